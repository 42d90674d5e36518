"""Right-hand sides, event observables and output samples of a run.

``case`` is a loadcalc.numeric.kernel_args.Case; its prescribed loads (``case.loads``,
loadcalc.numeric.kernels.loads) are added to the external loads at every time and sample;
with ``case.servo.active`` the cylinder forces are the servo's (loadcalc.numeric.kernels.servo)
and the chamber pressures are held; with ``case.water.active`` the hydrodynamic members' water
loads join the load channels and their added mass the mass matrix
(loadcalc.numeric.kernels.water); with ``case.seabed.active`` the cut's force acts on the
cutting edge (loadcalc.numeric.kernels.seabed).
``case.dig.phase`` 0 is a run without
soil (states [L, dL/dt, P_pis, P_rod]), 1–4 a dig phase (two more states, the vehicle's
travel and the payload area; loadcalc.numeric.kernels.dig).
"""

import numpy as np

from loadcalc.core.dense import solve
from loadcalc.core.jit import kernel
from loadcalc.numeric.circuit_layout import FP_LMAX, FP_LMIN, SP_LIM, SP_SIGN
from loadcalc.numeric.dig_layout import (
    DF_ENDTOL,
    DF_T0,
    DI_ROLLSTOP,
    DI_TILT,
    DI_TILTDIR,
    N_OBS,
    OB_DEPTH,
    OB_ENGAGED,
    OB_MASS,
    OB_RAKE,
    OB_ROLL_MARGIN,
    OB_SPEED,
    OB_VOLUME,
    OB_WEDGE,
)
from loadcalc.numeric.kernel_results import DigSamples, Samples
from loadcalc.numeric.kernels.circuit import (
    chamber_rates,
    lever_throws,
    load_channels,
    stop_rotation,
)
from loadcalc.numeric.kernels.dig import dig_inputs, edge_at, geometry_at, payload_parameters
from loadcalc.numeric.kernels.linkage import (
    accelerations,
    dependent_speeds,
    forcing,
    mass_forcing,
    positions_speeds,
    solve_positions,
)
from loadcalc.numeric.kernels.loads import prescribed_loads
from loadcalc.numeric.kernels.seabed import seabed_loads, seabed_payload
from loadcalc.numeric.kernels.servo import servo_forces
from loadcalc.numeric.kernels.swing import (
    add_centrifugal,
    swing_fed_pressure,
    swing_rates,
    swing_start,
)
from loadcalc.numeric.kernels.water import add_added_mass, complete_inertia, water_loads
from loadcalc.numeric.seabed_layout import CUT_RATE, CUT_VOLUME, N_SEABED_OUT
from loadcalc.numeric.state_layout import (
    LENGTH,
    P_PISTON,
    P_ROD,
    RATE,
    block,
    elastic_start,
    independent,
    payload_index,
    start,
    travel_index,
)
from loadcalc.numeric.swing_layout import N_SWING_OUT, N_SWING_STATES
from loadcalc.physics.soil.cutting import (
    DP_T_END,
    DP_WEDGE_END,
    DP_WIDTH,
    N_OUT,
    O_PAYLOAD_RATE,
    O_VEHICLE_SPEED,
    SP_GAMMA,
)
from loadcalc.physics.soil.phases import DIGGING, SUPPORTED


