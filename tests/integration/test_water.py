"""Water loads by strip theory (docs/water.md) against closed forms: steady drag on a fixed
member, buoyancy and its centre when partly submerged, a submerged pendulum's period with its
added mass and buoyancy, and the energy a decaying swing loses against the drag's work."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

from loadcalc.config.loader import load_run
from loadcalc.core.errors import ConfigError
from loadcalc.loads.channels import channels
from loadcalc.simulation.histories import time_histories
from loadcalc.simulation.integrate import simulate
from loadcalc.simulation.prepare import prepare
from loadcalc.simulation.water_arrays import static_water_loads, water_arrays

DATA = Path(__file__).parents[1] / "data"
RUN = DATA / "submerged_pendulum_run.yaml"
RHO, G = 1025.0, 9.81
L, D, V, STRIPS = 3.0, 0.4, 0.2, 40  # the tube of submerged_pendulum.yaml
M, I_CM, L_CM, L_B = 600.0, 450.0, 1.5, 1.6  # arm mass, inertia, to its mass and volume centres


def _prepared(**assignments):
    return prepare(load_run(RUN, assignments=assignments).run)


def _static(prepared, lengths=None):
    """The water's external-load channels at rest at a pose, by name."""
    model = prepared.model
    q = prepared.q0 if lengths is None else model.assemble(lengths)
    ext = static_water_loads(model, water_arrays(model, prepared.run), q)
    names = model.load_names[1 + model.n_cyl :]
    return dict(zip(names, ext, strict=True)), q


def test_steady_current_drag_on_a_fixed_member_is_half_rho_cd_d_l_u_squared():
    """A uniform current u across the hanging tube: F = ½·ρ·C_D·D·L·u² at its middle, so the
    moment about the pivot J1 at the tube's top is F·L/2 (exact: the strips are uniform). A
    current growing with depth, u = a + b·d over the tube's depths 1…4 m: ∫½ρC_D·D·u² dd in
    closed form, to the midpoint rule's error (4e-5 of it with 40 strips)."""
    u = 0.8
    loads, _ = _static(_prepared(**{"water.current": {"depth": [0.0], "speed": [u]}}))
    f = 0.5 * RHO * 1.0 * D * L * u**2
    assert loads["Fx_water_tube"] == pytest.approx(f, rel=1e-12)
    assert loads["Mz_water_tube"] == pytest.approx(f * L / 2, rel=1e-12)
    assert loads["Fy_water_tube"] == pytest.approx(RHO * G * V, rel=1e-12)  # buoyancy only

    a, b = 0.2, 0.3
    current = {"depth": [0.0, 10.0], "speed": [a, a + 10 * b]}
    loads, _ = _static(_prepared(**{"water.current": current}))
    d0, d1 = 1.0, 1.0 + L  # the level is 1 m above the pivot
    integral = ((a + b * d1) ** 3 - (a + b * d0) ** 3) / (3 * b)
    assert loads["Fx_water_tube"] == pytest.approx(0.5 * RHO * D * integral, rel=1e-4)
    dry, _ = _static(_prepared(**{"water.level": -4.0, "water.current": current}))
    assert dry["Fx_water_tube"] == dry["Fy_water_tube"] == dry["Mz_water_tube"] == 0.0


def test_buoyancy_of_a_partly_submerged_member_and_its_centre():
    """The water level 1 m below the pivot cuts the buoyancy line (3 m through the volume's
    centre 1.6 m down the tube, parallel to it): ρ·g·V·ℓ_wet/L up at the wet part's middle,
    at the hanging pose and with the tube swung out, where the moment about J1 is x_c·F."""
    prepared = _prepared(**{"water.level": -1.0})
    loads, _ = _static(prepared)
    wet = 3.1 - 1.0  # the line runs from 0.1 to 3.1 m below the pivot
    assert loads["Fy_water_tube"] == pytest.approx(RHO * G * V * wet / L, rel=1e-12)
    assert loads["Mz_water_tube"] == pytest.approx(0.0, abs=1e-9)
    loads, q = _static(prepared, [1.45])
    theta = q[prepared.model.topology.q_dep.index("th_arm") + prepared.model.n_ind]
    assert abs(theta) > 0.3  # swung well out
    # the line along (sin θ, −cos θ) from 0.1 m to 3.1 m: wet below y = −1
    s_wet = 1.0 / np.cos(theta)
    wet = 3.1 - s_wet
    s_c = 0.5 * (s_wet + 3.1)
    force = RHO * G * V * wet / L
    assert loads["Fy_water_tube"] == pytest.approx(force, rel=1e-12)
    assert loads["Mz_water_tube"] == pytest.approx(s_c * np.sin(theta) * force, rel=1e-12)


