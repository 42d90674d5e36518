"""Soil loads on the cutting edge at one instant of a dig cycle: the scalar kernel the compiled
right-hand side calls ([W] §2.3, eqs 20–38 and 42–44 in continuous form).

Geometry (machine frame: x forward, y up, origin at ground level, the pile fixed in the world).
The vehicle has travelled ``s`` [m]; the pile toe is at x = x_toe − s, and its free surface
rises at the angle of repose θ with unit direction DP1 = (cos θ, sin θ) and outward normal
DP2 = (−sin θ, cos θ). For the cutting edge P3 at (x, y) moving at (v_x, v_y):

    d = sin θ·(x + s − x_toe) − cos θ·y                 depth normal to the surface [m]
    dd/dt = V_FWD·sin θ − v_P3·DP2                      [W] (44) as a rate
    dχ/dt = v_P3·DP1 + V_FWD·cos θ                      [W] (43) as a rate
    ρ = θ − α                                           rake, α the cutting-edge inclination

so d is algebraic in the states (its derivative is (44) exactly) and only the payload area P
is integrated, dP/dt = max(d·dχ/dt − dW/dt, 0) with the wedge W capped by the bucket floor
(:mod:`loadcalc.physics.soil.accumulation`); the wedge force and L_T use the floor-capped wedge
depth d_w = min(d, L_floor·sin ρ), the Bekker penetration the edge depth d. The wedge factors are
evaluated at ρ_w = ρ clipped to the table's range (lower end θ − δ: see
:mod:`loadcalc.physics.soil.wedge` and docs/dig_cycle.md), with β from a table of the admissible
minimiser of N_γ over ρ_w (linear interpolation; N_γ is stationary in β there, so the error in
N_γ is second order: < 1e-6 relative, tested).

Loads on the bucket at P3: F_H against the edge direction e_x = (cos α, sin α), F_V against the
floor normal e_y = (−sin α, cos α) (the wedge presses the floor down), M about P3
counter-clockwise. The horizontal resistance H that enters the rimpull relation is taken from
the same force vector (:func:`loadcalc.physics.soil.vehicle.horizontal_load`, [W] 35 as read there).

While filling, the operator holds the forward speed at most at the top of the speed band
(``DP_VMAX``): [W] omits the powertrain, so where (33) would drive the machine faster the
operator's accelerator is taken to hold it there, the rimpull then being what the soil
resists ([W] §3 has the operator keep the speed in the band; its template deviations alone
cannot slow a machine the soil does not slow, see docs/dig_cycle.md).

The cutting speed V in (23) is the edge speed relative to the pile, |v_P3 + V_FWD·e_x|. The
soil only resists an edge that is driven into it ([W] §2.3 says so of P): every soil load is
scaled by a mobilisation factor rising smoothly (smoothstep) from 0 to 1 as the edge's advance
into the pile along its own direction, (v_P3 + V_FWD·x̂)·e_x, rises from 0 to the run's
``mobilisation_speed``, so a stalled or retreating bucket is not pulled into the pile. V_FWD
depends on the loads through (33) and the loads on V_FWD; the residual
V − V_gear1·(1 − H(V)/Rimpull_max) rises monotonically on [0, V_gear1] and is solved there by
the Illinois method to 1e-13·V_gear1.
"""

from __future__ import annotations

import math

import numpy as np

from loadcalc.core.jit import kernel
from loadcalc.core.smooth import smoothstep
from loadcalc.physics.soil.accumulation import (
    payload_rate,
    wedge_area,
    wedge_area_rate,
    wedge_depth,
)
from loadcalc.physics.soil.bekker import penetration_force
from loadcalc.physics.soil.phases import (
    CUTTING,
    FILLING_PAYLOAD,
    HOLDING_PAYLOAD,
    SUPPORTED,
    crowding_loads,
    filling_loads,
)
from loadcalc.physics.soil.vehicle import forward_speed, horizontal_load
from loadcalc.physics.soil.wedge import critical_beta, wedge_force

