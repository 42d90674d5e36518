"""A stop block carried by a flexible member, its pad on another (docs/flexible.md eq F10): the
block and the pad turn with their members' sections at the hinge, and the pad force must then
do exactly the work of the contact law's potential. Checked on the flexible test arm with a
flexible flap hinged at its tip (tests/data/flap_flexible.yaml), swung by gravity onto a block
on the arm: kinetic + gravity +
elastic + contact energy (and the constant cylinder forces' potential) stays at its initial
value through the impact, for an elastic block (restitution 1); the pad force's work on the member
is not negligible (taken with the frame angle alone, the energy does not hold)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from loadcalc.config.loader import load_machine
from loadcalc.mechanics.stop_geometry import penetration
from loadcalc.numeric.model import NumericModel
from tests.conftest import ROOT
from tests.integration.test_flexible_dynamics import _energy_terms

K_PAD = 2.0e6  # [N/m]: the file's soft block, so the impact lasts ~ 20 ms
F_LIFT = 5400.0  # [N]: about the holding force of the arm and flap (6.5 kN·m at 1.2 m)


@pytest.fixture(scope="module")
def model() -> NumericModel:
    return NumericModel(load_machine(ROOT / "tests" / "data" / "flap_flexible.yaml"))


def _swing(model: NumericModel, geo, t_end: float):
    """The arm held by a constant lift force, the flap released level with the arm undeformed,
    integrated by DOP853 on Kane's accelerations with the pad force k·δ of ``geo``."""
    ni = model.n_ind
    names = list(model.topology.q_ind + model.topology.q_dep)
    guess = [model.assemble([1.0, 1.2])[ni:]]
    el = slice(model.n_cyl, ni)

    def pose(y):
        q = model.assemble(y[:ni], guess=guess[0])
        guess[0] = q[ni:]
        return q

    def pad(q):
        th = q[names.index("th_flap")], q[names.index("th_arm")]
        return K_PAD * float(penetration(geo, *th, q[el])[0])

    def rhs(t, y):
        q = pose(y)
        lam = model.loads(F_lift=F_LIFT, Fn_catch=pad(q))
        du, _ = model.accelerations(q, y[ni : 2 * ni], lam)
        return np.concatenate([y[ni : 2 * ni], du[:ni]])

    y0 = np.zeros(2 * ni)
    y0[:ni] = model.assemble([1.0, 1.2])[:ni]  # the design pose: level, undeformed
    sol = solve_ivp(
        rhs, (0.0, t_end), y0, method="DOP853", rtol=1e-10, atol=1e-12, dense_output=True
    )
    assert sol.success
    return sol, pose


def _energy(model, geo, sol, pose, t) -> tuple[float, float]:
    """(total energy [J], pad force [N]) at t: kinetic + gravity + elastic + the pad's
    k·δ²/2 − F_lift·L_lift."""
    y = sol.sol(t)
    q = pose(y)
    u = model.speeds(q, y[model.n_ind : 2 * model.n_ind])
    names = list(model.topology.q_ind + model.topology.q_dep)
    th = q[names.index("th_flap")], q[names.index("th_arm")]
    delta = float(penetration(geo, *th, q[model.n_cyl : model.n_ind])[0])
    contact = 0.5 * K_PAD * delta**2
    return sum(_energy_terms(model, q, u)) + contact - F_LIFT * q[0], K_PAD * delta


def test_a_flap_meeting_a_block_on_a_flexible_arm_keeps_the_energy(model):
    geo = model.stops["catch"]
    assert np.any(geo.carrier_turn != 0.0)  # the block turns with the arm's tip section
    assert np.any(geo.body_turn != 0.0)  # and the pad with the flexible flap's root section
    t_end = 0.6
    sol, pose = _swing(model, geo, t_end)
    ts = np.linspace(0.0, t_end, 301)
    values = [_energy(model, geo, sol, pose, t) for t in ts]
    energy = np.array([v[0] for v in values])
    force = np.array([v[1] for v in values])
    assert force.max() > 1e3  # the flap did strike the block
    swing = 40.0 * 9.81 * 0.4 * np.sin(np.radians(20.0))  # the flap's fall to the block [J]
    drift = np.max(np.abs(energy - energy[0]))
    print(f"energy drift {drift:.3g} J against {swing:.3g} J of the flap's fall")
    assert drift < 1e-6 * swing
    # the pin reactions through the impact: every part balances, the pad placed and turned
    # with both hinge sections (analysis.reactions), to 1e-9 of the largest load
    worst = max(_reaction_residual(model, geo, pose, sol.sol(t)) for t in ts[force > 1e3])
    assert worst < 1e-9


