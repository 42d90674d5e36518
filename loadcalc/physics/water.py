"""Water loads on a slender member by strip theory (docs/water.md), as HydroDyn applies them to
the strips of its slender members (Jonkman et al., OpenFAST HydroDyn; Morison, O'Brien, Johnson
& Schaaf, Petroleum Transactions AIME 189 (1950) 149–157; [H] eq 15). Per unit length of the
line, with u_n the water's velocity relative to the strip across the line [m/s]:

    drag           f_D = ½·ρ·C_D·D·|u_n|·u_n                 [N/m]   (eq W1)
    added mass     f_A = −ρ·C_A·A·a_n                        [N/m]   (eq W2)
    buoyancy       F_B = ρ·g·V_wet, up, at the wet centre    [N]     (eq W3)

a_n the strip's acceleration across the line. In still water or a steady current the water's
own acceleration is zero, so the Froude–Krylov force is the hydrostatic pressure's, the
buoyancy. Scalar kernels (compiled by numba when present).
"""

from __future__ import annotations

import numpy as np

from loadcalc.core.jit import kernel


@kernel
def submerged_fraction(z_a: float, z_b: float, level: float) -> float:
    """The fraction of the straight segment from height z_a to z_b [m] below the water
    ``level`` [m] (0 … 1): exact for a line, continuous as it crosses the surface unless it
    lies level (then 0 or 1)."""
    lo, hi = min(z_a, z_b), max(z_a, z_b)
    if hi <= level:
        return 1.0
    if lo >= level:
        return 0.0
    return (level - lo) / (hi - lo)


@kernel
def wet_part(z_a: float, z_b: float, level: float) -> tuple[float, float]:
    """Where the part of the segment A→B below ``level`` lies along it: (s0, s1), the
    fractions of the way from A to B at its two ends [-] (s0 = s1 when it is dry)."""
    f = submerged_fraction(z_a, z_b, level)
    if f >= 1.0:
        return 0.0, 1.0
    if f <= 0.0:
        return 0.0, 0.0
    if z_a < z_b:  # A is the deeper end
        return 0.0, f
    return 1.0 - f, 1.0


@kernel
def drag_per_length(density: float, cd: float, width: float, speed: float) -> float:
    """Eq W1: ½·ρ·C_D·D·|u_n|·u_n [N/m] for the relative speed u_n across the line [m/s]
    (along u_n: the water drags the strip with it)."""
    return 0.5 * density * cd * width * abs(speed) * speed


@kernel
def added_mass_per_length(density: float, ca: float, area: float) -> float:
    """Eq W2: ρ·C_A·A [kg/m], the water moved with a strip accelerating across its line."""
    return density * ca * area


@kernel
def current_at(depth: float, depths: np.ndarray, speeds: np.ndarray) -> float:
    """The current's speed [m/s] at ``depth`` below the still water level [m], linear in the
    table and held beyond its ends; 0 above the surface (depth < 0) or without a table."""
    if depth < 0.0 or depths.shape[0] == 0:
        return 0.0
    return np.interp(depth, depths, speeds)
