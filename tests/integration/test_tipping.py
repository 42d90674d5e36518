"""Static tipping load and hydraulic lift capacity (loadcalc.statics.tipping) against independent
balances: a moment balance about the front axle on mass centres placed by hand from the machine
file's points and the assembled angles, and a virtual-work balance on finite differences of
assembled poses with the tilt locked; a vehicle with its front axle behind its rear axle is a
one-line validation error."""

from __future__ import annotations

import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.cli import app
from loadcalc.statics.tipping import (
    lift_capacity,
    lift_point,
    rolled_back,
    tipping_load,
    tipping_pose,
)
from tests.conftest import LOADERS, MACHINES, numeric_model

runner = CliRunner()


def _rot(th: float, p) -> np.ndarray:
    c, s = np.cos(th), np.sin(th)
    return np.array([c * p[0] - s * p[1], s * p[0] + c * p[1]])


def _hand_placement(model, q):
    """Every rigid body's frame origin and angle at pose q from the machine file's points and
    the assembled angles th_<body>, psi_<cyl> alone: a body pinned to a placed one (or to
    ground) has origin = pin − R(θ)·p_pin."""
    m = model.machine
    value = dict(zip(model.topology.q_dep, q[model.n_ind :], strict=True))
    placed = {"ground": (np.zeros(2), 0.0)}
    pins = [tuple(p.split(".") for p in j.between) for j in m.joints.values()]
    while len(placed) < len(m.bodies) + 1:
        for (a, pa), (b, pb) in pins:
            for known, pk, new, pn in ((a, pa, b, pb), (b, pb, a, pa)):
                if known in placed and new not in placed:
                    o, th = placed[known]
                    src = m.ground.points if known == "ground" else m.bodies[known].points
                    pin = o + _rot(th, src[pk])
                    th_new = value[f"th_{new}"]
                    placed[new] = (pin - _rot(th_new, m.bodies[new].points[pn]), th_new)
    return placed, value


def _world(model, placed, ref: str) -> np.ndarray:
    body, point = ref.split(".")
    m = model.machine
    if body == "ground":
        return np.asarray(m.ground.points[point], float)
    o, th = placed[body]
    return o + _rot(th, m.bodies[body].points[point])


def _hand_tipping_load(model, q) -> float:
    """W [kg] from Σ m_i·(x_f − x_i) = W·(x_W − x_f), mass centres placed by hand."""
    m = model.machine
    placed, value = _hand_placement(model, q)
    masses, xs = [], []
    for name, body in m.bodies.items():
        o, th = placed[name]
        masses.append(body.mass)
        xs.append((o + _rot(th, body.mass_centre))[0])
    for name, cyl in m.cylinders.items():
        a, b = _world(model, placed, cyl.barrel_end), _world(model, placed, cyl.rod_end)
        e = np.array([np.cos(value[f"psi_{name}"]), np.sin(value[f"psi_{name}"])])
        assert np.allclose(a + e * np.hypot(*(b - a)), b, atol=1e-9)  # the axis runs a → b
        masses += [cyl.barrel.mass * cyl.count, cyl.rod.mass * cyl.count]
        xs += [(a + cyl.barrel.cg_distance * e)[0], (b - cyl.rod.cg_distance * e)[0]]
    v = m.vehicle
    masses.append(v.mass)
    xs.append(v.mass_centre[0])
    x_f = v.front_axle[0]
    payload = _world(model, placed, f"{m.tool.body}.{m.tool.payload_centre}")
    moment = sum(mi * (x_f - xi) for mi, xi in zip(masses, xs, strict=True))
    return moment / (payload[0] - x_f)


@pytest.mark.parametrize("name", LOADERS)
def test_tipping_load_matches_a_hand_moment_balance(name):
    """At the tipping pose (hinge at the boom pivot's height, bucket rolled back) and at two
    other rolled-back poses the tipping load equals the hand balance about the front axle, the
    rear reaction vanishes under it, and operating_mass = chassis + linkage."""
    model = numeric_model(name)
    lift = model.machine.cylinders[model.machine.tool.lift_cylinder]
    poses = [tipping_pose(model)] + [
        rolled_back(model, lift.length_min + f * (lift.length_max - lift.length_min))
        for f in (0.2, 0.7)
    ]
    v = model.machine.vehicle
    for q in poses:
        t = tipping_load(model, q)
        assert t.load == pytest.approx(_hand_tipping_load(model, q), rel=1e-6)
        assert t.force == pytest.approx(t.load * model.machine.gravity, rel=1e-12)
        assert t.rated_operating_capacity == pytest.approx(0.5 * t.load, rel=1e-12)
        # rear reaction under W: (restoring − W·g·arm)/wheelbase = 0
        arm = t.payload[0] - v.front_axle[0]
        assert abs(t.restoring - t.force * arm) <= 1e-9 * t.restoring
    assert v.mass + t.linkage_mass == pytest.approx(v.operating_mass, rel=1e-12)
    assert t.front_reaction + t.rear_reaction == pytest.approx(
        v.operating_mass * model.machine.gravity, rel=1e-12
    )
    # the tipping pose: the hinge pin at the height of the boom's pin to ground
    placed, _ = _hand_placement(model, poses[0])
    hinge = model.machine.joints[model.machine.tool.hinge_joint].between
    boom = next(p.split(".")[0] for p in hinge if not p.startswith(model.machine.tool.body + "."))
    pivot = next(
        j.between
        for j in model.machine.joints.values()
        if {p.split(".")[0] for p in j.between} == {boom, "ground"}
    )
    y_hinge, y_pivot = (_world(model, placed, pair[0])[1] for pair in (hinge, pivot))
    assert y_hinge == pytest.approx(y_pivot, abs=1e-9)


