"""FEA decks read as a solver reads them: Nastran through pyNastran (in its own environment,
tests/readers), the CSV through pandas, and APDL/Abaqus (no Python reader of their load
commands exists) through the few commands they hold. Every load case's free body must close
from the values parsed back, with the mass properties the deck itself carries where it does.
Also: identical rows merged into one case, least loads dropped, cases named by what governs.

Tolerances: reals are written with 9 or more significant digits (15-character Nastran
fields, 12-digit text elsewhere), so a free body closes to ~1e-9 of its largest pin force;
1e-7 leaves room for the sums of a dozen terms.
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.export.free_bodies import governs_part, needed, part_cases
from loadcalc.export.nastran_cards import card16, real16
from loadcalc.store.read import read_table
from tests.conftest import ROOT

PARTS = ["boom", "bellcrank", "bucket"]
READER = ROOT / "tests" / "readers" / "bdf_loads.py"
runner = CliRunner()


def _bdf_python() -> str:
    path = os.environ.get("LOADCALC_BDF_PYTHON") or str(ROOT / ".venv-decks" / "bin" / "python")
    if not os.path.exists(path):
        if os.environ.get("LOADCALC_BDF_PYTHON"):
            pytest.fail(f"LOADCALC_BDF_PYTHON={path} does not exist")
        pytest.skip("no pyNastran environment: `make test` builds .venv-decks")
    return path


def _pynastran(path, bulk_only=False) -> dict:
    args = [_bdf_python(), str(READER), str(path)] + (["--bulk-only"] if bulk_only else [])
    done = subprocess.run(args, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


def _export(out, part, fmt, path, *extra):
    res = runner.invoke(
        app, ["export", str(out), "--part", part, "--format", fmt, "-o", str(path), *extra]
    )
    assert res.exit_code == 0, res.output
    return path


def _subcase_loads(deck: dict, k: int):
    """(points, forces, moments, body force per unit mass, ω, α) of subcase k of a parsed deck:
    its LOAD combination's FORCE, MOMENT, GRAV and RFORCE cards, each scaled."""
    combo = deck["combinations"][str(deck["subcases"][str(k)]["load"])]
    pts, fs, ms, body, omega, alpha = [], [], [], np.zeros(2), 0.0, 0.0
    for scale, sid in combo["parts"]:
        s = scale * combo["scale"]
        loads = deck["loads"][str(sid)]
        for grid, cid, vec in loads["force"]:
            assert cid == 0
            pts.append(deck["grids"][str(grid)][:2])
            fs.append(np.array(vec[:2]) * s)
            ms.append(0.0)
        for grid, _cid, vec in loads["moment"]:
            pts.append(deck["grids"][str(grid)][:2])
            fs.append(np.zeros(2))
            ms.append(vec[2] * s)
        for _cid, vec in loads["grav"]:
            body += np.array(vec[:2]) * s
        for rf in loads["rforce"]:
            assert rf["nid"] == 0 and rf["r"] == [0.0, 0.0, 1.0] and rf["method"] == 1
            omega += 2 * math.pi * rf["a"] * s
            alpha += 2 * math.pi * rf["racc"] * s
    return pts, fs, ms, body, omega, alpha


def _closes(points, forces, moments, body, omega, alpha, mass, inertia, c):
    """Residual of the free body (force [N], moment about the origin [N·m]) for point forces
    and couples and the body-force field b(p) = body + ω²p − α ẑ×p per unit mass."""
    c = np.asarray(c, float)
    force = np.sum(forces, axis=0) + mass * (
        np.asarray(body) + omega**2 * c - alpha * np.array([-c[1], c[0]])
    )
    pts = np.asarray(points)
    fs = np.asarray(forces)
    moment = np.sum(pts[:, 0] * fs[:, 1] - pts[:, 1] * fs[:, 0]) + np.sum(moments)
    moment += mass * (c[0] * body[1] - c[1] * body[0]) - alpha * (inertia + mass * (c @ c))
    return np.hypot(*force), abs(moment), np.max(np.hypot(fs[:, 0], fs[:, 1]))


