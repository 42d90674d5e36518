"""The compare gate as CI sees it: JUnit XML read with a real JUnit parser, the JSON rows, the
per-row tolerances file (first match wins) and the exit codes 0 / 1 / 2."""

from __future__ import annotations

import csv
import json
import shutil

import pytest
from junitparser import Failure, JUnitXml, Skipped
from typer.testing import CliRunner

from loadcalc.cli import app
from tests.conftest import ROOT

BASELINE = ROOT / "configs" / "baselines" / "ci_small"
SHIPPED_TOLERANCES = ROOT / "configs" / "baselines" / "tolerances.yaml"
FILES = ("extremes.csv", "fatigue.csv")
N_EXT = len((BASELINE / "extremes.csv").read_text().splitlines()) - 1  # rows of each table
N_FAT = len((BASELINE / "fatigue.csv").read_text().splitlines()) - 1
NEXT_LINE = f"line {N_EXT + 2}"  # the first line after the table
runner = CliRunner()


def _copy(dst):
    dst.mkdir()
    for name in FILES:
        shutil.copy(BASELINE / name, dst / name)
    return dst


def _keys(name):
    with open(BASELINE / name, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if name == "fatigue.csv":
        return [f"{r['channel']} DEL m={r['m']}" for r in rows]
    return [f"{r['channel']} {r['kind']}" for r in rows]


def _edit(path, key, scale=None, drop=False, add=None):
    """Scale the value of row ``key`` ("<channel>,<kind>") of an extremes table, or drop it, or
    add a copy of it under the channel ``add``; returns the old value."""
    lines = path.read_text().splitlines()
    (i,) = [i for i, line in enumerate(lines) if line.startswith(key + ",")]
    cells = lines[i].split(",")
    old = float(cells[4])
    if scale is not None:
        cells[4] = repr(old * scale)
        lines[i] = ",".join(cells)
    if drop:
        del lines[i]
    if add is not None:
        lines.append(",".join([add] + cells[1:]))
    path.write_text("\n".join(lines) + "\n")
    return old


def _gate(base, cur, tmp_path, *extra):
    junit, js = tmp_path / "gate.xml", tmp_path / "gate.json"
    argv = ["compare", str(base), str(cur), "--junit", str(junit), "--json", str(js), *extra]
    res = runner.invoke(app, argv)
    return res, junit, js


def _no_nan(text):
    def refuse(constant):
        raise AssertionError(f"{constant} in the JSON")

    return json.loads(text, parse_constant=refuse)


def _results(xml):
    """{(suite, case): [results]} and check every suite's counts against its children."""
    cases = {}
    totals = dict.fromkeys(("tests", "failures", "errors", "skipped"), 0)
    assert isinstance(xml, JUnitXml)
    for suite in xml:
        children = list(suite)
        failures = sum(any(isinstance(r, Failure) for r in c.result) for c in children)
        skipped = sum(any(isinstance(r, Skipped) for r in c.result) for c in children)
        assert (suite.tests, suite.failures, suite.errors, suite.skipped) == (
            len(children),
            failures,
            0,
            skipped,
        ), suite.name
        for key, n in zip(totals, (len(children), failures, 0, skipped), strict=True):
            totals[key] += n
        for c in children:
            cases[(suite.name, c.name)] = c
    assert (xml.tests, xml.failures, xml.errors, xml.skipped) == tuple(totals.values())
    return cases


def test_a_planted_growth_is_one_junit_failure_and_its_json_row(tmp_path):
    cur = _copy(tmp_path / "cur")
    base_value = _edit(cur / "extremes.csv", "joint.J12.resultant,max", scale=1.10)
    res, junit, js = _gate(BASELINE, cur, tmp_path, "--tolerance", "5%")
    assert res.exit_code == 1, res.output
    cases = _results(JUnitXml.fromfile(str(junit)))
    suites = [s for s, _ in dict.fromkeys(cases)]
    assert suites == ["extremes.csv"] * N_EXT + ["fatigue.csv"] * N_FAT
    assert sorted(cases) == sorted((n, k) for n in FILES for k in _keys(n))
    failed = {k: c for k, c in cases.items() if not c.is_passed}
    assert list(failed) == [("extremes.csv", "joint.J12.resultant max")]
    (failure,) = failed["extremes.csv", "joint.J12.resultant max"].result
    cur_value = base_value * 1.10
    for words in (f"{base_value:.6g} N", f"{cur_value:.6g} N", "+10.0%", "tolerance 5.0%"):
        assert words in failure.message, (words, failure.message)
    assert f"{cur_value - base_value:+.6g} N" in failure.message

    doc = _no_nan(js.read_text())
    assert doc["passed"] is False and doc["counts"]["grew"] == 1
    assert len(doc["rows"]) == N_EXT + N_FAT
    (row,) = [r for r in doc["rows"] if r["key"] == "joint.J12.resultant max"]
    assert row["file"] == "extremes.csv" and row["unit"] == "N" and row["status"] == "grew"
    assert row["baseline"] == base_value and row["current"] == pytest.approx(cur_value)
    assert row["relative"] == pytest.approx((row["current"] - row["baseline"]) / row["baseline"])
    assert row["relative"] == pytest.approx(0.10) and row["tolerance"] == 0.05
    others = {r["status"] for r in doc["rows"] if r is not row}
    assert others == {"same"} and all(r["unit"] for r in doc["rows"])


def test_an_unchanged_result_passes_with_every_row_a_passed_testcase(tmp_path):
    res, junit, js = _gate(BASELINE, BASELINE, tmp_path)
    assert res.exit_code == 0, res.output
    cases = _results(JUnitXml.fromfile(str(junit)))
    assert len(cases) == N_EXT + N_FAT and all(c.is_passed for c in cases.values())
    assert _no_nan(js.read_text())["passed"] is True


def test_a_missing_row_fails_the_gate_and_a_new_row_passes_with_a_note(tmp_path):
    cur = _copy(tmp_path / "cur")
    _edit(cur / "extremes.csv", "joint.J4.resultant,max", drop=True)
    _edit(cur / "extremes.csv", "joint.J2.resultant,max", add="joint.J99.resultant")
    res, junit, js = _gate(BASELINE, cur, tmp_path)
    assert res.exit_code == 1, res.output
    cases = _results(JUnitXml.fromfile(str(junit)))
    (missing,) = [c for c in cases.values() if not c.is_passed]
    assert missing.name == "joint.J4.resultant max" and missing.is_failure
    assert "missing" in missing.result[0].message and " N" in missing.result[0].message
    new = cases["extremes.csv", "joint.J99.resultant max"]
    assert new.is_passed and "new row" in new.system_out
    rows = {r["key"]: r for r in _no_nan(js.read_text())["rows"]}
    assert rows["joint.J4.resultant max"]["status"] == "missing"
    assert rows["joint.J4.resultant max"]["current"] is None
    assert rows["joint.J99.resultant max"]["status"] == "new"
    assert rows["joint.J99.resultant max"]["baseline"] is None

    only_new = _copy(tmp_path / "only_new")
    _edit(only_new / "extremes.csv", "joint.J2.resultant,max", add="joint.J99.resultant")
    assert _gate(BASELINE, only_new, tmp_path)[0].exit_code == 0


def test_a_tolerances_file_loosens_one_channel_only(tmp_path):
    cur = _copy(tmp_path / "cur")
    for key in ("joint.J12.resultant,max", "joint.J11.resultant,max"):
        _edit(cur / "extremes.csv", key, scale=1.10)
    tolerances = tmp_path / "tolerances.yaml"
    tolerances.write_text('"joint.J12.*": 15%\n')
    res, junit, js = _gate(BASELINE, cur, tmp_path, "--tolerances", str(tolerances))
    assert res.exit_code == 1, res.output
    cases = _results(JUnitXml.fromfile(str(junit)))
    assert [k for k, c in cases.items() if not c.is_passed] == [
        ("extremes.csv", "joint.J11.resultant max")
    ]
    rows = {r["key"]: r for r in _no_nan(js.read_text())["rows"]}
    j12, j11 = rows["joint.J12.resultant max"], rows["joint.J11.resultant max"]
    assert (j12["status"], j12["tolerance"], j12["rule"]) == ("same", 0.15, "joint.J12.*")
    assert (j11["status"], j11["tolerance"], j11["rule"]) == ("grew", 0.05, "--tolerance")
    assert j12["relative"] == pytest.approx(j11["relative"]) == pytest.approx(0.10)


def test_the_first_matching_pattern_sets_the_tolerance(tmp_path):
    cur = _copy(tmp_path / "cur")
    _edit(cur / "extremes.csv", "joint.J12.resultant,max", scale=1.10)
    narrow_first = tmp_path / "narrow_first.yaml"
    narrow_first.write_text('"joint.J12.resultant max": 20%\n"joint.*": 1%\n')
    res, _, js = _gate(BASELINE, cur, tmp_path, "--tolerances", str(narrow_first))
    assert res.exit_code == 0, res.output
    rows = {r["key"]: r for r in _no_nan(js.read_text())["rows"]}
    assert rows["joint.J12.resultant max"]["tolerance"] == 0.20
    assert rows["joint.J12.resultant min"]["tolerance"] == 0.01
    wide_first = tmp_path / "wide_first.yaml"
    wide_first.write_text('"joint.*": 1%\n"joint.J12.resultant max": 20%\n')
    res, _, js = _gate(BASELINE, cur, tmp_path, "--tolerances", str(wide_first))
    assert res.exit_code == 1, res.output
    rows = {r["key"]: r for r in _no_nan(js.read_text())["rows"]}
    assert rows["joint.J12.resultant max"]["tolerance"] == 0.01
    assert f"{wide_first}: joint.J12.resultant max: sets the tolerance of no row" in res.output


def test_a_skipped_pattern_is_junit_skipped_and_not_gated(tmp_path):
    cur = _copy(tmp_path / "cur")
    _edit(cur / "extremes.csv", "joint.J12.resultant,max", scale=1.50)
    _edit(cur / "extremes.csv", "joint.J12.fx_local,max", drop=True)
    tolerances = tmp_path / "tolerances.yaml"
    tolerances.write_text('"joint.J12.*": skip\n')
    res, junit, _ = _gate(BASELINE, cur, tmp_path, "--tolerances", str(tolerances))
    assert res.exit_code == 0, res.output
    cases = _results(JUnitXml.fromfile(str(junit)))
    skipped = sorted(k for k, c in cases.items() if c.is_skipped)
    expected = [(n, k) for n in FILES for k in _keys(n) if k.startswith("joint.J12.")]
    assert skipped == sorted(expected) and len(expected) == 6 + 6
    assert not any(c.is_failure for c in cases.values())


@pytest.mark.parametrize(
    ("text", "key", "words"),
    [
        ('"soil.*": 10%\n"joint.*.resultant max": 5\n', "joint.*.resultant max", "ambiguous"),
        ('"soil.*": true\n', "soil.*", "got true"),
        ('"stop.*": [1, 2]\n', "stop.*", "got a list"),
        ('"stop.*": 3%\n"stop.*": 4%\n', "line 2", "duplicated key 'stop.*'"),
    ],
)
def test_a_malformed_tolerances_file_is_a_one_line_error(tmp_path, text, key, words):
    tolerances = tmp_path / "tol.yaml"
    tolerances.write_text(text)
    res, junit, js = _gate(BASELINE, BASELINE, tmp_path, "--tolerances", str(tolerances))
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.strip().splitlines() if x]
    assert len(lines) == 1 and "Traceback" not in res.output
    assert lines[0].startswith(f"{tolerances}: {key}") and words in lines[0], lines[0]
    assert not junit.exists() and not js.exists()


