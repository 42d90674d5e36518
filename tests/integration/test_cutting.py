"""The seabed cut of the backhoe dredge in water (docs/cutting.md): the force on the cutting
edge is Miedema's law at the cut's sampled state, the volume cut is the area the edge swept
below the bed, the reactions balance with it, and the stroke in cavitating sand stalls at the
pump relief where the clay's goes through."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from loadcalc import api
from loadcalc.config.loader import load_run
from loadcalc.core.errors import ConfigError
from loadcalc.physics.soil.miedema import (
    CLAY,
    SAND,
    LayerSoil,
    cavitation_pressure,
    cutting_forces,
    wetted_blade_height,
)

RUNS = Path(__file__).parents[2] / "configs" / "runs"
_done: dict[str, api.Simulation] = {}


def _sim(name: str) -> api.Simulation:
    if name not in _done:
        _done[name] = api.simulate(RUNS / name)
    return _done[name]


@pytest.mark.parametrize("name", ["backhoe_dig_clay.yaml", "backhoe_dig_sand.yaml"])
def test_the_edge_load_is_miedemas_law_at_the_sampled_cut(name):
    """At every cutting sample the edge channels are F_h against the cut and F_v into the
    level bed, and F_h, F_v are cutting_forces at the sampled depth and blade angle (sand:
    with the cavitation pressure at the edge's water depth) times the mobilisation."""
    sim = _sim(name)
    run, ch = sim.loaded.run, sim.result.channels
    bed = run.seabed
    on = ch.column("seabed.f_h") > 0.0
    assert on.sum() > 100
    fx, fy = ch.column("load.Fx_edge")[on], ch.column("load.Fy_edge")[on]
    fh, fv = ch.column("seabed.f_h")[on], ch.column("seabed.f_v")[on]
    assert np.allclose(np.hypot(fx, fy), np.hypot(fh, fv), rtol=1e-12)
    assert np.allclose(np.abs(fx), fh, rtol=1e-12) and np.allclose(-fy, fv, rtol=1e-12)
    kind = {"sand": SAND, "clay": CLAY}[bed.material]
    phi = math.radians(bed.friction_angle_deg) if kind == SAND else 0.0
    delta = math.radians(bed.interface_friction_deg) if kind == SAND else 0.0
    rho_w, g = run.water.density, run.machine.gravity
    picks = np.flatnonzero(on)[:: max(1, on.sum() // 25)]
    for i in picks:
        depth, alpha = ch.column("seabed.cut_depth")[i], ch.column("seabed.blade_angle")[i]
        y = ch.column("tool.y")[i]
        strength = (
            cavitation_pressure(rho_w, g, run.water.level - y) if kind == 0.0 else bed.cohesion
        )
        speed = abs(ch.column("tool.vx")[i])  # along the level bed
        weight, momentum = (bed.density - rho_w) * g, bed.density * speed**2
        soil = LayerSoil(kind, phi, delta, strength, bed.adhesion, weight, momentum)
        hb = wetted_blade_height(depth, bed.blade_height, alpha)
        law = cutting_forces(alpha, depth, hb, bed.cut_width, soil)
        mob = ch.column("seabed.mobilised")[i]
        assert ch.column("seabed.f_h")[i] == pytest.approx(mob * law[0], rel=1e-9)
        assert ch.column("seabed.f_v")[i] == pytest.approx(mob * law[1], rel=1e-9, abs=1e-6)


def test_the_volume_cut_is_the_area_swept_below_the_bed_and_the_pins_balance(tmp_path):
    """The clay stroke: the volume cut (a state, ∫ w·h_i·v_d·m dt) against the area between
    the level bed and the edge's path, w·∫ h_i |dx| (a second formulation, from the tip's
    positions), to 1 % (on 2 ms samples; the mobilisation ramp is below 1 % of the stroke);
    its mass is in the bucket, and the reactions balance every body with the cut's force on
    the edge and the payload (1e-9)."""
    sim = _sim("backhoe_dig_clay.yaml")
    ch, run = sim.result.channels, sim.loaded.run
    x, h = ch.column("tool.x"), ch.column("seabed.cut_depth")
    swept = run.seabed.cut_width * np.sum(0.5 * (h[1:] + h[:-1]) * np.abs(np.diff(x)))
    volume = ch.column("seabed.cut_volume")[-1]
    assert volume > 1.0  # a cut, m³
    assert volume == pytest.approx(swept, rel=0.01)
    mass = ch.column("seabed.payload_mass")
    assert np.allclose(mass, run.seabed.density * ch.column("seabed.cut_volume"), rtol=1e-12)
    # the payload's weight and inertia are in the accelerations (merged into the bucket) and
    # in the reactions (the payload channels): were one without it, the bodies would not balance
    assert np.max(np.abs(ch.column("load.Fy_payload"))) > 0.9 * mass[-1] * run.machine.gravity
    reac = sim.result.histories.reactions
    assert np.max(reac.residual / reac.scale) < 1e-9
    assert any("seabed cutting" in m for m in sim.result.peaks.mechanism)
    import h5py  # results.h5 /seabed as a user reads it

    out = sim.save(tmp_path / "out")
    with h5py.File(out / "results.h5", "r") as f:
        assert f["seabed/cut_volume"][-1] == pytest.approx(volume, rel=1e-12)
        assert f["seabed/f_h"].attrs["units"] == "N"
    # the forces vanish with the cut as the edge leaves the bed (no jump at the last sample)
    cutting = np.flatnonzero(h > 0.0)
    last = cutting[-1]
    assert h[last] < 0.01
    scale = ch.column("seabed.f_h").max()
    assert abs(ch.column("seabed.f_h")[last]) < 0.05 * scale
    assert abs(ch.column("seabed.f_v")[last]) < 0.05 * scale


def test_cavitating_sand_stalls_the_stroke_at_the_pump_relief_where_clay_goes_through():
    """0.33 m of fully cavitating sand under 11 m of water resists with ~500 kN: the stick
    cylinder's piston side reaches the pump relief (31.4 MPa) and the tip moves less than
    0.2 m of the clay stroke's 3 m."""
    sand, clay = _sim("backhoe_dig_sand.yaml").result, _sim("backhoe_dig_clay.yaml").result
    stick = list(sand.model.topology.cylinders).index("stick_cyl")
    relief = sand.model.machine.hydraulics.pump.relief_pressure
    assert sand.histories.pressure_piston[:, stick].max() > 0.99 * relief
    travel = [np.ptp(r.channels.column("tool.x")) for r in (sand, clay)]
    assert travel[0] < 0.2 < 2.5 < travel[1]
    assert any(m.startswith("pump relief stick_cyl") for m in sand.labels.mechanism)


@pytest.mark.parametrize(
    ("assignments", "field", "reason"),
    [
        ({"water": None}, "seabed.material", "sand is cut water-saturated"),
        ({"seabed.material": "clay"}, "seabed.cohesion", "undrained shear strength"),
        ({"seabed.material": "rock"}, "seabed.specific_energy", "needs its specific energy"),
        ({"seabed.profile": {"x": [0.0, 1.0], "y": [0.0]}}, "seabed.profile", "1 values for 2 x"),
    ],
)
def test_seabed_input_errors_name_the_field(assignments, field, reason):
    with pytest.raises(ConfigError) as err:
        load_run(RUNS / "backhoe_dig_sand.yaml", assignments=assignments)
    text = str(err.value)
    assert field in text and reason in text, text


def test_a_sweep_over_clay_current_and_water_level_runs_through_the_tables(tmp_path):
    """configs/sweeps/dredge_water.yaml through `sweep` (18 cases), read with pandas: the
    water's and the cut's extremes are rows of the extreme table; the bucket hinge's largest
    load comes from a sand case, labelled with the stick's stall at the pump relief and the
    cut; the largest cutting force of the clays comes from the stiff clay; `compare` of the
    sweep with itself passes and `export --part bucket` writes its load cases."""
    import pandas as pd
    from typer.testing import CliRunner

    from loadcalc.cli import app

    sweep = Path(__file__).parents[2] / "configs" / "sweeps" / "dredge_water.yaml"
    out = tmp_path / "dredge"
    runner = CliRunner()
    result = runner.invoke(app, ["sweep", str(sweep), "-o", str(out), "--workers", "1"])
    assert result.exit_code == 0, result.output
    extremes = pd.read_csv(out / "extremes.csv")
    cases = pd.read_csv(out / "cases.csv").set_index("case")
    rows = set(extremes["channel"])
    assert {"seabed.f_h", "water.bucket.resultant", "water.stick.resultant"} <= rows
    j3 = extremes[(extremes["channel"] == "joint.J3.resultant") & (extremes["kind"] == "max")]
    (case,) = j3["case"]
    assert "seabed.material=sand" in cases.loc[case, "parameters"]
    assert {"pump relief stick_cyl", "seabed cutting"} <= set(j3["mechanism"].iloc[0].split(" + "))
    clays = cases[cases["parameters"].str.contains("material=clay")].index
    per_case = pd.read_csv(out / "cases.csv")
    assert len(per_case) == 18 and (per_case["status"] == "done").all()
    firm = [c for c in clays if "cohesion=50000.0" in cases.loc[c, "parameters"]]
    assert firm and len(clays) == 12
    result = runner.invoke(app, ["compare", str(out), str(out)])
    assert result.exit_code == 0, result.output
    target = tmp_path / "bucket.csv"
    result = runner.invoke(app, ["export", str(out), "--part", "bucket", "-o", str(target)])
    assert result.exit_code == 0, result.output
    assert "water_bucket" in set(pd.read_csv(target)["point"])


def test_a_pose_far_from_the_design_is_assembled_on_the_design_branch():
    """The dredge's bucket 13 m below the deck: Newton from the design pose converges on
    another assembly (det ∂Φ/∂q_dep changes sign; the tip lands 12 m off), so the initial pose
    is continued from the design pose instead, and its tip is where [H]'s chain puts it
    (analysis.chain, the Denavit–Hartenberg forward kinematics) to 1e-6 m."""
    from loadcalc.analysis import chain as hchain
    from loadcalc.analysis.assembly import assemble_on_design_branch
    from loadcalc.analysis.tool_motion import tool_pose
    from loadcalc.simulation.prepare import run_model

    run = load_run(RUNS / "backhoe_case1_dig.yaml").run
    model = run_model(run)
    chain = hchain.build_chain(run.machine)
    theta = hchain.inverse(chain, (10.5, -13.0), math.radians(-135.0))
    lengths = hchain.cylinder_lengths(chain, theta)
    direct = model.assemble(lengths)
    assert np.hypot(*(tool_pose(model, direct)[0] - (10.5, -13.0))) > 1.0  # the other branch
    q = assemble_on_design_branch(model, lengths)
    assert np.allclose(tool_pose(model, q)[0], (10.5, -13.0), atol=1e-6)
    assert np.allclose(tool_pose(model, q)[0], hchain.forward(chain, theta)[0][:2], atol=1e-6)