@pytest.mark.parametrize("part", PARTS)
def test_nastran_deck_read_by_pynastran_balances_every_subcase(small_sweep, tmp_path, part):
    """The SOL 101 deck as pyNastran reads it: one SUBCASE per load case with its LOAD, GRIDs at
    the pins, the part's mass and inertia on a CONM2 at its mass centre, inertia relief with
    SUPORT 1, 2, 6 there; every subcase's FORCE/MOMENT + GRAV + RFORCE (α read from RACC, the
    continuation field) closes the part's free body."""
    out, _ = small_sweep
    cases = part_cases(read_table(out), part)
    deck = _pynastran(_export(out, part, "nastran-deck", tmp_path / f"{part}.dat"))
    assert deck["sol"] == 101 and deck["params"]["INREL"] == [-1]
    assert {"GRID", "CONM2", "CBAR", "SUPORT"} <= set(deck["cards"])
    (conm2,) = deck["masses"].values()
    cm = np.array(deck["grids"][str(conm2["nid"])][:2])
    assert deck["suport"] == [[conm2["nid"], "126"]]
    assert all(deck["ps"][g] == "345" for g in deck["grids"])  # planar
    lc0 = cases[0]
    assert conm2["mass"] == pytest.approx(lc0.mass, rel=1e-12)
    assert conm2["I"][-1] == pytest.approx(lc0.inertia, rel=1e-12)
    np.testing.assert_allclose(cm, lc0.mass_centre, atol=1e-12)
    assert sorted(map(int, deck["subcases"])) == list(range(1, len(cases) + 1))
    for k, lc in enumerate(cases, 1):
        sub = deck["subcases"][str(k)]
        pts, fs, ms, body, omega, alpha = _subcase_loads(deck, k)
        assert alpha == pytest.approx(lc.alpha, rel=1e-8, abs=1e-9)
        assert omega == pytest.approx(lc.omega, rel=1e-8, abs=1e-9)
        f_res, m_res, scale = _closes(
            pts, fs, ms, body, omega, alpha, conm2["mass"], conm2["I"][-1], cm
        )
        assert f_res < 1e-7 * scale and m_res < 1e-7 * scale, (k, f_res, m_res, scale)
        assert sub["label"].split(",")[0] == lc.governs[0].removeprefix("joint.")


@pytest.mark.parametrize("part", ["bucket"])
def test_nastran_include_file_holds_the_same_load_sets(small_sweep, tmp_path, part):
    """The bulk-data include file (loads only) reads as the deck's load sets, card for card."""
    out, _ = small_sweep
    bulk = _pynastran(_export(out, part, "nastran", tmp_path / "b.bdf"), bulk_only=True)
    deck = _pynastran(_export(out, part, "nastran-deck", tmp_path / "b.dat"))
    assert bulk["loads"] == deck["loads"] and bulk["combinations"] == deck["combinations"]
    assert not bulk["grids"] and set(bulk["cards"]) == {"FORCE", "GRAV", "LOAD", "MOMENT", "RFORCE"}


@pytest.mark.parametrize("part", PARTS)
def test_csv_one_schema_with_units_closes_every_case(small_sweep, tmp_path, part):
    """The CSV read by pandas: forces, moments and accelerations each under a column with its
    unit; every case's rows alone close its free body."""
    out, _ = small_sweep
    df = pd.read_csv(_export(out, part, "csv", tmp_path / "p.csv"))
    for col in (
        "fx [N]",
        "fy [N]",
        "mz [N*m]",
        "gx [m/s^2]",
        "ax_origin [m/s^2]",
        "omega [rad/s]",
        "alpha [rad/s^2]",
        "mass [kg]",
        "inertia [kg*m^2]",
    ):
        assert col in df.columns and df[col].dtype == float, col
    assert not df["point"].isin(["ACCEL_ORIGIN", "GRAVITY", "OMEGA_ALPHA"]).any()
    for _, rows in df.groupby("load_case"):
        one = rows.iloc[0]
        body = np.array(
            [
                one["gx [m/s^2]"] - one["ax_origin [m/s^2]"],
                one["gy [m/s^2]"] - one["ay_origin [m/s^2]"],
            ]
        )
        f_res, m_res, scale = _closes(
            rows[["x [m]", "y [m]"]].to_numpy(),
            rows[["fx [N]", "fy [N]"]].to_numpy(),
            rows["mz [N*m]"].to_numpy(),
            body,
            one["omega [rad/s]"],
            one["alpha [rad/s^2]"],
            one["mass [kg]"],
            one["inertia [kg*m^2]"],
            (one["xc [m]"], one["yc [m]"]),
        )
        assert f_res < 1e-7 * scale and m_res < 1e-7 * scale


