"""[H]'s chain relations (loadcalc.analysis.chain) on the shipped backhoe dredge, against the
engine: cosine-rule lengths against assembled poses, Denavit–Hartenberg tip against the engine's
tip, inverse kinematics round trip, the Jacobian against central differences and, through the
chain rule, against the engine's tip velocity per cylinder rate."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.analysis import chain as ch
from loadcalc.analysis.assembly import assemble_path
from loadcalc.config.loader import load_machine
from loadcalc.numeric.model import NumericModel
from tests.conftest import ROOT

BACKHOE = ROOT / "configs" / "machines" / "backhoe_dredge.yaml"


@pytest.fixture(scope="module")
def backhoe():
    return NumericModel(load_machine(BACKHOE))


@pytest.fixture(scope="module")
def chain(backhoe):
    return ch.build_chain(backhoe.machine)


def _poses(model, n=40, seed=11):
    """n assembled poses at random lengths over the whole strokes (ends included)."""
    rng = np.random.default_rng(seed)
    cyl = list(model.machine.cylinders.values())
    lo = np.array([c.length_min for c in cyl])
    hi = np.array([c.length_max for c in cyl])
    lengths = lo + (hi - lo) * rng.random((n, len(cyl)))
    lengths[:4] = [lo, hi, np.where([1, 0, 1], lo, hi), np.where([0, 1, 0], lo, hi)]
    return assemble_path(model, lengths)


def _order(model, chain):
    names = list(model.machine.cylinders)
    return [names.index(c) for c in chain.cylinders]


def test_chain_is_read_from_the_machine(backhoe, chain):
    """Boom, stick, bucket on J1, J2, J3; [H]'s 12 m and 8.5 m between the file's pins; the
    boom and stick cylinders on triangles, the bucket cylinder through the four-bar; the
    design pose is [H] case 3 (30°, −120°, −15°) and the stick folds clockwise (elbow −1)."""
    assert chain.bodies == ("boom", "stick", "bucket")
    assert chain.joints == ("J1", "J2", "J3")
    assert chain.cylinders == ("boom_cyl", "stick_cyl", "bucket_cyl")
    assert abs(chain.a[0] - 12.0) < 1e-4 and abs(chain.a[1] - 8.5) < 1e-4
    assert isinstance(chain.drives[0], ch.Triangle) and isinstance(chain.drives[1], ch.Triangle)
    assert isinstance(chain.drives[2], ch.FourBar)
    assert np.allclose(np.degrees(chain.theta_design), [30.0, -120.0, -15.0], atol=1e-3)
    assert chain.elbow == -1.0
    assert np.allclose(chain.base, backhoe.machine.ground.points["J1"])


def test_cosine_rule_lengths_match_assembled_poses(backhoe, chain):
    """[H] eqs 1–5 at the engine's joint angles give back the lengths the engine assembled
    at (1e-10 m), and inverted give back the angles (1e-10 rad)."""
    order = _order(backhoe, chain)
    for q in _poses(backhoe):
        theta = ch.engine_joint_angles(chain, backhoe, q)
        lengths = q[order]
        assert np.max(np.abs(ch.cylinder_lengths(chain, theta) - lengths)) < 1e-10
        assert np.max(np.abs(ch.joint_angles_from_lengths(chain, lengths) - theta)) < 1e-10


def test_dh_tip_matches_the_engine(backhoe, chain):
    """[H] eqs 6–7: the DH product's tip equals the engine's cutting edge to 1e-12 m, and every
    joint of the chain sits where the engine puts it; φ is the hinge → edge line's angle."""
    topo = backhoe.topology
    k = [topo.joints.index(topo.joint(j)) for j in chain.joints]
    for q in _poses(backhoe):
        theta = ch.engine_joint_angles(chain, backhoe, q)
        kin = backhoe.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
        tip, phi = ch.forward(chain, theta)
        assert np.max(np.abs(tip - kin.tool_pos[0])) < 1e-12
        joints = ch.joint_positions(chain, theta)
        assert np.max(np.abs(joints[:3] - kin.joint_pos[k])) < 1e-12
        d = kin.tool_pos[0] - kin.joint_pos[k[2]]
        assert abs(ch._wrap(phi - np.arctan2(d[1], d[0]))) < 1e-12


def test_inverse_kinematics_round_trip(backhoe, chain):
    """[H] eqs 8–9: from the engine's tip and bucket orientation, the reduced boom + stick
    chain on the machine's elbow branch gives back the angles, and through the cosine rule the
    cylinder lengths the engine assembled at (1e-9 m); the other branch reaches the same tip
    with the stick folded the other way."""
    order = _order(backhoe, chain)
    for q in _poses(backhoe):
        theta = ch.engine_joint_angles(chain, backhoe, q)
        tip, phi = ch.forward(chain, theta)
        back = ch.inverse(chain, tip, phi)
        assert np.max(np.abs(ch.cylinder_lengths(chain, back) - q[order])) < 1e-9
        assert np.max(np.abs(ch.forward(chain, back)[0] - tip)) < 1e-9
        other = ch.inverse(chain, tip, phi, elbow=+1.0)
        assert other[1] > 0.0 and np.max(np.abs(ch.forward(chain, other)[0] - tip)) < 1e-9
    with pytest.raises(ch.ChainError, match="reach"):
        ch.inverse(chain, chain.base + [40.0, 0.0], 0.0)


