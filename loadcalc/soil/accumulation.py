"""Soil inertia and payload accumulation, [W] eqs (20)–(22) and (39)–(44).

The paper steps (42)–(44) with a fixed Δt; loadcalc integrates their continuous forms with the
mechanics (MODEL.md §4 reading): χ (travel along the pile surface), d (depth normal to it)
and A (swept area) are states with

    dχ/dt = v_P3·DP1 + V_FWD·cos θ                       ([W] 43 / Δt)
    dd/dt = V_FWD·sin θ − v_P3·DP2                       ([W] 44 / Δt)
    dA/dt = d·dχ/dt − d/dt(½·d²·cot ρ)                   ([W] 42 / Δt)

so that A is the area swept by the cutting edge minus the current wedge triangle ½·d²·cot ρ,
which stays separate until rollback. Units: m, m/s, rad, m², kg/m³, N.
"""

from __future__ import annotations

import numpy as np


def cut_soil_speed(speed, beta, rho):
    """Speed of the cut soil V′ = V/(cos β·(1 + tan β·cot ρ)) [m/s], [W] eqs (20)–(21)."""
    return speed / (np.cos(beta) * (1.0 + np.tan(beta) / np.tan(rho)))


def soil_inertia_force(gamma, speed, d, w, beta, rho):
    """Force accelerating the accumulating soil γ·V²·d·w/(cos β·(1 + tan β·cot ρ)) [N], (22)."""
    return gamma * speed**2 * d * w / (np.cos(beta) * (1.0 + np.tan(beta) / np.tan(rho)))


def swept_area_rate(chi_rate, d, d_rate, rho, rho_rate):
    """dA/dt [m²/s]: swept area rate, the continuous form of [W] eq (42)."""
    cot = 1.0 / np.tan(rho)
    wedge_rate = d * d_rate * cot - 0.5 * d**2 * rho_rate / np.sin(rho) ** 2
    return chi_rate * d - wedge_rate


def accumulated_mass(gamma, w, area):
    """M_accum = γ·w·ΣA [kg], [W] eq (41)."""
    return gamma * w * area
