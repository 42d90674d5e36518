"""The hydraulic circuit at one state: lever throws, valve and relief flows, cylinder forces,
load channels and chamber pressure rates ([W] 15–19 through loadcalc.physics.hydraulics, the stop
law of loadcalc.physics.contact). The state y is laid out by loadcalc.numeric.state_layout (n =
n_cyl cylinders in topology order); the structures are those of loadcalc.numeric.kernel_args."""

import numpy as np

from loadcalc.core.jit import inline_kernel, kernel
from loadcalc.numeric.circuit_layout import (
    FP_AP,
    FP_AR,
    FP_AS,
    FP_C1I,
    FP_C1O,
    FP_C2I,
    FP_C2O,
    FP_ECU,
    FP_FC,
    FP_FV,
    FP_GCP,
    FP_GCR,
    FP_KMU,
    FP_KREL,
    FP_KS,
    FP_LCU,
    FP_LEAK,
    FP_LMAX,
    FP_LMIN,
    FP_MUS,
    FP_NS,
    FP_PPORT,
    FP_VDP,
    FP_VDR,
    FP_VS,
    GP_BETA,
    GP_G,
    GP_MARGIN,
    GP_PLAM,
    GP_PT,
    GP_QMAX,
    GP_RELIEF,
    GP_RHO,
    GP_STANDBY,
    SP_ALPHA,
    SP_K,
    SP_LIM,
    SP_N,
    SP_R,
    SP_REF,
    SP_SIGN,
)
from loadcalc.numeric.state_layout import LENGTH, P_PISTON, P_ROD, RATE, block, start
from loadcalc.physics.contact import cylinder_stop_force, hunt_crossley_force, pad_penetration
from loadcalc.physics.hydraulics.chamber import (
    cylinder_force,
    piston_pressure_rate,
    piston_volume,
    rod_pressure_rate,
    rod_volume,
)
from loadcalc.physics.hydraulics.cushion import cushion_throttle, throttled_relief_flow
from loadcalc.physics.hydraulics.cylinder import friction_force
from loadcalc.physics.hydraulics.valves import (
    fed_pressure,
    flow_share,
    makeup_flow,
    pump_demand,
    shared_flows,
    supply_pressure,
    valve_flows,
)


@kernel
def lever_throws(g, t, levers):
    """Lever throw of every cylinder's function at time t [s] (piecewise linear tables)."""
    throw = np.zeros(g.n_cyl)
    for i in range(g.n_cyl):
        k = levers.n[i]
        if k > 0:
            throw[i] = np.interp(t, levers.time[i, :k], levers.throw[i, :k])
    return throw


@kernel
def lever_table(g, ts, levers):
    """Lever throws at every sample time (ns, n_cyl)."""
    out = np.empty((ts.shape[0], g.n_cyl))
    for s in range(ts.shape[0]):
        out[s] = lever_throws(g, ts[s], levers)
    return out


@inline_kernel
def _supply(g, throw, p_pis, p_rod, circuit, fed_other):
    """(open area of every valve [m²], leakage included; the load-sensing supply pressure
    [Pa]) at the lever throws; ``fed_other`` is the signal of a valve besides the cylinders'
    (the swing's; −inf: none)."""
    n = g.n_cyl
    fpar, gpar = circuit.fpar, circuit.gpar
    vt, va, nv = circuit.valve_throw, circuit.valve_area, circuit.valve_n
    area = np.zeros(n)
    highest = fed_other
    for i in range(n):
        a = np.interp(abs(throw[i]), vt[i, : nv[i]], va[i, : nv[i]]) if nv[i] > 0 else 0.0
        area[i] = a + fpar[i, FP_LEAK]
        highest = max(highest, fed_pressure(throw[i], a, p_pis[i], p_rod[i]))
    return area, supply_pressure(highest, gpar[GP_MARGIN], gpar[GP_RELIEF], gpar[GP_STANDBY])