def test_submerged_pendulum_period_with_added_mass_and_buoyancy():
    """Drag off, pushed for 0.1 s: the swing's period is 2π·√(I/K) with
    I = I_cm + m·l² + ρ·C_A·π·D²/4·∫₀ᴸ s² ds (the added mass, in the mass matrix) and
    K = (m·l − ρ·V·l_B)·g (buoyancy); ±1.7°, whose amplitude lengthens the period by
    θ₀²/16 = 6e-5. Without the added mass it would be 22 % shorter."""
    prepared = _prepared(**{"machine.hydrodynamics.tube.drag_coefficient": 0.0, "duration": 12.0})
    th = time_histories(prepared, simulate(prepared))
    t, a = th.t[th.t > 0.2], th.angle[th.t > 0.2, 0]
    i = np.flatnonzero((a[:-1] < 0) & (a[1:] >= 0))
    crossings = t[i] - a[i] * (t[i + 1] - t[i]) / (a[i + 1] - a[i])
    ds = L / STRIPS
    strips = np.sum(ds * ((np.arange(STRIPS) + 0.5) * ds) ** 2)  # ∫s² ds by the strips
    inertia = I_CM + M * L_CM**2 + RHO * np.pi * D**2 / 4 * strips
    stiffness = (M * L_CM - RHO * V * L_B) * G
    period = 2 * np.pi * np.sqrt(inertia / stiffness)
    assert np.diff(crossings)[0] == pytest.approx(period, rel=2e-4)


def test_energy_lost_by_a_decaying_swing_is_the_drag_channels_work():
    """A 0.35 rad swing decays by drag: from the end of the push the arm's kinetic energy, the
    added mass's ½·Σ m_k·(n·v_k)², gravity's and buoyancy's potentials fall by exactly the work
    of the drag channel's moment about the fixed pivot, ∫ M_D·ω dt (to the trapezoid rule on
    2 ms samples), and the pin reactions balance every body with the water loads in them."""
    prepared = _prepared(**{"loads.push.fx": [0.0, 6000.0, 6000.0, 0.0], "duration": 12.0})
    th = time_histories(prepared, simulate(prepared))
    ch = channels(prepared.model, th)
    w, angle = th.omega[:, 0], th.angle[:, 0]
    assert angle.max() > 0.3
    ds = L / STRIPS
    s = (np.arange(STRIPS) + 0.5) * ds
    kinetic = 0.5 * M * np.sum(th.cm_vel[:, 0, :] ** 2, axis=1) + 0.5 * I_CM * w**2
    kinetic += 0.5 * RHO * np.pi * D**2 / 4 * np.sum(ds * s**2) * w**2
    potential = M * G * th.cm_pos[:, 0, 1] + RHO * G * V * L_B * np.cos(angle)
    energy = kinetic + potential
    work = cumulative_trapezoid(ch.column("water.tube.drag.mz") * w, th.t, initial=0.0)
    i = np.flatnonzero(th.t >= 0.12)[0]
    lost = energy[i] - energy[-1]
    assert lost > 0.5 * (energy[i] - energy.min())  # most of it: the swing decays
    mismatch = (energy - energy[i]) - (work - work[i])
    assert np.abs(mismatch[i:]).max() < 1e-4 * lost
    total = sum(ch.column(f"water.tube.{p}.fx") for p in ("drag", "inertia", "buoyancy"))
    assert np.allclose(total, ch.column("load.Fx_water_tube"), rtol=0, atol=1e-9)
    assert np.max(th.reactions.residual / th.reactions.scale) < 1e-9