@kernel
def case_rhs(g, t, y, qd_guess, case):
    """dy/dt of the hydraulically driven linkage: mechanics (Kane) + chambers ([W] 17–18);
    in a dig phase also the soil loads and payload, the vehicle's travel (ds/dt = V_FWD,
    [W] 33) and the payload area (dP/dt, [W] 42–43).

    qd_guess (dependent coordinates) is updated in place when Newton converged close to it,
    so wild trial states of implicit solvers do not move the warm start to another branch.
    NaN everywhere when the linkage does not assemble at y.
    """
    n = g.n_cyl
    link = case.linkage
    prm = link.prm
    q, u, x, ok = positions_speeds(
        g,
        independent(y, LENGTH, n, g.n_el),
        independent(y, RATE, n, g.n_el),
        qd_guess,
        prm,
        link.newton_tol,
        link.newton_max_iter,
    )
    dig = case.dig
    phase = dig.phase
    if DIGGING[phase]:
        o, throw, prm_s, ext, payload = dig_inputs(
            g, t, y, q, u, case, case.levers, phase, dig.dp, dig.digf, g.n_load - 1 - n
        )
    else:
        o = np.zeros(0)
        throw = lever_throws(g, t, case.levers)
        prm_s = prm
        ext = case.ext
    if case.loads.n.shape[0] > 0:
        ext = prescribed_loads(t, q, case.loads, ext)
    swing = case.swing
    fed = swing_fed_pressure(t, y, g.n_el, swing) if swing.active else -np.inf
    lam, throw, ps, qv_pis, qv_rod, q_pis, q_rod, force = load_channels(
        g, throw, y, q, u, case.circuit, ext, fed
    )
    if case.servo.active:
        lam[1 : 1 + n] = servo_forces(g, t, y, case.servo, case.circuit.fpar)
    cut_rate = 0.0
    if case.seabed.active:  # the cut's force on the edge, the volume cut filling the bucket
        lam, cut = seabed_loads(g, q, u, prm, case.seabed, lam)
        cut_rate = cut[CUT_RATE]
        prm_s = seabed_payload(prm, y[payload_index(n)], case.seabed)
    mm, f0, b = mass_forcing(g, q, u, x.ravel(), prm_s)
    if case.water.active:  # eq W4: the added mass joins the mass matrix
        lam, cm, _ = water_loads(g, q, u, prm, case.water, lam)
        add_added_mass(g, mm, b, cm, case.water)
    if swing.active:  # eqs S2–S5: the slew, and its centrifugal load on the plane
        swing_dy, dj, _ = swing_rates(g, t, y, g.n_el, q, u, prm, ps, case.circuit.gpar, swing)
        add_centrifugal(g, f0, x.ravel(), y[swing_start(y, g.n_el) + 1], dj)
    du = solve(mm, forcing(f0, b, lam))
    if ok and np.max(np.abs(q[g.n_ind :] - qd_guess)) < 0.05:
        qd_guess[:] = q[g.n_ind :]
    dy = np.empty(y.shape[0])
    if case.servo.active:  # no chambers: the pressures stay as they were at t = 0
        block(dy, LENGTH, n)[:] = block(y, RATE, n)
        block(dy, RATE, n)[:] = du[:n]
        block(dy, P_PISTON, n)[:] = 0.0
        block(dy, P_ROD, n)[:] = 0.0
    else:
        chamber_rates(g, y, du, q_pis, q_rod, case.circuit.fpar, case.circuit.gpar, dy)
    if DIGGING[phase]:
        dy[travel_index(n)] = o[O_VEHICLE_SPEED]
        dy[payload_index(n)] = o[O_PAYLOAD_RATE]
    elif case.seabed.active:  # no vehicle; the bank volume cut [m³/s]
        dy[travel_index(n)] = 0.0
        dy[payload_index(n)] = cut_rate
    if swing.active:
        k = swing_start(y, g.n_el)
        dy[k : k + N_SWING_STATES] = swing_dy
    e = elastic_start(y, g.n_el)
    for j in range(g.n_el):  # η' and η'' of the flexible bodies
        dy[e + j] = y[e + g.n_el + j]
        dy[e + g.n_el + j] = du[n + j]
    if not ok:
        dy[:] = np.nan
    return dy


