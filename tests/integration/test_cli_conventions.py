"""CLI conventions: --version, an unambiguous --tolerance, units visible in console tables,
checks that can fail before a simulation fail before it, export names by format."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from loadcalc import __version__
from loadcalc.cli import app
from loadcalc.core.errors import ConfigError
from loadcalc.gate.tolerances import parse_tolerance
from tests.conftest import DATA

runner = CliRunner()
RUN = DATA / "pendulum_run.yaml"


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0 and result.output.strip() == f"loadcalc {__version__}"


def test_tolerance_takes_a_percentage_or_a_fraction_and_refuses_a_bare_5():
    assert parse_tolerance("5%") == pytest.approx(0.05) == parse_tolerance("0.05")
    for text in ("5", "1", "-1%", "nan"):
        with pytest.raises(ConfigError):
            parse_tolerance(text)


def test_units_in_console_tables_are_not_eaten_as_markup(tmp_path):
    result = runner.invoke(
        app,
        ["run", str(RUN), "-o", str(tmp_path / "o"), "--set", "duration=0.2"],
        env={"COLUMNS": "200"},
    )
    assert result.exit_code == 0, result.output
    assert "time [s]" in result.output


def test_plot_of_a_run_without_soil_fails_before_it_runs(tmp_path):
    out = tmp_path / "o"
    result = runner.invoke(
        app, ["run", str(RUN), "-o", str(out), "--plot", str(tmp_path / "p.png")]
    )
    assert result.exit_code == 2 and "this run has no soil" in result.output
    assert not out.exists()


def test_export_names_its_file_by_the_format(tmp_path, monkeypatch):
    out = tmp_path / "o"
    assert (
        runner.invoke(app, ["run", str(RUN), "-o", str(out), "--set", "duration=0.2"]).exit_code
        == 0
    )
    monkeypatch.chdir(tmp_path)
    for fmt, name in (("csv", "arm.csv"), ("nastran", "arm.bdf"), ("abaqus", "arm.inp")):
        result = runner.invoke(app, ["export", str(out), "--part", "arm", "--format", fmt])
        assert result.exit_code == 0, result.output
        assert (tmp_path / name).exists()


@pytest.mark.parametrize(
    "args, words",
    [
        (["export", "x", "--part", "boom", "--format", "step"], "'step' is not one of 'csv'"),
        (["export", "x"], "Missing option '--part'"),
        (["frob"], "No such command 'frob'"),
        (["run", "--frob", "1"], "No such option: --frob"),
        (["schema", "frob"], "'frob' is not one of 'machine'"),
        (["-q", "-v", "validate", "x"], "not both"),
    ],
)
def test_usage_errors_are_one_line_naming_the_command_with_exit_2(args, words):
    """A usage error is bad input like any other: one line on stderr that names the command
    and the reason, exit code 2 (typer's own rendering is a box of many lines)."""
    import subprocess
    import sys
    from pathlib import Path

    exe = Path(sys.executable).parent / "loadcalc"
    done = subprocess.run([str(exe), *args], capture_output=True, text=True, check=False)
    assert done.returncode == 2 and done.stdout == ""
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and lines[0].startswith("loadcalc"), lines
