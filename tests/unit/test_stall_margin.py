"""The stall set's geometry (loadcalc.loads.stall_margin): the convex hull against scipy's
Qhull on random forces, the gauge against closed forms on a square, and the distance."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull

from loadcalc.loads.stall_margin import distance, force_hull, gauge


def test_the_hull_is_qhulls_with_the_origin():
    rng = np.random.default_rng(5)
    for _ in range(20):
        pts = rng.normal(size=(40, 2)) * [3e5, 1e5] + rng.normal(size=2) * 2e5
        ours = force_hull(pts)
        ref = ConvexHull(np.vstack([pts, [0.0, 0.0]]))
        assert {tuple(np.round(p, 6)) for p in ours} == {
            tuple(np.round(p, 6)) for p in ref.points[ref.vertices]
        }
        area = 0.5 * np.sum(
            ours[:, 0] * np.roll(ours[:, 1], -1) - np.roll(ours[:, 0], -1) * ours[:, 1]
        )
        assert area == pytest.approx(ref.volume, rel=1e-12)  # counter-clockwise: positive


def test_the_gauge_of_a_square_about_the_origin():
    """H = [−1, 2] × [−1, 1] (kN): g(F) = max(F_x/2, −F_x, |F_y|) / 1 kN."""
    hull = force_hull(np.array([[2e3, 1e3], [-1e3, 1e3], [-1e3, -1e3], [2e3, -1e3]]))
    for f in ([1e3, 0.0], [-3e3, 0.5e3], [0.4e3, -0.9e3], [6e3, 2e3]):
        want = max(f[0] / 2e3, -f[0] / 1e3, abs(f[1]) / 1e3)
        assert gauge(hull, np.array(f)) == pytest.approx(want, rel=1e-9)
    assert gauge(hull, np.zeros(2)) == 0.0


def test_a_direction_the_set_does_not_reach_has_an_infinite_gauge_unless_within_slack():
    """Forces along +x only (a two-force link in compression): a pull is a new direction; a
    small lateral force counts as inside only within the slack."""
    hull = force_hull(np.array([[1e5, 0.0], [5e4, 0.0]]))
    assert len(hull) == 2
    assert gauge(hull, np.array([-1e3, 0.0])) == np.inf
    assert gauge(hull, np.array([5e4, 2e3])) == np.inf
    # F/s within 1 kN of the segment: the lateral 2 kN/s ≤ 1 kN sets s = 2 (5e4/2 on it)
    assert gauge(hull, np.array([5e4, 2e3]), slack=1e3) == pytest.approx(2.0, rel=1e-8)
    assert distance(hull, np.array([5e4, 2e3])) == pytest.approx(2e3)
