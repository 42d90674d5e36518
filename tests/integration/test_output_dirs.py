"""loadcalc never deletes or replaces what it did not write: output directories carry a marker,
unmarked non-empty directories are refused, only loadcalc's own files are removed, a write
that did not finish is refused by the readers (loadcalc.store.output_dir)."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_sweep
from loadcalc.config.sweep import Sweep
from loadcalc.store.output_dir import MARKER, read_marker
from loadcalc.sweep.runner import run_sweep
from tests.conftest import DATA, ROOT

runner = CliRunner()
RUN = DATA / "pendulum_run.yaml"
SHORT = ("--set", "duration=0.5")


def _run(out, *extra):
    return runner.invoke(app, ["run", str(RUN), "-o", str(out), *SHORT, *extra])


def test_run_refuses_a_directory_it_did_not_write(tmp_path):
    """A non-empty directory without loadcalc's marker: exit 2, one line naming it and the
    way out, the user's files untouched and nothing added."""
    (tmp_path / "results.h5").write_text("the user's own file")
    (tmp_path / "notes.txt").write_text("keep me")
    result = _run(tmp_path)
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and str(tmp_path) in lines[0] and "--overwrite" in lines[0]
    assert (tmp_path / "results.h5").read_text() == "the user's own file"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt", "results.h5"]


def test_overwrite_replaces_only_loadcalc_files(tmp_path):
    """--overwrite writes into the directory; the user's other file survives; the marker says
    the write completed and lists what was written."""
    (tmp_path / "notes.txt").write_text("keep me")
    assert _run(tmp_path, "--overwrite").exit_code == 0
    assert (tmp_path / "notes.txt").read_text() == "keep me"
    marker = read_marker(tmp_path)
    assert marker["complete"] is True and marker["files"] == ["peaks.csv", "results.h5"]
    # a marked directory needs no flag the next time
    assert _run(tmp_path).exit_code == 0


def test_a_killed_runs_temporaries_are_removed_by_the_next_run(tmp_path):
    """A run killed during its write leaves .results-*.h5.tmp; the next run into the
    directory removes it (loadcalc's own name pattern), and nothing else."""
    assert _run(tmp_path).exit_code == 0
    stale = tmp_path / ".results-abc123.h5.tmp"
    stale.write_bytes(b"\x89HDF half")
    other = tmp_path / ".something-else.tmp"
    other.write_text("not ours")
    assert _run(tmp_path).exit_code == 0
    assert not stale.exists() and other.exists()


def test_readers_refuse_an_unfinished_directory(tmp_path):
    """A directory whose writer stopped between its renames (marker incomplete): compare and
    export refuse it with one line, exit 2; complete again after a rerun."""
    assert _run(tmp_path).exit_code == 0
    marker = json.loads((tmp_path / MARKER).read_text())
    (tmp_path / MARKER).write_text(json.dumps({**marker, "complete": False}))
    (tmp_path / "results.h5").unlink()  # killed between the renames
    result = runner.invoke(app, ["compare", str(tmp_path), str(tmp_path)])
    assert result.exit_code == 2
    assert "unfinished run" in result.output and len(result.output.strip().splitlines()) == 1
    result = runner.invoke(
        app, ["export", str(tmp_path), "--part", "arm", "-o", str(tmp_path / "x.csv")]
    )
    assert result.exit_code == 2 and "unfinished run" in result.output


def test_a_fresh_sweep_keeps_a_users_file_under_cases(tmp_path):
    """A new sweep into a directory of an earlier sweep replaces that sweep's files only: a
    user's file under cases/ survives; an unmarked non-empty directory is refused."""
    sweep = DATA / "sweep_small.yaml"
    one = Sweep.model_validate({**load_sweep(sweep).model_dump(), "parameters": [{"cases": [{}]}]})
    run_sweep(one, sweep, tmp_path)
    mine = tmp_path / "cases" / "my_notes.txt"
    mine.write_text("keep me")
    run_sweep(one, sweep, tmp_path)
    assert mine.read_text() == "keep me"
    assert read_marker(tmp_path)["complete"] is True
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "data.csv").write_text("1,2,3")
    result = runner.invoke(app, ["sweep", str(sweep), "-o", str(foreign)])
    assert result.exit_code == 2 and "--overwrite" in result.output
    assert sorted(p.name for p in foreign.iterdir()) == ["data.csv"]


