"""Vehicle speed, soil inertia and payload accumulation against closed forms."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from loadcalc.soil.accumulation import (
    accumulated_mass,
    cut_soil_speed,
    soil_inertia_force,
    swept_area_rate,
)
from loadcalc.soil.vehicle import forward_speed, horizontal_load, rimpull_max


def test_rimpull_speed_relation():
    """[W] (33)–(35): a 17 t machine with μ_d = 0.6 has 100.06 kN rimpull; half of it as
    horizontal load halves the first-gear speed; more than all of it stops the machine."""
    r = rimpull_max(17000.0, 0.6)
    assert np.isclose(r, 9.81 * 0.6 * 17000.0)
    h = horizontal_load(0.0, 0.5 * r, 0.0)
    assert np.isclose(forward_speed(2.0, h, r), 1.0)
    assert forward_speed(2.0, 1.5 * r, r) == 0.0
    assert np.isclose(horizontal_load(10.0, 0.0, np.pi / 2), 10.0)


def test_swept_mass_of_a_straight_edge_path():
    """The edge runs into the pile on a straight line (travel χ = v·t, depth d = s·t, rake
    fixed): integrating dA/dt gives the triangle under the path, ½·v·s·T², minus the current
    wedge ½·d²·cot ρ; the swept mass is γ·w times that area (1e-9)."""
    v, s, rho, gamma, w, t_end = 0.4, 0.15, np.radians(35.0), 1400.0, 2.9, 2.0

    def rhs(t, y):
        return [swept_area_rate(v, s * t, s, rho, 0.0)]

    sol = solve_ivp(rhs, (0.0, t_end), [0.0], rtol=1e-12, atol=1e-14)
    d = s * t_end
    area = 0.5 * v * s * t_end**2 - 0.5 * d**2 / np.tan(rho)
    assert np.isclose(sol.y[0, -1], area, rtol=1e-9)
    assert np.isclose(accumulated_mass(gamma, w, sol.y[0, -1]), gamma * w * area, rtol=1e-9)


def test_soil_inertia_is_mass_flow_times_cut_speed():
    """(22) is the momentum flux: mass flow γ·V·d·w times the cut-soil speed V′ of (20)–(21)."""
    gamma, v, d, w = 1400.0, 0.5, 0.3, 2.9
    beta, rho = np.radians(40.0), np.radians(50.0)
    flux = gamma * v * d * w * cut_soil_speed(v, beta, rho)
    assert np.isclose(soil_inertia_force(gamma, v, d, w, beta, rho), flux, rtol=1e-12)