# soil parameter vector (from the soil file, SI and rad)
SP_GAMMA, SP_PHI, SP_DELTA, SP_C, SP_CA, SP_Q, SP_THETA, SP_N, SP_KC, SP_KPHI = range(10)
N_SP = 10
# dig parameter vector (machine, run, phase); DP_FLOOR: bucket floor length [m] (caps the wedge);
# DP_WEDGE_END, DP_T_END: the wedge area [m²] and the time [s] at the end of filling,
# DP_TRANSFER: how long that wedge takes to join the payload [s] (see wedge_transfer);
# DP_VMAX: the operator's highest forward speed while filling [m/s] (the speed band's top)
(
    DP_G,
    DP_WIDTH,
    DP_B,
    DP_LBOC,
    DP_TOE,
    DP_VGEAR,
    DP_RIMPULL,
    DP_RHO_LO,
    DP_RHO_HI,
    DP_FLOOR,
    DP_VMOB,
    DP_WEDGE_END,
    DP_T_END,
    DP_TRANSFER,
    DP_VMAX,
) = range(15)
N_DP = 15
# outputs of edge_state
OUT_NAMES = (
    "phase",
    "depth",
    "rake",
    "beta",
    "contact_length",
    "wedge_force",
    "penetration",
    "f_v",
    "f_h",
    "moment",
    "force_x",
    "force_y",
    "horizontal_load",
    "vehicle_speed",
    "cutting_speed",
    "payload_rate",
    "wedge_area",
    "payload_area",
    "engaged_length",
)
N_OUT = len(OUT_NAMES)
# their positions in edge_state's output vector (one definition with OUT_NAMES)
(
    O_PHASE,
    O_DEPTH,
    O_RAKE,
    O_BETA,
    O_CONTACT_LENGTH,
    O_WEDGE_FORCE,
    O_PENETRATION,
    O_F_V,
    O_F_H,
    O_MOMENT,
    O_FORCE_X,
    O_FORCE_Y,
    O_HORIZONTAL_LOAD,
    O_VEHICLE_SPEED,
    O_CUTTING_SPEED,
    O_PAYLOAD_RATE,
    O_WEDGE_AREA,
    O_PAYLOAD_AREA,
    O_ENGAGED_LENGTH,
) = range(N_OUT)
RAKE_MIN = math.radians(10.0)  # lowest rake the wedge factors are evaluated at [rad]
OUT_UNITS = (
    "1",
    "m",
    "rad",
    "rad",
    "m",
    "N",
    "N",
    "N",
    "N",
    "N*m",
    "N",
    "N",
    "N",
    "m/s",
    "m/s",
    "m^2/s",
    "m^2",
    "m^2",
    "m",
)
OUT_MEANING = {
    "phase": "1 crowding, 2 filling, 3 rollback, 4 settle",
    "depth": "cutting depth d normal to the pile surface",
    "rake": "rake angle rho = theta - alpha (unclipped)",
    "beta": "failure-plane angle minimising N_gamma",
    "contact_length": "tool-soil contact length L_T = d_w/sin(rho), at most the floor length",
    "wedge_force": "soil-wedge force F, [W] (23)",
    "penetration": "Bekker penetration force P, [W] (29)",
    "f_v": "F_V at P3 in the cutting-edge frame, presses the floor (normal)",
    "f_h": "F_H at P3 in the cutting-edge frame, against the edge direction",
    "moment": "M about P3, counter-clockwise",
    "force_x": "soil force on the bucket at P3, ground frame x",
    "force_y": "soil force on the bucket at P3, ground frame y",
    "horizontal_load": "horizontal terrain load H = tractive effort (rimpull) used",
    "vehicle_speed": "forward speed V_FWD, [W] (33)",
    "cutting_speed": "edge speed relative to the pile, V in (23)",
    "payload_rate": "dP/dt: what the edge sweeps less the wedge's growth, never negative",
    "wedge_area": "current wedge 1/2 d_w^2 cot(rho), d_w = min(d, L_floor sin(rho))",
    "payload_area": "payload section area (payload volume / w)",
    "engaged_length": "edge engagement d/sin(rho) (the crowding trigger, uncapped)",
}


def beta_table(
    phi: float, delta: float, theta: float, n: int = 257
) -> tuple[float, float, np.ndarray]:
    """(ρ_lo, ρ_hi, β) [rad]: the admissible minimiser of N_γ on the rake grid
    ρ_k = ρ_lo + (ρ_hi − ρ_lo)·(k/(n−1))², clustered at ρ_lo where β(ρ) turns sharply.

    ρ_lo = max(θ − δ, 10°) (below θ − δ N_γ has no interior minimum, [W] Table 1 angles;
    below 10° the tool lies almost along the surface and cot ρ makes every factor blow up), ρ_hi
    keeps 5° of admissible range at the top (ρ + δ + φ < 175°) and at most 150°.
    """
    lo = max(theta - delta, RAKE_MIN) + 1e-4
    hi = min(math.pi - phi - delta - math.radians(5.0), math.radians(150.0))
    rho = lo + (hi - lo) * np.linspace(0.0, 1.0, n) ** 2  # dense where β(ρ) bends at ρ_lo
    beta, _ = critical_beta(rho, phi, delta, theta)
    return lo, hi, np.asarray(beta, float)


