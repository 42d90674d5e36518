"""The seabed's cutting loads on the tool's cutting edge (docs/cutting.md; the laws of
loadcalc.physics.soil.miedema). ``seabed`` is a loadcalc.numeric.kernel_args.Seabed (columns:
loadcalc.numeric.seabed_layout). The loads go into the edge's channels Fx_edge, Fy_edge."""

import numpy as np

from loadcalc.core.jit import kernel
from loadcalc.core.smooth import smoothstep
from loadcalc.numeric.kernels.dig import payload_parameters
from loadcalc.numeric.seabed_layout import (
    BLADE_ANGLE,
    CUT_DEPTH,
    CUT_RATE,
    CUT_VOLUME,
    F_H,
    F_V,
    MOBILISED,
    N_SEABED_OUT,
    SB_ADHESION,
    SB_BLADE,
    SB_DELTA,
    SB_DENSITY,
    SB_KIND,
    SB_LINE_X,
    SB_LINE_Y,
    SB_MOBILISE,
    SB_OFFSET,
    SB_PHI,
    SB_STRENGTH,
    SB_WATER_DENSITY,
    SB_WATER_LEVEL,
    SB_WIDTH,
    SHEAR_ANGLE,
    SI_SLOT,
    SI_THETA,
)
from loadcalc.physics.soil.miedema import (
    SAND,
    LayerSoil,
    cavitation_pressure,
    cutting_forces,
    wetted_blade_height,
)


@kernel
def seabed_payload(prm, volume, seabed):
    """prm with the bank volume cut so far [m³] (its mass at the bed's saturated density)
    merged into the tool body (loadcalc.numeric.kernels.dig.payload_parameters)."""
    return payload_parameters(prm, seabed.par[SB_DENSITY] * volume, seabed.digi, seabed.digf)


@kernel
def surface_tangent(x, xs, ys):
    """The unit tangent (+x) of the piecewise-linear surface through (xs, ys) at x (level
    beyond its ends)."""
    k = np.searchsorted(xs, x) - 1
    if k < 0 or k >= xs.shape[0] - 1:
        return 1.0, 0.0
    slope = (ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k])
    norm = np.sqrt(1.0 + slope * slope)
    return 1.0 / norm, slope / norm


@kernel
def seabed_loads(g, q, u, prm, seabed, lam):
    """(λ with the cut's force on the cutting edge added to Fx_edge, Fy_edge; the cut's state,
    seabed_layout.SEABED_OUT). The edge at (x, y) cuts the layer between it and the surface
    above it, h_i = y_s(x) − y, along the bed: d is the surface's tangent there, turned the
    way the edge moves along it (speed v_d = |v·d|); the blade angle α is the angle between
    the tool's line (edge → hinge) and −d, plus the offset, kept within 0.2…2.0 rad. Miedema's
    F_h acts against d, F_v into the bed (normal to d); both rise with the smoothstep of v_d
    over the mobilisation speed, so the force is continuous, with its slope, as the edge stops
    or turns back. Sand's under-pressure is that of the edge's water depth (eq M4), the
    layer's weight its submerged weight, its inertia ρ_s·v_d²."""
    out = lam.copy()
    res = np.zeros(N_SEABED_OUT)
    res[CUT_VOLUME] = np.nan  # the state's (the caller's): not known here
    p = seabed.par
    tp, tv = g.tool_motion(q, u, prm)
    x, y = tp[0, 0], tp[0, 1]
    vx, vy = tv[0, 0], tv[0, 1]
    hi = np.interp(x, seabed.x, seabed.y) - y
    if hi <= 0.0:
        return out, res
    res[CUT_DEPTH] = hi
    tx, ty = surface_tangent(x, seabed.x, seabed.y)
    along = vx * tx + vy * ty  # the edge's speed along the bed
    if along < 0.0:
        tx, ty = -tx, -ty
    speed = abs(along)
    mob = smoothstep(speed / p[SB_MOBILISE])
    res[MOBILISED] = mob
    if mob <= 0.0:
        return out, res
    dx, dy = tx, ty
    th = q[seabed.idx[SI_THETA]]
    c, s = np.cos(th), np.sin(th)
    lx, ly = c * p[SB_LINE_X] - s * p[SB_LINE_Y], s * p[SB_LINE_X] + c * p[SB_LINE_Y]
    cosine = -(lx * dx + ly * dy) / np.hypot(lx, ly)
    alpha = np.arccos(min(max(cosine, -1.0), 1.0)) + p[SB_OFFSET]
    alpha = min(max(alpha, 0.2), 2.0)  # 11°…115°: a blade, not a sledge or a plough
    grav = lam[0]
    kind = p[SB_KIND]
    rho_w = p[SB_WATER_DENSITY]
    strength = p[SB_STRENGTH]
    if kind == SAND:
        strength = cavitation_pressure(rho_w, grav, p[SB_WATER_LEVEL] - y)
    soil = LayerSoil(
        kind,
        p[SB_PHI],
        p[SB_DELTA],
        strength,
        p[SB_ADHESION],
        (p[SB_DENSITY] - rho_w) * grav,
        p[SB_DENSITY] * speed * speed,
    )
    hb = wetted_blade_height(hi, p[SB_BLADE], alpha)
    fh, fv, beta = cutting_forces(alpha, hi, hb, p[SB_WIDTH], soil)
    fh, fv = mob * fh, mob * fv
    nx, ny = -dy, dx  # normal to the bed, turned to point into it
    if ny > 0.0:
        nx, ny = -nx, -ny
    i = 1 + g.n_cyl + seabed.idx[SI_SLOT]
    out[i] += -fh * dx + fv * nx
    out[i + 1] += -fh * dy + fv * ny
    res[BLADE_ANGLE] = alpha
    res[SHEAR_ANGLE] = beta
    res[F_H] = fh
    res[F_V] = fv
    res[CUT_RATE] = mob * p[SB_WIDTH] * hi * speed
    return out, res
