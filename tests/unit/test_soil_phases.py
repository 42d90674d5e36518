"""Load rules of the dig phases ([W] eqs 30–32, 36–38): the kernels the dig kernel calls."""

from __future__ import annotations

import numpy as np

from loadcalc.physics.soil.phases import crowding_loads, filling_loads

# wedge force F, penetration P, δ, C_a, L_T, L_BOC, w
STATE = (60e3, 15e3, np.radians(17.5), 2e3, 0.45, 0.25, 2.9)


def test_crowding_has_no_vertical_load():
    """Phase 1: the pile's support cancels the wedge's vertical component, F_V = 0 (30); the
    horizontal load carries both wedge faces' friction and adhesion on L_BOC + L_T (31)."""
    f_v, f_h, moment = crowding_loads(*STATE)
    force, pen, delta, adhesion = STATE[:4]
    assert f_v == 0.0
    expected = pen + 2 * force * np.sin(delta) + adhesion * (0.25 + 0.45) * 2.9
    assert np.isclose(f_h, expected)
    assert np.isclose(moment, force * np.cos(delta) * 0.45 / 2)


def test_filling_loads_and_the_jump_at_phase_change():
    """Phase 2: F_V = F·cos δ (36); losing the support at 1→2 adds F·cos δ of vertical load
    (the lift-pressure jump of [W] Fig. 12) and removes one F·sin δ and C_a·L_BOC·w from F_H."""
    one, two = crowding_loads(*STATE), filling_loads(*STATE)
    force, _, delta, adhesion = STATE[:4]
    assert np.isclose(two[0] - one[0], force * np.cos(delta))
    assert np.isclose(one[1] - two[1], force * np.sin(delta) + adhesion * 0.25 * 2.9)
    assert np.isclose(two[2], one[2])
