"""The cutting-edge kernel against the pieces it is built from and against geometry by hand:
β table vs direct minimisation, depth and its rate ([W] 44), the phase load rules, the
rimpull fixed point ([W] 33) and the horizontal load from the applied force vector."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcalc.physics.soil import cutting as C
from loadcalc.physics.soil.bekker import penetration_force
from loadcalc.physics.soil.wedge import critical_beta, n_gamma, wedge_force

PHI, DELTA, THETA = math.radians(29.0), math.radians(17.5), math.radians(37.5)


def _arrays(toe=4.5, rimpull=1.0e5):
    lo, hi, table = C.beta_table(PHI, DELTA, THETA)
    sp = np.zeros(C.N_SP)
    sp[[C.SP_GAMMA, C.SP_PHI, C.SP_DELTA, C.SP_C, C.SP_CA, C.SP_Q, C.SP_THETA]] = [
        1400.0,
        PHI,
        DELTA,
        1720.0,
        800.0,
        0.0,
        THETA,
    ]
    sp[[C.SP_N, C.SP_KC, C.SP_KPHI]] = [0.7, 5270.0, 1515040.0]
    dp = np.zeros(C.N_DP)
    dp[[C.DP_G, C.DP_WIDTH, C.DP_B, C.DP_LBOC, C.DP_TOE, C.DP_VGEAR, C.DP_RIMPULL]] = [
        9.81,
        2.9,
        0.0125,
        0.2,
        toe,
        2.0,
        rimpull,
    ]
    dp[C.DP_RHO_LO], dp[C.DP_RHO_HI] = lo, hi
    dp[C.DP_VMOB] = 0.05
    dp[C.DP_FLOOR] = 1.1
    dp[C.DP_VMAX] = 10.0  # no speed cap unless a test sets one
    return sp, dp, table


def _out(o):
    return dict(zip(C.OUT_NAMES, o, strict=True))


def test_beta_table_gives_the_minimum_n_gamma():
    """Linear interpolation of β between table points loses < 1e-6 of N_γ (stationary)."""
    sp, dp, table = _arrays()
    lo, hi = dp[C.DP_RHO_LO], dp[C.DP_RHO_HI]
    rho = np.linspace(lo, hi, 401)[1:-1] + 1e-3 * np.sin(np.arange(399))  # off the grid
    beta_direct, _ = critical_beta(rho, PHI, DELTA, THETA)
    beta_table = np.array([C._interp_beta(r, lo, hi, table) for r in rho])
    exact = n_gamma(beta_direct, rho, PHI, DELTA, THETA)
    tabled = n_gamma(beta_table, rho, PHI, DELTA, THETA)
    assert np.max(np.abs(tabled / exact - 1.0)) < 1e-6
    assert np.all(tabled >= exact * (1.0 - 1e-12))  # never below the true minimum


def test_depth_is_normal_distance_below_the_pile_surface():
    sp, dp, table = _arrays(toe=4.5)
    # edge 0.6 m past the toe at grade: depth = 0.6·sin θ
    o = _out(C.edge_state(1, 0.1, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert o["depth"] == pytest.approx(0.6 * math.sin(THETA), rel=1e-12)
    # a point on the surface itself has zero depth
    x = 5.0
    y = (x + 0.1 - 4.5) * math.tan(THETA)
    o = _out(C.edge_state(1, 0.1, 0.0, x, y, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert abs(o["depth"]) < 1e-12


def test_depth_rate_is_equation_44():
    """d/dt of the geometric depth along a motion equals V_FWD·sin θ − v_P3·DP2 ([W] 44)."""
    sp, dp, table = _arrays()
    x0, y0, vx, vy, s0 = 4.9, 0.2, 0.3, 0.5, 0.2
    o = _out(C.edge_state(1, s0, 0.0, x0, y0, vx, vy, 0.0, 0.0, sp, dp, table))
    v = o["vehicle_speed"]
    h = 1e-6
    o2 = _out(
        C.edge_state(1, s0 + v * h, 0.0, x0 + vx * h, y0 + vy * h, vx, vy, 0.0, 0.0, sp, dp, table)
    )
    rate_fd = (o2["depth"] - o["depth"]) / h
    dp2 = np.array([-math.sin(THETA), math.cos(THETA)])
    rate_44 = v * math.sin(THETA) - np.dot([vx, vy], dp2)
    assert rate_fd == pytest.approx(rate_44, rel=1e-6)


@pytest.mark.parametrize("phase", [1, 2])
def test_phase_loads_from_wedge_and_bekker(phase):
    """The kernel's F_V, F_H, M are (30)-(32) / (36)-(38) of the wedge force (23) and the
    Bekker force (29) at the kernel's own depth, rake, β and cutting speed."""
    sp, dp, table = _arrays()
    alpha = math.radians(6.0)
    o = _out(C.edge_state(phase, 0.3, 0.0, 5.0, 0.05, 0.1, 0.2, alpha, 0.0, sp, dp, table))
    d, rho, beta, v = o["depth"], o["rake"], o["beta"], o["cutting_speed"]
    assert rho == pytest.approx(THETA - alpha)
    f = wedge_force(1400.0, 9.81, d, 2.9, 1720.0, 800.0, 0.0, v, beta, rho, PHI, DELTA, THETA)
    p = penetration_force(5270.0, 1515040.0, 0.7, 0.0125, d, 2.9)
    lt = d / math.sin(rho)
    assert o["wedge_force"] == pytest.approx(f, rel=1e-12)
    assert o["penetration"] == pytest.approx(p, rel=1e-12)
    if phase == 1:
        assert o["f_v"] == 0.0  # (30): the pile supports the edge
        f_h = p + 2 * f * math.sin(DELTA) + 800.0 * (0.2 + lt) * 2.9
    else:
        assert o["f_v"] == pytest.approx(f * math.cos(DELTA), rel=1e-12)
        f_h = p + f * math.sin(DELTA) + 800.0 * lt * 2.9
    assert o["f_h"] == pytest.approx(f_h, rel=1e-12)
    assert o["moment"] == pytest.approx(f * math.cos(DELTA) * lt / 2.0, rel=1e-12)
    # the applied vector: F_H against the edge direction, F_V into the floor
    ex = np.array([math.cos(alpha), math.sin(alpha)])
    ey = np.array([-math.sin(alpha), math.cos(alpha)])
    force = -o["f_h"] * ex - o["f_v"] * ey
    assert o["force_x"] == pytest.approx(force[0]) and o["force_y"] == pytest.approx(force[1])
    h = o["f_h"] * math.cos(alpha) - o["f_v"] * math.sin(alpha)
    assert o["horizontal_load"] == pytest.approx(h) == -force[0]


