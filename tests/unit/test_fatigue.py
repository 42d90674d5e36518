"""Rainflow damage sums and damage-equivalent loads against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.loads.fatigue import damage_equivalent_load, damage_sums, weighted_sums


@pytest.mark.parametrize("m", [3.0, 4.0, 10.0])
def test_a_sine_has_del_twice_its_amplitude(m):
    """N cycles of amplitude A: N ranges of 2A, so DEL = 2A at N_ref = N (the two half cycles
    at the ends change it by less than 1/N)."""
    n, amplitude = 200, 3.5
    t = np.linspace(0.0, n, 64 * n + 1)
    d = damage_sums(amplitude * np.sin(2 * np.pi * t) + 10.0, [m])  # a mean does not matter
    assert damage_equivalent_load(d, [m], n)[0] == pytest.approx(2 * amplitude, rel=1.0 / n)


def test_two_block_spectrum():
    """n1 cycles of range S1 then n2 of S2: DEL = ((n1·S1ᵐ + n2·S2ᵐ)/N_ref)^(1/m)."""
    m, n1, n2, s1, s2 = 4.0, 50, 150, 2.0, 0.5
    t1 = np.linspace(0, n1, 32 * n1 + 1)
    t2 = np.linspace(0, n2, 32 * n2 + 1)[1:]
    series = np.concatenate([0.5 * s1 * np.sin(2 * np.pi * t1), 0.5 * s2 * np.sin(2 * np.pi * t2)])
    d = damage_sums(series, [m])[0]
    expected = n1 * s1**m + n2 * s2**m
    assert d == pytest.approx(expected, rel=0.02)
    assert damage_equivalent_load([d], [m], 1e6, 1.0)[0] == pytest.approx((d / 1e6) ** (1 / m))


def test_weighted_sweep_damage():
    """Σ w_c·D_c with the weights normalised; DEL scales with design cycles as N^(1/m)."""
    sums = [np.array([[1.0, 2.0]]), np.array([[3.0, 6.0]])]
    total = weighted_sums(sums, [1.0, 3.0])
    np.testing.assert_allclose(total, [[2.5, 5.0]])
    m = np.array([4.0, 10.0])
    one = damage_equivalent_load(total[0], m, 1e6, 1.0)
    many = damage_equivalent_load(total[0], m, 1e6, 1e4)
    np.testing.assert_allclose(many / one, 1e4 ** (1 / m))


def test_reversal_filter_changes_no_count():
    """Counting the turning points gives exactly the counts of the whole series."""
    import rainflow

    from loadcalc.loads.fatigue import reversals

    rng = np.random.default_rng(3)
    x = np.cumsum(rng.normal(size=3000))
    x[100:110] = x[100]  # a plateau
    assert rainflow.count_cycles(reversals(x)) == rainflow.count_cycles(x)
    assert reversals(x).size < 0.8 * x.size
