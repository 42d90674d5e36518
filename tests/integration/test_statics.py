"""Statics through the run's own model (loadcalc.statics.equilibrium) and the breakout force
(loadcalc.statics.breakout): the static solve is the dynamic model at rest — zero accelerations,
the pin forces of a run's first sample — for every shipped machine, and each breakout force matches
an independent virtual-work balance on finite differences of assembled poses."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.analysis.tool_motion import tool_pose
from loadcalc.config.loader import load_run
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.prepare import initial_loads, initial_pose
from loadcalc.statics.breakout import breakout, floor_angle, load_point
from loadcalc.statics.equilibrium import StaticsError, point_load, static_state
from tests.conftest import LOADERS, ROOT, numeric_model

RUNS = ROOT / "configs" / "runs"
AT_REST = {  # a 0.01 s run started at rest at its initial pose
    "powerllel_loader": (RUNS / "boom_cycle.yaml", {}),
    "zbar_loader": (
        RUNS / "boom_cycle.yaml",
        {"machine": "../machines/zbar_loader.yaml"},
    ),
    "backhoe_dredge": (RUNS / "backhoe_case3_hydraulic.yaml", {}),
}
ZBAR_POSE = ("initial_pose.lift=1.68", "initial_pose.tilt=1.88")


@pytest.fixture(scope="module", params=list(AT_REST))
def at_rest(request):
    path, refs = AT_REST[request.param]
    sets = ("duration=0.01",) + (ZBAR_POSE if request.param == "zbar_loader" else ())
    run = load_run(path, sets, references=refs).run
    return run, run_case(run)


def test_the_static_solve_is_the_model_at_rest(at_rest):
    """At the static cylinder forces Kane's equations give zero accelerations (relative to
    those of gravity alone, unheld), and the pin forces, cylinder forces and pressures equal
    the run's first sample (a run starts in static equilibrium)."""
    run, res = at_rest
    model = res.model
    q0 = initial_pose(model, run)
    st = static_state(model, q0, initial_loads(model, run, q0), p_other=run.initial_rod_pressure)
    zero = np.zeros(model.n_ind)
    du, _ = model.accelerations(q0, zero, st.lam)
    du_gravity, _ = model.accelerations(q0, zero, model.loads())
    assert np.max(np.abs(du)) <= 1e-9 * np.max(np.abs(du_gravity))
    th = res.histories
    first = th.reactions.force[0]
    assert np.max(np.abs(st.reactions.force[0] - first)) <= 1e-9 * np.max(np.abs(first))
    assert st.reactions.residual[0] <= 1e-9 * st.reactions.scale[0]
    f_run = th.loads[0, 1 : 1 + model.n_ind]
    assert np.allclose(st.force, f_run, rtol=1e-9, atol=1e-9 * np.max(np.abs(f_run)))
    names = st.reactions.joint_names
    assert set(st.pin_forces()) == set(names)


def test_a_pose_pressing_a_stop_is_refused():
    """Statics assume the stops clear: a pose beyond a stop's contact angle is an error."""
    model = numeric_model("powerllel")
    cyl = model.machine.cylinders
    for tilt in np.linspace(cyl["tilt"].length_min, cyl["tilt"].length_max, 41):
        q = model.assemble([1.75, tilt])
        try:
            static_state(model, q)
        except StaticsError as exc:
            assert "stop" in str(exc)
            return
    pytest.fail("no tilt length presses a stop")  # pragma: no cover


def _pose_derivatives(model, q, k: int, h: float = 1e-4):
    """∂(y of every mass centre, y of the breakout point)/∂L_k, the other lengths locked, by
    a fourth-order central difference of assembled poses (positions only)."""
    point = load_point(model, q)
    edge = tool_pose(model, q)[0]
    i_b = [b.name for b in model.topology.bodies].index(model.machine.tool.body)
    zero = np.zeros(q.size)
    th0 = model.body_kinematics(q, zero, zero).angle[i_b]
    rows = []
    for step in (-2 * h, -h, h, 2 * h):
        lengths = q[: model.n_ind].copy()
        lengths[k] += step
        qs = model.assemble(lengths, q[model.n_ind :])
        kin = model.body_kinematics(qs, zero, zero)
        # the breakout point moves with the bucket: turn its offset from the edge with it
        dth = kin.angle[i_b] - th0
        c, s = np.cos(dth), np.sin(dth)
        d = point - edge
        p = kin.tool_pos[0] + np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
        rows.append(np.concatenate([kin.cm_pos[:, 1], [p[1]]]))
    a, b, c2, d2 = rows
    return (a - 8 * b + 8 * c2 - d2) / (12 * h)