@kernel
def case_observe(g, t, y, qd_guess, case):
    """Observables of the phase events (loadcalc.numeric.dig_layout OBS_NAMES); qd_guess
    is not changed. The vehicle speed is only evaluated in crowding, the one phase it ends
    (0 in the others); the rest is the edge's geometry."""
    n = g.n_cyl
    link, dig, circuit = case.linkage, case.dig, case.circuit
    obs = np.zeros(N_OBS)
    if not DIGGING[dig.phase]:
        return obs
    q, u, x, ok = positions_speeds(
        g,
        independent(y, LENGTH, n, g.n_el),
        independent(y, RATE, n, g.n_el),
        qd_guess,
        link.prm,
        link.newton_tol,
        link.newton_max_iter,
    )
    depth, rake, rho, wedge, engaged = geometry_at(g, y, q, u, link.prm, dig, dig.dp)
    if SUPPORTED[dig.phase]:  # the vehicle's speed (its root of [W] 33) ends crowding only
        obs[OB_SPEED] = edge_at(g, y, q, u, link.prm, dig.phase, dig, dig.dp)[O_VEHICLE_SPEED]
    area = y[payload_index(n)] + wedge  # payload and wedge
    margin = np.inf
    k = dig.digi[DI_ROLLSTOP]
    spar = circuit.stop_par
    if k >= 0:
        rel = stop_rotation(g, k, q, u, circuit)[0]
        margin = spar[k, SP_SIGN] * (spar[k, SP_LIM] - rel)
    i = dig.digi[DI_TILT]
    fpar = circuit.fpar
    if dig.digi[DI_TILTDIR] > 0:
        margin = min(margin, fpar[i, FP_LMAX] - y[start(LENGTH, n) + i] - dig.digf[DF_ENDTOL])
    else:
        margin = min(margin, y[start(LENGTH, n) + i] - fpar[i, FP_LMIN] - dig.digf[DF_ENDTOL])
    obs[OB_ENGAGED] = engaged
    obs[OB_RAKE] = rake
    obs[OB_MASS] = dig.sp[SP_GAMMA] * dig.dp[DP_WIDTH] * area
    obs[OB_VOLUME] = dig.dp[DP_WIDTH] * area
    obs[OB_DEPTH] = depth
    obs[OB_ROLL_MARGIN] = margin
    obs[OB_WEDGE] = wedge
    return obs


@kernel
def sample_histories(g, ts, ys, qd0, case, throws, exts, payload):
    """Everything at every output sample: coordinates, speeds, accelerations, load channels,
    circuit quantities and body kinematics (one compiled loop instead of per-sample calls),
    as a :class:`~loadcalc.numeric.kernel_results.Samples`.

    throws (ns, n) and exts (ns, n_ext) are the lever throws and external loads per sample;
    payload (ns,) the payload mass carried by the tool [kg] (dig cycles, else zeros): the
    accelerations include it, the body kinematics are those of the bare bodies."""
    ns = ts.shape[0]
    n = g.n_cyl
    link, digi, digf = case.linkage, case.dig.digi, case.dig.digf
    prm = link.prm
    out_q = np.empty((ns, g.n_q))
    out_u = np.empty((ns, g.n_q))
    out_du = np.empty((ns, g.n_q))
    out_lam = np.empty((ns, g.n_load))
    out_throw = np.empty((ns, n))
    out_ps = np.empty(ns)
    out_qvp = np.empty((ns, n))
    out_qvr = np.empty((ns, n))
    out_f = np.empty((ns, n))
    cm_p = np.empty((ns, g.n_body, 2))
    cm_v = np.empty((ns, g.n_body, 2))
    cm_a = np.empty((ns, g.n_body, 2))
    ang = np.empty((ns, g.n_body))
    om = np.empty((ns, g.n_body))
    al = np.empty((ns, g.n_body))
    jp = np.empty((ns, g.n_joint, 2))
    tp = np.empty((ns, g.n_tool, 2))
    tv = np.empty((ns, g.n_tool, 2))
    water = np.zeros((ns, case.water.mint.shape[0], 3, 3))
    cut = np.zeros((ns, N_SEABED_OUT))
    slew = np.zeros((ns, N_SWING_OUT))
    swing = case.swing
    ok_all = True
    qd = qd0.copy()
    for s in range(ns):
        y = ys[s]
        q, u, x, ok = positions_speeds(
            g,
            independent(y, LENGTH, n, g.n_el),
            independent(y, RATE, n, g.n_el),
            qd,
            prm,
            link.newton_tol,
            link.newton_max_iter,
        )
        ok_all = ok_all and ok
        qd = q[g.n_ind :].copy()
        ext = exts[s]
        if case.loads.n.shape[0] > 0:
            ext = prescribed_loads(ts[s], q, case.loads, ext)
        fed = swing_fed_pressure(ts[s], y, g.n_el, swing) if swing.active else -np.inf
        lam, throw, ps, qvp, qvr, q_pis, q_rod, force = load_channels(
            g, throws[s], y, q, u, case.circuit, ext, fed
        )
        if case.servo.active:
            force = servo_forces(g, ts[s], y, case.servo, case.circuit.fpar)
            lam[1 : 1 + n] = force
        if case.seabed.active:
            lam, state = seabed_loads(g, q, u, prm, case.seabed, lam)
            state[CUT_VOLUME] = y[payload_index(n)]
            cut[s] = state
        if case.seabed.active:  # the cut's volume in the bucket (payload: its mass [kg])
            prm_s = payload_parameters(prm, payload[s], case.seabed.digi, case.seabed.digf)
        else:
            prm_s = payload_parameters(prm, payload[s], digi, digf)
        if case.water.active:  # as case_rhs: eq W4, then the inertia's part in u'
            u, x = dependent_speeds(g, q, independent(y, RATE, n, g.n_el), prm_s)
            mm, f0, b = mass_forcing(g, q, u, x.ravel(), prm_s)
            lam, cm, comp = water_loads(g, q, u, prm, case.water, lam)
            add_added_mass(g, mm, b, cm, case.water)
            du = solve(mm, forcing(f0, b, lam))
            complete_inertia(g, cm, du, case.water, lam, comp)
            water[s] = comp
        elif swing.active:  # as case_rhs: eqs S2–S5
            u, x = dependent_speeds(g, q, independent(y, RATE, n, g.n_el), prm_s)
            mm, f0, b = mass_forcing(g, q, u, x.ravel(), prm_s)
            _, dj, slew[s] = swing_rates(
                g, ts[s], y, g.n_el, q, u, prm, ps, case.circuit.gpar, swing
            )
            add_centrifugal(g, f0, x.ravel(), y[swing_start(y, g.n_el) + 1], dj)
            du = solve(mm, forcing(f0, b, lam))
        else:
            du, u = accelerations(g, q, independent(y, RATE, n, g.n_el), prm_s, lam)
        k = g.body_kinematics(q, u, du, prm)
        out_q[s], out_u[s], out_du[s], out_lam[s] = q, u, du, lam
        out_throw[s], out_ps[s], out_qvp[s], out_qvr[s], out_f[s] = throw, ps, qvp, qvr, force
        cm_p[s], cm_v[s], cm_a[s] = k[0], k[1], k[2]
        ang[s], om[s], al[s] = k[3], k[4], k[5]
        jp[s], tp[s], tv[s] = k[6], k[7], k[8]
    return Samples(
        out_q,
        out_u,
        out_du,
        out_lam,
        out_throw,
        out_ps,
        out_qvp,
        out_qvr,
        out_f,
        cm_p,
        cm_v,
        cm_a,
        ang,
        om,
        al,
        jp,
        tp,
        tv,
        water,
        cut,
        slew,
        ok_all,
    )


