"""Soil loads, payload and the operator's speed band of a dig phase at one state ([W] §2.3).

States y = [L (n), dL/dt (n), P_pis (n), P_rod (n), s, P]: the hydraulic linkage plus the
vehicle's travel s [m] and the payload area P [m²] of [W] (41)–(42)
(loadcalc.physics.soil.accumulation). The soil loads come from
loadcalc.physics.soil.cutting.edge_state; the payload rides on the bucket as a point mass. ``case``
is a loadcalc.numeric.kernel_args.Case.
"""

import numpy as np

from loadcalc.core.jit import kernel
from loadcalc.numeric.dig_layout import (
    DF_ALPHA0,
    DF_BAND_HI,
    DF_BAND_LO,
    DF_CX,
    DF_CY,
    DF_IB,
    DF_MB,
    DF_PX,
    DF_PY,
    DF_T0,
    DI_BUCKET,
    DI_CX,
    DI_CY,
    DI_FX,
    DI_FY,
    DI_INERTIA,
    DI_MASS,
    DI_MZ,
)
from loadcalc.numeric.kernels.circuit import lever_throws
from loadcalc.numeric.state_layout import payload_index, travel_index
from loadcalc.physics.soil.cutting import (
    DP_WEDGE_END,
    DP_WIDTH,
    O_FORCE_X,
    O_FORCE_Y,
    O_MOMENT,
    O_PAYLOAD_AREA,
    O_VEHICLE_SPEED,
    SP_GAMMA,
    edge_geometry,
    edge_state,
    wedge_transfer,
)
from loadcalc.physics.soil.phases import FILLING_PAYLOAD, HOLDING_PAYLOAD


@kernel
def payload_parameters(prm, payload, digi, digf):
    """prm with the payload point mass [kg] merged into the bucket: mass, mass centre and
    central inertia (parallel-axis theorem), so Kane's mass matrix carries its weight and
    inertia exactly."""
    if payload <= 0.0:
        return prm
    out = prm.copy()
    mb, ib = digf[DF_MB], digf[DF_IB]
    cx, cy, px, py = digf[DF_CX], digf[DF_CY], digf[DF_PX], digf[DF_PY]
    m = mb + payload
    gx = (mb * cx + payload * px) / m
    gy = (mb * cy + payload * py) / m
    out[digi[DI_MASS]] = m
    out[digi[DI_CX]] = gx
    out[digi[DI_CY]] = gy
    out[digi[DI_INERTIA]] = (
        ib + mb * ((cx - gx) ** 2 + (cy - gy) ** 2) + payload * ((px - gx) ** 2 + (py - gy) ** 2)
    )
    return out


@kernel
def edge_at(g, y, q, u, prm, phase, dig, dp):
    """Soil state (loadcalc.physics.soil.cutting OUT_NAMES) at the linkage state (q, u)."""
    n = g.n_cyl
    digi, digf = dig.digi, dig.digf
    tp, tv = g.tool_motion(q, u, prm)
    alpha = q[digi[DI_BUCKET]] + digf[DF_ALPHA0]
    return edge_state(
        phase,
        y[travel_index(n)],
        y[payload_index(n)],
        tp[0, 0],
        tp[0, 1],
        tv[0, 0],
        tv[0, 1],
        alpha,
        u[digi[DI_BUCKET]],
        dig.sp,
        dp,
        dig.table,
    )


@kernel
def geometry_at(g, y, q, u, prm, dig, dp):
    """(depth, rake, ρ_w, wedge area, engaged length) of the edge at the linkage state
    (loadcalc.physics.soil.cutting.edge_geometry: no loads, no vehicle-speed root)."""
    n = g.n_cyl
    tp, tv = g.tool_motion(q, u, prm)
    alpha = q[dig.digi[DI_BUCKET]] + dig.digf[DF_ALPHA0]
    return edge_geometry(y[travel_index(n)], tp[0, 0], tp[0, 1], alpha, dig.sp, dp)


@kernel
def dig_inputs(g, t, y, q, u, case, levers, phase, dp, digf, n_ext):
    """Soil state, lever throws, payload-augmented prm, external loads and payload mass.

    ``levers``, ``phase``, ``dp`` and ``digf`` are the phase's (those of ``case`` in a
    right-hand side; per sample when histories are rebuilt)."""
    n = g.n_cyl
    dig, prm = case.dig, case.linkage.prm
    o = edge_at(g, y, q, u, prm, phase, dig, dp)
    if HOLDING_PAYLOAD[phase]:  # the last wedge joins the payload gradually
        transfer = dp[DP_WEDGE_END] * wedge_transfer(t, dp)
        o[O_PAYLOAD_AREA] = max(o[O_PAYLOAD_AREA] - transfer, 0.0)
    payload = dig.sp[SP_GAMMA] * dp[DP_WIDTH] * o[O_PAYLOAD_AREA]
    throw = lever_throws(g, t - digf[DF_T0], levers)
    if FILLING_PAYLOAD[phase]:
        v = o[O_VEHICLE_SPEED]
        err = 0.0
        if v < digf[DF_BAND_LO]:
            err = digf[DF_BAND_LO] - v
        elif v > digf[DF_BAND_HI]:
            err = digf[DF_BAND_HI] - v
        for i in range(n):
            # the operator changes how far a lever is thrown, not its direction (gains carry
            # the sign of the rolling-back or lifting direction)
            dev = throw[i] + dig.gains[i] * err
            if dig.gains[i] > 0.0:
                throw[i] = min(max(dev, 0.0), 1.0)
            elif dig.gains[i] < 0.0:
                throw[i] = min(max(dev, -1.0), 0.0)
    ext = np.zeros(n_ext)
    ext[dig.digi[DI_FX]] = o[O_FORCE_X]
    ext[dig.digi[DI_FY]] = o[O_FORCE_Y]
    ext[dig.digi[DI_MZ]] = o[O_MOMENT]
    return o, throw, payload_parameters(prm, payload, dig.digi, digf), ext, payload
