"""Event location of the stepping driver against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcalc.simulation.stepping import integrate_to_event


def _decay(t, y):
    return -y


@pytest.mark.parametrize("method", ["LSODA", "BDF", "RK45"])
def test_a_crossing_is_located_to_the_integrator_accuracy(method):
    """y' = −y, y(0) = 1 reaches 0.5 at t = ln 2; samples before it are the exact solution."""

    def half(t, y):
        return y[0] - 0.5

    half.direction = -1
    grid = np.arange(0.0, 2.0, 0.01)
    seg = integrate_to_event(
        _decay,
        0.0,
        np.array([1.0]),
        2.0,
        grid,
        [half],
        method=method,
        rtol=1e-9,
        atol=np.array([1e-12]),
        max_step=0.05,
    )
    assert seg.event == 0
    assert seg.t_end == pytest.approx(math.log(2.0), abs=1e-7)
    assert seg.y_end[0] == pytest.approx(0.5, abs=1e-7)
    assert seg.t[-1] <= seg.t_end and seg.t.size == np.count_nonzero(grid <= seg.t_end)
    np.testing.assert_allclose(seg.y[:, 0], np.exp(-seg.t), rtol=1e-6)


def test_direction_and_the_first_of_several_events():
    """An event crossing the wrong way is ignored; of two, the earlier one ends the segment."""

    def rising(t, y):
        return y[0] - 0.5

    rising.direction = 1  # y only falls: never fires

    def late(t, y):
        return y[0] - 0.2

    late.direction = -1

    def early(t, y):
        return y[0] - 0.7

    early.direction = -1
    seg = integrate_to_event(
        _decay,
        0.0,
        np.array([1.0]),
        5.0,
        np.arange(0.0, 5.0, 0.1),
        [rising, late, early],
        method="LSODA",
        rtol=1e-9,
        atol=np.array([1e-12]),
        max_step=0.05,
    )
    assert seg.event == 2
    assert seg.t_end == pytest.approx(math.log(1 / 0.7), abs=1e-7)


def test_no_event_runs_to_the_end():
    seg = integrate_to_event(
        _decay,
        0.0,
        np.array([1.0]),
        1.0,
        np.linspace(0.0, 1.0, 11),
        [],
        method="LSODA",
        rtol=1e-9,
        atol=np.array([1e-12]),
        max_step=0.05,
    )
    assert seg.event is None and seg.t_end == 1.0 and seg.t.size == 11
    assert seg.y_end[0] == pytest.approx(math.exp(-1.0), rel=1e-7)