def _reaction_residual(model: NumericModel, geo, pose, y) -> float:
    """The Newton–Euler residual of the recovered reactions in the swing's state y, over the
    largest load."""
    from loadcalc.analysis.reactions import reactions, spin_rates

    names = list(model.topology.q_ind + model.topology.q_dep)
    el = slice(model.n_cyl, model.n_ind)
    q = pose(y)
    th = q[names.index("th_flap")], q[names.index("th_arm")]
    lam = model.loads(F_lift=F_LIFT, Fn_catch=K_PAD * float(penetration(geo, *th, q[el])[0]))
    du, u = model.accelerations(q, y[model.n_ind : 2 * model.n_ind], lam)
    kin = model.body_kinematics(q, u, du)
    one = (q[None], u[None], du[None], kin.alpha[None], kin.omega[None])
    spin = spin_rates(model, *one)
    args = (kin.cm_pos, kin.cm_acc, kin.alpha, kin.angle, kin.joint_pos, kin.tool_pos)
    reac = reactions(model, *(a[None] for a in args), lam[None], spin, q[None, el])
    return float(reac.residual[0] / reac.scale[0])


def test_taken_with_the_frame_angle_alone_the_contact_does_work_no_potential_holds(model):
    """The same swing with the block fixed to the arm's frame (no section rotation): the
    penetration the law is written in and the pad's motion disagree, and the energy drifts by
    more than a thousandth of the flap's fall: the check above can fail."""
    geo = model.stops["catch"]
    frame_only = replace(geo, carrier_turn=np.zeros_like(geo.carrier_turn))
    t_end = 0.6
    sol, pose = _swing(model, frame_only, t_end)
    ts = np.linspace(0.0, t_end, 301)
    energy = np.array([_energy(model, frame_only, sol, pose, t)[0] for t in ts])
    swing = 40.0 * 9.81 * 0.4 * np.sin(np.radians(20.0))
    assert np.max(np.abs(energy - energy[0])) > 1e-3 * swing


def test_the_flexible_boom_loader_carries_its_block_moment_through_the_hinge_section(tmp_path):
    """The shipped dig cycle of the loader with a flexible boom (configs/runs/
    dig_table1_flexible.yaml), read back from its results.h5 with h5py: the recovered pin
    reactions balance every part, the boom and its block included, to 1e-9 of the largest load
    through the roll-back impacts; and while the bucket is held on its block at the end of the
    cycle, the bending moment of the boom's section at the hinge J12 (a free end but for the
    block) is the block's moment about the hinge, F·r·cos Δ, within 1 % (the rest is the
    member's inertia in a dynamic recovery; the static part is exact by the hinge's rotation
    coordinate)."""
    import h5py

    from loadcalc import api

    sim = api.simulate(ROOT / "configs" / "runs" / "dig_table1_flexible.yaml")
    out = sim.save(tmp_path / "out")
    geo = sim.result.model.stops["rollback"]
    with h5py.File(out / "results.h5") as f:
        residual = f["checks/newton_euler_residual"][()] / f["checks/force_scale"][()]
        t = f["time"][()]
        force = f["stops/rollback/normal_force"][()]
        depth = f["stops/rollback/deflection"][()]
        moment = f["members/boom/J12/moment"][()]
        assert f["members/boom/J12/moment"].attrs["units"] == "N*m"
    assert np.max(residual) < 1e-9
    held = (t > t[np.argmax(force)] + 0.2) & (force > 2e4)
    assert held.sum() > 50  # 0.1 s at the 2 ms output interval
    block = force * geo.radius * np.sqrt(1.0 - (depth / geo.radius) ** 2)
    ratio = np.abs(moment[held]) / block[held]
    print(f"held on the block: M(J12) / F·r·cos Δ from {ratio.min():.4f} to {ratio.max():.4f}")
    assert np.all(np.abs(ratio - 1.0) < 0.01)


