"""`loadcalc envelope` end to end on the pendulum with prescribed loads (tests/data/
pendulum_loads_run.yaml): over a band of the arm's mass (±10 %) and one of the oil's bulk
modulus (±20 %), the pivot J1's largest load grows with the mass, so its worst case is at the
mass band's upper end exactly; the worst point re-run with its histories gives the same peaks
bit for bit, and so does an independent run of those values; the tables read with pandas and
json; `export` takes the worst case's folder as it takes a run's."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.pipeline.case import run_case
from tests.conftest import DATA

RUN = DATA / "pendulum_loads_run.yaml"
runner = CliRunner()
BANDS = """name: pendulum_bands
bands:
  machine.bodies.arm.mass: {kind: scale, low: 0.9, high: 1.1, source: "test: ±10 %"}
  machine.hydraulics.bulk_modulus: {kind: scale, low: 0.8, high: 1.2, source: "test: ±20 %"}
"""


@pytest.fixture(scope="module")
def envelope_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("envelope")
    bands = root / "bands.yaml"
    bands.write_text(BANDS)
    out = root / "out"
    args = ["envelope", str(RUN), "--tolerances", str(bands), "-o", str(out)]
    res = runner.invoke(app, [*args, "--samples", "8", "--refine", "4"])
    assert res.exit_code == 0, res.output
    return out


def test_the_worst_pivot_load_is_at_the_mass_bands_end_and_reproduces(envelope_dir):
    env = pd.read_csv(envelope_dir / "worst_cases.csv")
    row = env[(env.channel == "joint.J1.resultant") & (env.kind == "max")].iloc[0]
    assert row["at worst: machine.bodies.arm.mass"] == 1800.0 * 1.1
    assert "machine.bodies.arm.mass" in row["at_bound"]
    assert row["value"] > row["nominal"]
    assert row["reproduced"] == 1
    assert row["drivers"].startswith("machine.bodies.arm.mass")
    direct = run_case(
        load_run(
            RUN,
            assignments={
                "machine.bodies.arm.mass": row["at worst: machine.bodies.arm.mass"],
                "machine.hydraulics.bulk_modulus": row["at worst: machine.hydraulics.bulk_modulus"],
            },
        ).run
    )
    ch = direct.channels
    assert float(np.max(ch.column("joint.J1.resultant"))) == row["value"]


def test_the_evaluations_record_the_convergence_and_the_verdict_reads(envelope_dir):
    ev = pd.read_csv(envelope_dir / "evaluations.csv")
    assert ev.stage.iloc[0] == "nominal" and (ev.stage == "lhs_01").sum() == 8
    assert ev.stage.str.startswith("refine_").sum() > 0
    col = "joint.J1.resultant max [N]"
    env = pd.read_csv(envelope_dir / "worst_cases.csv")
    worst = env[(env.channel == "joint.J1.resultant") & (env.kind == "max")].iloc[0]["value"]
    assert ev[col].max() == worst
    verdict = json.loads((envelope_dir / "robustness.json").read_text())
    assert verdict["runs"] == len(ev) and verdict["margin"] == 0.10
    flagged = {(f["channel"], f["kind"]) for f in verdict["flagged"]}
    beyond = env[env.excess > 0.10]
    assert flagged == set(zip(beyond.channel, beyond.kind, strict=True))
    assert verdict["robust"] == (not flagged)


def test_export_takes_the_worst_cases_folder(envelope_dir, tmp_path):
    env = pd.read_csv(envelope_dir / "worst_cases.csv")
    row = env[(env.channel == "joint.J1.resultant") & (env.kind == "max")].iloc[0]
    folder = envelope_dir / row["history"]
    csv = tmp_path / "arm.csv"
    res = runner.invoke(app, ["export", str(folder), "--part", "arm", "-o", str(csv)])
    assert res.exit_code == 0, res.output
    cases = pd.read_csv(csv)
    j1 = cases[(cases.point == "J1") & cases.title.str.startswith("J1.resultant max")]
    assert np.hypot(j1["fx [N]"], j1["fy [N]"]).max() == pytest.approx(row["value"], rel=1e-9)


def test_a_band_the_run_has_no_number_for_is_refused_in_one_line(tmp_path):
    bands = tmp_path / "bands.yaml"
    bands.write_text(
        BANDS + '  machine.bodies.arm.colour: {kind: offset, low: -1, high: 1, source: "x"}\n'
    )
    out = tmp_path / "out"
    res = runner.invoke(app, ["envelope", str(RUN), "--tolerances", str(bands), "-o", str(out)])
    assert res.exit_code == 2, res.output
    assert "bands.machine.bodies.arm.colour" in res.output and "no number" in res.output
    assert "Traceback" not in res.output


def test_the_gate_compares_worst_cases_and_reports_the_verdict(envelope_dir, tmp_path):
    """`compare` takes an envelope folder as it takes a sweep's: its worst-case rows compared
    with themselves pass, and the JSON carries the robustness verdict (read with json)."""
    report = tmp_path / "gate.json"
    res = runner.invoke(
        app, ["compare", str(envelope_dir), str(envelope_dir), "--json", str(report)]
    )
    assert res.exit_code == 0, res.output
    doc = json.loads(report.read_text())
    assert doc["passed"] and any(r["file"] == "worst_cases.csv" for r in doc["rows"])
    verdict = json.loads((envelope_dir / "robustness.json").read_text())
    assert doc["robustness"] == verdict


def test_the_report_of_an_envelope_states_the_verdict_and_the_worst_cases(envelope_dir, tmp_path):
    """`report` on an envelope folder (parsed as a browser does, html5lib): its worst-case
    table holds a row per governing peak whose flag agrees with robustness.json."""
    import html5lib

    html = tmp_path / "robust.html"
    res = runner.invoke(app, ["report", str(envelope_dir), "-o", str(html)])
    assert res.exit_code == 0, res.output
    root = html5lib.parse(html.read_text(encoding="utf-8"), namespaceHTMLElements=False)
    (table,) = [
        t
        for t in root.iter("table")
        if t.find("caption") is not None
        and "".join(t.find("caption").itertext()).startswith("Worst case of each governing")
    ]
    rows = [["".join(td.itertext()) for td in tr.findall("td")] for tr in table.find("tbody")]
    env = pd.read_csv(envelope_dir / "worst_cases.csv")
    assert len(rows) == len(env)
    verdict = json.loads((envelope_dir / "robustness.json").read_text())
    flagged = {f"{f['channel']} {f['kind']}" for f in verdict["flagged"]}
    assert {r[0] for r in rows if r[5]} == flagged


def test_run_with_tolerances_flags_what_is_not_robust_and_its_report_says_so(tmp_path):
    """`run --tolerances` writes the run, then the search into OUTPUT/robustness, and prints one
    'not robust' line per peak robustness.json flags; the run's report (html5lib) carries the
    robustness section."""
    import html5lib

    bands = tmp_path / "bands.yaml"
    bands.write_text(BANDS)
    out = tmp_path / "run"
    args = ["run", str(RUN), "-o", str(out), "--tolerances", str(bands), "--samples", "6"]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    verdict = json.loads((out / "robustness" / "robustness.json").read_text())
    lines = [ln for ln in res.output.splitlines() if ln.startswith("not robust:")]
    assert len(lines) == len(verdict["flagged"])
    html = tmp_path / "r.html"
    res = runner.invoke(app, ["report", str(out), "-o", str(html)])
    assert res.exit_code == 0, res.output
    root = html5lib.parse(html.read_text(encoding="utf-8"), namespaceHTMLElements=False)
    heads = ["".join(h.itertext()) for h in root.iter("h2")]
    assert "Robustness over the tolerance bands" in heads


def test_run_with_a_bad_tolerance_file_writes_nothing(tmp_path):
    bands = tmp_path / "bands.yaml"
    band = "  machine.bodies.arm.mass: {kind: scale, low: 1.1, high: 0.9, source: s}\n"
    bands.write_text("name: x\nbands:\n" + band)
    out = tmp_path / "run"
    res = runner.invoke(app, ["run", str(RUN), "-o", str(out), "--tolerances", str(bands)])
    assert res.exit_code == 2, res.output
    assert "must be below high" in res.output and not out.exists()


def test_the_search_on_a_dask_cluster_finds_the_same_worst_cases(envelope_dir, tmp_path):
    """The stages run on a Dask LocalCluster (the sweep engine's other path) give the same
    worst_cases.csv values, bit for bit, as the in-process search."""
    from distributed import LocalCluster

    bands = tmp_path / "bands.yaml"
    bands.write_text(BANDS)
    out = tmp_path / "dask"
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as c:
        args = ["envelope", str(RUN), "--tolerances", str(bands), "-o", str(out)]
        args += ["--samples", "8", "--refine", "4", "--scheduler", c.scheduler_address]
        res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    here = pd.read_csv(envelope_dir / "worst_cases.csv")
    there = pd.read_csv(out / "worst_cases.csv")
    assert list(here["value"]) == list(there["value"])
    assert list(here["case"].str[-8:]) == list(there["case"].str[-8:])
