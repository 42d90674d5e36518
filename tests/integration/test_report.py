"""The report an engineer reads: its tables are the result tables row for row, its time
histories are of the case's own inputs (a history of other inputs is run again, one of the same
inputs is reused), a moved results folder still makes one, its header names the machine and the
inputs, the HTML is accessible and every value from the inputs comes out escaped."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import h5py
import html5lib
import numpy as np
import pandas as pd
import pytest
import yaml
from markdown_it import MarkdownIt
from typer.testing import CliRunner

from loadcalc import __version__
from loadcalc.cli import app
from loadcalc.config.loader import load_run, load_sweep
from loadcalc.numeric.model import NumericModel
from loadcalc.pipeline.case import run_case
from loadcalc.report.writer import md_escape, write_report
from loadcalc.store.run_store import run_inputs_sha256, write_run
from loadcalc.sweep.runner import run_sweep
from tests.conftest import DATA, ROOT

SWEEP = DATA / "sweep_small.yaml"
MACHINE = "powerllel_loader"
PLANTED = "<script>alert(1)</script>"
runner = CliRunner()


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """A sweep's results whose sweep file is gone (renamed after the sweep)."""
    root = tmp_path_factory.mktemp("report")
    sweep = root / "inputs" / "sweep.yaml"
    sweep.parent.mkdir()
    sweep.write_text(SWEEP.read_text().replace("../../configs", str(ROOT / "configs")))
    out = root / "results"
    run_sweep(load_sweep(sweep), sweep, out)
    sweep.rename(sweep.with_name("renamed.yaml"))
    return out


def _copy(results, tmp_path, name="results"):
    """A copy of the sweep's results to report on (the report writes governing/ into it)."""
    return shutil.copytree(results, tmp_path / name)


def _report(results, output, governing=2):
    res = runner.invoke(
        app, ["report", str(results), "-o", str(output), "--governing", str(governing)]
    )
    assert res.exit_code == 0, res.output
    return output.read_text(encoding="utf-8")


def _parse(text):
    return html5lib.parse(text, namespaceHTMLElements=False)


def _text(element) -> str:
    return "".join(element.itertext()).strip()


def _table(root, caption: str):
    """The table whose caption starts with ``caption``."""
    found = [
        t
        for t in root.iter("table")
        if t.find("caption") is not None and _text(t.find("caption")).startswith(caption)
    ]
    assert len(found) == 1, caption
    return found[0]


def _body_rows(table) -> list[list[str]]:
    return [[_text(td) for td in tr.findall("td")] for tr in table.find("tbody").findall("tr")]


def _manifest(results) -> dict:
    return json.loads((results / "manifest.json").read_text())


def _md_cells(line: str) -> list[str]:
    """The cells of a Markdown table row, split at the pipes that are not escaped."""
    assert line.startswith("| ") and line.endswith(" |"), line
    return [c.strip() for c in re.split(r"(?<!\\)\|", line[1:-1])]


def _unescape(cell: str) -> str:
    return re.sub(r"\\(.)", r"\1", cell)


def _md_tables(text: str) -> dict[str, tuple[list[str], list[list[str]]]]:
    """Every Markdown table by the caption line before it: (header, rows) as cell text."""
    lines = text.splitlines()
    tables = {}
    for k, line in enumerate(lines):
        if line.startswith("|---"):
            header = _md_cells(lines[k - 1])
            rows = []
            for row in lines[k + 1 :]:
                if not row.startswith("|"):
                    break
                rows.append(_md_cells(row))
            tables[lines[k - 3]] = (header, rows)
    return tables


def _pin_extremes(h5_path) -> dict[tuple[str, str], float]:
    """(channel, kind) → the max or min of each pin resultant of a results.h5."""
    out = {}
    with h5py.File(h5_path, "r") as f:
        for joint, g in f["joints"].items():
            if isinstance(g, h5py.Group):
                force = np.hypot(*g["force"][()].T)
                out[(f"joint.{joint}.resultant", "max")] = float(force.max())
                out[(f"joint.{joint}.resultant", "min")] = float(force.min())
    return out


def _case_hash(results, case) -> str:
    with h5py.File(results / "cases" / f"{case}.h5", "r") as f:
        return run_inputs_sha256(str(f.attrs["config"]))


def _history_hash(path) -> str:
    with h5py.File(path, "r") as f:
        return str(f.attrs["inputs_sha256"])


