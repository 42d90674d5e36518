"""Hydraulic pure functions against closed forms: orifice flow, chamber stiffness."""

from __future__ import annotations

import numpy as np

from loadcalc.physics.hydraulics.chamber import (
    chamber_stiffness,
    piston_area,
    piston_pressure_rate,
    piston_volume,
)
from loadcalc.physics.hydraulics.orifice import orifice_flow, signed_sqrt


def test_orifice_flow_is_the_turbulent_law_outside_the_band():
    """Q = C·A·sqrt(2Δp/ρ) exactly for |Δp| ≥ p_lam ([W] 15): 1 mm² at 0.65, 10 MPa, 900 kg/m³
    gives 0.65e-6·sqrt(2e7/900) = 9.6896e-5 m³/s."""
    q = [orifice_flow(1e-6, 0.65, dp, 900.0, 1e5) for dp in (10e6, -10e6)]
    expected = 0.65e-6 * np.sqrt(2 * 10e6 / 900.0)
    assert np.allclose(q, [expected, -expected], rtol=1e-14)
    assert abs(expected - 9.6896e-5) < 1e-9


def test_laminar_band_is_continuous_monotone_and_finite_slope():
    """The regularised root matches sqrt in value and slope at the band edge (C¹), is odd and
    monotone, and its slope at zero is 5/(4·sqrt(p_lam)), not infinite."""
    p_lam = 2e5
    eps = 1e-3
    for edge in (p_lam, -p_lam):
        inside, outside = signed_sqrt(edge * (1 - 1e-12), p_lam), np.sign(edge) * np.sqrt(p_lam)
        assert abs(inside - outside) < 1e-6
    slope_in = (signed_sqrt(p_lam * (1 - 1e-6), p_lam) - signed_sqrt(p_lam * (1 - 2e-6), p_lam)) / (
        p_lam * 1e-6
    )
    assert abs(slope_in - 0.5 / np.sqrt(p_lam)) < 1e-5 / np.sqrt(p_lam)
    x = np.linspace(-3 * p_lam, 3 * p_lam, 2001)
    y = np.array([signed_sqrt(v, p_lam) for v in x])
    assert np.all(np.diff(y) > 0)
    assert np.allclose(y, [-signed_sqrt(-v, p_lam) for v in x])
    slope0 = (signed_sqrt(eps, p_lam) - signed_sqrt(-eps, p_lam)) / (2 * eps)
    assert abs(slope0 - 1.25 / np.sqrt(p_lam)) < 1e-9


def test_closed_chamber_stiffness_is_beta_a_squared_over_v():
    """Linearising eq (18) with no flow: dF/dx = −A·dP/dx = β·A²/V, hose volume included
    ([H] eq 13); a 125 mm bore, 0.4 m stroke, 1 L dead+hose volume, β = 2 GPa."""
    beta, a = 2e9, piston_area(0.125)
    dead = 1e-3
    stroke = 0.4
    v_pis = piston_volume(stroke, a, dead)  # the kernel the compiled right-hand side calls
    retraction = -1e-3  # m/s: the piston moves in and compresses the closed column
    dp_dt = piston_pressure_rate(beta, 0.0, a, retraction, v_pis)  # [W] eq (18), Q = 0
    k_numeric = a * dp_dt / abs(retraction)  # dF/dx = A·(dP/dt)/|v|
    assert np.isclose(k_numeric, chamber_stiffness(beta, a, v_pis), rtol=1e-12)
    assert np.isclose(chamber_stiffness(beta, a, v_pis), beta * a**2 / (a * stroke + dead))