def test_jacobian_matches_central_differences(backhoe, chain):
    """[H] eq 10 against central differences of the DH tip, h = 1e-5 rad: truncation
    h²/6·|∂³x/∂θ³| ≤ 1e-10·25 m/6 ≈ 4e-10 and round-off ε·|x|/h ≈ 2.2e-16·25 m/1e-5 ≈ 6e-10
    m/rad, so 5e-9 m/rad (a wrong column is off by metres per radian)."""
    h = 1e-5
    for q in _poses(backhoe, 15):
        theta = ch.engine_joint_angles(chain, backhoe, q)
        jac = ch.jacobian(chain, theta)
        for j in range(3):
            e = np.zeros(3)
            e[j] = h
            (xa, pa), (xb, pb) = ch.forward(chain, theta + e), ch.forward(chain, theta - e)
            assert np.max(np.abs((xa - xb) / (2 * h) - jac[:2, j])) < 5e-9
            assert abs(ch._wrap(pa - pb) / (2 * h) - jac[2, j]) < 5e-9


def test_length_rates_match_central_differences(chain):
    """dL/dθ from the cosine rule (and the four-bar's velocity relation) against central
    differences of the lengths, h = 1e-6 rad: 1e-8 m/rad (truncation ~1e-12·L''', round-off
    ~1e-16·8 m/1e-6)."""
    h = 1e-6
    lo = np.radians([-38.0, -148.0, -138.0])
    hi = np.radians([43.0, -52.0, 21.0])
    for s in np.linspace(0.0, 1.0, 9):
        theta = lo + s * (hi - lo)
        rates = ch.length_rates(chain, theta)
        for j in range(3):
            e = np.zeros(3)
            e[j] = h
            fd = ch.cylinder_lengths(chain, theta + e) - ch.cylinder_lengths(chain, theta - e)
            fd /= 2 * h
            assert abs(fd[j] - rates[j]) < 1e-8
            assert np.all(np.abs(np.delete(fd, j)) < 1e-12)  # each cylinder turns one joint


def test_chain_rule_gives_the_engines_tip_velocity(backhoe, chain):
    """Tip velocity per unit cylinder rate, [H] eq 10 with θ̇ = L̇/(dL/dθ), equals the engine's
    (its velocity constraints and tool-point velocity) to 1e-9 relative."""
    order = _order(backhoe, chain)
    for q in _poses(backhoe, 15):
        theta = ch.engine_joint_angles(chain, backhoe, q)
        per_length = ch.tip_jacobian_lengths(chain, theta)
        for j, k in enumerate(order):
            e = np.zeros(backhoe.n_ind)
            e[k] = 1.0
            u = backhoe.speeds(q, e)
            kin = backhoe.body_kinematics(q, u, np.zeros_like(u))
            v = kin.tool_vel[0]
            assert np.max(np.abs(per_length[:2, j] - v)) < 1e-9 * np.hypot(*v)
            w_bucket = kin.omega[[b.name for b in backhoe.topology.bodies].index("bucket")]
            assert abs(per_length[2, j] - w_bucket) < 1e-9 * (abs(w_bucket) + 1e-3)


def test_a_loader_has_a_chain_without_the_backhoe_drives():
    """The loaders' boom and bucket form a two-link chain (DH forward still holds); the tilt
    cylinder works through a bellcrank, not one of [H]'s drives, so its length relation says
    so; inverse kinematics needs three links."""
    from tests.conftest import numeric_model

    model = numeric_model("zbar")
    c = ch.build_chain(model.machine)
    assert c.bodies == ("boom", "bucket") and c.cylinders[0] == "lift"
    assert c.drives[1] is None
    q = model.design_pose()
    tip, _ = ch.forward(c, ch.engine_joint_angles(c, model, model.assemble(q[:2], q[2:])))
    kin = model.body_kinematics(model.assemble(q[:2], q[2:]), np.zeros_like(q), np.zeros_like(q))
    assert np.max(np.abs(tip - kin.tool_pos[0])) < 1e-12
    with pytest.raises(ch.ChainError, match="J12"):
        ch.cylinder_lengths(c, c.theta_design)
    with pytest.raises(ch.ChainError, match="3-link"):
        ch.inverse(c, tip, 0.0)


def test_hs_closed_form_inverse_agrees_with_the_engines_newton(backhoe, chain):
    """Two formulations of [H] eq 9: the closed-form inverse of the reduced chain (this
    module, through the cosine rule to lengths) and the servo path's Newton on the assembled
    linkage (loadcalc.analysis.tool_motion.inverse_lengths, tool angle = the bucket body's
    angle). From a guess 5 cm off on every cylinder (towards mid-stroke) both give the same
    lengths (1e-9 m)."""
    from loadcalc.analysis.tool_motion import inverse_lengths, tool_pose
    from tests.conftest import random_poses

    order = _order(backhoe, chain)
    for q in random_poses(backhoe, 10, seed=5):  # inside the strokes (10 % margins)
        tip, phi = ch.forward(chain, ch.engine_joint_angles(chain, backhoe, q))
        closed = ch.cylinder_lengths(chain, ch.inverse(chain, tip, phi))
        edge, angle = tool_pose(backhoe, q)
        cyl = [backhoe.machine.cylinders[c] for c in backhoe.topology.cylinders]
        mid = np.array([0.5 * (c.length_min + c.length_max) for c in cyl])
        lengths = q[: backhoe.n_ind]
        start = backhoe.assemble(lengths + 0.05 * np.sign(mid - lengths))
        newton = inverse_lengths(backhoe, edge, angle, start)[: backhoe.n_ind]
        assert np.max(np.abs(newton[order] - closed)) < 1e-9
        assert np.max(np.abs(edge - tip)) < 1e-12