@kernel
def _interp_beta(rho, lo, hi, table):
    n = table.shape[0]
    x = math.sqrt(max(rho - lo, 0.0) / (hi - lo)) * (n - 1)
    i = min(max(int(x), 0), n - 2)
    f = x - i
    return table[i] * (1.0 - f) + table[i + 1] * f


@kernel
def _edge_loads(phase, v_fwd, depth, rho, beta, vx, vy, ca, sa, sp, dp):
    """(F_V, F_H, M, F, P, L_T, V_cut, mobilisation) with the vehicle at speed v_fwd: the
    wedge of the floor-capped depth, the penetration at the edge depth."""
    width = dp[DP_WIDTH]
    v_cut = math.hypot(vx + v_fwd, vy)
    advance = (vx + v_fwd) * ca + vy * sa  # edge speed into the pile along its own direction
    mob = smoothstep(advance / dp[DP_VMOB])
    d_w = wedge_depth(depth, rho, dp[DP_FLOOR])
    l_t = d_w / math.sin(rho)
    force = mob * wedge_force(
        sp[SP_GAMMA],
        dp[DP_G],
        d_w,
        width,
        sp[SP_C],
        sp[SP_CA],
        sp[SP_Q],
        v_cut,
        beta,
        rho,
        sp[SP_PHI],
        sp[SP_DELTA],
        sp[SP_THETA],
    )
    pen = mob * penetration_force(sp[SP_KC], sp[SP_KPHI], sp[SP_N], dp[DP_B], depth, width)
    adhesion = mob * sp[SP_CA]
    if SUPPORTED[phase]:
        f_v, f_h, moment = crowding_loads(
            force, pen, sp[SP_DELTA], adhesion, l_t, dp[DP_LBOC], width
        )
    else:
        f_v, f_h, moment = filling_loads(
            force, pen, sp[SP_DELTA], adhesion, l_t, dp[DP_LBOC], width
        )
    return f_v, f_h, moment, force, pen, l_t, v_cut, mob


@kernel
def _speed_residual(v, phase, depth, rho, beta, vx, vy, alpha, ca, sa, sp, dp):
    loads = _edge_loads(phase, v, depth, rho, beta, vx, vy, ca, sa, sp, dp)
    h = horizontal_load(loads[0], loads[1], alpha)  # (35), read as in its docstring
    return v - forward_speed(dp[DP_VGEAR], h, dp[DP_RIMPULL])  # (33)


@kernel
def wedge_transfer(t, dp):
    """Share [0…1] of the last wedge still outside the payload at time t [s] after filling:
    it joins the payload linearly over DP_TRANSFER seconds ([W] move it at once and note that
    in reality the transfer is more gradual; a step in the carried mass rings the linkage
    like a dropped load). 0 with DP_TRANSFER = 0."""
    if dp[DP_TRANSFER] <= 0.0:
        return 0.0
    return min(max(1.0 - (t - dp[DP_T_END]) / dp[DP_TRANSFER], 0.0), 1.0)


@kernel
def edge_geometry(travel, x, y, alpha, sp, dp):
    """The cutting edge against the pile, no loads: depth d [m] normal to the surface, rake
    ρ = θ − α [rad], ρ_w (ρ clipped to the wedge table) [rad], the wedge area ½·d_w²·cot ρ_w
    [m²] and the engaged length d/sin ρ_w [m] (0 out of the pile); arguments as edge_state."""
    theta = sp[SP_THETA]
    depth = math.sin(theta) * (x + travel - dp[DP_TOE]) - math.cos(theta) * y
    rake = theta - alpha
    rho = min(max(rake, dp[DP_RHO_LO]), dp[DP_RHO_HI])
    wedge = wedge_area(depth, rho, dp[DP_FLOOR])
    engaged = depth / math.sin(rho) if depth > 0.0 else 0.0
    return depth, rake, rho, wedge, engaged


