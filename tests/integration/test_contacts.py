"""Contacts whose loads rest on physics: a stop block's pad force against hand statics, the
Hunt–Crossley law's restitution and continuity, the cushion against the orifice law."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, fsolve

from loadcalc.analysis.reactions import solve_reactions
from loadcalc.config.loader import load_machine, load_run
from loadcalc.core.errors import ConfigError
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.contact import hunt_crossley_alpha, hunt_crossley_force
from loadcalc.physics.hydraulics.chamber import piston_area, rod_side_area
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.arrays import circuit_arrays
from tests.conftest import DATA


def _rot(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


@pytest.fixture(scope="module")
def clamp():
    machine = load_machine(DATA / "clamp_bucket.yaml")
    return machine, NumericModel(machine), circuit_arrays(machine, None)


def _state(machine, lengths, f_lift, f_tilt):
    """y at rest with chamber pressures giving the two cylinder forces."""
    cyl = machine.cylinders
    p_pis = [
        max(f, 0.0) / piston_area(cyl[c].bore) for c, f in (("lift", f_lift), ("tilt", f_tilt))
    ]
    p_rod = [
        max(-f, 0.0) / rod_side_area(cyl[c].bore, cyl[c].rod_diameter)
        for c, f in (("lift", f_lift), ("tilt", f_tilt))
    ]
    return np.concatenate([lengths, [0.0, 0.0], p_pis, p_rod])


def _loads(model, arrays, y, q):
    """The load channels as the compiled right-hand side forms them (stop law included)."""
    n = model.n_ind
    ext = np.zeros(model.n_ext)  # the stop channels are overwritten
    u = model.speeds(q, np.zeros(n))
    return model.k.load_channels(np.zeros(n), y, q, u, arrays.circuit, ext, -np.inf)[0]


def test_bucket_clamped_on_its_stop_matches_hand_statics(clamp):
    """The tilt cylinder pulls the bucket onto its roll-back block with 50 kN; at rest (lift
    force and tilt length solved so that every acceleration vanishes), the pad force from the
    compiled contact law and the hinge reaction J12 from the Newton–Euler recovery equal the
    hand solution of the bucket's free body — moments about J12 give the pad force, the force
    balance the hinge reaction — to 1e-6. The pad sits exactly F/k into the block."""
    machine, model, arrays = clamp
    f_tilt, l_lift = -5.0e4, 1.25
    names = model.topology.q_dep
    th = {b: model.n_ind + names.index(f"th_{b}") for b in ("boom", "bucket")}

    def rotation(l_tilt):
        q = model.assemble([l_lift, l_tilt])
        return np.degrees(q[th["bucket"]] - q[th["boom"]])

    l_contact = brentq(lambda x: rotation(x) - 5.0, 1.35, 1.85)

    def residual(x):
        y = _state(machine, [l_lift, x[0]], x[1], f_tilt)
        q = model.assemble(y[:2])
        du, _ = model.accelerations(q, np.zeros(2), _loads(model, arrays, y, q))
        return du[:2]

    x = fsolve(residual, [l_contact - 1e-3, 5e4], xtol=1e-13)
    assert np.max(np.abs(residual(x))) < 1e-9
    y = _state(machine, [l_lift, x[0]], x[1], f_tilt)
    q = model.assemble(y[:2])
    lam = _loads(model, arrays, y, q)
    kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
    reac = solve_reactions(model, [kin], lam[None])

    # hand statics of the bucket (angles from the solved pose; geometry from the file)
    boom, bucket = machine.bodies["boom"], machine.bodies["bucket"]
    a_boom, a_bucket = q[th["boom"]], q[th["bucket"]]
    hinge = np.array(machine.ground.points["J1"]) + _rot(a_boom) @ (
        np.array(boom.points["J12"]) - boom.points["J1"]
    )

    def on_bucket(p):
        return hinge + _rot(a_bucket) @ (np.array(p) - bucket.points["J12"])

    tilt_barrel = np.array(machine.ground.points["J1"]) + _rot(a_boom) @ (
        np.array(boom.points["T"]) - boom.points["J1"]
    )
    tilt_rod, pad = on_bucket(bucket.points["Tb"]), on_bucket(bucket.points["pad"])
    cm = on_bucket(bucket.mass_centre)
    e = (tilt_rod - tilt_barrel) / np.linalg.norm(tilt_rod - tilt_barrel)
    radius = np.array(bucket.points["pad"]) - bucket.points["J12"]
    r_contact = _rot(np.radians(5.0)) @ radius  # boom frame, at first contact
    normal = _rot(a_boom) @ (-np.array([-r_contact[1], r_contact[0]]) / np.hypot(*radius))
    weight = np.array([0.0, -bucket.mass * machine.gravity])
    m_tilt = _cross(tilt_rod - hinge, f_tilt * e)
    m_weight = _cross(cm - hinge, weight)
    pad_force = -(m_tilt + m_weight) / _cross(pad - hinge, normal)
    hinge_force = -(f_tilt * e + pad_force * normal + weight)

    fn = lam[list(model.load_names).index("Fn_rollback")]
    assert pad_force > 0.0
    assert abs(fn - pad_force) < 1e-6 * pad_force
    j12 = reac.force[0, list(reac.joint_names).index("J12")]
    assert np.max(np.abs(j12 - hinge_force)) < 1e-6 * np.linalg.norm(hinge_force)
    assert reac.residual[0] < 1e-9 * reac.scale[0]
    stop = machine.stops["rollback"]
    past = np.radians(rotation(x[0]) - stop.contact_angle_deg)
    depth = np.hypot(*radius) * np.sin(past)
    assert abs(depth - fn / stop.stiffness) < 1e-6 * depth


@pytest.mark.parametrize(
    ("restitution", "mass", "stiffness", "exponent"),
    [(0.5, 800.0, 1.5e8, 1.0), (0.8, 50.0, 3.0e9, 1.5), (0.2, 2000.0, 5.0e7, 1.0)],
)
def test_hunt_crossley_rebound_gives_the_specified_restitution(
    restitution, mass, stiffness, exponent
):
    """A mass striking the contact at the reference speed rebounds at e times it (2 %),
    whatever its mass, the stiffness and the exponent; the force rises from zero at contact
    (continuous), where a spring-damper would jump by c·v."""
    v_ref = 0.3
    alpha = hunt_crossley_alpha(restitution, v_ref)

    def rhs(_t, s):
        return [s[1], -hunt_crossley_force(s[0], s[1], stiffness, exponent, alpha) / mass]

    def leaves(_t, s):
        return s[0]

    leaves.terminal, leaves.direction = True, -1
    sol = solve_ivp(
        rhs, (0.0, 5.0), [0.0, v_ref], events=leaves, rtol=1e-10, atol=1e-14, max_step=1e-4
    )
    v_out = sol.y_events[0][0][1]
    assert abs(-v_out / v_ref - restitution) < 0.02 * restitution
    assert hunt_crossley_force(1e-12, v_ref, stiffness, exponent, alpha) < 1e-2
    assert hunt_crossley_force(-1e-6, v_ref, stiffness, exponent, alpha) == 0.0


def test_cushion_pressure_follows_the_orifice_law():
    """The arm extends at full throw into the head-end cushion. Once the throttle has closed,
    the rod chamber's outflow Q = A_rod·v − (V/β)·ṗ ([W] 17) passes the valve in series with
    the groove, so p_rod = ρ/2·(Q/(C·A))², A = A_v/√(1 + (A_v/A_g)²) (orifice law, [W] 16), to
    3 % (ṗ by central differences of 2 ms samples); the piston decelerates in the cushion."""
    overrides = [
        "machine.cylinders.lift.end_stop={cushion_length: 0.05, cushion_entry: 0.005, "
        "cushion_area_piston: 2.0e-6, cushion_area_rod: 2.0e-6}",
        "operator.levers.lift={time: [0.0, 0.2], throw: [0.0, 1.0]}",
        "duration=5.0",
    ]
    res = run_case(load_run(DATA / "pendulum_run.yaml", overrides).run)
    m = res.model.machine
    cyl, fn, hyd = m.cylinders["lift"], m.hydraulics.functions["lift"], m.hydraulics
    th = res.histories
    into = th.q[:, 0] - (cyl.length_max - 0.05)
    closed = (into > 0.01) & (th.q[:, 0] < cyl.length_max) & (th.u[:, 0] > 1e-3)
    assert closed.sum() > 20
    a_rod = rod_side_area(cyl.bore, cyl.rod_diameter)
    a_v, a_g = fn.valve_area[-1], 2.0e-6
    area = a_v / np.sqrt(1.0 + (a_v / a_g) ** 2)
    volume = a_rod * (cyl.length_max - th.q[:, 0]) + fn.dead_volume_rod
    p_rate = np.gradient(th.pressure_rod[:, 0], th.t)
    flow = a_rod * th.u[:, 0] - volume / hyd.bulk_modulus * p_rate
    expected = 0.5 * hyd.oil_density * (flow / (fn.c2_out * area)) ** 2 + hyd.tank_pressure
    assert np.allclose(th.pressure_rod[closed, 0], expected[closed], rtol=0.03)
    before = th.u[into < 0.0, 0].max()
    assert th.u[closed, 0][-1] < 0.5 * before  # it decelerates


def test_the_pump_flow_must_be_stated(tmp_path):
    """A pump without its flow (max_flow, displacement × shaft speed, or unlimited_flow) is a
    validation error naming the field."""
    text = (DATA / "clamp_bucket.yaml").read_text().replace(", unlimited_flow: true", "")
    bad = tmp_path / "no_flow.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match="hydraulics.pump.*state the pump flow once"):
        load_machine(bad)


@pytest.mark.parametrize(
    ("old", "new", "field", "reason"),
    [
        ("    pad: pad\n", "    pad: J12\n", "stops.rollback.pad", "lies on the hinge"),
        ("    pad: pad\n", "    pad: padd\n", "stops.rollback.pad", "unknown point 'padd'"),
        (
            "    relative_to: boom\n",
            "    relative_to: ground\n",
            "stops.rollback.relative_to",
            "share no revolute joint",
        ),
        ("    closes: increasing\n", "    closes: up\n", "stops.rollback.closes", "increasing"),
    ],
)
def test_a_bad_stop_block_is_a_one_line_error(tmp_path, old, new, field, reason):
    """A stop whose pad is missing or on the hinge, or whose bodies share no hinge, is a
    validation error naming the file and the field, exit code 2."""
    from typer.testing import CliRunner

    from loadcalc.cli import app

    text = (DATA / "clamp_bucket.yaml").read_text()
    assert old in text
    bad = tmp_path / "bad_stop.yaml"
    bad.write_text(text.replace(old, new))
    result = CliRunner().invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert any(
        ln.startswith(f"{bad}: {field}: ") and reason in ln for ln in result.output.splitlines()
    ), result.output


def test_pad_forces_written_and_read_back(tmp_path):
    """`loadcalc run` of the bucket cycle writes /stops/<name> (h5py) and a pad-force row in
    peaks.csv (pandas): the ground-frame pad force has the magnitude of the normal force, the
    carrier's copy is its opposite (rotated back by the carrier's angle), and the peak row is
    the history's maximum, labelled as that stop's contact."""
    import subprocess
    import sys

    import h5py
    import pandas as pd

    from tests.conftest import ROOT

    out = tmp_path / "bucket"
    run = ROOT / "configs" / "runs" / "bucket_cycle.yaml"
    proc = subprocess.run(
        [sys.executable, "-m", "loadcalc", "run", str(run), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    peaks = pd.read_csv(out / "peaks.csv")
    with h5py.File(out / "results.h5", "r") as f:
        for name in ("rollback", "dump"):
            g = f[f"stops/{name}"]
            normal, force, carrier = (g[k][()] for k in ("normal_force", "force", "force_carrier"))
            assert g["normal_force"].attrs["units"] == "N" and normal.max() > 1e5
            assert np.all(normal >= 0.0)
            assert np.allclose(np.hypot(*force.T), normal, rtol=1e-9, atol=1e-6)
            theta = f[f"bodies/{g.attrs['carrier']}/angle"][()]
            c, s = np.cos(theta), np.sin(theta)
            back = np.column_stack(
                [c * carrier[:, 0] - s * carrier[:, 1], s * carrier[:, 0] + c * carrier[:, 1]]
            )
            assert np.allclose(back, -force, rtol=1e-9, atol=1e-6)
            row = peaks[(peaks["channel"] == f"stop.{name}.force") & (peaks["kind"] == "max")]
            assert len(row) == 1 and row["value"].iloc[0] == pytest.approx(normal.max())
            assert f"stop {name}" in row["mechanism"].iloc[0]
