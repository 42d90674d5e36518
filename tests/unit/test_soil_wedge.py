"""Soil-wedge factors against closed-form earth pressure theory, the admissible-β rule on
[W] Table 1 angles, and Bekker's pressure by hand."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.physics.soil.bekker import bekker_pressure, penetration_force
from loadcalc.physics.soil.wedge import (
    admissible_limit,
    critical_beta,
    n_cohesion,
    n_gamma,
)

PHI = np.radians([15.0, 25.0, 29.0, 35.0, 42.0])


def test_rankine_passive_limit():
    """Vertical smooth tool in level ground (ρ = 90°, θ = 0, δ = 0): the minimised N_γ is
    Rankine's K_p/2 and N_C at that β is 2·√K_p, K_p = tan²(45° + φ/2) (to 1e-9)."""
    rho, delta, theta = np.pi / 2, 0.0, 0.0
    beta, degenerate = critical_beta(rho, PHI, delta, theta)
    kp = np.tan(np.pi / 4 + PHI / 2) ** 2
    assert not np.any(degenerate)
    assert np.allclose(beta, np.pi / 4 - PHI / 2, atol=1e-6)
    assert np.allclose(n_gamma(beta, rho, PHI, delta, theta), kp / 2, rtol=1e-9)
    assert np.allclose(n_cohesion(beta, rho, PHI, delta), 2 * np.sqrt(kp), rtol=1e-9)


@pytest.mark.parametrize("delta_over_phi", [1 / 3, 1 / 2, 2 / 3])
def test_coulomb_passive_with_wall_friction(delta_over_phi):
    """Vertical rough tool, level ground: the minimised N_γ equals Coulomb's passive K_p/2,
    K_p = cos²φ / (cos δ·(1 − √(sin(φ+δ)·sin φ / cos δ))²) (planar failure surface; 1e-9)."""
    delta = delta_over_phi * PHI
    beta, _ = critical_beta(np.pi / 2, PHI, delta, 0.0)
    kp = np.cos(PHI) ** 2 / (
        np.cos(delta) * (1 - np.sqrt(np.sin(PHI + delta) * np.sin(PHI) / np.cos(delta))) ** 2
    )
    assert np.allclose(n_gamma(beta, np.pi / 2, PHI, delta, 0.0), kp / 2, rtol=1e-9)


def test_admissible_rule_on_table1_angles():
    """[W] Table 1: θ 37.5°, φ 29°, δ 17.5°. At ρ = 45° the admissible minimum is interior
    (β ≈ 54.5°, N_γ ≈ 1.313, a scan of β agrees); at ρ = 10° N_γ has no interior minimum:
    the plain minimiser runs to β = 180° − φ − θ where N_γ → 0, and critical_beta flags it."""
    phi, delta, theta = np.radians([29.0, 17.5, 37.5])
    rho = np.radians(45.0)
    beta, degenerate = critical_beta(rho, phi, delta, theta)
    scan = np.linspace(1e-3, admissible_limit(rho, phi, delta, theta) - 1e-4, 200001)
    k = np.argmin(n_gamma(scan, rho, phi, delta, theta))
    assert not degenerate
    assert abs(beta - scan[k]) < 1e-4
    assert abs(n_gamma(beta, rho, phi, delta, theta) - 1.3131) < 1e-3

    shallow = np.radians(10.0)
    limit = admissible_limit(shallow, phi, delta, theta)
    assert np.isclose(limit, np.pi - phi - theta)  # the weight term, not D, bounds β
    beta_s, degenerate_s = critical_beta(shallow, phi, delta, theta)
    assert degenerate_s
    assert n_gamma(beta_s, shallow, phi, delta, theta) < 0.01


def test_bekker_pressure_by_hand():
    """Table 1 sandy loam (n 0.7, k_c 5.27 kN/m^1.7, k_φ 1515.04 kN/m^2.7), b = 12.5 mm (half a
    25 mm edge), z = 0.1 m: p = (5270/0.0125 + 1515040)·0.1^0.7 = 386.4 kPa; P = p·b·w."""
    p = bekker_pressure(5270.0, 1515040.0, 0.7, 0.0125, 0.1)
    assert abs(p - (421600.0 + 1515040.0) * 0.1**0.7) < 1e-6
    assert abs(p - 386.41e3) < 10.0
    assert np.isclose(penetration_force(5270.0, 1515040.0, 0.7, 0.0125, 0.1, 2.9), p * 0.0125 * 2.9)
