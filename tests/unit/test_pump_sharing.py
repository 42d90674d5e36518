"""Load-sensing selection and the pump's flow shared between functions
(loadcalc.physics.hydraulics.valves): the laws the compiled circuit calls, checked against
their definitions: the supply follows the highest fed chamber, a saturated pump delivers
exactly its flow, split in proportion to what each function asks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from loadcalc.physics.hydraulics.valves import (
    fed_pressure,
    flow_share,
    pump_demand,
    shared_flows,
    supply_pressure,
)


def test_the_supply_follows_the_highest_chamber_the_pump_feeds():
    """Extending feeds the piston side, retracting the rod side; a closed spool does not
    count, so the supply is that chamber's pressure plus the margin, within standby and
    relief."""
    p_pis, p_rod = np.array([12e6, 3e6]), np.array([1e6, 18e6])
    throws, areas = np.array([0.5, -0.8]), np.array([2e-5, 3e-5])
    signals = [
        fed_pressure(t, a, pp, pr) for t, a, pp, pr in zip(throws, areas, p_pis, p_rod, strict=True)
    ]
    assert signals == [12e6, 18e6]
    assert supply_pressure(max(signals), 1.5e6, 25e6, 2e6) == 19.5e6
    assert supply_pressure(max(signals), 1.5e6, 19e6, 2e6) == 19e6  # relief caps it
    closed = fed_pressure(0.0, 2e-5, 12e6, 1e6), fed_pressure(0.5, 0.0, 12e6, 1e6)
    assert closed == (-math.inf, -math.inf)
    assert supply_pressure(max(closed), 1.5e6, 25e6, 2e6) == 2e6  # all closed: standby


@pytest.mark.parametrize("q_max", [1e-3, 2.5e-3, 1.0])
def test_a_saturated_pump_delivers_its_flow_shared_in_proportion(q_max):
    """Σ meter-in flow after sharing = min(demand, pump flow) (continuity at the pump), each
    function's share the same fraction of what it asked, meter-out flows untouched."""
    throws = np.array([1.0, -1.0, 0.6, 0.0])
    q_pis = np.array([1.2e-3, -0.4e-3, 0.9e-3, 0.3e-3])  # into the piston chambers
    q_rod = np.array([0.6e-3, -1.1e-3, 0.45e-3, 0.1e-3])  # out of the rod chambers
    asked = np.array([pump_demand(t, p, r) for t, p, r in zip(throws, q_pis, q_rod, strict=True)])
    np.testing.assert_array_equal(asked, [1.2e-3, 1.1e-3, 0.9e-3, 0.0])
    share = flow_share(asked.sum(), q_max)
    got = [shared_flows(t, p, r, share) for t, p, r in zip(throws, q_pis, q_rod, strict=True)]
    delivered = np.array([pump_demand(t, p, r) for t, (p, r) in zip(throws, got, strict=True)])
    assert delivered.sum() == pytest.approx(min(asked.sum(), q_max), rel=1e-14)
    np.testing.assert_allclose(delivered, asked * min(1.0, q_max / asked.sum()), rtol=1e-14)
    outs = [g[1] if t > 0 else g[0] for t, g in zip(throws[:3], got[:3], strict=True)]
    np.testing.assert_array_equal(outs, [q_rod[0], q_pis[1], q_rod[2]])  # meter-out kept
