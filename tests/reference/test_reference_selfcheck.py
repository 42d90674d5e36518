"""Self-checks of the reference DAE formulation on a hand-solvable 1-DOF machine.

The machine (tests/data/pendulum_cylinder.yaml) is one arm pinned to ground at J1 and lifted by a
cylinder from ground J3 to the arm's J5. With the arm angle θ as the single coordinate, every
position is a closed-form function of θ, and the equation of motion follows from virtual power:

    Σ_k [m_k r_k'·(r_k' θ̈ + r_k'' θ̇²) + I_k φ_k'(φ_k' θ̈ + φ_k'' θ̇²)] = count·F·L' − g Σ_k m_k y_k'

(k over arm, barrel and rod; r_k their mass centres, φ_k their angles, ' = d/dθ).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from tests.reference import lagrange_dae as ref

DATA = Path(__file__).resolve().parents[1] / "data" / "pendulum_cylinder.yaml"


def _raw() -> dict:
    return yaml.safe_load(DATA.read_text(encoding="utf-8"))


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _rot(t: float) -> np.ndarray:
    return np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])


_J = np.array([[0.0, -1.0], [1.0, 0.0]])


def hand_model(raw: dict, theta: float) -> dict:
    """Closed-form kinematics of the pendulum at arm angle θ (design pose θ = 0)."""
    gp = raw["ground"]["points"]
    arm = raw["bodies"]["arm"]
    cyl = raw["cylinders"]["lift"]
    cnt = cyl["count"]
    o, a = np.array(gp["J1"]), np.array(gp["J3"])
    b = np.array(arm["points"]["J5"]) - np.array(arm["points"]["J1"])
    cv = np.array(arm["mass_centre"]) - np.array(arm["points"]["J1"])
    rot = _rot(theta)
    p, dp, ddp = o + rot @ b, _J @ rot @ b, -(rot @ b)
    d = p - a
    length = float(np.hypot(*d))
    dl = float(d @ dp) / length
    ddl = (float(dp @ dp) + float(d @ ddp) - dl * dl) / length
    dphi = _cross(d, dp) / length**2
    ddphi = _cross(d, ddp) / length**2 - 2.0 * dphi * dl / length
    e = d / length
    n = _J @ e
    cb, cr = cyl["barrel"]["cg_distance"], cyl["rod"]["cg_distance"]
    parts = [  # (mass, inertia, r', r'', φ', φ'')
        (arm["mass"], arm["inertia"], _J @ rot @ cv, -(rot @ cv), 1.0, 0.0),
        (
            cnt * cyl["barrel"]["mass"],
            cnt * cyl["barrel"]["inertia"],
            cb * n * dphi,
            cb * (n * ddphi - e * dphi**2),
            dphi,
            ddphi,
        ),
        (
            cnt * cyl["rod"]["mass"],
            cnt * cyl["rod"]["inertia"],
            dp - cr * n * dphi,
            ddp - cr * (n * ddphi - e * dphi**2),
            dphi,
            ddphi,
        ),
    ]
    mgen = sum(m * float(r1 @ r1) + i * f1 * f1 for m, i, r1, _, f1, _ in parts)
    hgen = sum(m * float(r1 @ r2) + i * f1 * f2 for m, i, r1, r2, f1, f2 in parts)
    grav = raw["gravity"] * sum(m * r1[1] for m, _, r1, _, _, _ in parts)
    return {"L": length, "dL": dl, "ddL": ddl, "M": mgen, "h": hgen, "gQ": grav, "count": cnt}


def hand_length_acc(raw: dict, theta: float, theta_dot: float, force: float) -> float:
    """L̈ [m/s²] from the 1-DOF virtual-power equation (force per cylinder, count applied)."""
    h = hand_model(raw, theta)
    q_gen = h["count"] * force * h["dL"] - h["gQ"]
    theta_dd = (q_gen - h["h"] * theta_dot**2) / h["M"]
    return h["dL"] * theta_dd + h["ddL"] * theta_dot**2


def _state(machine: ref.RefMachine, length: float, rate: float):
    q = ref.assemble(machine, {"lift": length})
    qd = ref.velocities(machine, q, {"lift": rate})
    return q, qd


def test_file_is_valid_loadcalc_machine():
    pytest.importorskip("pydantic")
    from loadcalc.config.machine import Machine

    m = Machine.model_validate(_raw())
    nb, nj, nc = len(m.bodies), len(m.joints), len(m.cylinders)
    assert 3 * (nb + 2 * nc) - 2 * (nj + 2 * nc) - 2 * nc == nc == 1


def test_assembly_and_velocity_match_hand_kinematics():
    raw = _raw()
    machine = ref.machine_from_dict(raw)
    q0 = ref.design_pose(machine)
    assert np.max(np.abs(ref.constraints(machine, q0))) < 1e-14
    for length in (0.98, 1.14, 1.3, 1.55):
        q, qd = _state(machine, length, 0.2)
        assert np.max(np.abs(ref.constraints(machine, q))) < 1e-12
        assert np.max(np.abs(ref.jacobian(machine, q) @ qd)) < 1e-12
        h = hand_model(raw, q[2])
        assert h["L"] == pytest.approx(length, abs=1e-12)
        assert ref.cylinder_lengths(machine, q)["lift"] == pytest.approx(length, abs=1e-12)
        assert qd[2] == pytest.approx(0.2 / h["dL"], rel=1e-12)
        assert ref.cylinder_length_rates(machine, q, qd)["lift"] == pytest.approx(0.2, rel=1e-12)
        assert ref.kinetic_energy(machine, q, qd) == pytest.approx(
            0.5 * h["M"] * qd[2] ** 2, rel=1e-12
        )


def test_jacobian_and_gamma_against_finite_differences():
    machine = ref.machine_from_dict(_raw())
    rng = np.random.default_rng(7)
    q = ref.assemble(machine, {"lift": 1.25}) + 0.05 * rng.standard_normal(machine.n_coords)
    qd = rng.standard_normal(machine.n_coords)
    eps = 1e-6
    fd = np.column_stack(
        [
            (ref.constraints(machine, q + eps * e) - ref.constraints(machine, q - eps * e))
            / (2 * eps)
            for e in np.eye(machine.n_coords)
        ]
    )
    assert np.max(np.abs(fd - ref.jacobian(machine, q))) < 1e-8
    fd_g = -(
        ref.jacobian(machine, q + eps * qd) @ qd - ref.jacobian(machine, q - eps * qd) @ qd
    ) / (2 * eps)
    assert np.max(np.abs(fd_g - ref.gamma(machine, q, qd))) < 1e-7


@pytest.mark.parametrize("count", [1, 2])
@pytest.mark.parametrize(
    ("length", "rate", "force"),
    [(1.14, 0.0, 3.0e4), (1.3, 0.15, 4.0e4), (1.0, -0.3, 1.0e4), (1.55, 0.4, 6.0e4)],
)
def test_length_acceleration_matches_hand_formula(count, length, rate, force):
    raw = _raw()
    raw["cylinders"]["lift"]["count"] = count
    machine = ref.machine_from_dict(raw)
    q, qd = _state(machine, length, rate)
    res = ref.accelerations(machine, q, qd, {"lift": force})
    expected = hand_length_acc(raw, q[2], qd[2], force)
    assert res.length_acc["lift"] == pytest.approx(expected, rel=1e-10)
    assert np.max(np.abs(ref.jacobian(machine, q) @ res.qddot - ref.gamma(machine, q, qd))) < 1e-9


def test_static_equilibrium_from_potential_energy():
    raw = _raw()
    machine = ref.machine_from_dict(raw)
    length, h = 1.3, 1e-4
    q = ref.assemble(machine, {"lift": length})
    v_plus = ref.potential_energy(machine, ref.assemble(machine, {"lift": length + h}, guess=q))
    v_minus = ref.potential_energy(machine, ref.assemble(machine, {"lift": length - h}, guess=q))
    # equilibrium by virtual work: F δL − δV = 0, so the holding force (count = 1) is +dV/dL
    # (the generalized gravity force along L is −dV/dL; the cylinder must cancel it)
    force = (v_plus - v_minus) / (2 * h)
    hm = hand_model(raw, q[2])
    assert force == pytest.approx(hm["gQ"] / hm["dL"], rel=1e-8)
    res = ref.accelerations(machine, q, np.zeros(machine.n_coords), {"lift": force})
    assert abs(res.length_acc["lift"]) < 1e-7
    assert np.max(np.abs(res.qddot)) < 1e-6
    # static reactions: the ground carries the whole weight through J1 and J3
    weight = machine.gravity * machine.mass.sum()
    fy = res.reactions["J1"][1] + res.reactions["J3"][1]
    assert fy == pytest.approx(weight, rel=1e-8)


def _loads():
    return (
        {"tip": ("arm", "tip", 1500.0, -2.0e4), "rod_side": ("lift.rod", "cg", 300.0, 100.0)},
        {"arm": 5.0e3, "lift.barrel": -200.0},
    )


@pytest.mark.parametrize("count", [1, 3])
def test_newton_euler_balance_closes(count):
    raw = _raw()
    raw["cylinders"]["lift"]["count"] = count
    machine = ref.machine_from_dict(raw)
    q, qd = _state(machine, 1.35, 0.25)
    pf, bm = _loads()
    res = ref.accelerations(machine, q, qd, {"lift": 5.0e4}, pf, bm)
    resid = ref.check_newton_euler(machine, q, qd, res, {"lift": 5.0e4}, pf, bm)
    scale = max(np.hypot(*f) for f in res.reactions.values())
    assert set(resid) == set(machine.body_names)
    for r in resid.values():
        assert np.max(np.abs(r)) < 1e-9 * scale
    assert set(res.reactions) == {"J1", "J3", "J5"}
    # flipping a reaction sign must break the balance (the check is not vacuous)
    bad = res._replace(reactions={**res.reactions, "J5": tuple(-x for x in res.reactions["J5"])})
    bad_resid = ref.check_newton_euler(machine, q, qd, bad, {"lift": 5.0e4}, pf, bm)
    assert np.max(np.abs(bad_resid["arm"])) > 1e-3 * scale


def test_reactions_are_physical_signs():
    """A pushing cylinder is compressed by its pins: the reactions oppose the hydraulic force."""
    machine = ref.machine_from_dict(_raw())
    q = ref.assemble(machine, {"lift": 1.14})
    res = ref.accelerations(machine, q, np.zeros(machine.n_coords), {"lift": 1.0e5})
    e = np.array(ref.point_position(machine, q, "arm", "J5")) - q[3:5]
    e /= np.hypot(*e)
    # force ON the rod BY the arm points back along the axis (compresses the rod),
    # force ON the barrel BY the ground points forward along the axis
    assert np.array(res.reactions["J5"]) @ e < -5.0e4
    assert np.array(res.reactions["J3"]) @ e > 5.0e4


def test_body_frame_choice_does_not_matter():
    raw = _raw()
    machine = ref.machine_from_dict(raw)
    raw2 = copy.deepcopy(raw)
    alpha, t = 0.4, np.array([0.7, -0.2])
    arm = raw2["bodies"]["arm"]
    inv = _rot(-alpha)
    arm["angle_guess"] = alpha
    arm["mass_centre"] = (inv @ (np.array(arm["mass_centre"]) - t)).tolist()
    arm["points"] = {k: (inv @ (np.array(v) - t)).tolist() for k, v in arm["points"].items()}
    machine2 = ref.machine_from_dict(raw2)
    pf = {"tip": ("arm", "tip", 1500.0, -2.0e4)}
    out = []
    for m in (machine, machine2):
        q, qd = _state(m, 1.45, -0.2)
        res = ref.accelerations(m, q, qd, {"lift": 3.0e4}, pf)
        out.append((ref.point_position(m, q, "arm", "tip"), res))
    np.testing.assert_allclose(out[0][0], out[1][0], atol=1e-12)
    assert out[0][1].length_acc["lift"] == pytest.approx(out[1][1].length_acc["lift"], rel=1e-10)
    for name in ("J1", "J3", "J5"):
        np.testing.assert_allclose(out[0][1].reactions[name], out[1][1].reactions[name], rtol=1e-9)


def test_continuation_stays_on_branch():
    machine = ref.machine_from_dict(_raw())
    q_far = ref.assemble(machine, {"lift": 1.58})
    design = ref.cylinder_lengths(machine, ref.design_pose(machine))["lift"]
    q_back = ref.assemble(machine, {"lift": design}, guess=q_far)
    np.testing.assert_allclose(q_back, ref.design_pose(machine), atol=1e-10)
