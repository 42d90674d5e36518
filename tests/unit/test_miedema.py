"""Miedema's generic cutting equations (loadcalc.physics.soil.miedema, docs/cutting.md) against
closed forms nobody here wrote: Coulomb's passive earth pressure with wall friction, Rankine's
with a uniform pore under-pressure, and the flow-type clay cut."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcalc.physics.soil import miedema as m

W = 1.0  # [m] width


def _sand(phi, delta, p=0.0, gamma=0.0, rho_v2=0.0):
    return m.LayerSoil(m.SAND, math.radians(phi), math.radians(delta), p, 0.0, gamma, rho_v2)


def _clay(c, a=0.0):
    return m.LayerSoil(m.CLAY, 0.0, 0.0, c, a, 0.0, 0.0)


@pytest.mark.parametrize(("phi", "delta"), [(30.0, 0.0), (30.0, 15.0), (35.0, 20.0), (25.0, 10.0)])
def test_a_vertical_blade_in_dry_sand_is_coulombs_passive_pressure(phi, delta):
    """α = 90°, the layer's weight alone, h_b = h_i: the least F_h over β is the horizontal
    part of Coulomb's passive thrust on a vertical wall with friction δ and a level surface,
    ½·γ·h²·K_p·cos δ, K_p = cos²φ / (cos δ·(1 − √(sin(φ+δ)·sin φ / cos δ))²)."""
    gamma, h = 18000.0, 0.8
    soil = _sand(phi, delta, gamma=gamma)
    fh, fv, beta = m.cutting_forces(math.pi / 2, h, h, W, soil)
    p, d = math.radians(phi), math.radians(delta)
    kp = math.cos(p) ** 2 / (
        math.cos(d) * (1.0 - math.sqrt(math.sin(p + d) * math.sin(p) / math.cos(d))) ** 2
    )
    assert fh == pytest.approx(0.5 * gamma * h**2 * kp * math.cos(d), rel=1e-9)
    # the thrust is inclined at δ: the friction of the layer rising on the blade lifts it
    assert fv == pytest.approx(-fh * math.tan(d), rel=1e-9, abs=1e-9 * fh)
    if delta == 0.0:
        assert beta == pytest.approx(math.pi / 4 - p / 2, abs=1e-6)  # Rankine's plane


def test_fully_cavitating_sand_on_a_vertical_blade_is_rankine_with_the_suction():
    """α = 90°, δ = 0, weightless, h_b = h_i, the pore water at the vapour pressure: the
    under-pressure p_c adds p_c to every effective stress, so the passive pressure on the blade
    is K_p·p_c less the suction p_c itself: F_h = (K_p − 1)·p_c·h·w, F_v = 0."""
    phi, h = 30.0, 0.3
    p_c = m.cavitation_pressure(1025.0, 9.81, 15.0)
    assert p_c == pytest.approx(1025.0 * 9.81 * 25.0, rel=1e-15)
    fh, fv, _ = m.cutting_forces(math.pi / 2, h, h, W, _sand(phi, 0.0, p=p_c))
    kp = math.tan(math.pi / 4 + math.radians(phi) / 2) ** 2
    assert fh == pytest.approx((kp - 1.0) * p_c * h * W, rel=1e-9)
    assert fv == pytest.approx(0.0, abs=1e-6 * fh)


def test_cavitating_sand_force_grows_with_the_water_depth_as_z_plus_ten():
    """F ∝ ρ_w·g·(z + 10)·h_i·w ([H]: the digging force set by the water depth)."""
    soil = [_sand(30.0, 20.0, p=m.cavitation_pressure(1025.0, 9.81, z)) for z in (5.0, 20.0)]
    f = [m.cutting_forces(math.radians(50.0), 0.2, 0.5, 2.0, s)[0] for s in soil]
    assert f[1] / f[0] == pytest.approx(30.0 / 15.0, rel=1e-9)


@pytest.mark.parametrize("alpha_deg", [45.0, 55.0, 70.0, 90.0])
def test_flow_type_clay_without_adhesion_is_two_c_h_tan_half_alpha(alpha_deg):
    """φ = δ = 0, cohesion only: F_h = c·h·w·sin α / (sin β·sin(α + β)), least at
    β = (π − α)/2, where it is 2·c·h·w·tan(α/2) (at α = 90° Rankine's 2·c·h)."""
    c, h, alpha = 40e3, 0.25, math.radians(alpha_deg)
    fh, fv, beta = m.cutting_forces(alpha, h, 0.6, W, _clay(c))
    assert beta == pytest.approx((math.pi - alpha) / 2, abs=1e-6)
    assert fh == pytest.approx(2 * c * h * W * math.tan(alpha / 2), rel=1e-9)
    assert fv == pytest.approx(fh / math.tan(alpha), rel=1e-9)  # K2 normal to the blade


def test_the_shear_angle_search_finds_the_least_force_of_a_dense_scan():
    """Clay with adhesion and sand with weight and inertia: the golden-section β gives the
    smallest F_h of 20 001 shear angles over the admissible range (to the scan's spacing)."""
    cases = [
        (math.radians(55.0), 0.3, 0.8, _clay(30e3, 12e3)),
        (math.radians(45.0), 0.2, 0.5, _sand(32.0, 21.0, p=2.4e5, gamma=9000.0, rho_v2=2000.0)),
    ]
    for alpha, hi, hb, soil in cases:
        fh, _, beta = m.cutting_forces(alpha, hi, hb, W, soil)
        top = math.pi - alpha - soil.phi - soil.delta
        scan = np.linspace(1e-3, top - 1e-3, 20001)
        values = [m.horizontal_force(b, alpha, hi, hb, W, soil) for b in scan]
        assert fh <= min(values) * (1 + 1e-9)
        assert fh == pytest.approx(min(values), rel=1e-6)
        assert abs(beta - scan[int(np.argmin(values))]) < 2 * (scan[1] - scan[0]) + 1e-3


def test_rock_by_specific_energy_and_no_cut_above_the_surface():
    """[H] eq 14: F = E·b·h along the cut; nothing when the edge is not in the bed."""
    soil = m.LayerSoil(m.ROCK, 0.0, 0.0, 5.0e6, 0.0, 0.0, 0.0)
    assert m.cutting_forces(math.radians(50.0), 0.1, 0.5, 3.0, soil) == (1.5e6, 0.0, 0.0)
    assert m.cutting_forces(math.radians(50.0), 0.0, 0.5, 3.0, _clay(1e4)) == (0.0, 0.0, 0.0)


def test_every_force_vanishes_with_the_layer_as_the_edge_leaves_the_bed():
    """Clay with adhesion and cavitating sand: the blade height the layer wets is h_i / sin α
    at most h_b, so F_h and F_v go to 0 with h_i (no jump as the edge leaves the bed) and are
    unchanged once the layer is thick enough to wet the whole blade."""
    alpha, hb = math.radians(50.0), 0.5
    for soil in (_clay(1e5, 2e4), _sand(30.0, 20.0, p=2e5, gamma=9000.0)):
        small = [m.cutting_forces(alpha, h, m.wetted_blade_height(h, hb, alpha), W, soil)
                 for h in (1e-3, 1e-4)]  # fmt: skip
        assert abs(small[1][0]) < 0.2 * abs(small[0][0]) and abs(small[1][1]) < 1e-3 * 1e5
        thick = 0.6
        assert m.wetted_blade_height(thick, hb, alpha) == hb


def test_the_cavitating_shear_angle_is_that_of_miedemas_appendix_h():
    """Miedema's Appendix H tabulates β of the fully cavitating cut for h_b/h_i = 1 over α,
    δ and φ (120 entries, tests/data/miedema_appendix_h.csv). The search finds each within
    0.05° (0.04° at worst, always a little below: F_h is flat at its minimum, so β is its most
    sensitive figure), and F_h at the book's β exceeds ours by at most 5e-6 of it: the same
    least force. Gravity and inertia off, as the book's pure cavitation coefficients have them."""
    import csv
    from pathlib import Path

    path = Path(__file__).parents[1] / "data" / "miedema_appendix_h.csv"
    lines = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    rows = list(csv.reader(lines))
    header, body = rows[0], rows[1:]
    phis = [float(h.removeprefix("phi")) for h in header[2:]]
    worst_beta = worst_force = 0.0
    for row in body:
        alpha, delta = math.radians(float(row[0])), math.radians(float(row[1]))
        for phi, book in zip(phis, map(float, row[2:]), strict=True):
            soil = m.LayerSoil(m.SAND, math.radians(phi), delta, 1.0e5, 0.0, 0.0, 0.0)
            beta = m.shear_angle(alpha, 1.0, 1.0, 1.0, soil)
            ours = m.horizontal_force(beta, alpha, 1.0, 1.0, 1.0, soil)
            theirs = m.horizontal_force(math.radians(book), alpha, 1.0, 1.0, 1.0, soil)
            worst_beta = max(worst_beta, abs(math.degrees(beta) - book))
            worst_force = max(worst_force, theirs / ours - 1.0)
            assert theirs >= ours * (1.0 - 1e-12)
    assert len(body) * len(phis) == 120
    assert worst_beta < 0.05
    assert worst_force < 5e-6
