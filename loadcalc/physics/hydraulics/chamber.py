"""Cylinder chambers: areas, volumes, pressure rates ([W] eqs 17–18), force (19), stiffness
([H] 13). The volume, rate and force kernels are what the compiled right-hand side calls
(numba-compiled when present).

Sign conventions: rod velocity v > 0 extends the cylinder; Q_pis is the flow INTO the piston
chamber, Q_rod the flow OUT of the rod chamber (the reading of eq 17 in docs/nomenclature.md).
Units: m, m², m³, m/s, m³/s, Pa, N.
"""

from __future__ import annotations

import math

from loadcalc.core.jit import kernel


def piston_area(bore: float) -> float:
    """Piston-side area π·D²/4 [m²]."""
    return math.pi * bore**2 / 4.0


def rod_side_area(bore: float, rod_diameter: float) -> float:
    """Annulus area π·(D² − d²)/4 [m²]."""
    return math.pi * (bore**2 - rod_diameter**2) / 4.0


@kernel
def piston_volume(stroke: float, a_pis: float, dead: float) -> float:
    """Piston-chamber oil volume A_pis·stroke + V_dead [m³], stroke = L − L_min [m].

    V_dead is the chamber at full retraction plus hoses and pipes. Beyond the stroke end (the
    piston pressed into its stop by the contact's small penetration, or a wild solver trial
    state) the volume is held at least ½·V_dead, so it stays positive."""
    return max(a_pis * stroke + dead, 0.5 * dead)


@kernel
def rod_volume(stroke: float, stroke_max: float, a_rod: float, dead: float) -> float:
    """Rod-chamber oil volume A_rod·(stroke_max − stroke) + V_dead [m³] (at least ½·V_dead)."""
    return max(a_rod * (stroke_max - stroke) + dead, 0.5 * dead)


@kernel
def piston_pressure_rate(beta: float, q_in: float, a_pis: float, velocity: float, volume: float):
    """dP_pis/dt = β·(Q_pis − A_pis·v)/Vol_pis [Pa/s], [W] eq (18)."""
    return beta * (q_in - a_pis * velocity) / volume


@kernel
def rod_pressure_rate(beta: float, q_out: float, a_rod: float, velocity: float, volume: float):
    """dP_rod/dt = β·(A_rod·v − Q_rod)/Vol_rod [Pa/s], [W] eq (17) (sign read as in
    docs/nomenclature.md: Q_rod leaves the chamber)."""
    return beta * (a_rod * velocity - q_out) / volume


@kernel
def cylinder_force(p_pis: float, p_rod: float, a_pis: float, a_rod: float) -> float:
    """Hydraulic axial force A_pis·P_pis − A_rod·P_rod [N], [W] eq (19) (areas of all the
    function's cylinders together)."""
    return a_pis * p_pis - a_rod * p_rod


def chamber_stiffness(beta: float, area: float, volume):
    """Oil-column spring rate β·A²/V of one closed chamber [N/m], [H] eqs (11)–(13)."""
    return beta * area**2 / volume
