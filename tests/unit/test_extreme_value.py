"""The extreme-value fit of per-cycle maxima (loadcalc.loads.extreme_value) against known
distributions: the return level's closed form, the recovery of a GEV's parameters within their
confidence intervals at the stated rate, the weights as repeated cases, and the profile
likelihood's interval around a known quantile."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from loadcalc.loads import extreme_value as ev


@pytest.mark.parametrize("xi", [0.0, 0.2, -0.15])
def test_the_return_level_is_the_gev_quantile_in_closed_form(xi):
    """x_N,p = μ + σ/ξ·((−ln q)^(−ξ) − 1), q = (1 − p)^(1/N) (Gumbel: μ − σ·ln(−ln q)),
    against scipy's genextreme.ppf at N = 1 and against the closed form at N = 1e6, p = 0.01
    (q = 1 − 1e-8, where ppf has few digits left)."""
    fit = ev.GevFit(xi, 100.0, 10.0, np.eye(3), 100.0, 0.0)
    q1 = ev.cycle_quantile(0.01, 1.0)
    assert ev.return_level(fit, 0.01, 1.0) == pytest.approx(
        stats.genextreme.ppf(q1, -xi, loc=100.0, scale=10.0), rel=1e-12
    )
    assert ev.cycle_quantile(0.01, 1e6) == pytest.approx(0.99 ** (1.0 / 1e6), abs=1e-15)
    y = -math.log1p(-0.01) / 1e6
    closed = 100.0 - 10.0 * math.log(y) if xi == 0.0 else 100.0 + 10.0 / xi * (y**-xi - 1.0)
    assert ev.return_level(fit, 0.01, 1e6) == pytest.approx(closed, rel=1e-10)


def test_a_gevs_parameters_are_recovered_within_their_intervals_at_the_stated_rate():
    """80 samples of 300 from GEV(ξ = 0.1, μ = 100, σ = 10): the 95 % Wald intervals of the
    observed information hold the true ξ, μ and σ in at least 86 % of them each (95 % less
    three binomial standard deviations of 80 trials), and the estimates are unbiased to
    within their spread."""
    rng = np.random.default_rng(11)
    truth = np.array([0.1, 100.0, 10.0])
    hits = np.zeros(3)
    estimates = []
    trials = 80
    for _ in range(trials):
        x = stats.genextreme.rvs(
            -truth[0], loc=truth[1], scale=truth[2], size=300, random_state=rng
        )
        fit = ev.fit_gev(x)
        est = np.array([fit.xi, fit.mu, fit.sigma])
        estimates.append(est)
        hits += np.abs(est - truth) <= 1.96 * fit.standard_errors()
    rate = hits / trials
    assert np.all(rate >= 0.95 - 3.0 * math.sqrt(0.95 * 0.05 / trials)), rate
    est = np.array(estimates)
    assert np.all(np.abs(est.mean(axis=0) - truth) < 3.0 * est.std(axis=0) / math.sqrt(trials))


def test_weights_act_as_repeated_cases():
    """Integer weights give the point estimates of the cases repeated that many times."""
    rng = np.random.default_rng(3)
    x = stats.gumbel_r.rvs(loc=50.0, scale=5.0, size=40, random_state=rng)
    counts = rng.integers(1, 4, size=40)
    weighted = ev.fit_gev(x, counts)
    repeated = ev.fit_gev(np.repeat(x, counts))
    for a, b in ((weighted.xi, repeated.xi), (weighted.mu, repeated.mu)):
        assert a == pytest.approx(b, abs=1e-5 * 50.0)
    assert weighted.sigma == pytest.approx(repeated.sigma, rel=1e-5)


def test_the_profile_interval_holds_a_known_quantile_and_the_fit_check_passes():
    """500 Gumbel(50, 5) maxima: the 90 % profile-likelihood interval of the 1-in-1000-cycles
    load (p = 0.63 over 1000 cycles: the 0.999 quantile) holds the true 84.5 and the estimate;
    the probability plot correlates above 0.99 and nothing is against the extrapolation."""
    rng = np.random.default_rng(5)
    x = stats.gumbel_r.rvs(loc=50.0, scale=5.0, size=500, random_state=rng)
    fit = ev.fit_gev(x)
    p = 1.0 - math.exp(-1.0)
    true = stats.gumbel_r.ppf(ev.cycle_quantile(p, 1000.0), loc=50.0, scale=5.0)
    lo, hi = ev.profile_interval(fit, x, None, p, 1000.0)
    assert lo < true < hi
    assert lo < ev.return_level(fit, p, 1000.0) < hi
    check = ev.check_fit(fit, x)
    assert check.ppcc > 0.99 and check.ks < 0.06
    assert ev.trust(fit, check) == ""
    few = ev.fit_gev(x[:12])
    assert "too few cases" in ev.trust(few, ev.check_fit(few, x[:12]))


def test_maxima_against_a_limit_are_a_bounded_tail_and_the_sweeps_largest_is_the_load():
    """Per-cycle maxima of which a third stall at a relief (a hard cap at 80): the fit runs to
    ξ ≤ −0.5, the return level stays at the cap within 1 %, no interval is given (the
    estimates are not regular there) and the verdict says why."""
    rng = np.random.default_rng(8)
    x = np.minimum(stats.gumbel_r.rvs(loc=70.0, scale=10.0, size=300, random_state=rng), 80.0)
    fit = ev.fit_gev(x)
    assert fit.xi <= -0.5
    assert ev.return_level(fit, 0.01, 1e6) == pytest.approx(80.0, rel=0.01)
    assert all(math.isnan(v) for v in ev.profile_interval(fit, x, None, 0.01, 1e6))
    assert "bounded tail" in ev.trust(fit, ev.check_fit(fit, x))
