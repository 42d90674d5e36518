"""Turbulent orifice flow, [W] eqs (15)–(16), with a laminar band near zero pressure drop.

    Q = C · A · sqrt(2·|Δp| / ρ) · sign(Δp)                        (|Δp| ≥ p_lam)

The square root has infinite slope at Δp = 0, which stalls stiff integrators.
Inside the band |Δp| < p_lam it is replaced by the odd cubic

    sqrt(|Δp|)·sign(Δp)  →  sqrt(p_lam) · x·(5 − x²)/4,      x = Δp / p_lam,

which matches the square root's value and slope at |Δp| = p_lam (C¹), is monotone, and has the
finite slope 5/(4·sqrt(p_lam)) at zero — a laminar (linear) orifice for small drops, as real
spool valves behave at low Reynolds number. Scalar functions (compiled by numba when present).
"""

from __future__ import annotations

import math

from loadcalc.core.jit import kernel


@kernel
def signed_sqrt(dp: float, p_laminar: float) -> float:
    """sign(Δp)·sqrt(|Δp|) [Pa^½], regularised below ``p_laminar`` [Pa] (C¹ cubic)."""
    x = dp / p_laminar
    if abs(x) < 1.0:
        return math.sqrt(p_laminar) * x * (5.0 - x * x) / 4.0
    return math.copysign(math.sqrt(abs(dp)), dp)


@kernel
def orifice_flow(area: float, cd: float, dp: float, density: float, p_laminar: float) -> float:
    """Volume flow [m³/s] through ``area`` [m²] with discharge coefficient ``cd`` under the
    drop ``dp`` [Pa] (positive drives positive flow), oil ``density`` [kg/m³]; [W] eq (15)."""
    return area * cd * math.sqrt(2.0 / density) * signed_sqrt(dp, p_laminar)


@kernel
def series_area(area: float, throttle: float) -> float:
    """Area [m²] of an orifice ``area`` in series with a throttle of inverse area g [1/m²]
    (same discharge coefficient): the same flow passes both, the drops add, so
    1/A² = 1/A_v² + g², A = A_v/sqrt(1 + (A_v·g)²)."""
    return area / math.sqrt(1.0 + (area * throttle) ** 2)