def _lift_derivatives(model, q, k: int, h: float = 1e-4):
    """∂(y of every mass centre, y of the payload centre)/∂L_k, the other lengths locked, by a
    fourth-order central difference of assembled poses (positions only)."""
    zero = np.zeros(q.size)
    rows = []
    for step in (-2 * h, -h, h, 2 * h):
        lengths = q[: model.n_ind].copy()
        lengths[k] += step
        qs = model.assemble(lengths, q[model.n_ind :])
        kin = model.body_kinematics(qs, zero, zero)
        rows.append(np.concatenate([kin.cm_pos[:, 1], [kin.tool_pos[1, 1]]]))
    a, b, c, d = rows
    return (a - 8 * b + 8 * c - d) / (12 * h)


@pytest.mark.parametrize("name", LOADERS)
def test_lift_capacity_matches_a_virtual_work_balance(name):
    """With the tilt locked, virtual work along the lift cylinder at relief gives
    F_relief = Σ m·g·∂y_cm/∂L + W·∂y_P/∂L (the load −W·ŷ at the payload centre P); at the
    limiting grid point and mid-stroke the lift-limited capacity matches it, the lift's
    working chamber is at relief and the tilt's below its port relief."""
    model = numeric_model(name)
    m = model.machine
    cap = lift_capacity(model)
    assert cap.force == min(p.force for p in cap.points)
    lift = m.cylinders[m.tool.lift_cylinder]
    k = model.topology.cylinders.index(m.tool.lift_cylinder)
    p_rel = min(
        m.hydraulics.pump.relief_pressure,
        *(
            f.port_relief_pressure
            for f in m.hydraulics.functions.values()
            if f.cylinder == m.tool.lift_cylinder
        ),
    )
    a_p = np.pi / 4 * lift.bore**2 * lift.count
    a_r = np.pi / 4 * (lift.bore**2 - lift.rod_diameter**2) * lift.count
    mass, _ = body_mass_properties(model)
    mid = rolled_back(model, 0.5 * (lift.length_min + lift.length_max))
    for q in (cap.state.q, mid):
        point = lift_point(model, q)[0]
        assert point.limit == "lift"
        deriv = _lift_derivatives(model, q, k)
        gravity_term = m.gravity * float(mass @ deriv[:-1])
        f_relief = p_rel * a_p - m.hydraulics.tank_pressure * a_r  # the piston side lifts
        assert deriv[-1] > 0.0
        assert point.force == pytest.approx((f_relief - gravity_term) / deriv[-1], rel=1e-6)
    st = cap.state
    assert st.pressure_piston[k] == pytest.approx(p_rel, rel=1e-9)
    i_t = model.topology.cylinders.index(m.tool.tilt_cylinder)
    port = m.hydraulics.functions["tilt"].port_relief_pressure
    assert max(st.pressure_piston[i_t], st.pressure_rod[i_t]) < port


def test_a_front_axle_behind_the_rear_axle_is_a_one_line_error(tmp_path):
    """`loadcalc validate` on a vehicle with front_axle behind rear_axle: exit 2, one line
    naming the field."""
    data = yaml.safe_load(MACHINES["powerllel"].read_text())
    data["vehicle"]["front_axle"], data["vehicle"]["rear_axle"] = [-2.45, 0.0], [1.0, 0.0]
    path = tmp_path / "swapped.yaml"
    path.write_text(yaml.safe_dump(data))
    result = runner.invoke(app, ["validate", str(path)])
    lines = result.output.strip().splitlines()
    assert result.exit_code == 2 and len(lines) == 1, result.output
    assert "vehicle" in lines[0] and "front_axle" in lines[0] and "rear_axle" in lines[0]
    assert "Traceback" not in result.output


@pytest.mark.parametrize("name", LOADERS)
def test_the_tipping_command_prints_what_the_library_solves(name):
    """`loadcalc tipping` prints the tipping load, the ROC and the lift capacity that
    tipping_load and lift_capacity solve (to the printed kilogram), and the capacity over the
    stroke row by row (every fifth grid point and the last)."""
    model = numeric_model(name)
    tip = tipping_load(model, tipping_pose(model))
    cap = lift_capacity(model)
    result = CliRunner().invoke(app, ["tipping", str(MACHINES[name])])
    assert result.exit_code == 0, result.output
    assert f"static tipping load: {tip.load:.0f} kg" in result.output
    cells = [
        [c.strip() for c in line.split("│")[1:-1]]
        for line in result.output.splitlines()
        if line.startswith("│")
    ]
    quantities = {r[0]: r[1] for r in cells if len(r) == 4 and r[0]}
    assert quantities["static tipping load"] == f"{tip.load:.0f}"
    assert quantities["hydraulic lift capacity"] == f"{cap.load:.0f}"
    assert f"{tip.rated_operating_capacity:.0f}" in quantities.values()
    over = [r for r in cells if len(r) == 6]
    shown = cap.points[::5] + ((cap.points[-1],) if (len(cap.points) - 1) % 5 else ())
    assert [float(r[0]) for r in over] == [round(p.lift_length, 4) for p in shown]
    assert [int(r[2]) for r in over] == [round(p.load) for p in shown]
    assert min(int(r[2]) for r in over) == round(cap.load)