@inline_kernel
def _valve_flows(g, throw, lengths, p_pis, p_rod, area, ps, fpar, gpar):
    """The valves' flows of every cylinder ([W] 15–16, through its cushion throttles g_pis,
    g_rod), the pump's flow shared when the functions draw more than it delivers: (q_pis into
    the piston chambers, q_rod out of the rod chambers, g_pis, g_rod)."""
    n = g.n_cyl
    p_tank = gpar[GP_PT]
    qv_pis = np.zeros(n)
    qv_rod = np.zeros(n)
    g_pis = np.zeros(n)
    g_rod = np.zeros(n)
    for i in range(n):
        length = lengths[i]
        g_pis[i] = cushion_throttle(
            length - fpar[i, FP_LMIN], fpar[i, FP_LCU], fpar[i, FP_ECU], fpar[i, FP_GCP]
        )
        g_rod[i] = cushion_throttle(
            fpar[i, FP_LMAX] - length, fpar[i, FP_LCU], fpar[i, FP_ECU], fpar[i, FP_GCR]
        )
        qv_pis[i], qv_rod[i] = valve_flows(
            throw[i],
            area[i],
            ps,
            p_tank,
            p_pis[i],
            p_rod[i],
            fpar[i, FP_C1I],
            fpar[i, FP_C1O],
            fpar[i, FP_C2I],
            fpar[i, FP_C2O],
            gpar[GP_RHO],
            gpar[GP_PLAM],
            g_pis[i],
            g_rod[i],
        )
    demand = 0.0
    for i in range(n):
        demand += pump_demand(throw[i], qv_pis[i], qv_rod[i])
    share = flow_share(demand, gpar[GP_QMAX])
    if share < 1.0:
        for i in range(n):
            qv_pis[i], qv_rod[i] = shared_flows(throw[i], qv_pis[i], qv_rod[i], share)
    return qv_pis, qv_rod, g_pis, g_rod


@inline_kernel
def _net_flows(g, throw, p_pis, p_rod, area, ps, qv_pis, qv_rod, g_pis, g_rod, fpar, gpar):
    """The chambers' net flows: the valves' plus the port reliefs (through the cushion
    throttle, to what the valve connects the chamber to) and the make-up valves (q_pis into
    the piston chambers, q_rod out of the rod chambers) [m³/s]."""
    n = g.n_cyl
    p_tank = gpar[GP_PT]
    q_pis = np.zeros(n)
    q_rod = np.zeros(n)
    for i in range(n):
        crack, k_rel = fpar[i, FP_PPORT], fpar[i, FP_KREL]
        # what each chamber's valve orifice connects it to (meter-in/meter-out switch)
        down_pis, down_rod = (ps, p_tank) if throw[i] >= 0.0 else (p_tank, ps)
        q_pis[i] = (
            qv_pis[i]
            - throttled_relief_flow(
                p_pis[i],
                down_pis,
                area[i],
                g_pis[i],
                crack,
                k_rel,
                fpar[i, FP_C1O],
                gpar[GP_RHO],
                gpar[GP_PLAM],
            )
            + makeup_flow(p_pis[i], p_tank, fpar[i, FP_KMU])
        )
        q_rod[i] = (
            qv_rod[i]
            + throttled_relief_flow(
                p_rod[i],
                down_rod,
                area[i],
                g_rod[i],
                crack,
                k_rel,
                fpar[i, FP_C2O],
                gpar[GP_RHO],
                gpar[GP_PLAM],
            )
            - makeup_flow(p_rod[i], p_tank, fpar[i, FP_KMU])
        )
    return q_pis, q_rod


@inline_kernel
def _forces(g, lengths, rates, p_pis, p_rod, fpar):
    """Axial force of every cylinder [N]: A_pis·P_pis − A_rod·P_rod ([W] 19) minus seal
    friction ([H] 16) plus the stroke-end contact."""
    n = g.n_cyl
    force = np.zeros(n)
    for i in range(n):
        length, vel = lengths[i], rates[i]
        f_hyd = cylinder_force(p_pis[i], p_rod[i], fpar[i, FP_AP], fpar[i, FP_AR])
        force[i] = (
            f_hyd
            - friction_force(
                vel, f_hyd, fpar[i, FP_FC], fpar[i, FP_MUS], fpar[i, FP_FV], fpar[i, FP_VS]
            )
            + cylinder_stop_force(
                length,
                vel,
                fpar[i, FP_LMIN],
                fpar[i, FP_LMAX],
                fpar[i, FP_KS],
                fpar[i, FP_NS],
                fpar[i, FP_AS],
            )
        )
    return force


@kernel
def circuit_state(g, throw, y, circuit, fed_other):
    """Supply pressure, net chamber flows and cylinder axial forces at state y and lever throws.

    Returns (throw, p_supply, q_valve_pis, q_valve_rod, q_pis_net, q_rod_net, force) where the
    valve flows are [W] (15)-(16), the net flows add port reliefs and make-up valves (q_pis into
    the piston chamber, q_rod out of the rod chamber), and force is A_pis·P_pis − A_rod·P_rod
    ([W] 19) minus seal friction plus the end-stop contact force, all cylinders of a function.
    ``fed_other``: the load-sensing signal of the swing valve (−inf: none) [Pa].
    """
    n = g.n_cyl
    fpar, gpar = circuit.fpar, circuit.gpar
    lengths, rates = block(y, LENGTH, n), block(y, RATE, n)
    p_pis, p_rod = block(y, P_PISTON, n), block(y, P_ROD, n)
    area, ps = _supply(g, throw, p_pis, p_rod, circuit, fed_other)
    qv_pis, qv_rod, g_pis, g_rod = _valve_flows(
        g, throw, lengths, p_pis, p_rod, area, ps, fpar, gpar
    )
    q_pis, q_rod = _net_flows(
        g, throw, p_pis, p_rod, area, ps, qv_pis, qv_rod, g_pis, g_rod, fpar, gpar
    )
    return throw, ps, qv_pis, qv_rod, q_pis, q_rod, _forces(g, lengths, rates, p_pis, p_rod, fpar)


