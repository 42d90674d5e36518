"""`loadcalc return-level` on a sweep (tests/data/sweep_small.yaml: two soils × two operator
gains, weights 0.7 and 0.3): the table (read with pandas) has a row per pin, its sweep maximum
is the largest case value of that pin in the sweep's own case files, the return level of so few
cases is marked not to be trusted, and --family fits each soil apart."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.store.sweep_store import load_outcome, read_manifest
from tests.conftest import DATA

runner = CliRunner()


@pytest.fixture(scope="module")
def sweep_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("rl") / "sweep"
    res = runner.invoke(app, ["sweep", str(DATA / "sweep_small.yaml"), "-o", str(out)])
    assert res.exit_code == 0, res.output
    return out


def test_the_table_holds_each_pins_sweep_maximum_and_says_not_to_trust_four_cases(
    sweep_dir, tmp_path
):
    out = tmp_path / "rl"
    res = runner.invoke(app, ["return-level", str(sweep_dir), "-o", str(out)])
    assert res.exit_code == 0, res.output
    table = pd.read_csv(out / "return_levels.csv")
    manifest = read_manifest(sweep_dir)
    cases = [load_outcome(sweep_dir, n).extremes for n in manifest["cases"]]
    for _, row in table.iterrows():
        values = [
            t.value[list(zip(t.channel, t.kind, strict=True)).index((row.channel, "max"))]
            for t in cases
        ]
        assert row.sweep_max == max(values)
        assert row.cases == 4
        assert "too few cases" in row.not_trusted
    assert set(table.channel) == {c for c in cases[0].channel if c.endswith(".resultant")}
    assert np.isclose(table.effective_cases.iloc[0], 1.0 / (2 * 0.35**2 + 2 * 0.15**2))


def test_families_are_fitted_apart(sweep_dir, tmp_path):
    out = tmp_path / "rl"
    args = ["return-level", str(sweep_dir), "-o", str(out), "--family", "soil.name"]
    res = runner.invoke(app, [*args, "--channel", "joint.J4.resultant"])
    assert res.exit_code == 0, res.output
    table = pd.read_csv(out / "return_levels.csv")
    assert sorted(table.family) == ["dry_sand_lll_0pct", "worley_table1"]
    assert (table.cases == 2).all()
    assert table.not_trusted.str.contains("no spread to fit|too few").all()


def test_a_probability_outside_zero_and_one_is_refused(sweep_dir, tmp_path):
    res = runner.invoke(
        app, ["return-level", str(sweep_dir), "-o", str(tmp_path / "x"), "--exceedance", "1.5"]
    )
    assert res.exit_code == 2 and "--exceedance" in res.output
    assert not (tmp_path / "x").exists()
