"""Sweeps end to end: determinism, pool and Dask agree, resume after a kill, concurrency of
the extreme rows, failed cases, the CI compare gate and the FEA export's free bodies."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_sweep
from loadcalc.gate.compare import compare
from loadcalc.store.read import read_table
from loadcalc.store.sweep_store import read_manifest
from loadcalc.sweep.runner import run_sweep
from tests.conftest import DATA

SWEEP = DATA / "sweep_small.yaml"
TABLES = ("extremes.csv", "fatigue.csv", "envelope.csv")
runner = CliRunner()


@pytest.fixture
def swept(small_sweep):
    return small_sweep


def _same_tables(a, b):
    for name in TABLES:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_sweep_reduces_every_case(swept):
    out, summary = swept
    assert summary.cases == 4 and summary.ran == 4 and not summary.failed
    manifest = json.loads((out / "manifest.json").read_text())
    assert {e["status"] for e in manifest["cases"].values()} == {"done"}
    weights = [e["weight"] for e in manifest["cases"].values()]
    assert sorted(weights) == pytest.approx([0.15, 0.15, 0.35, 0.35])


def test_twice_gives_identical_tables_and_rows_are_simultaneous(swept, tmp_path):
    """A second run (keeping every case's full results) writes the same tables byte for byte;
    every extreme row's concurrent values are the case's histories at that very sample."""
    out, _ = swept
    spec = load_sweep(SWEEP).model_copy(update={"histories": True})
    run_sweep(spec, SWEEP, tmp_path)
    _same_tables(out, tmp_path)
    table = read_table(tmp_path)
    for r in range(0, len(table.channel), 7):
        with h5py.File(tmp_path / "cases" / table.case[r] / "results.h5", "r") as f:
            k = int(np.flatnonzero(f["time"][()] == table.time[r])[0])
            for j in ("J1", "J12", "J10"):
                got = f[f"joints/{j}/force"][k]
                want = [
                    table.concurrent[r, table.names.index(f"joint.{j}.fx")],
                    table.concurrent[r, table.names.index(f"joint.{j}.fy")],
                ]
                np.testing.assert_array_equal(got, want)
            lift = f["cylinders/lift/pressure_piston"][k]
            assert lift == table.concurrent[r, table.names.index("cylinder.lift.pressure_piston")]


def test_process_pool_and_dask_give_the_same_tables(swept, tmp_path):
    from distributed import LocalCluster

    out, _ = swept
    spec = load_sweep(SWEEP)
    run_sweep(spec, SWEEP, tmp_path / "pool", workers=2)
    _same_tables(out, tmp_path / "pool")
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as c:
        run_sweep(spec, SWEEP, tmp_path / "dask", scheduler=c.scheduler_address)
    _same_tables(out, tmp_path / "dask")


def test_one_pool_serves_several_sweeps(swept, tmp_path):
    """An executor kept open across sweeps (the envelope's stages) runs them in the same
    worker processes, started once, and writes the same tables as a sweep of its own."""
    from loadcalc.sweep.executor import LocalPool

    out, _ = swept
    spec = load_sweep(SWEEP)
    with LocalPool(2) as pool:
        run_sweep(spec, SWEEP, tmp_path / "a", executor=pool)
        first = pool.worker_pids()
        run_sweep(spec, SWEEP, tmp_path / "b", executor=pool)
        assert pool.worker_pids() == first and len(first) == 2
        assert pool.pools_started == 1
    assert pool.worker_pids() == frozenset()
    _same_tables(out, tmp_path / "a")
    _same_tables(out, tmp_path / "b")


def test_a_killed_sweep_resumes_with_only_the_rest(swept, tmp_path):
    out, _ = swept
    cmd = [sys.executable, "-m", "loadcalc", "sweep", str(SWEEP), "-o", str(tmp_path)]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    done = 0
    while time.time() < deadline and proc.poll() is None:
        manifest = read_manifest(tmp_path)  # the manifest with its journal of finished cases
        if manifest is not None:
            done = sum(e["status"] == "done" for e in manifest["cases"].values())
            if done >= 2:
                os.kill(proc.pid, signal.SIGKILL)
                break
        time.sleep(0.02)
    proc.wait()
    if done < 2 or done >= 4:
        pytest.skip(f"could not interrupt the sweep mid-way (done {done})")
    first = read_manifest(tmp_path)["cases"]
    finished = {n for n, e in first.items() if e["status"] == "done"}
    result = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert f"4 cases ({4 - len(finished)} run now)" in result.stdout
    after = read_manifest(tmp_path)["cases"]
    assert all(after[n]["session"] == 1 for n in finished)  # kept, not rerun
    assert all(after[n]["session"] == 2 for n in after if n not in finished)
    _same_tables(out, tmp_path)


def test_a_failed_case_is_recorded_and_the_sweep_goes_on(tmp_path):
    """A case that fails while it runs (here its solver's work bound is spent, a valid input)
    is recorded with its error; the others finish (a case the schema refuses is refused with
    the sweep before any case runs: test_hostile_inputs)."""
    text = SWEEP.read_text().replace("[2.0, 4.0]", "[20000000, 2000]")
    text = text.replace("operator.dig.band_gain.lift", "limits.max_rhs_calls")
    bad = tmp_path / "bad_sweep.yaml"
    bad.write_text(text.replace("../../configs", str(DATA.parent.parent / "configs")))
    summary = run_sweep(load_sweep(bad), bad, tmp_path / "out")
    assert len(summary.failed) == 2 and summary.extremes is not None
    for _, error in summary.failed:
        assert "no progress" in error and "limits.max_rhs_calls" in error
    cases = (tmp_path / "out" / "cases.csv").read_text()
    assert cases.count(",failed,") == 2 and cases.count(",done,") == 2
    # the command says so and exits 3, so a CI gate cannot pass on a partial envelope
    res = runner.invoke(app, ["sweep", str(bad), "-o", str(tmp_path / "cli")])
    assert res.exit_code == 3, res.output
    assert "2 of 4 cases failed" in res.output


def test_extreme_rows_carry_the_phase_and_mechanism_of_their_governing_case(swept):
    """extremes.csv/.h5 name, per row, the phase and mechanism of the governing case's own
    extreme row (cases/<case>.h5), as text."""
    import pandas as pd

    from loadcalc.store.sweep_store import load_outcome

    out, _ = swept
    csv = pd.read_csv(out / "extremes.csv")
    assert list(csv.columns[5:8]) == ["unit", "phase", "mechanism"]
    assert (csv["mechanism"].str.len() > 0).all() and (csv["phase"].str.len() > 0).all()
    table = read_table(out)
    assert table.mechanism == tuple(csv["mechanism"]) and table.phase == tuple(csv["phase"])
    with h5py.File(out / "extremes.h5", "r") as f:
        for field in ("phase", "mechanism"):
            assert h5py.check_string_dtype(f["extremes"].dtype[field]).encoding == "utf-8"
    for r in range(len(table.channel)):
        own = load_outcome(out, table.case[r]).extremes
        i = list(zip(own.channel, own.kind, strict=True)).index((table.channel[r], table.kind[r]))
        assert own.time[i] == table.time[r]
        assert (own.phase[i], own.mechanism[i]) == (table.phase[r], table.mechanism[r])


def test_compare_ignores_the_phase_and_mechanism_columns(swept, tmp_path):
    """A baseline written before the text columns compares row for row as before."""
    import pandas as pd

    out, _ = swept
    old = tmp_path / "old"
    old.mkdir()
    table = pd.read_csv(out / "extremes.csv", dtype=str, keep_default_na=False)
    table.drop(columns=["phase", "mechanism"]).to_csv(old / "extremes.csv", index=False)
    (old / "fatigue.csv").write_text((out / "fatigue.csv").read_text())
    changes = compare(old, out, 0.0)
    assert changes and {c.status for c in changes} == {"same"}


def test_compare_gates_on_growth(swept, tmp_path):
    out, _ = swept
    same = runner.invoke(app, ["compare", str(out), str(out), "--tolerance", "5%"])
    assert same.exit_code == 0, same.output
    planted = tmp_path / "planted"
    planted.mkdir()
    lines = (out / "extremes.csv").read_text().splitlines()
    for i, line in enumerate(lines):
        if line.startswith("joint.J12.resultant,max"):
            cells = line.split(",")
            cells[4] = repr(float(cells[4]) * 1.10)  # a 10 % larger peak
            lines[i] = ",".join(cells)
    (planted / "extremes.csv").write_text("\n".join(lines) + "\n")
    (planted / "fatigue.csv").write_text((out / "fatigue.csv").read_text())
    grew = runner.invoke(app, ["compare", str(out), str(planted), "--tolerance", "5%"])
    assert grew.exit_code == 1
    assert "1 grew" in grew.output and "+10.0%" in grew.output
    changes = compare(out, planted, 0.05)
    assert [c.key for c in changes if c.status == "grew"] == ["joint.J12.resultant max"]
    shrank = runner.invoke(app, ["compare", str(planted), str(out), "--tolerance", "5%"])
    assert shrank.exit_code == 0 and "shrank" in shrank.output


def test_report_shows_the_governing_cases(swept, tmp_path):
    """The report lists the extremes of extremes.csv and plots the governing cases, which it
    re-runs: a re-run reproduces the extreme it governs exactly (determinism)."""
    out, _ = swept
    md = tmp_path / "report.md"
    res = runner.invoke(app, ["report", str(out), "-o", str(md), "--governing", "2"])
    assert res.exit_code == 0, res.output
    text = md.read_text()
    table = read_table(out)
    # the largest pin load is listed (J12 with the earlier Powerllel geometry, the Y-link now)
    pins = [i for i, c in enumerate(table.channel) if c.startswith("joint.")]
    r = max(pins, key=lambda i: abs(table.value[i]))
    row = f"| {table.channel[r]} | {table.kind[r]} | {table.value[r] / 1e3:.1f} | kN | "
    assert f"{row}{table.case[r]} |" in text
    figures = sorted(p.name for p in (tmp_path / "report_files").glob("*.png"))
    assert "envelopes.png" in figures and len(figures) == 3
    for png in (tmp_path / "report_files").glob("*.png"):
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    checked = 0
    for case_dir in (out / "governing").iterdir():
        with h5py.File(case_dir / "results.h5", "r") as f:
            for i, channel in enumerate(table.channel):
                if table.case[i] == case_dir.name and channel.endswith(".resultant"):
                    joint = channel.split(".")[1]
                    force = np.hypot(*f[f"joints/{joint}/force"][()].T)
                    extreme = force.max() if table.kind[i] == "max" else force.min()
                    assert extreme == table.value[i]
                    checked += 1
    assert checked > 0
    html = tmp_path / "report.html"
    assert runner.invoke(app, ["report", str(out), "-o", str(html)]).exit_code == 0
    assert html.read_text().count("<table>") >= 3


@pytest.mark.parametrize(
    "args, words",
    [
        (["sweep", "{bad_sweep}", "-o", "{tmp}/o"], "lists differ in length"),
        (["export", "{out}", "--part", "stick", "-o", "{tmp}/x.csv"], "'stick' is not a body"),
        (["export", "{out}", "--part", "boom", "--format", "step", "-o", "{tmp}/x"], "--format"),
        (["compare", "{tmp}", "{out}"], "extremes.csv: missing (the other side has it)"),
        (["report", "{tmp}/nothing", "-o", "{tmp}/r.md"], "no extremes.h5"),
    ],
)
def test_bad_workflow_input_is_a_one_line_error(swept, tmp_path, args, words):
    out, _ = swept
    bad = tmp_path / "bad_sweep.yaml"
    text = SWEEP.read_text().replace("weight: [0.7, 0.3]", "weight: [0.7, 0.2, 0.1]")
    bad.write_text(text.replace("../../configs", str(DATA.parent.parent / "configs")))
    (tmp_path / "nothing").mkdir()
    argv = [a.format(bad_sweep=bad, tmp=tmp_path, out=out) for a in args]
    res = runner.invoke(app, argv)
    assert res.exit_code == 2, res.output
    lines = [x for x in res.output.strip().splitlines() if x]
    assert len(lines) == 1 and words in lines[0] and "Traceback" not in res.output


def test_resume_refuses_changed_inputs(tmp_path):
    """After a soil file a case uses has changed, --resume is a clear error, not a mixed table."""
    configs = DATA.parent.parent / "configs"
    soil = tmp_path / "soil.yaml"
    soil.write_text((configs / "soils" / "worley_table1.yaml").read_text())
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"name: t\nbase: {configs / 'runs' / 'dig_table1.yaml'}\n"
        f"parameters:\n  - cases: [{{soil: {soil}}}]\n"
    )
    out = tmp_path / "out"
    first = runner.invoke(app, ["sweep", str(sweep), "-o", str(out)])
    assert first.exit_code == 0, first.output
    soil.write_text(soil.read_text().replace("density: 1400.0", "density: 1500.0"))
    res = runner.invoke(app, ["sweep", str(sweep), "-o", str(out), "--resume"])
    assert res.exit_code == 2 and "inputs changed" in res.output


def test_compare_of_run_peak_tables_scales_each_unit_alone(tmp_path):
    """A peaks.csv without a unit column (written before it had one): units come from the
    channel names, so a 10 % rise of a pin force is 10 %, not diluted by the pressures' scale."""
    from loadcalc.gate.compare import compare as compare_tables

    base, cur = tmp_path / "base", tmp_path / "cur"
    base.mkdir()
    cur.mkdir()
    header = "channel,kind,time [s],value\n"
    rows = ["joint.J1.resultant,max,1.0,100000.0", "cylinder.lift.pressure_piston,max,1.0,2.5e7"]
    (base / "peaks.csv").write_text(header + "\n".join(rows) + "\n")
    rows[0] = "joint.J1.resultant,max,1.0,110000.0"
    (cur / "peaks.csv").write_text(header + "\n".join(rows) + "\n")
    (change,) = [c for c in compare_tables(base, cur, 0.05) if c.status == "grew"]
    assert change.key == "joint.J1.resultant max" and change.relative == pytest.approx(0.10)