def test_the_shipped_baseline_without_a_marker_is_read_as_it_is():
    """A committed baseline (no marker) stays comparable."""
    base = ROOT / "configs" / "baselines" / "ci_small"
    result = runner.invoke(app, ["compare", str(base), str(base)])
    assert result.exit_code == 0, result.output


def test_a_run_directory_from_before_the_marker_is_loadcalcs(tmp_path):
    """results.h5 (with loadcalc's version in its root) and peaks.csv alone, no marker: a run
    directory written before markers existed, replaced without a flag."""
    assert _run(tmp_path).exit_code == 0
    (tmp_path / MARKER).unlink()
    assert _run(tmp_path).exit_code == 0
    assert read_marker(tmp_path)["complete"] is True


def test_markdown_tables_survive_a_pipe_in_an_input_string(tmp_path):
    """A '|' or a newline in a value from the inputs (a machine name, a case parameter) stays
    inside its cell: the Markdown parser sees the table's own columns and rows."""
    from markdown_it import MarkdownIt

    from loadcalc.report.writer import Table, render_markdown

    table = Table(("case", "value"), [("soil a|b\nnext", "1"), ("plain", "2")])
    html = MarkdownIt().enable("table").render(render_markdown([("table", table)], tmp_path))
    assert html.count("<tr>") == 3 and html.count("<td>") == 4
    assert "soil a|b next" in html


_KILLER = """
import os, signal, sys
from loadcalc.cli import app

kill_at, calls, real = int(sys.argv[1]), [0], os.replace


def replace(src, dst):  # every rename of the process: markers, temporaries, the commit
    if calls[0] == kill_at:
        os.kill(os.getpid(), signal.SIGKILL)
    calls[0] += 1
    real(src, dst)


os.replace = replace
try:
    app(sys.argv[2:])
finally:
    print("renames", calls[0], file=sys.stderr)
"""


