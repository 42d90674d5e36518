"""The worst-case search (loadcalc.sweep.worst_case) on functions with a known maximum in the
unit cube: a smooth interior peak, a knife-edge ridge narrower than a tenth of the box (the
stop-in-cushion kind), and a monotone output whose worst is at a bound; and the drivers it
names."""

from __future__ import annotations

import numpy as np

from loadcalc.sweep import worst_case as wc


def _search(f, d, samples=32, seed=3, min_step=1.0 / 256.0, iterations=40):
    ev = wc.Evaluations()
    x = wc.latin_hypercube(samples, d, seed)
    ev.add(x, f(x), "lhs_01")
    starts = wc.refinement_starts(ev, range(ev.y.shape[1]))
    wc.compass_search(f, ev, starts, min_step=min_step, max_iterations=iterations)
    return ev


def test_a_smooth_interior_maximum_is_found_to_the_last_step():
    """f = 1 − |x − c|² over [0, 1]^5, c inside: the search ends within the last step
    (1/256) of c in every coordinate, and f within 1e-4 of 1."""
    c = np.array([0.31, 0.72, 0.55, 0.18, 0.9])

    def f(x):
        return (1.0 - np.sum((x - c) ** 2, axis=1))[:, None]

    ev = _search(f, 5)
    best = ev.x[ev.best(0)]
    assert np.max(np.abs(best - c)) <= 1.0 / 256.0
    assert ev.y[ev.best(0), 0] > 1.0 - 1e-4


def test_a_worst_case_at_a_cliff_edge_is_found():
    """The stop-in-cushion kind: the output grows with x0 up to where a mechanism switches off
    across 2 % of the band (x0 = 0.35…0.37), then drops by 3; the worst is at the cliff's top,
    (0.35, 1), f = 4.7. One-at-a-time corners miss it (f(1, 1) = 3, f(0, 1) = 4); the
    hypercube lands on the plateau and the compass search climbs to its edge, within the last
    step (1/256) in x0 and 0.01 in f."""

    def f(x):
        on = np.clip((0.37 - x[:, 0]) / 0.02, 0.0, 1.0)
        return (x[:, 1] + 3.0 * on + 2.0 * x[:, 0])[:, None]

    ev = _search(f, 2, samples=32, seed=7)
    best = ev.x[ev.best(0)]
    assert np.max(ev.y[:, 0]) > 4.7 - 0.01
    assert abs(best[0] - 0.35) <= 1.0 / 256.0 and best[1] == 1.0
    corners = f(np.array([[0.0, 1.0], [1.0, 1.0], [0.0, 0.0], [1.0, 0.0]]))
    assert np.max(corners) < 4.7 - 0.5


def test_a_monotone_output_is_worst_exactly_at_its_bound():
    """f = x0 + 0.1·x1·(1 − x1): the worst is x0 = 1 exactly (the probes are clipped to the
    band, so the bound itself is evaluated), x1 = 1/2 within the last step."""

    def f(x):
        return (x[:, 0] + 0.1 * x[:, 1] * (1.0 - x[:, 1]))[:, None]

    ev = _search(f, 2)
    best = ev.x[ev.best(0)]
    assert best[0] == 1.0
    assert abs(best[1] - 0.5) <= 1.0 / 256.0


def test_the_running_worst_never_falls_and_ends_at_the_best():
    rng = np.random.default_rng(0)
    ev = wc.Evaluations()
    ev.add(rng.random((20, 3)), rng.random((20, 2)), "lhs_01")
    for k in range(2):
        run = ev.running_max(k)
        assert np.all(np.diff(run) >= 0.0)
        assert run[-1] == np.max(ev.y[:, k])


def test_drivers_are_the_parameters_the_output_rests_on():
    """Over 200 hypercube points, y = 3·x2 − x0 + noise-free x1-independent: x2 then x0 are
    the drivers (ρ ≈ +0.95 and −0.3), x1 is not."""
    x = wc.latin_hypercube(200, 3, 5)
    y = 3.0 * x[:, 2] - x[:, 0]
    d = wc.drivers(x, y, ["a", "b", "c"])
    assert [n for n, _ in d] == ["c", "a"]
    assert d[0][1] > 0.9 and d[1][1] < 0.0
    assert wc.drivers(x[:4], np.zeros(4), ["a", "b", "c"]) == []