def _apdl(text):
    cases, cur = {}, None
    for line in text.splitlines():
        if m := re.match(r"! load case (\d+):", line):
            cur = cases.setdefault(int(m.group(1)), {})
        elif m := re.match(r"F,PIN_(\w+),(FX|FY|MZ),(\S+)", line):
            cur.setdefault(m.group(1), {})[m.group(2)] = float(m.group(3))
        elif line.startswith(("ACEL,", "OMEGA,", "DOMEGA,")):
            name, *vals = line.split(",")
            cur[name] = [float(v) for v in vals]
    nodes = dict(re.findall(r"^N,PIN_(\w+),(\S+)$", text, re.M))
    return cases, {k: tuple(float(x) for x in v.split(",")[:2]) for k, v in nodes.items()}


def _abaqus(text):
    cases, cur = {}, None
    dof = {"1": "FX", "2": "FY", "6": "MZ"}
    sets = re.findall(r"^\*NODE, NSET=PIN_(\w+)\n(\d+), (\S+), (\S+), ", text, re.M)
    for line in text.splitlines():
        if m := re.match(r"\*STEP, NAME=LC(\d+)", line):
            cur = cases.setdefault(int(m.group(1)), {})
        elif m := re.match(r"PIN_(\w+), ([126]), (\S+)", line):
            cur.setdefault(m.group(1), {})[dof[m.group(2)]] = float(m.group(3))
        elif m := re.match(r"PART, (GRAV|ROTA|CENTRIF), (.*)", line):
            cur[m.group(1)] = [float(x) for x in m.group(2).split(",")]
    return cases, {name: (float(x.rstrip(",")), float(y.rstrip(","))) for name, _, x, y in sets}


@pytest.mark.parametrize("part", PARTS)
def test_apdl_and_abaqus_close_every_case_on_one_reference_node_per_pin(
    small_sweep, tmp_path, part
):
    """APDL: one pilot node per pin, numbered above the model's nodes (*GET MAXD); Abaqus: one
    node per PIN_ set (a set of n nodes would take n times the load). Loads, ACEL/OMEGA/DOMEGA
    and GRAV/ROTA/CENTRIF close each case with the part's mass properties."""
    out, _ = small_sweep
    cases = part_cases(read_table(out), part)
    apdl = _export(out, part, "ansys", tmp_path / "p.mac").read_text()
    abq = _export(out, part, "abaqus", tmp_path / "p.inp").read_text()
    assert "*GET,LC_NMAX,NODE,0,NUM,MAXD" in apdl
    (a_cases, a_nodes), (b_cases, b_nodes) = _apdl(apdl), _abaqus(abq)
    assert len(re.findall(r"^\*NODE, NSET=PIN_", abq, re.M)) == len(b_nodes)
    ids = re.findall(r"^\*NODE, NSET=PIN_\w+\n(\d+),", abq, re.M)
    assert len(set(ids)) == len(ids)
    for k, lc in enumerate(cases, 1):
        for parsed, nodes, kind in ((a_cases[k], a_nodes, "apdl"), (b_cases[k], b_nodes, "abq")):
            pins = [n for n in parsed if n in nodes]
            pts = [nodes[n] for n in pins]
            fs = [(parsed[n].get("FX", 0.0), parsed[n].get("FY", 0.0)) for n in pins]
            ms = [parsed[n].get("MZ", 0.0) for n in pins]
            if kind == "apdl":
                body = -np.array(parsed["ACEL"][:2])
                omega, alpha = parsed["OMEGA"][2], parsed["DOMEGA"][2]
            else:
                mag, nx, ny = parsed["GRAV"][:3]
                body = mag * np.array([nx, ny])
                alpha = parsed["ROTA"][0]
                omega = math.sqrt(parsed["CENTRIF"][0])
                assert omega == pytest.approx(abs(lc.omega), rel=1e-9, abs=1e-12)
                omega = lc.omega  # the sign of ω does not enter ω²
            f_res, m_res, scale = _closes(
                pts, fs, ms, body, omega, alpha, lc.mass, lc.inertia, lc.mass_centre
            )
            assert f_res < 1e-7 * scale and m_res < 1e-7 * scale, (kind, k)


