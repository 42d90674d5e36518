"""The working plane slewing on its turntable (docs/swing.md, eqs S1–S6). ``swing`` is a
loadcalc.numeric.kernel_args.Swing (columns: loadcalc.numeric.swing_layout).

The linkage stays planar in the turntable's frame, and with the machine symmetric about its
working plane the kinetic energy splits exactly, T = T_plane(q, u) + ½·J(q)·ω², so the
in-plane equations gain the centrifugal generalised force ½·ω²·∂J/∂q (eq S2) and the slew
obeys d(J·ω)/dt = T_motor + T_loads (eq S3); neither holds the other's acceleration. The
motor's lines are the cylinders' chambers with the displacement D for the area and a fixed
volume (eqs S4–S5): the valve, relief and make-up laws of loadcalc.physics.hydraulics."""

import numpy as np

from loadcalc.core.jit import kernel
from loadcalc.numeric.circuit_layout import GP_BETA, GP_PLAM, GP_PT, GP_RHO
from loadcalc.numeric.swing_layout import (
    N_SWING_OUT,
    N_SWING_STATES,
    SO_ACC,
    SO_ANGLE,
    SO_FRICTION,
    SO_J,
    SO_LOAD,
    SO_PA,
    SO_PB,
    SO_QA,
    SO_QB,
    SO_RATE,
    SO_THROW,
    SO_TORQUE,
    ST_ANGLE,
    ST_PA,
    ST_PB,
    ST_RATE,
    SW_AXIS,
    SW_CIN,
    SW_COUT,
    SW_CV,
    SW_D,
    SW_J0,
    SW_KMU,
    SW_KREL,
    SW_LEAK,
    SW_MUS,
    SW_PPORT,
    SW_TC,
    SW_VA,
    SW_VB,
    SW_WS,
)
from loadcalc.physics.hydraulics.chamber import piston_pressure_rate, rod_pressure_rate
from loadcalc.physics.hydraulics.cylinder import friction_force
from loadcalc.physics.hydraulics.valves import (
    fed_pressure,
    makeup_flow,
    relief_flow,
    valve_flows,
)


@kernel
def swing_start(y, n_el):
    """Index of the slew angle ψ in y: the four swing states sit before the elastic block."""
    return y.shape[0] - 2 * n_el - N_SWING_STATES


@kernel
def yaw_inertia(g, q, u, prm, swing):
    """Eq S1: the yaw inertia about the slew axis J(q) = J_0 + Σ_b m_b·(x_b − x_s)² +
    d_bᵀ·I_b·d_b [kg·m²], d_b = (sin θ_b, cos θ_b) the vertical in body b's frame and I_b its
    in-plane inertia tensor (I_xx, I_yy, I_xy); its gradient ∂J/∂q (n_q,) and its rate
    J' = ∂J/∂q·u."""
    xc, jxc = g.mass_centre_x(q, prm)
    xs = swing.par[SW_AXIS]
    j = swing.par[SW_J0]
    dj = np.zeros(g.n_q)
    for b in range(g.n_body):
        m, r = swing.mass[b], xc[b] - xs
        ith = swing.angle[b]
        c, s = np.cos(q[ith]), np.sin(q[ith])
        ixx, iyy, ixy = swing.tensor[b, 0], swing.tensor[b, 1], swing.tensor[b, 2]
        j += m * r * r + ixx * s * s + iyy * c * c + 2.0 * ixy * s * c
        for col in range(g.n_q):
            dj[col] += 2.0 * m * r * jxc[b, col]
        dj[ith] += 2.0 * (ixx - iyy) * s * c + 2.0 * ixy * (c * c - s * s)
    jdot = 0.0
    for col in range(g.n_q):
        jdot += dj[col] * u[col]
    return j, dj, jdot


@kernel
def add_centrifugal(g, f0, x, rate, dj):
    """Eq S2: the centrifugal generalised force ½·ω²·∂J/∂q reduced onto the independent speeds
    (u_dep = −X·u_ind), added to Kane's rows of the forcing f0 in place."""
    n_dep = g.n_q - g.n_ind
    half = 0.5 * rate * rate
    for r in range(g.n_ind):
        jr = dj[r]
        for d in range(n_dep):
            jr -= dj[g.n_ind + d] * x[d * g.n_ind + r]
        f0[r] += half * jr


