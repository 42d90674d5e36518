"""Water loads on the hydrodynamic members by strip theory (docs/water.md, eqs W1–W4; the laws
of loadcalc.physics.water). ``water`` is a loadcalc.numeric.kernel_args.Water (columns:
loadcalc.numeric.water_layout). Each member's loads go into its channels Fx_water_<member>,
Fy_water_<member> (ground frame, at its end A) and Mz_water_<member> of the load vector λ.

The added mass is not a force lagging the motion: it is linear in the accelerations u',
λ_water = λ_v − C·u', so Kane's equations M·u' = F0 + B·λ become (M + B·C)·u' = F0 + B·λ_v
(eq W4), solved as one system, and λ_water is completed with the solved u' afterwards."""

import numpy as np

from loadcalc.core.jit import kernel
from loadcalc.numeric.water_layout import (
    WG_DENSITY,
    WG_LEVEL,
    WI_FRAME,
    WI_SLOT,
    WI_STRIPS,
    WI_THETA,
    WP_AX,
    WP_AY,
    WP_BX,
    WP_BY,
    WP_CAA,
    WP_CBX,
    WP_CBY,
    WP_CD,
    WP_VOLUME,
    WP_WIDTH,
)
from loadcalc.physics.water import (
    added_mass_per_length,
    current_at,
    drag_per_length,
    submerged_fraction,
    wet_part,
)


@kernel
def water_loads(g, q, u, prm, water, lam):
    """The water loads at (q, u) without their part in u': (λ with every member's drag,
    buoyancy and added-mass velocity terms added to its channels, C (3·n_member, n_q) with
    λ_water = λ_v − C·u', the components (n_member, 3, 3): drag, inertia, buoyancy, each
    fx, fy [N] at end A and mz [N·m]; water_layout.WATER_COMPONENTS).

    Strip k of a member, at r_k = o + R(θ)·p_k, of length ds and wet fraction w_k (eq W3's
    line clip), with n the line's normal: drag w_k·ds·f_D(u_n) along n at the strip's centre
    (u_n = (u_c − v_k)·n, u_c the current at its depth), added mass m_k = w_k·ds·ρ·C_A·A with
    the force −m_k·n·(n·a_k), a_k = J_k·u' + a_o0 − ω²·R·p_k (J_k = ∂r_k/∂q from the frame's
    ∂o/∂q). Buoyancy ρ·g·V·(s1 − s0) at the middle of the wet part of the buoyancy line
    (through the volume's centre, parallel to A→B, as long)."""
    n_m = water.mint.shape[0]
    out = lam.copy()
    cm = np.zeros((3 * n_m, g.n_q))
    comp = np.zeros((n_m, 3, 3))
    if n_m == 0:
        return out, cm, comp
    jo, ao, op = g.frames(q, u, prm)
    level, rho = water.gpar[WG_LEVEL], water.gpar[WG_DENSITY]
    grav = lam[0]
    for m in range(n_m):
        f = g.n_flex + water.mint[m, WI_FRAME]
        ith = water.mint[m, WI_THETA]
        ns = water.mint[m, WI_STRIPS]
        p = water.mpar[m]
        c, s = np.cos(q[ith]), np.sin(q[ith])
        w = u[ith]
        ox, oy = op[2 * f], op[2 * f + 1]
        vox, voy = 0.0, 0.0
        for col in range(g.n_q):
            vox += jo[2 * f, col] * u[col]
            voy += jo[2 * f + 1, col] * u[col]
        dxb, dyb = p[WP_BX] - p[WP_AX], p[WP_BY] - p[WP_AY]
        length = np.hypot(dxb, dyb)
        tx, ty = (c * dxb - s * dyb) / length, (s * dxb + c * dyb) / length
        nx, ny = -ty, tx
        rax = ox + c * p[WP_AX] - s * p[WP_AY]
        ray = oy + s * p[WP_AX] + c * p[WP_AY]
        ds = length / ns
        for k in range(ns):
            sk = (k + 0.5) / ns
            pxb, pyb = p[WP_AX] + sk * dxb, p[WP_AY] + sk * dyb
            rpx, rpy = c * pxb - s * pyb, s * pxb + c * pyb
            rx, ry = ox + rpx, oy + rpy
            wet = submerged_fraction(ry - 0.5 * ds * ty, ry + 0.5 * ds * ty, level)
            if wet <= 0.0:
                continue
            armx, army = rx - rax, ry - ray
            arm_n = armx * ny - army * nx  # (r_k − A) × n
            vx, vy = vox - w * rpy, voy + w * rpx
            un = (current_at(level - ry, water.depth, water.speed) - vx) * nx - vy * ny
            fd = drag_per_length(rho, p[WP_CD], p[WP_WIDTH], un) * ds * wet
            comp[m, 0, 0] += fd * nx
            comp[m, 0, 1] += fd * ny
            comp[m, 0, 2] += fd * arm_n
            mk = added_mass_per_length(rho, 1.0, p[WP_CAA]) * ds * wet
            a0n = (ao[2 * f] - w * w * rpx) * nx + (ao[2 * f + 1] - w * w * rpy) * ny
            comp[m, 1, 0] -= mk * a0n * nx
            comp[m, 1, 1] -= mk * a0n * ny
            comp[m, 1, 2] -= mk * a0n * arm_n
            for col in range(g.n_q):
                jn = nx * jo[2 * f, col] + ny * jo[2 * f + 1, col]
                if col == ith:
                    jn += -nx * rpy + ny * rpx
                cm[3 * m, col] += mk * nx * jn
                cm[3 * m + 1, col] += mk * ny * jn
                cm[3 * m + 2, col] += mk * arm_n * jn
        if p[WP_VOLUME] > 0.0:
            bax, bay = p[WP_CBX] - 0.5 * dxb, p[WP_CBY] - 0.5 * dyb  # the buoyancy line's ends
            za = oy + s * bax + c * bay
            zb = oy + s * (bax + dxb) + c * (bay + dyb)
            s0, s1 = wet_part(za, zb, level)
            if s1 > s0:
                sc = 0.5 * (s0 + s1)
                cx = ox + c * (bax + sc * dxb) - s * (bay + sc * dyb)
                fb = rho * grav * p[WP_VOLUME] * (s1 - s0)
                comp[m, 2, 1] += fb
                comp[m, 2, 2] += (cx - rax) * fb
        i = 1 + g.n_cyl + water.mint[m, WI_SLOT]
        for a in range(3):
            out[i + a] += comp[m, 0, a] + comp[m, 1, a] + comp[m, 2, a]
    return out, cm, comp


@kernel
def add_added_mass(g, mm, b, cm, water):
    """Eq W4: M += B·C over the members' channels, in place (C from :func:`water_loads`)."""
    for m in range(water.mint.shape[0]):
        i = 1 + g.n_cyl + water.mint[m, WI_SLOT]
        for a in range(3):
            for r in range(g.n_q):
                br = b[r, i + a]
                if br != 0.0:
                    for col in range(g.n_q):
                        mm[r, col] += br * cm[3 * m + a, col]


@kernel
def complete_inertia(g, cm, du, water, lam, comp):
    """The added-mass forces' part in the solved u': λ_water −= C·u' and the inertia
    component with it, in place."""
    for m in range(water.mint.shape[0]):
        i = 1 + g.n_cyl + water.mint[m, WI_SLOT]
        for a in range(3):
            acc = 0.0
            for col in range(g.n_q):
                acc += cm[3 * m + a, col] * du[col]
            lam[i + a] -= acc
            comp[m, 1, a] -= acc