def test_identical_rows_are_one_case_and_least_loads_are_dropped(small_sweep, tmp_path):
    """The bucket's 26 governing rows hold 6 minima at t = 0 with no soil load: they, the
    minima of resultants and a stop's zero maximum are least loads, bound nothing and are
    dropped; rows at the same instant of the same case are one case listing all of them.
    --all-cases keeps every row, each in exactly one case."""
    out, _ = small_sweep
    table = read_table(out)
    m = next(iter(table.machines.values()))
    rows = [r for r in range(len(table.channel)) if governs_part(m, "bucket", table.channel[r])]
    kept = [r for r in rows if needed(table.kind[r], table.value[r])]
    assert 0 < len(kept) < len(rows)
    for r in set(rows) - set(kept):  # every dropped row is a least load
        v = table.value[r]
        assert (table.kind[r] == "min" and v >= 0) or (table.kind[r] == "max" and v <= 0)
    cases = part_cases(table, "bucket")
    assert sum(len(lc.governs) for lc in cases) == len(kept)
    assert len({(lc.case, lc.time) for lc in cases}) == len(cases)  # no two at one instant
    distinct = {tuple(np.round(np.ravel([p.force for p in lc.loads]), 3)) for lc in cases}
    assert len(distinct) == len(cases)
    every = part_cases(table, "bucket", every=True)
    listed = [g for lc in every for g in lc.governs]
    assert sorted(listed) == sorted(f"{table.channel[r]} {table.kind[r]}" for r in rows)
    text = _export(out, "bucket", "csv", tmp_path / "b.csv").read_text()
    df = pd.read_csv(tmp_path / "b.csv")
    assert df["load_case"].nunique() == len(cases) and text.count("\n") == len(df) + 1
    for lc in cases:  # named by every extreme it governs, then phase and mechanism
        assert lc.title.startswith(", ".join(g.removeprefix("joint.") for g in lc.governs))
        assert lc.phase in lc.title and lc.mechanism in lc.title


def test_real16_keeps_the_most_digits_that_fit_and_cards_have_paired_lines():
    """Reals: the shortest exact text when it fits, else ≥ 9 significant digits in 15
    characters; a card is 2·n lines of 8 + 4×16 columns, continuation lines starting '*'."""
    for x in (
        3.9308,
        -0.3589,
        1e-20,
        -1.2345678901234567e-7,
        6.02214076e23,
        123456789.123456,
        -254039.33231732147,
        2 * math.pi,
    ):
        text = real16(x)
        assert len(text) <= 15 and "." in text
        assert float(text) == pytest.approx(x, rel=5e-10)
    assert real16(3.9308) == "3.9308" and real16(0.0) == "0."
    card = card16("RFORCE", 103, 0, 0, 0.5, 0.0, 0.0, 1.0, 1, -2.5).split("\n")
    assert len(card) % 2 == 0 and card[0].startswith("RFORCE* ")
    assert all(line.startswith("*") for line in card[1:])
    assert card[2][8:24].strip() == "-2.5"  # RACC: continuation field 1, card field 9
    assert all(len(line) <= 72 for line in card)
