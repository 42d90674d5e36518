"""The shipped soil library and bad soil files."""

from __future__ import annotations

import csv

import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_soil
from tests.conftest import DATA, ROOT

SOILS = ROOT / "configs" / "soils"
runner = CliRunner()


def test_library_matches_wong_table():
    """Every non-snow row of Wong's table is a soil file with the table's n, k_c, k_φ, c and φ
    (converted to SI), and its source names the row; δ ≤ φ as the schema demands."""
    lines = [ln for ln in (SOILS / "wong_terrain_values.csv").read_text().splitlines() if ln]
    rows = [r for r in csv.DictReader(ln for ln in lines if not ln.startswith("#"))]
    rows = [r for r in rows if "snow" not in r["terrain"]]
    files = {p.stem: load_soil(p) for p in SOILS.glob("*.yaml")}
    for r in rows:
        match = [
            s
            for s in files.values()
            if r["terrain"] in s.source and s.phi_deg == float(r["phi_deg"])
        ]
        assert len(match) == 1, r
        s = match[0]
        assert s.bekker_n == float(r["n"])
        assert s.bekker_kc == pytest.approx(float(r["k_c"]) * 1e3)
        assert s.bekker_kphi == pytest.approx(float(r["k_phi"]) * 1e3)
        assert s.cohesion == pytest.approx(float(r["c_kPa"]) * 1e3)
        assert s.delta_deg <= s.phi_deg


def test_table1_soil_is_the_paper_values():
    s = load_soil(SOILS / "worley_table1.yaml")
    assert (s.repose_deg, s.phi_deg, s.delta_deg) == (37.5, 29.0, 17.5)
    assert (s.bekker_n, s.bekker_kc, s.bekker_kphi, s.density) == (0.7, 5270.0, 1515040.0, 1400.0)


@pytest.mark.parametrize(
    ("name", "field", "reason"),
    [
        ("bad_soil_phi.yaml", "phi_deg", "less than 90"),
        ("bad_soil_density.yaml", "density", "greater than 0"),
        ("bad_soil_n.yaml", "bekker_n", "greater than 0"),
    ],
)
def test_bad_soil_files(name, field, reason):
    result = runner.invoke(app, ["validate", str(DATA / name)])
    assert result.exit_code == 2
    assert result.output.strip() == f"{DATA / name}: {field}: Input should be {reason}"