def test_html_report_is_accessible_and_its_tables_are_the_result_tables(swept, tmp_path):
    results = _copy(swept, tmp_path)
    html = tmp_path / "report.html"
    root = _parse(_report(results, html))
    assert root.get("lang") == "en"
    title = _text(root.find("head/title"))
    assert MACHINE in title and "sweep" in title
    header = _text(root.find("body/main/header"))
    manifest = _manifest(results)
    for fact in (MACHINE, "sweep.yaml", manifest["inputs"], __version__, "4 (4 done, 0 failed)"):
        assert fact in header, fact
    tables = list(root.iter("table"))
    assert len(tables) >= 5
    for table in tables:
        heads = table.findall("thead/tr/th")
        assert heads and all(th.get("scope") == "col" and _text(th) for th in heads)
        rows = _body_rows(table)
        assert rows and all(len(r) == len(heads) for r in rows)
    csv = pd.read_csv(results / "extremes.csv", keep_default_na=False)
    every = _table(root, "Every row of extremes.csv")
    rows = _body_rows(every)
    assert len(rows) == len(csv)
    assert [(r[0], r[1], r[4], r[6], r[7]) for r in rows] == list(
        zip(csv["channel"], csv["kind"], csv["case"], csv["phase"], csv["mechanism"], strict=True)
    )
    units = {"N": 1e3, "Pa": 1e6, "N*m": 1e3}
    for r, (value, unit) in zip(rows, zip(csv["value"], csv["unit"], strict=True), strict=True):
        assert float(r[2]) == pytest.approx(value / units.get(unit, 1.0), rel=1e-3, abs=0.051)
    cases = _table(root, "Every case of the sweep")
    assert len(_body_rows(cases)) == len(manifest["cases"]) == 4
    images = list(root.iter("img"))
    assert len(images) == 3  # the envelopes and two governing cases
    for img in images:
        assert len(img.get("alt", "").strip()) > 40
        assert (html.parent / img.get("src")).is_file()
    histories = [img for img in images if "history_" in img.get("src")]
    governing = sorted(p.name for p in (results / "governing").iterdir())
    assert len(histories) == 2 and len(governing) == 2
    for img, case in zip(histories, governing, strict=True):
        assert case in img.get("alt") and MACHINE in img.get("alt")


def test_values_from_the_inputs_come_out_escaped(swept, tmp_path):
    """A planted channel and case parameter holding markup and table syntax stay text: no
    script element in the HTML, no split cell, emphasis or raw HTML in the Markdown."""
    results = _copy(swept, tmp_path)
    channel = f"joint.J1{PLANTED}.resultant"
    with h5py.File(results / "extremes.h5", "r+") as f:
        rec = f["extremes"][()]
        rec["channel"][0] = channel.encode() if rec.dtype["channel"].kind == "S" else channel
        f["extremes"][...] = rec
    parameters = f"soil=a|b {PLANTED} *bold* _under_ [link](x) &amp;"
    cases = pd.read_csv(results / "cases.csv", dtype=str, keep_default_na=False)
    cases.loc[0, "parameters"] = parameters
    cases.to_csv(results / "cases.csv", index=False)
    text = _report(results, tmp_path / "report.html", governing=1)
    root = _parse(text)
    assert list(root.iter("script")) == []
    assert "&lt;script&gt;" in text
    every = _body_rows(_table(root, "Every row of extremes.csv"))
    assert every[0][0] == channel
    case_rows = _body_rows(_table(root, "Every case of the sweep"))
    assert case_rows[0][3] == parameters

    md = _report(results, tmp_path / "report.md", governing=1)
    tables = _md_tables(md)
    for header, rows in tables.values():
        assert all(len(r) == len(header) for r in rows)
    header, rows = next(t for caption, t in tables.items() if caption.startswith("Every case"))
    assert _unescape(rows[0][header.index("parameters")]) == parameters
    header, rows = next(t for c, t in tables.items() if c.startswith("Every row of extremes"))
    assert _unescape(rows[0][0]) == channel
    rendered = MarkdownIt().enable("table").render(md)
    assert "<script>" not in rendered and "<em>" not in rendered and "<a href" not in rendered
    assert "&amp;amp;" in rendered  # the planted entity is text, not an ampersand


def test_markdown_report_lists_every_extreme_row_with_escaped_names(swept, tmp_path):
    results = _copy(swept, tmp_path)
    md_path = tmp_path / "out" / "report.md"
    md = _report(results, md_path)
    csv = pd.read_csv(results / "extremes.csv", keep_default_na=False)
    tables = _md_tables(md)
    header, rows = next(t for c, t in tables.items() if c.startswith("Every row of extremes"))
    assert header[:2] == ["channel", "kind"] and len(rows) == len(csv)
    assert [_unescape(r[0]) for r in rows] == list(csv["channel"])
    assert [_unescape(r[header.index("mechanism")]) for r in rows] == list(csv["mechanism"])
    underscored = [r[0] for r in rows if "_" in _unescape(r[0])]
    assert underscored and all(re.search(r"(?<!\\)_", c) is None for c in underscored)
    links = re.findall(r"!\[([^\]]+)\]\(([^)]+)\)", md)
    assert len(links) == 3
    for alt, src in links:
        assert len(alt) > 40 and (md_path.parent / src).is_file()
    assert f"- Machine: {md_escape(MACHINE)} (4 cases)" in md


