"""Load rules of the three dig phases ([W] eqs 30–32, 36–38)."""

from __future__ import annotations

import numpy as np

from loadcalc.soil.phases import Crowding, Filling, Rollback, WedgeState

STATE = WedgeState(
    force=60e3,
    penetration=15e3,
    delta=np.radians(17.5),
    adhesion=2e3,
    contact_length=0.45,
    edge_length=0.25,
    width=2.9,
)


def test_crowding_has_no_vertical_load():
    """Phase 1: the pile's support cancels the wedge's vertical component, F_V = 0 (30); the
    horizontal load carries both wedge faces' friction and adhesion on L_BOC + L_T (31)."""
    loads = Crowding.loads(STATE)
    assert loads.f_v == 0.0
    s = STATE
    expected = s.penetration + 2 * s.force * np.sin(s.delta) + s.adhesion * (0.25 + 0.45) * 2.9
    assert np.isclose(loads.f_h, expected)
    assert np.isclose(loads.moment, s.force * np.cos(s.delta) * 0.45 / 2)


def test_filling_loads_and_the_jump_at_phase_change():
    """Phase 2: F_V = F·cos δ (36); losing the support at 1→2 adds F·cos δ of vertical load
    (the lift-pressure jump of [W] Fig. 12) and removes one F·sin δ and C_a·L_BOC·w from F_H."""
    one, two = Crowding.loads(STATE), Filling.loads(STATE)
    s = STATE
    assert np.isclose(two.f_v - one.f_v, s.force * np.cos(s.delta))
    assert np.isclose(one.f_h - two.f_h, s.force * np.sin(s.delta) + s.adhesion * 0.25 * 2.9)
    assert np.isclose(two.moment, one.moment)


def test_rollback_has_no_cutting_load():
    loads = Rollback.loads(STATE)
    assert (loads.f_v, loads.f_h, loads.moment) == (0.0, 0.0, 0.0)