@pytest.mark.parametrize(
    ("assignments", "field", "reason"),
    [
        ({"machine.hydrodynamics": {}}, "water", "no hydrodynamics members"),
        ({"machine.hydrodynamics.tube.end_b": "J9"}, "hydrodynamics.tube.end_b", "unknown point"),
        ({"machine.hydrodynamics.tube.body": "boom"}, "hydrodynamics.tube.body", "unknown body"),
        ({"water.density": 800.0}, "water.density", "greater than or equal"),
        ({"water.current": {"depth": [0.0, 1.0], "speed": [1.0]}}, "water.current", "values"),
    ],
)
def test_water_input_errors_name_the_field(assignments, field, reason):
    with pytest.raises(ConfigError) as err:
        load_run(RUN, assignments=assignments)
    text = str(err.value)
    assert field in text and reason in text, text


def test_the_dredge_in_water_starts_at_rest_and_its_free_bodies_close(tmp_path):
    """[H] case 3 in water (configs/runs/backhoe_case3_water.yaml): the initial statics carry
    the buoyancy, so before the load ramps on (0–0.5 s) the tip stays put (with a dry statics
    the buoyancy's 24 kN would set it moving); the samples where the bucket's drag and added
    mass reach 5 % of its pins' largest load are labelled ``hydrodynamic bucket``; and the
    bucket's and the stick's exported free bodies, read with pandas, balance with the water's
    resultant at the member's end A among their loads."""
    from loadcalc import api
    from tests.integration.test_flexible_stops import _closure, _exported

    sim = api.simulate(Path(__file__).parents[2] / "configs" / "runs" / "backhoe_case3_water.yaml")
    result = sim.result
    ch = result.channels
    before = result.histories.t < 0.5
    tip = result.histories.tool_pos[before, 0, :]
    assert np.max(np.abs(tip - tip[0])) < 1e-6
    assert ch.column("water.bucket.buoyancy.fy")[0] == pytest.approx(RHO * G * 1.66, rel=1e-12)
    assert "hydrodynamic bucket" in " ".join(result.labels.mechanism)
    out = sim.save(tmp_path / "out")
    import h5py  # results.h5 as a user reads it: the parts sum to the member's load channels

    with h5py.File(out / "results.h5", "r") as f:
        g = f["water/bucket"]
        total = g["drag"][()] + g["inertia"][()] + g["buoyancy"][()]
        assert np.allclose(total, g["total"][()], rtol=0, atol=1e-6)
        assert np.allclose(total[:, 0], f["loads/Fx_water_bucket"][()], rtol=0, atol=1e-6)
        assert f["water"].attrs["level"] == -1.5 and g.attrs["point"] == "J3"
    for part in ("bucket", "stick"):
        table = _exported(out, part, tmp_path)
        assert f"water_{part}" in set(table["point"])
        force, moment, _ = _closure(table)
        assert force < 1e-9 and moment < 1e-9, (part, force, moment)


def test_a_member_on_a_flexible_body_in_water_is_refused_naming_it(tmp_path):
    """The flexible dredge (boom and stick bend) given the rigid dredge's members: dry it
    runs as before, in water the stick's member is refused in one line (its strips would bend
    with the stick, which the water loads do not model)."""
    from loadcalc.config.loader import read_yaml

    root = Path(__file__).parents[2] / "configs"
    rigid = read_yaml(root / "machines" / "backhoe_dredge.yaml")
    machine = tmp_path / "flexible.yaml"
    text = (root / "machines" / "backhoe_dredge_flexible.yaml").read_text()
    import yaml

    machine.write_text(text + "\n" + yaml.safe_dump({"hydrodynamics": rigid["hydrodynamics"]}))
    run = tmp_path / "run.yaml"
    doc = read_yaml(root / "runs" / "backhoe_case3_water.yaml")
    doc["machine"] = str(machine)
    doc["operator"] = str(root / "operators" / "backhoe_case3_closed.yaml")
    doc["output_dir"] = str(tmp_path / "out")
    run.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as err:
        load_run(run)
    assert "run.yaml: machine.hydrodynamics.stick.body: 'stick' is flexible" in str(err.value)
    dry = load_run(run, assignments={"water": None}).run
    assert dry.water is None and dry.machine.bodies["stick"].flexible is not None