@kernel
def dig_sample_inputs(g, ts, ys, qd0, case, by_phase, phases, t0s, wedge_ends, t_ends):
    """Per output sample of a dig cycle: soil state (ns, N_OUT), lever throws, external loads,
    payload mass (a :class:`~loadcalc.numeric.kernel_results.DigSamples`). ``by_phase`` holds
    the Levers of every phase code (a tuple); phases, t0s, wedge_ends and t_ends give each
    sample's phase, its start time, the wedge at the end of filling and when filling ended."""
    ns = ts.shape[0]
    n = g.n_cyl
    n_ext = g.n_load - 1 - n
    link = case.linkage
    soil = np.empty((ns, N_OUT))
    throws = np.empty((ns, n))
    exts = np.empty((ns, n_ext))
    payload = np.empty(ns)
    qd = qd0.copy()
    dps = case.dig.dp.copy()
    dfs = case.dig.digf.copy()
    ok_all = True
    for s in range(ns):
        y = np.ascontiguousarray(ys[s])
        pos = solve_positions(
            g,
            independent(y, LENGTH, n, g.n_el),
            qd,
            link.prm,
            link.newton_tol,
            link.newton_max_iter,
        )
        q, ok = pos.q, pos.converged
        ok_all = ok_all and ok
        qd = q[g.n_ind :].copy()
        u, x = dependent_speeds(g, q, independent(y, RATE, n, g.n_el), link.prm)
        dps[DP_WEDGE_END] = wedge_ends[s]
        dps[DP_T_END] = t_ends[s]
        dfs[DF_T0] = t0s[s]
        p = phases[s]
        o, throw, prm_s, ext, m_p = dig_inputs(
            g, ts[s], y, q, u, case, by_phase[p], p, dps, dfs, n_ext
        )
        soil[s], throws[s], exts[s], payload[s] = o, throw, ext, m_p
    return DigSamples(soil, throws, exts, payload, ok_all)