@kernel
def swing_throw(t, swing):
    """The swing lever's throw at time t [-] (0: no lever)."""
    k = swing.lever_n
    if k == 0:
        return 0.0
    return np.interp(t, swing.lever_time[:k], swing.lever_throw[:k])


@kernel
def swing_fed_pressure(t, y, n_el, swing):
    """The load-sensing signal of the swing valve [Pa] (−inf while it is closed), joining the
    cylinders' for the pump's supply pressure."""
    if swing.par[SW_D] <= 0.0:
        return -np.inf
    k = swing_start(y, n_el)
    throw = swing_throw(t, swing)
    area = _valve_area(throw, swing)
    return fed_pressure(throw, area, y[k + ST_PA], y[k + ST_PB])


@kernel
def _valve_area(throw, swing):
    n = swing.valve_throw.shape[0]
    return np.interp(abs(throw), swing.valve_throw[:n], swing.valve_area[:n]) + swing.par[SW_LEAK]


@kernel
def lateral_torque(g, t, q, u, prm, swing):
    """The moment of the lateral loads about the slew axis [N·m]: each F_s·(x_p − x_s), x_p
    the load's point (its tool-point row ``lat_tool``)."""
    out = 0.0
    if swing.lat_n.shape[0] == 0:
        return out
    tool_x = g.tool_motion(q, u, prm)[0][:, 0]
    xs = swing.par[SW_AXIS]
    for m in range(swing.lat_n.shape[0]):
        k = swing.lat_n[m]
        f = np.interp(t, swing.lat_time[m, :k], swing.lat_value[m, :k])
        out += f * (tool_x[swing.lat_tool[m]] - xs)
    return out


@kernel
def swing_rates(g, t, y, n_el, q, u, prm, ps, gpar, swing):
    """The swing states' rates (ψ' = ω; eq S3 for ω'; eqs S4–S5 for the lines), ∂J/∂q and
    the swing's outputs at this instant (swing_layout.SWING_OUT)."""
    k = swing_start(y, n_el)
    psi, w = y[k + ST_ANGLE], y[k + ST_RATE]
    pa, pb = y[k + ST_PA], y[k + ST_PB]
    p = swing.par
    j, dj, jdot = yaw_inertia(g, q, u, prm, swing)
    out = np.zeros(N_SWING_OUT)
    d = p[SW_D]
    throw = swing_throw(t, swing)
    torque, friction = 0.0, 0.0
    qa, qb = 0.0, 0.0
    dpa, dpb = 0.0, 0.0
    if d > 0.0:
        area = _valve_area(throw, swing)
        rho, plam, p_tank = gpar[GP_RHO], gpar[GP_PLAM], gpar[GP_PT]
        qa, qb = valve_flows(
            throw,
            area,
            ps,
            p_tank,
            pa,
            pb,
            p[SW_CIN],
            p[SW_COUT],
            p[SW_CIN],
            p[SW_COUT],
            rho,
            plam,
            0.0,
            0.0,
        )
        qa_net = qa - relief_flow(pa, p[SW_PPORT], p[SW_KREL]) + makeup_flow(pa, p_tank, p[SW_KMU])
        qb_net = qb + relief_flow(pb, p[SW_PPORT], p[SW_KREL]) - makeup_flow(pb, p_tank, p[SW_KMU])
        t_hyd = d * (pa - pb)
        friction = friction_force(w, t_hyd, p[SW_TC], p[SW_MUS], p[SW_CV], p[SW_WS])
        torque = t_hyd - friction
        beta = gpar[GP_BETA]
        dpa = piston_pressure_rate(beta, qa_net, d, w, p[SW_VA])
        dpb = rod_pressure_rate(beta, qb_net, d, w, p[SW_VB])
    load = lateral_torque(g, t, q, u, prm, swing)
    acc = (torque + load - jdot * w) / j
    rates = np.empty(N_SWING_STATES)
    rates[ST_ANGLE], rates[ST_RATE], rates[ST_PA], rates[ST_PB] = w, acc, dpa, dpb
    out[SO_ANGLE], out[SO_RATE], out[SO_ACC], out[SO_J] = psi, w, acc, j
    out[SO_TORQUE], out[SO_FRICTION], out[SO_LOAD] = torque, friction, load
    out[SO_PA], out[SO_PB], out[SO_QA], out[SO_QB], out[SO_THROW] = pa, pb, qa, qb, throw
    return rates, dj, out