def _killed_run(tmp_path, out, duration: str, kill_at: int):
    import subprocess
    import sys

    script = tmp_path / "killer.py"
    script.write_text(_KILLER)
    args = ["run", str(RUN), "-o", str(out), "--set", f"duration={duration}"]
    return subprocess.run(
        [sys.executable, str(script), str(kill_at), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        check=False,
    )


def _pair(out):
    """(duration in results.h5, peaks.csv text) as loadcalc's readers see the directory."""
    import h5py

    from loadcalc.store.output_dir import check_complete

    check_complete(out)  # finishes a commit whose renames were killed
    with h5py.File(out / "results.h5", "r") as f:
        end = float(f["time"][-1])
    return round(end, 6), (out / "peaks.csv").read_text()


def test_a_killed_rerun_leaves_the_old_pair_or_the_new_one(tmp_path):
    """A re-run into a finished run directory, SIGKILLed at every rename it makes (each marker
    write, each temporary, each step of the commit): afterwards the directory holds the old
    results.h5 and peaks.csv or the new pair, never one of each and never neither, and the next
    run leaves no staging folder or temporary behind (loadcalc.store.output_dir)."""
    old_dir, new_dir = tmp_path / "old", tmp_path / "new"
    assert _killed_run(tmp_path, old_dir, "0.5", -1).returncode == 0
    done = _killed_run(tmp_path, new_dir, "0.4", -1)
    assert done.returncode == 0, done.stderr
    old, new = _pair(old_dir), _pair(new_dir)
    assert old != new
    renames = int(done.stderr.split("renames")[-1])
    assert renames >= 4  # the run's marker, the two results and the commit's markers
    for kill_at in range(renames):
        out = tmp_path / f"k{kill_at}"
        assert _killed_run(tmp_path, out, "0.5", -1).returncode == 0
        killed = _killed_run(tmp_path, out, "0.4", kill_at)
        assert killed.returncode == -9, killed.stderr
        assert _pair(out) in (old, new), kill_at
        assert _killed_run(tmp_path, out, "0.4", -1).returncode == 0
        assert _pair(out) == new
        left = sorted(p.name for p in out.iterdir())
        assert left == [MARKER, "peaks.csv", "results.h5"], left


def test_a_killed_fresh_sweep_keeps_the_finished_one(tmp_path):
    """A fresh sweep into the directory of a finished one, SIGKILLed after its first case: the
    previous sweep's tables and cases are still there, complete and comparable (exit 0 against
    themselves); the next fresh sweep replaces them whole and leaves no staging folder."""
    from loadcalc.config.loader import read_yaml

    doc = read_yaml(DATA / "sweep_small.yaml")
    doc["base"] = str(ROOT / "configs" / "runs" / "dig_table1.yaml")
    doc["parameters"] = [{"zip": {"operator.dig.band_gain.lift": [2.0, 4.0]}}]
    sweep = tmp_path / "two.yaml"
    sweep.write_text(json.dumps(doc))
    out = tmp_path / "o"
    assert runner.invoke(app, ["sweep", str(sweep), "-o", str(out)]).exit_code == 0
    before = (out / "extremes.csv").read_text()
    doc["parameters"] = [{"zip": {"operator.dig.band_gain.lift": [3.0, 5.0]}}]
    sweep.write_text(json.dumps(doc))
    script = tmp_path / "killer.py"
    script.write_text(_KILLER)
    import subprocess
    import sys

    args = ["sweep", str(sweep), "-o", str(out)]
    # a sweep's renames: markers, the manifest after each case, the case files, the tables
    killed = subprocess.run(
        [sys.executable, str(script), "6", *args], capture_output=True, text=True, check=False
    )
    assert killed.returncode == -9, killed.stderr
    assert (out / ".next").is_dir()
    assert (out / "extremes.csv").read_text() == before
    assert runner.invoke(app, ["compare", str(out), str(out)]).exit_code == 0
    assert runner.invoke(app, ["sweep", str(sweep), "-o", str(out)]).exit_code == 0
    assert (out / "extremes.csv").read_text() != before
    assert not (out / ".next").exists()
    assert runner.invoke(app, ["compare", str(out), str(out)]).exit_code == 0


def test_a_killed_report_leaves_the_previous_report_whole(tmp_path):
    """A report written over an earlier one, SIGKILLed while its figures are being written: the
    earlier report and its figures are unchanged; the next report finishes cleanly and leaves
    no staging folder beside it (loadcalc.report.writer)."""
    import subprocess
    import sys

    assert _run(tmp_path / "r").exit_code == 0
    report = tmp_path / "rep" / "report.html"
    args = ["report", str(tmp_path / "r"), "-o", str(report)]
    assert runner.invoke(app, args).exit_code == 0
    figures = report.parent / "report_files"
    before = {p.name: p.read_bytes() for p in figures.iterdir()}
    html = report.read_text()
    assert before and all(f"report_files/{n}" in html for n in before)
    (tmp_path / "killer.py").write_text(_KILLER)
    killed = subprocess.run(
        [sys.executable, str(tmp_path / "killer.py"), "0", *args],
        capture_output=True,
        text=True,
        check=False,
    )
    assert killed.returncode == -9, killed.stderr
    assert report.read_text() == html
    assert {p.name: p.read_bytes() for p in figures.iterdir()} == before
    assert runner.invoke(app, args).exit_code == 0
    assert sorted(p.name for p in report.parent.iterdir()) == ["report.html", "report_files"]


def test_an_interrupted_catalogue_says_so_and_keeps_the_finished_results(tmp_path):
    """SIGINT to `loadcases` re-run into a finished catalogue: exit 130 with one line naming
    the catalogue and saying the previous results are kept; they are, complete and readable."""
    import signal
    import subprocess
    import sys
    import time

    catalogue = ROOT / "configs" / "loadcases" / "zbar_loader.yaml"
    out = tmp_path / "lc"
    assert runner.invoke(app, ["loadcases", str(catalogue), "-o", str(out)]).exit_code == 0
    before = (out / "extremes.csv").read_text()
    proc = subprocess.Popen(
        [sys.executable, "-m", "loadcalc", "loadcases", str(catalogue), "-o", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while not (out / ".next" / "manifest.json").exists() and time.monotonic() < deadline:
        time.sleep(0.05)  # the first case is finished and recorded
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert f"{catalogue}: interrupted; the previous finished results" in stderr
    assert "Traceback" not in stderr
    assert (out / "extremes.csv").read_text() == before and not (out / ".next").exists()
    assert runner.invoke(app, ["compare", str(out), str(out)]).exit_code == 0