@pytest.mark.parametrize("circuit", ["tilt", "lift"])
@pytest.mark.parametrize("name", LOADERS)
def test_breakout_matches_a_virtual_work_balance(name, circuit):
    """With the other cylinder locked, virtual work along the circuit's cylinder gives
    F_relief = Σ m·g·∂y_cm/∂L + F·∂y_P/∂L (the load −F·ŷ at P), so
    F = (F_relief − Σ m·g·∂y_cm/∂L)/∂y_P/∂L, from finite differences of assembled poses alone.
    The pose has the floor level and the edge at ground level (or the boom lowered), and the
    working chamber is at the relief pressure."""
    model = numeric_model(name)
    b = breakout(model, None, circuit)
    q = b.state.q
    assert abs(floor_angle(model, q)) < 1e-10
    assert b.boom_lowered or abs(b.edge[1]) < 1e-10
    assert np.allclose(b.point, b.edge - [0.1, 0.0], atol=1e-12)
    k = model.topology.cylinders.index(b.cylinder)
    deriv = _pose_derivatives(model, q, k)
    mass, _ = body_mass_properties(model)
    gravity_term = model.machine.gravity * float(mass @ deriv[:-1])
    f_hand = (b.relief_force - gravity_term) / deriv[-1]
    assert f_hand == pytest.approx(b.hydraulic, rel=1e-6)
    assert b.gravity_force == pytest.approx(gravity_term, rel=1e-6)
    at_relief = static_state(model, q, point_load(model, q, b.point, 0.0, -b.hydraulic))
    p = at_relief.pressure_piston if b.chamber == "piston" else at_relief.pressure_rod
    assert p[k] == pytest.approx(b.pressure, rel=1e-9)
    assert at_relief.force[k] == pytest.approx(b.relief_force, rel=1e-9)


@pytest.mark.parametrize("name", LOADERS)
def test_breakout_is_capped_where_the_rear_axle_lifts(name):
    """The tipping cap equals the hand moment balance of the whole machine about the front
    wheels' ground contact, F_tip·(x_P − x_f) = Σ m_i·g·(x_f − x_i) (chassis and every body at
    the pose), and the breakout force is the smaller of it and the relief limit."""
    model = numeric_model(name)
    v = model.machine.vehicle
    for circuit in ("tilt", "lift"):
        b = breakout(model, None, circuit)
        zero = np.zeros(b.state.q.size)
        cm = model.body_kinematics(b.state.q, zero, zero).cm_pos
        mass, _ = body_mass_properties(model)
        g = model.machine.gravity
        x_f = v.front_axle[0]
        moment = g * (float(mass @ (x_f - cm[:, 0])) + v.mass * (x_f - v.mass_centre[0]))
        assert b.tipping == pytest.approx(moment / (b.point[0] - x_f), rel=1e-6)
        assert b.force == pytest.approx(min(b.hydraulic, b.tipping), rel=1e-12)
        assert b.limit == ("tipping" if b.tipping < b.hydraulic else "relief")


def test_a_given_lift_length_levels_the_floor():
    """breakout(model, lift_length) keeps that lift length and levels the floor."""
    model = numeric_model("zbar")
    b = breakout(model, 1.5, "tilt")
    assert b.lengths["lift"] == pytest.approx(1.5, abs=1e-12)
    assert abs(floor_angle(model, b.state.q)) < 1e-10
    assert b.force > 0.0