def test_a_history_of_other_inputs_is_run_again_one_of_the_same_is_reused(swept, tmp_path):
    """governing/ of an earlier sweep into the same folder, with other inputs (planted: case
    B's history as case A's), is simulated again, and then agrees with extremes.csv; the
    history of unchanged inputs is not touched."""
    results = _copy(swept, tmp_path)
    _report(results, tmp_path / "first.md")
    a, b = sorted((results / "governing").iterdir(), key=lambda p: p.name)
    shutil.copy2(b / "results.h5", a / "results.h5")
    assert _history_hash(a / "results.h5") != _case_hash(results, a.name)
    before = {p.name: (p / "results.h5").stat() for p in (a, b)}
    text = _report(results, tmp_path / "second.md")
    after = {p.name: (p / "results.h5").stat() for p in (a, b)}
    assert after[b.name].st_ino == before[b.name].st_ino  # reused, not run again
    assert after[b.name].st_mtime_ns == before[b.name].st_mtime_ns
    assert after[a.name].st_ino != before[a.name].st_ino  # run again
    for case in (a, b):
        assert _history_hash(case / "results.h5") == _case_hash(results, case.name)
    csv = pd.read_csv(results / "extremes.csv", keep_default_na=False)
    checked = 0
    for case in (a, b):
        extremes = _pin_extremes(case / "results.h5")
        rows = csv[(csv["case"] == case.name) & csv["channel"].str.endswith(".resultant")]
        for channel, kind, value in zip(rows["channel"], rows["kind"], rows["value"], strict=True):
            assert extremes[(channel, kind)] == pytest.approx(value, rel=1e-8)
            checked += 1
    assert checked > 0
    assert "Warning" not in text and "Not shown" not in text


def test_a_stale_history_passed_in_is_not_plotted(swept, tmp_path):
    """write_report plots a history only when its inputs hash is its case's own."""
    results = _copy(swept, tmp_path)
    _report(results, tmp_path / "first.md")
    a, b = sorted((results / "governing").iterdir(), key=lambda p: p.name)
    md = tmp_path / "second.md"
    write_report(results, md, {a.name: b / "results.h5", b.name: b / "results.h5"})
    text = md.read_text()
    assert "Not shown" in text.split(f"## Time histories: {a.name}")[1].split("##")[0]
    figures = sorted(p.name for p in (tmp_path / "second_files").glob("history_*.png"))
    assert figures == [f"history_{b.name}.png"]


def test_a_moved_results_folder_still_makes_its_report(swept, tmp_path):
    """Without the sweep file (renamed) and from a copy at another path, the governing cases
    are re-run from their own resolved runs; the report names no absolute path."""
    sweep_file = _manifest(swept)["sweep_file"]
    assert not Path(sweep_file).exists()
    results = _copy(swept, tmp_path / "elsewhere", "renamed results")
    html = tmp_path / "report.html"
    text = _report(results, html)
    root = _parse(text)
    histories = [img for img in root.iter("img") if "history_" in img.get("src")]
    assert len(histories) == 2
    for img in histories:
        assert (html.parent / img.get("src")).is_file()
    assert len(list((results / "governing").glob("*/results.h5"))) == 2
    assert not (swept / "governing").exists()
    assert str(tmp_path) not in text and sweep_file not in text
    assert "governing/" in text


def test_run_report_names_the_machine_and_its_inputs(tmp_path):
    loaded = load_run(ROOT / "configs" / "runs" / "dig_table1.yaml")
    model = NumericModel(loaded.run.machine)
    result = run_case(loaded.run, model)
    config = yaml.safe_dump(loaded.resolved, sort_keys=False)
    out = tmp_path / "run"
    write_run(out, result, config)
    html = tmp_path / "run.html"
    root = _parse(_report(out, html))
    header = _text(root.find("body/main/header"))
    assert MACHINE in header and run_inputs_sha256(config) in header
    peaks = pd.read_csv(out / "peaks.csv", keep_default_na=False)
    rows = _body_rows(_table(root, "Every row of peaks.csv"))
    assert [(r[0], r[1]) for r in rows] == list(zip(peaks["channel"], peaks["kind"], strict=True))
    for table in root.iter("table"):
        assert table.findall("thead/tr/th")
    images = list(root.iter("img"))
    assert len(images) == 1 and "run" in images[0].get("alt")
    assert (html.parent / images[0].get("src")).is_file()