def test_the_flexible_boom_exports_free_bodies_that_close(tmp_path):
    """`loadcalc export --part boom` of the flexible-boom dig cycle, read back with pandas: each
    load case's pin, block and member-node loads (at their rest places, the FE model's nodes,
    with the couples of where they act now) with the inertia relief of the part frame's rigid
    motion balance the part: the forces to 1e-9 of the largest load (exact: the member's
    elastic inertia enters as its momentum rate), the moments about the part's origin to 1e-6
    of the largest load's moment (the second order in the deflection is left out). The member
    nodes' loads are not negligible: without them the moments miss by more than 100 times.
    The rigid bucket's free bodies beside it close exactly."""
    from loadcalc import api

    sim = api.simulate(ROOT / "configs" / "runs" / "dig_table1_flexible.yaml")
    out = sim.save(tmp_path / "out")
    table = _exported(out, "boom", tmp_path)
    assert len(table.groupby("load_case")) > 3
    points = {"J1", "J5", "J11", "J12", "stop_rollback", "member_01"}  # the root node is J1's
    assert set(table["point"]) >= points
    worst_force, worst_moment, worst_rigid = _closure(table)
    print(f"free bodies: forces {worst_force:.2g}, moments {worst_moment:.2g}", end="")
    print(f", without the member nodes {worst_rigid:.2g}")
    assert worst_force < 1e-9
    assert worst_moment < 1e-6
    assert worst_rigid > 100 * worst_moment
    # the rigid bucket beside it, its roll-back pad pressing a block that turns with the boom:
    # exact in both
    bucket = _closure(_exported(out, "bucket", tmp_path))
    assert bucket[0] < 1e-9 and bucket[1] < 1e-9, bucket
    # the SOL 101 deck as pyNastran reads it: the member's nodes are GRIDs with their FORCE and
    # MOMENT cards, the body's mass on the CONM2; every subcase closes as the CSV's cases do
    # (moments to 1e-6 of the largest load times the boom's 4 m)
    from tests.integration.test_fea_decks import _closes, _pynastran, _subcase_loads

    deck = _pynastran(_export_deck(out, tmp_path / "boom.dat"))
    (conm2,) = deck["masses"].values()
    cm = np.array(deck["grids"][str(conm2["nid"])][:2])
    assert len(deck["grids"]) > 10  # the pins, the block and the member's nodes
    for k in map(int, deck["subcases"]):
        pts, fs, ms, body, omega, alpha = _subcase_loads(deck, k)
        f_res, m_res, scale = _closes(
            pts, fs, ms, body, omega, alpha, conm2["mass"], conm2["I"][-1], cm
        )
        assert f_res < 1e-7 * scale and m_res < 1e-6 * scale * 4.0, (k, f_res, m_res, scale)


def _exported(out, part, tmp_path):
    """The part's load cases as the CSV export writes them, read by pandas."""
    import pandas as pd
    from typer.testing import CliRunner

    from loadcalc.cli import app

    target = tmp_path / f"{part}.csv"
    result = CliRunner().invoke(app, ["export", str(out), "--part", part, "-o", str(target)])
    assert result.exit_code == 0, result.output
    return pd.read_csv(target)


def _closure(table) -> tuple[float, float, float]:
    """The worst free-body residual over the cases of an exported CSV: force over the largest
    load, moment about the origin over the largest load's moment, and that moment without the
    member nodes' loads."""
    worst_force = worst_moment = worst_rigid = 0.0
    for _, rows in table.groupby("load_case"):
        first = rows.iloc[0]
        m, inertia = first["mass [kg]"], first["inertia [kg*m^2]"]
        alpha, omega = first["alpha [rad/s^2]"], first["omega [rad/s]"]
        c = np.array([first["xc [m]"], first["yc [m]"]])
        g = np.array([first["gx [m/s^2]"], first["gy [m/s^2]"]])
        a_o = np.array([first["ax_origin [m/s^2]"], first["ay_origin [m/s^2]"]])
        a_cm = a_o + alpha * np.array([-c[1], c[0]]) - omega**2 * c
        inertial = m * (g - a_cm)
        f = rows[["fx [N]", "fy [N]"]].to_numpy()
        p = rows[["x [m]", "y [m]"]].to_numpy()
        moments = p[:, 0] * f[:, 1] - p[:, 1] * f[:, 0] + rows["mz [N*m]"].to_numpy()
        scale = np.max(np.hypot(f[:, 0], f[:, 1]))
        arm = np.max(np.abs(moments))
        force = f.sum(axis=0) + inertial
        moment = moments.sum() + c[0] * inertial[1] - c[1] * inertial[0] - inertia * alpha
        nodes = rows["point"].str.startswith("member_").to_numpy()
        worst_force = max(worst_force, float(np.hypot(*force)) / scale)
        worst_moment = max(worst_moment, abs(moment) / arm)
        worst_rigid = max(worst_rigid, abs(moment - moments[nodes].sum()) / arm)
    return worst_force, worst_moment, worst_rigid


def _export_deck(out, path):
    from typer.testing import CliRunner

    from loadcalc.cli import app

    args = ["export", str(out), "--part", "boom", "--format", "nastran-deck", "-o", str(path)]
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    return path