def test_the_breakout_command_prints_both_circuits_and_refuses_a_backhoe():
    """`loadcalc breakout` reports the forces breakout() solves (to the printed 0.1 kN), units
    in its table titles; a machine without lift and tilt cylinders is a one-line error."""
    import subprocess
    import sys

    exe = str(Path(sys.executable).parent / "loadcalc")
    path = ROOT / "configs" / "machines" / "powerllel_loader.yaml"
    done = subprocess.run(
        [exe, "breakout", str(path)],
        capture_output=True,
        text=True,
        env={**os.environ, "COLUMNS": "200"},
        check=False,
    )
    assert done.returncode == 0, done.stderr
    model = numeric_model("powerllel")
    for circuit in ("tilt", "lift"):
        force = breakout(model, None, circuit).force / 1e3
        assert f"breakout by the {circuit} circuit: {force:.1f} kN" in done.stdout
    assert "[kN]" in done.stdout and "[MPa]" in done.stdout
    bad = subprocess.run(
        [exe, "breakout", str(ROOT / "configs/machines/backhoe_dredge.yaml")],
        capture_output=True,
        text=True,
        check=False,
    )
    lines = bad.stderr.strip().splitlines()
    assert bad.returncode == 2 and len(lines) == 1 and "lift_cylinder" in lines[0]


@pytest.mark.parametrize("name", LOADERS)
def test_a_pose_on_its_stop_balances_by_virtual_work_along_the_block(name):
    """stop_state on the roll-back block, the lift force given (its holding force clear of the
    block ± 30 kN, the sign that presses the block):
    along the one motion that keeps the bucket on the block (the bucket–boom angle fixed, the
    pad does no work), the cylinders' virtual work equals the potential energy's change,
    F_lift·δL_lift + F_tilt·δL_tilt = Σ m_i·g·δy_i, from fourth-order differences of assembled
    poses alone (1e-6); the pad presses (F_n > 0); a pad that would pull is refused."""
    from loadcalc.mechanics.stop_geometry import relative_rotation, stop_geometry
    from loadcalc.statics.equilibrium import stop_loads, stop_state
    from loadcalc.statics.stall import stop_pose

    model = numeric_model(name)
    lift = model.machine.cylinders["lift"]
    reach = (
        stop_pose(model, "rollback", x) for x in np.linspace(lift.length_min, lift.length_max, 21)
    )
    q = next(p for p in reach if p is not None)  # the first lift length that reaches it
    geo = stop_geometry(model.machine, "rollback")
    names = list(model.topology.q_dep)
    zero = np.zeros(q.size)
    mass, _ = body_mass_properties(model)
    g = model.machine.gravity

    def at(lengths):
        qs = model.assemble(lengths, q[model.n_ind :])
        ang = dict(zip(names, qs[model.n_ind :], strict=True))
        rel = relative_rotation(geo, ang[f"th_{geo.body}"], ang.get(f"th_{geo.carrier}", 0.0))
        return rel, g * float(mass @ model.body_kinematics(qs, zero, zero).cm_pos[:, 1])

    def d4(f, direction, h=1e-4):
        vals = [np.array(f(q[: model.n_ind] + s * direction)) for s in (-2 * h, -h, h, 2 * h)]
        return (vals[0] - 8 * vals[1] + 8 * vals[2] - vals[3]) / (12 * h)

    grad = np.array([d4(at, e)[0] for e in np.eye(model.n_ind)])
    d = np.array([-grad[1], grad[0]])  # δ(angle) = 0 along d
    dv = d4(at, d)[1]
    i_l = model.topology.cylinders.index("lift")
    k_n = list(model.load_names).index("Fn_rollback")
    f_hold = static_state(model, q).force[i_l]  # the pose held clear of the block
    # ±30 kN of lift force beyond holding: the sign that presses the bucket onto its block
    f_lift = max(
        (f_hold + 30e3, f_hold - 30e3),
        key=lambda f: stop_loads(model, q, "rollback", {"lift": f})[k_n],
    )
    st = stop_state(model, q, "rollback", {"lift": f_lift})
    f = st.lam[1 : 1 + model.n_ind]
    assert f @ d == pytest.approx(dv, rel=1e-6)
    assert st.lam[k_n] > 0.0
    refused = []
    for tilt in (-5e5, 5e5):
        try:
            stop_state(model, q, "rollback", {"tilt": tilt})
        except StaticsError as exc:
            refused.append("pull" in str(exc))
    assert refused == [True]
