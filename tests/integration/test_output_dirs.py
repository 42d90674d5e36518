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