def _set_value(text, value):
    """The extremes table with the value cell of its joint.J12.resultant max row set."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("joint.J12.resultant,max,"):
            cells = line.split(",")
            cells[4] = value
            lines[i] = ",".join(cells)
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(
    ("edit", "words"),
    [
        (lambda t: t, None),  # the control: the unedited copy passes
        (
            lambda t: _set_value(t, "abc"),
            "row joint.J12.resultant max: value: 'abc' is not a number",
        ),
        (lambda t: _set_value(t, "nan"), "row joint.J12.resultant max: value: 'nan' is not finite"),
        (lambda t: _set_value(t, ""), "row joint.J12.resultant max: value: '' is not a number"),
        (lambda t: t.replace(",time [s],value,", ",time [s],peak,", 1), "no column value"),
        (lambda t: t + "joint.J1.fx_local,max\n", f"{NEXT_LINE}: fewer cells than the header"),
        (
            lambda t: t + t.splitlines()[1] + "\n",
            f"{NEXT_LINE}: row joint.J1.fx_local max given twice",
        ),
    ],
)
def test_unreadable_results_are_bad_input(tmp_path, edit, words):
    cur = _copy(tmp_path / "cur")
    table = cur / "extremes.csv"
    table.write_text(edit(table.read_text()))
    res, junit, _ = _gate(BASELINE, cur, tmp_path)
    if words is None:
        assert res.exit_code == 0, res.output
        return
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.strip().splitlines() if x]
    assert len(lines) == 1 and lines[0].startswith(f"{table}: ") and words in lines[0], lines
    assert not junit.exists()


@pytest.mark.parametrize("side", ["baseline", "current"])
@pytest.mark.parametrize(
    "cut",
    [
        lambda t: t.splitlines()[0] + "\n",  # the header only
        lambda t: t.splitlines()[0][: t.splitlines()[0].index(",phase") + 4],  # mid-header
    ],
)
def test_a_table_cut_off_or_emptied_fails_the_gate(tmp_path, side, cut):
    """An extremes.csv with no rows against one with rows compares nothing: a one-line error
    naming the emptied file, exit 2, no JUnit file (the gate used to pass, every row new)."""
    base, cur = _copy(tmp_path / "base"), _copy(tmp_path / "cur")
    table = (base if side == "baseline" else cur) / "extremes.csv"
    table.write_text(cut(table.read_text()))
    res, junit, js = _gate(base, cur, tmp_path, "--tolerance", "5%")
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.strip().splitlines() if x]
    assert (
        len(lines) == 1
        and lines[0].startswith(f"{table}: no rows, while ")
        and (f"has {N_EXT}" in lines[0])
    ), lines
    assert not junit.exists() and not js.exists()


def test_empty_tables_on_both_sides_are_not_a_cut(tmp_path):
    """A table empty on both sides (a catalogue's fatigue.csv has no rows) passes."""
    base, cur = _copy(tmp_path / "base"), _copy(tmp_path / "cur")
    for d in (base, cur):
        (d / "fatigue.csv").write_text((d / "fatigue.csv").read_text().splitlines()[0] + "\n")
    res, _, _ = _gate(base, cur, tmp_path, "--tolerance", "5%")
    assert res.exit_code == 0, res.output


def test_a_bare_number_tolerance_is_bad_input(tmp_path):
    res, junit, _ = _gate(BASELINE, BASELINE, tmp_path, "--tolerance", "5")
    assert res.exit_code == 2 and "ambiguous" in res.output and not junit.exists()


def test_a_run_peaks_table_is_one_suite_with_units_from_the_channel_names(tmp_path):
    base, cur = tmp_path / "base", tmp_path / "cur"
    header = "channel,kind,time [s],value\n"
    rows = ["joint.J1.resultant,max,1.0,100000.0", "cylinder.lift.pressure_piston,max,1.0,2.5e7"]
    for where, scale in ((base, 1.0), (cur, 1.08)):
        where.mkdir()
        pressure = f"cylinder.lift.pressure_piston,max,1.0,{2.5e7 * scale!r}"
        (where / "peaks.csv").write_text(header + rows[0] + "\n" + pressure + "\n")
    res, junit, js = _gate(base, cur, tmp_path)
    assert res.exit_code == 1, res.output
    xml = JUnitXml.fromfile(str(junit))
    cases = _results(xml)
    assert [s.name for s in xml] == ["peaks.csv"]
    (bad,) = [c for c in cases.values() if not c.is_passed]
    assert bad.name == "cylinder.lift.pressure_piston max"
    assert "2.5e+07 Pa" in bad.result[0].message and "2.7e+07 Pa" in bad.result[0].message
    units = {r["key"]: r["unit"] for r in _no_nan(js.read_text())["rows"]}
    assert units == {"joint.J1.resultant max": "N", "cylinder.lift.pressure_piston max": "Pa"}


def test_the_shipped_tolerances_file_loads_and_every_pattern_sets_a_row():
    res = runner.invoke(
        app, ["compare", str(BASELINE), str(BASELINE), "--tolerances", str(SHIPPED_TOLERANCES)]
    )
    assert res.exit_code == 0, res.output
    assert "warning" not in res.output and "gate passed" in res.output