@kernel
def chamber_volumes(g, y, fpar):
    """Piston and rod chamber volumes [m³] of every cylinder (loadcalc/hydraulics/chamber.py)."""
    n = g.n_cyl
    v_pis = np.empty(n)
    v_rod = np.empty(n)
    for i in range(n):
        stroke = y[start(LENGTH, n) + i] - fpar[i, FP_LMIN]
        full = fpar[i, FP_LMAX] - fpar[i, FP_LMIN]
        v_pis[i] = piston_volume(stroke, fpar[i, FP_AP], fpar[i, FP_VDP])
        v_rod[i] = rod_volume(stroke, full, fpar[i, FP_AR], fpar[i, FP_VDR])
    return v_pis, v_rod


@kernel
def stop_rotation(g, k, q, u, circuit):
    """Stop k's rotation φ of its body relative to its carrier from the design pose [rad] and
    its rate [rad/s]: the frame angles' difference, plus the rotation of a flexible side's
    section at the hinge, Σ turn·η (loadcalc/mechanics/stop_geometry.py)."""
    sidx, spar, turn = circuit.stop_index, circuit.stop_par, circuit.stop_turn
    rel = q[sidx[k, 0]] - spar[k, SP_REF]
    rate = u[sidx[k, 0]]
    if sidx[k, 1] >= 0:
        rel -= q[sidx[k, 1]]
        rate -= u[sidx[k, 1]]
    for j in range(turn.shape[1]):  # none on a rigid machine
        rel += turn[k, j] * q[g.n_cyl + j]
        rate += turn[k, j] * u[g.n_cyl + j]
    return rel, rate


@kernel
def load_channels(g, throw, y, q, u, circuit, ext, fed_other):
    """Load-channel vector: gravity, cylinder forces, external loads, then the stop blocks'
    pad forces (loadcalc/mechanics/stop_geometry.py: relative rotation of body sidx[k, 0] to its
    carrier sidx[k, 1] (-1: ground) past contact, penetration r·sin, Hunt-Crossley law);
    ``fed_other`` the swing valve's load-sensing signal (−inf: none) [Pa]."""
    n = g.n_cyl
    throw, ps, qv_pis, qv_rod, q_pis, q_rod, force = circuit_state(g, throw, y, circuit, fed_other)
    sidx, spar = circuit.stop_index, circuit.stop_par
    lam = np.zeros(g.n_load)
    lam[0] = circuit.gpar[GP_G]
    lam[1 : 1 + n] = force
    lam[1 + n :] = ext
    n_stop = sidx.shape[0]
    for k in range(n_stop):
        rel, rate = stop_rotation(g, k, q, u, circuit)
        depth, depth_rate = pad_penetration(
            rel, rate, spar[k, SP_LIM], spar[k, SP_SIGN], spar[k, SP_R]
        )
        if depth > 0.0:
            lam[g.n_load - n_stop + k] = hunt_crossley_force(
                depth, depth_rate, spar[k, SP_K], spar[k, SP_N], spar[k, SP_ALPHA]
            )
    return lam, throw, ps, qv_pis, qv_rod, q_pis, q_rod, force


@kernel
def chamber_rates(g, y, du, q_pis, q_rod, fpar, gpar, dy):
    """Fill the four blocks of dy (loadcalc.numeric.state_layout): dL/dt, d²L/dt² (from Kane)
    and the chamber pressure rates ([W] 17-18)."""
    n = g.n_cyl
    v_pis, v_rod = chamber_volumes(g, y, fpar)
    beta = gpar[GP_BETA]
    rates = block(y, RATE, n)
    dl, dv = block(dy, LENGTH, n), block(dy, RATE, n)
    dp_pis, dp_rod = block(dy, P_PISTON, n), block(dy, P_ROD, n)
    for i in range(n):
        vel = rates[i]
        dl[i] = vel
        dv[i] = du[i]
        dp_pis[i] = piston_pressure_rate(beta, q_pis[i], fpar[i, FP_AP], vel, v_pis[i])
        dp_rod[i] = rod_pressure_rate(beta, q_rod[i], fpar[i, FP_AR], vel, v_rod[i])
