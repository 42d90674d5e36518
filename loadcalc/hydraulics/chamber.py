"""Cylinder chambers: volumes, pressure rates ([W] eqs 17–18), force (19), stiffness ([H] 13).

Sign conventions: rod velocity v > 0 extends the cylinder; Q_pis is the flow INTO the piston
chamber, Q_rod the flow OUT of the rod chamber (MODEL.md §3 reading of eq 17).
"""

from __future__ import annotations

import numpy as np


def piston_area(bore: float) -> float:
    """Piston-side area π·D²/4 [m²]."""
    return np.pi * bore**2 / 4.0


def rod_side_area(bore: float, rod_diameter: float) -> float:
    """Annulus area π·(D² − d²)/4 [m²]."""
    return np.pi * (bore**2 - rod_diameter**2) / 4.0


def chamber_volumes(stroke, stroke_max: float, a_pis: float, a_rod: float, dead_pis, dead_rod):
    """Piston and rod chamber oil volumes [m³] at ``stroke`` = L − L_min [m].

    Each includes its dead volume (the chamber at its own end of stroke plus hoses and pipes
    to the valve) [m³].
    """
    stroke = np.asarray(stroke, dtype=float)
    return a_pis * stroke + dead_pis, a_rod * (stroke_max - stroke) + dead_rod


def piston_pressure_rate(beta: float, q_in, a_pis: float, velocity, volume):
    """dP_pis/dt = β·(Q_pis − A_pis·v)/Vol_pis [Pa/s], [W] eq (18)."""
    return beta * (q_in - a_pis * velocity) / volume


def rod_pressure_rate(beta: float, q_out, a_rod: float, velocity, volume):
    """dP_rod/dt = β·(A_rod·v − Q_rod)/Vol_rod [Pa/s], [W] eq (17) (sign read per MODEL.md)."""
    return beta * (a_rod * velocity - q_out) / volume


def cylinder_force(p_pis, p_rod, a_pis: float, a_rod: float, count: int = 1):
    """Axial force A_pis·P_pis − A_rod·P_rod of ``count`` cylinders [N], [W] eq (19)."""
    return count * (a_pis * np.asarray(p_pis) - a_rod * np.asarray(p_rod))


def chamber_stiffness(beta: float, area: float, volume):
    """Oil-column spring rate β·A²/V of one closed chamber [N/m], [H] eqs (11)–(13)."""
    return beta * area**2 / np.asarray(volume)
