"""Turbulent orifice flow, [W] eqs (15)–(16), with a laminar band near zero pressure drop.

    Q = C · A · sqrt(2·|Δp| / ρ) · sign(Δp)                        (|Δp| ≥ p_lam)

The square root has infinite slope at Δp = 0, which stalls stiff integrators (MODEL.md §3).
Inside the band |Δp| < p_lam it is replaced by the odd cubic

    sqrt(|Δp|)·sign(Δp)  →  sqrt(p_lam) · x·(5 − x²)/4,      x = Δp / p_lam,

which matches the square root's value and slope at |Δp| = p_lam (C¹), is monotone, and has the
finite slope 5/(4·sqrt(p_lam)) at zero — a laminar (linear) orifice for small drops, as real
spool valves behave at low Reynolds number.
"""

from __future__ import annotations

import numpy as np


def signed_sqrt(dp, p_laminar: float):
    """sign(Δp)·sqrt(|Δp|) [Pa^½], regularised below ``p_laminar`` [Pa] (C¹ cubic)."""
    dp = np.asarray(dp, dtype=float)
    x = dp / p_laminar
    inside = np.sqrt(p_laminar) * x * (5.0 - x * x) / 4.0
    outside = np.sign(dp) * np.sqrt(np.abs(dp))
    return np.where(np.abs(x) < 1.0, inside, outside)


def orifice_flow(area, discharge_coefficient, dp, density: float, p_laminar: float):
    """Volume flow [m³/s] through an orifice of ``area`` [m²] under drop ``dp`` [Pa] ([W] 15).

    Positive ``dp`` drives positive flow; ``density`` [kg/m³] of the oil.
    """
    return (
        np.asarray(area)
        * discharge_coefficient
        * np.sqrt(2.0 / density)
        * signed_sqrt(dp, p_laminar)
    )
