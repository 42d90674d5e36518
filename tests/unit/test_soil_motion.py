"""Vehicle speed and payload accumulation (wedge capped by the floor, payload never
decreasing) against closed forms."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from loadcalc.physics.soil.accumulation import payload_rate, wedge_area, wedge_area_rate
from loadcalc.physics.soil.vehicle import forward_speed, horizontal_load, rimpull_max


def test_rimpull_speed_relation():
    """[W] (33)–(35): a 17 t machine with μ_d = 0.6 has 100.06 kN rimpull; half of it as
    horizontal load halves the first-gear speed; more than all of it stops the machine. H is
    the horizontal part of the force on the bucket: F_H along the edge, F_V into the floor."""
    r = rimpull_max(17000.0, 0.6)
    assert np.isclose(r, 9.81 * 0.6 * 17000.0)
    h = horizontal_load(0.0, 0.5 * r, 0.0)
    assert np.isclose(forward_speed(2.0, h, r), 1.0)
    assert forward_speed(2.0, 1.5 * r, r) == 0.0
    alpha = np.radians(20.0)  # lip raised 20°: F_V presses the floor down and back
    f_h, f_v = 30e3, 10e3
    force = -f_h * np.array([np.cos(alpha), np.sin(alpha)]) - f_v * np.array(
        [-np.sin(alpha), np.cos(alpha)]
    )
    assert np.isclose(horizontal_load(f_v, f_h, alpha), -force[0], rtol=1e-12)


def _payload_along(v, s, rho, floor, t_end):
    """P(t_end) for an edge entering the pile on a straight line: travel χ = v·t along the
    surface, depth d = s·t, rake fixed; the kernel's rates integrated."""

    def rhs(t, _y):
        d = s * t
        return [payload_rate(v, d, wedge_area_rate(d, s, rho, 0.0, floor))]

    sol = solve_ivp(rhs, (1e-12, t_end), [0.0], rtol=1e-12, atol=1e-14, max_step=t_end / 200)
    return sol.y[0, -1]


def test_payload_of_a_straight_edge_path():
    """Below the floor cap the payload is the triangle under the path, ½·v·s·T², less the
    current wedge ½·d²·cot ρ ([W] 41–42); once d > L_floor·sin ρ (at t_c) the wedge stops
    growing and all the edge sweeps, v·s·t, is payload (closed forms, 1e-9)."""
    v, s, rho, floor = 0.4, 0.15, np.radians(35.0), 1.1
    t_end = 2.0  # d = 0.3 m < L·sin ρ = 0.63 m
    d = s * t_end
    expected = 0.5 * v * s * t_end**2 - 0.5 * d**2 / np.tan(rho)
    assert np.isclose(_payload_along(v, s, rho, floor, t_end), expected, rtol=1e-9)
    assert np.isclose(wedge_area(d, rho, floor), 0.5 * d**2 / np.tan(rho), rtol=1e-12)
    t_c, t_end = floor * np.sin(rho) / s, 6.0
    at_cap = 0.5 * v * s * t_c**2 - 0.5 * (s * t_c) ** 2 / np.tan(rho)
    expected = at_cap + 0.5 * v * s * (t_end**2 - t_c**2)
    assert np.isclose(_payload_along(v, s, rho, floor, t_end), expected, rtol=1e-9)
    assert np.isclose(wedge_area(s * t_end, rho, floor), 0.25 * floor**2 * np.sin(2 * rho))


def test_payload_never_decreases():
    """An edge plunging faster than it sweeps (v < s·cot ρ) grows the wedge from the pile and
    leaves the payload at zero; an edge moving back out sweeps nothing into the bucket."""
    s, rho, floor = 0.3, np.radians(35.0), 1.1
    assert _payload_along(0.2, s, rho, floor, 1.5) == 0.0  # 0.2 < 0.3·cot 35° = 0.43
    assert payload_rate(-0.5, 0.4, 0.0) == 0.0
    assert payload_rate(0.5, 0.4, 0.1) == 0.5 * 0.4 - 0.1