@kernel
def edge_state(phase, travel, payload_area, x, y, vx, vy, alpha, alpha_rate, sp, dp, table):
    """Soil and vehicle quantities at one instant (names and units: OUT_NAMES, SI).

    phase 1 crowding (also the approach to the pile: no load while d ≤ 0), 2 filling,
    3 rollback and 4 settling (no cutting force, the vehicle held, the payload complete).
    travel s [m], payload area P [m²] (the state), cutting edge (x, y) [m] and velocity
    (vx, vy) [m/s] in the machine frame, α [rad] and its rate [rad/s].
    """
    out = np.zeros(N_OUT)
    theta = sp[SP_THETA]
    st, ct = math.sin(theta), math.cos(theta)
    depth, rake, rho, wedge, engaged = edge_geometry(travel, x, y, alpha, sp, dp)
    beta = _interp_beta(rho, dp[DP_RHO_LO], dp[DP_RHO_HI], table)
    ca, sa = math.cos(alpha), math.sin(alpha)
    v_fwd = dp[DP_VGEAR] if CUTTING[phase] else 0.0  # rollback and after: the vehicle is held
    f_v = f_h = moment = force = pen = l_t = 0.0
    v_cut = math.hypot(vx + v_fwd, vy)
    if depth > 0.0 and CUTTING[phase]:
        # V_FWD solves V = V_gear1·(1 − H(V)/Rimpull_max): Illinois on [0, V_gear1], where
        # the residual rises monotonically from ≤ 0 to ≥ 0
        a, b = 0.0, dp[DP_VGEAR]
        ga = _speed_residual(a, phase, depth, rho, beta, vx, vy, alpha, ca, sa, sp, dp)
        gb = _speed_residual(b, phase, depth, rho, beta, vx, vy, alpha, ca, sa, sp, dp)
        v_fwd = b
        if ga >= 0.0:
            v_fwd = a
        elif gb > 0.0:
            for _ in range(60):
                c = b - gb * (b - a) / (gb - ga)
                gc = _speed_residual(c, phase, depth, rho, beta, vx, vy, alpha, ca, sa, sp, dp)
                v_fwd = c
                if abs(gc) < 1e-13 * dp[DP_VGEAR]:
                    break
                if gc * gb < 0.0:
                    a, ga = b, gb
                else:
                    ga *= 0.5
                b, gb = c, gc
        if FILLING_PAYLOAD[phase] and v_fwd > dp[DP_VMAX]:  # the operator eases off the pedal
            v_fwd = dp[DP_VMAX]
        f_v, f_h, moment, force, pen, l_t, v_cut, mob = _edge_loads(
            phase, v_fwd, depth, rho, beta, vx, vy, ca, sa, sp, dp
        )
    fx = -f_h * ca + f_v * sa
    fy = -f_h * sa - f_v * ca
    chi_rate = vx * ct + vy * st + v_fwd * ct  # (43)
    rate = 0.0
    if FILLING_PAYLOAD[phase] and depth > 0.0:
        depth_rate = (vx + v_fwd) * st - vy * ct  # (44)
        rho_rate = -alpha_rate if dp[DP_RHO_LO] < rake < dp[DP_RHO_HI] else 0.0
        w_rate = wedge_area_rate(depth, depth_rate, rho, rho_rate, dp[DP_FLOOR])
        rate = payload_rate(chi_rate, depth, w_rate)
    if FILLING_PAYLOAD[phase]:
        payload = payload_area
    elif HOLDING_PAYLOAD[phase]:
        payload = payload_area + dp[DP_WEDGE_END]
    else:
        payload = 0.0
    out[O_PHASE] = phase
    out[O_DEPTH] = depth
    out[O_RAKE] = rake
    out[O_BETA] = beta
    out[O_CONTACT_LENGTH] = l_t
    out[O_WEDGE_FORCE] = force
    out[O_PENETRATION] = pen
    out[O_F_V] = f_v
    out[O_F_H] = f_h
    out[O_MOMENT] = moment
    out[O_FORCE_X] = fx
    out[O_FORCE_Y] = fy
    out[O_HORIZONTAL_LOAD] = horizontal_load(f_v, f_h, alpha)  # = −fx
    out[O_VEHICLE_SPEED] = v_fwd
    out[O_CUTTING_SPEED] = v_cut
    out[O_PAYLOAD_RATE] = rate
    out[O_WEDGE_AREA] = wedge
    out[O_PAYLOAD_AREA] = payload
    out[O_ENGAGED_LENGTH] = engaged
    return out
