"""Cutting forces on a blade in a seabed, after Miedema's generic two-dimensional cutting model
(S.A. Miedema, *The Delft Sand, Clay & Rock Cutting Model*, IOS Press / Delft University Press,
open access, ch. 3 "The General Cutting Process"; [H] cites Miedema 1987 for sand and 1992/1997
for clay), and the specific-energy analogy for loose or blasted rock ([H] eq 14). SI units:
N, m, Pa, rad.

The layer of thickness h_i cut by a blade of height h_b at blade angle α (between the blade and
the cut surface behind it) shears off along a plane at angle β. On the layer act the grain
force K1 on the shear plane (at φ to its normal), K2 on the blade (at δ to its normal), the
pore-pressure forces W1, W2 on the two faces, its weight G, its inertia I, the cohesion C along
the shear plane and the adhesion A along the blade. Their equilibrium gives (eqs M1–M3)

    K2  = (W2·sin(α+β+φ) + W1·sin φ + G·sin(β+φ) + I·cos φ + C·cos φ − A·cos(α+β+φ))
          / sin(α+β+δ+φ)                                                        (M1)
    F_h = −W2·sin α + K2·sin(α+δ) + A·cos α                                     (M2)
    F_v = −W2·cos α + K2·cos(α+δ) − A·sin α                                     (M3)

F_h the force on the blade against its motion, F_v the force on it towards the soil below the
cut (positive: the blade is pulled in). β is the shear angle of least cutting force (least
work, as Miedema takes it): :func:`shear_angle`. The materials (docs/cutting.md):

- water-saturated sand in the fully cavitating limit: the pore water in the shear zone is at
  its vapour pressure, an under-pressure p_c = ρ_w·g·(z + 10) at water depth z (10 m: the
  atmosphere's head), so W1 = p_c·h_i·w / sin β, W2 = p_c·h_b·w / sin α; the submerged weight
  and the inertia of the layer are kept (eq M4);
- clay of the flow type, undrained (φ = δ = 0): C = c·h_i·w / sin β, A = a·h_b·w / sin α (M5);
- rock or loose material by specific energy: F_h = E·h_i·w along the cut, F_v = 0 (M6, [H] 14).

Scalar kernels (compiled by numba when present).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from loadcalc.core.jit import kernel

ATMOSPHERE_HEAD = 10.0  # [m] of water: the pressure the pore water can fall by beyond its depth
GOLDEN = 0.3819660112501051  # 2 − φ_golden
SAND, CLAY, ROCK = 0.0, 1.0, 2.0  # LayerSoil.kind


class LayerSoil(NamedTuple):
    """What the layer is made of, for one cut (the kernels build one per call)."""

    kind: float  # SAND (fully cavitating), CLAY (flow type) or ROCK (specific energy)
    phi: float  # internal friction angle φ [rad] (clay: 0)
    delta: float  # soil–blade friction angle δ [rad] (clay: 0)
    strength: float  # sand: the cavitation under-pressure p_c; clay: cohesion c; rock: E [Pa]
    adhesion: float  # clay: adhesion a [Pa]
    weight: float  # the layer's submerged unit weight γ' [N/m³]
    momentum: float  # ρ_s·v_c² [Pa]: the layer's momentum flux turning onto the blade


@kernel
def generic_forces(
    alpha: float,
    beta: float,
    phi: float,
    delta: float,
    w1: float,
    w2: float,
    g: float,
    inertia: float,
    c: float,
    a: float,
) -> tuple[float, float]:
    """Eqs M1–M3: (F_h, F_v) [N] on the blade from the forces on the layer [N]."""
    k2 = (
        w2 * math.sin(alpha + beta + phi)
        + w1 * math.sin(phi)
        + g * math.sin(beta + phi)
        + (inertia + c) * math.cos(phi)
        - a * math.cos(alpha + beta + phi)
    ) / math.sin(alpha + beta + delta + phi)
    fh = -w2 * math.sin(alpha) + k2 * math.sin(alpha + delta) + a * math.cos(alpha)
    fv = -w2 * math.cos(alpha) + k2 * math.cos(alpha + delta) - a * math.sin(alpha)
    return fh, fv


@kernel
def layer_forces(
    beta: float, alpha: float, hi: float, hb: float, width: float, soil
) -> tuple[float, float, float, float, float, float]:
    """The forces on the layer at shear angle β [N]: (W1, W2, G, I, C, A) of eqs M4–M5 for a
    :class:`LayerSoil`: sand fully cavitating (W1, W2 from the under-pressure p_c), clay (C, A
    from c and a). G = γ'·w·h_i²·(cot β + cot α)/2, the layer between the shear plane and the
    blade below the cut surface; I = ρ·v_c²·w·h_i·sin α / sin(α + β), the momentum the layer
    gains turning onto the blade."""
    p, a = soil.strength, soil.adhesion
    sb, sa = math.sin(beta), math.sin(alpha)
    g = soil.weight * width * hi * hi * (math.cos(beta) / sb + math.cos(alpha) / sa) / 2.0
    inertia = soil.momentum * width * hi * sa / math.sin(alpha + beta)
    if soil.kind == SAND:
        return p * hi * width / sb, p * hb * width / sa, g, inertia, 0.0, 0.0
    return 0.0, 0.0, g, inertia, p * hi * width / sb, a * hb * width / sa


@kernel
def horizontal_force(beta: float, alpha: float, hi: float, hb: float, width: float, soil) -> float:
    """F_h [N] at shear angle β (eq M2 with the layer forces of :func:`layer_forces`)."""
    w1, w2, g, inertia, c, a = layer_forces(beta, alpha, hi, hb, width, soil)
    return generic_forces(alpha, beta, soil.phi, soil.delta, w1, w2, g, inertia, c, a)[0]


@kernel
def shear_angle(alpha: float, hi: float, hb: float, width: float, soil) -> float:
    """The shear angle β [rad] of least F_h, by golden-section search over the admissible
    (0, π − α − δ − φ) (where the denominator of M1 stays positive), to 1e-10 rad: F_h is
    stationary there, so its error is of second order."""
    lo, hi_b = 1e-3, math.pi - alpha - soil.phi - soil.delta - 1e-3
    x1 = lo + GOLDEN * (hi_b - lo)
    x2 = hi_b - GOLDEN * (hi_b - lo)
    f1 = horizontal_force(x1, alpha, hi, hb, width, soil)
    f2 = horizontal_force(x2, alpha, hi, hb, width, soil)
    while hi_b - lo > 1e-10:
        if f1 < f2:
            hi_b, x2, f2 = x2, x1, f1
            x1 = lo + GOLDEN * (hi_b - lo)
            f1 = horizontal_force(x1, alpha, hi, hb, width, soil)
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = hi_b - GOLDEN * (hi_b - lo)
            f2 = horizontal_force(x2, alpha, hi, hb, width, soil)
    return 0.5 * (lo + hi_b)


@kernel
def cutting_forces(
    alpha: float, hi: float, hb: float, width: float, soil
) -> tuple[float, float, float]:
    """(F_h, F_v, β) [N, N, rad] of a cut of thickness ``hi`` [m] with a blade of height ``hb``
    and ``width`` [m] at blade angle ``alpha`` [rad] (eqs M1–M5, β of least F_h) in a
    :class:`LayerSoil`; rock by specific energy (M6: F_h = E·h_i·w, F_v = 0, β undefined: 0)."""
    if hi <= 0.0:
        return 0.0, 0.0, 0.0
    if soil.kind == ROCK:
        return soil.strength * hi * width, 0.0, 0.0
    beta = shear_angle(alpha, hi, hb, width, soil)
    w1, w2, g, inertia, c, a = layer_forces(beta, alpha, hi, hb, width, soil)
    fh, fv = generic_forces(alpha, beta, soil.phi, soil.delta, w1, w2, g, inertia, c, a)
    return fh, fv, beta


@kernel
def wetted_blade_height(hi: float, hb: float, alpha: float) -> float:
    """The blade height the layer acts on [m]: the layer's thickness measured along the blade,
    h_i / sin α, at most the blade's h_b. Miedema takes the whole blade height; a layer that
    thins to nothing (the edge leaving the bed) then keeps its adhesion and its pore-pressure
    force on the blade, a jump as the edge leaves; this makes every force vanish with h_i."""
    return min(hb, hi / math.sin(alpha))


@kernel
def cavitation_pressure(density: float, gravity: float, depth: float) -> float:
    """p_c = ρ_w·g·(z + 10) [Pa]: how far the pore water at water depth z [m] can fall below
    its hydrostatic pressure before it boils (eq M4)."""
    return density * gravity * (max(depth, 0.0) + ATMOSPHERE_HEAD)