def test_vehicle_speed_satisfies_the_rimpull_relation():
    """The fixed point: V = V_gear1·(1 − H(V)/Rimpull_max) with H evaluated at that V."""
    sp, dp, table = _arrays(rimpull=9.0e4)
    o = _out(C.edge_state(1, 0.6, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    v = o["vehicle_speed"]
    assert 0.2 < v < 1.9
    assert v == pytest.approx(2.0 * (1.0 - o["horizontal_load"] / 9.0e4), rel=1e-6)
    assert o["cutting_speed"] == pytest.approx(v, rel=1e-12)  # linkage at rest


def test_no_load_outside_the_pile_and_after_filling():
    sp, dp, table = _arrays()
    before = _out(C.edge_state(1, 0.0, 0.0, 4.0, 0.05, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert before["depth"] < 0 and before["f_h"] == 0.0 and before["vehicle_speed"] == 2.0
    roll = _out(C.edge_state(3, 0.5, 0.4, 5.0, 0.05, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert roll["f_h"] == roll["f_v"] == roll["moment"] == 0.0
    assert roll["payload_area"] == pytest.approx(0.4)  # payload + the last wedge (0 here)


def test_a_retreating_edge_is_not_pulled_into_the_pile():
    """The soil resists only an edge driven into it: loads vanish when the edge moves back out
    along its own direction faster than the vehicle advances, and are the full [W] loads once
    the advance exceeds the mobilisation speed."""
    sp, dp, table = _arrays()
    retreat = _out(C.edge_state(2, 0.3, 0.0, 5.0, 0.05, -2.5, 0.0, 0.0, 0.0, sp, dp, table))
    assert retreat["depth"] > 0.3
    assert retreat["f_v"] == retreat["f_h"] == retreat["moment"] == 0.0
    assert retreat["vehicle_speed"] == pytest.approx(2.0)  # nothing resists the vehicle
    full = _out(C.edge_state(2, 0.3, 0.0, 5.0, 0.05, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    v = full["vehicle_speed"]
    assert v > dp[C.DP_VMOB]
    f = wedge_force(
        1400.0,
        9.81,
        full["depth"],
        2.9,
        1720.0,
        800.0,
        0.0,
        v,
        full["beta"],
        full["rake"],
        PHI,
        DELTA,
        THETA,
    )
    assert full["wedge_force"] == pytest.approx(f, rel=1e-12)


def test_the_wedge_is_capped_by_the_bucket_floor():
    """An edge deeper than L_floor·sin ρ loads the bucket with the wedge of depth
    L_floor·sin ρ: its force is (23) at that depth, L_T is the floor length, the wedge area
    ½·d_w²·cot ρ; the Bekker penetration keeps the full edge depth."""
    sp, dp, table = _arrays()
    o = _out(C.edge_state(2, 1.6, 0.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    d, rho, beta, v = o["depth"], o["rake"], o["beta"], o["cutting_speed"]
    d_w = 1.1 * math.sin(rho)
    assert d > 1.2 * d_w
    f = wedge_force(1400.0, 9.81, d_w, 2.9, 1720.0, 800.0, 0.0, v, beta, rho, PHI, DELTA, THETA)
    assert o["wedge_force"] == pytest.approx(f, rel=1e-12)
    assert o["contact_length"] == pytest.approx(1.1, rel=1e-12)
    assert o["engaged_length"] == pytest.approx(d / math.sin(rho), rel=1e-12)
    assert o["wedge_area"] == pytest.approx(0.5 * d_w**2 / math.tan(rho), rel=1e-12)
    p = penetration_force(5270.0, 1515040.0, 0.7, 0.0125, d, 2.9)
    assert o["penetration"] == pytest.approx(p, rel=1e-12)


def test_the_operator_holds_filling_at_the_top_of_the_speed_band():
    """Filling where (33) alone would run faster than the band's top: the speed is held there
    and the loads are those at that speed; crowding runs at the (33) speed."""
    sp, dp, table = _arrays()
    free = _out(C.edge_state(2, 0.3, 0.0, 5.0, 0.05, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert free["vehicle_speed"] > 0.6
    dp[C.DP_VMAX] = 0.5
    held = _out(C.edge_state(2, 0.3, 0.0, 5.0, 0.05, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert held["vehicle_speed"] == 0.5 and held["cutting_speed"] == pytest.approx(0.5)
    f = wedge_force(
        1400.0,
        9.81,
        held["depth"],
        2.9,
        1720.0,
        800.0,
        0.0,
        0.5,
        held["beta"],
        held["rake"],
        PHI,
        DELTA,
        THETA,
    )
    assert held["wedge_force"] == pytest.approx(f, rel=1e-12)
    crowd = _out(C.edge_state(1, 0.3, 0.0, 5.0, 0.05, 0.0, 0.0, 0.0, 0.0, sp, dp, table))
    assert crowd["vehicle_speed"] > 0.6
