"""The shipped Powerllel loader's boom and bucket cycles ([W] §4) end to end."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.config.loader import load_run
from loadcalc.kinematics import workspace
from loadcalc.simulation.case import run_case
from tests.conftest import ROOT

RUNS = ROOT / "configs" / "runs"


@pytest.fixture(scope="module")
def boom():
    return run_case(load_run(RUNS / "boom_cycle.yaml").run)


@pytest.fixture(scope="module")
def bucket():
    return run_case(load_run(RUNS / "bucket_cycle.yaml").run)


def test_boom_cycle_reaches_full_lift_holds_and_returns(boom):
    """Full lift (hinge ≈ 4.09 m, the stroke end) is reached and held, then the boom returns
    to the bottom; the pump relief caps the lift pressure while the lever holds into the stop."""
    th, machine = boom.histories, boom.model.machine
    lift = machine.cylinders["lift"]
    t = th.t
    hold = (t > 5.2) & (t < 6.4)
    assert np.all(np.abs(th.q[hold, 0] - lift.length_max) < 3e-3)
    assert abs(th.q[-1, 0] - lift.length_min) < 3e-3
    assert np.max(th.pressure_piston[:, 0]) <= machine.hydraulics.pump.relief_pressure * 1.01
    hinge = workspace(boom.model, n=3).hinge_height
    assert 3.9 < hinge[-1].max() < 4.2


def test_bucket_cycle_reaches_full_roll(bucket):
    """From full dump the bucket rolls back to full roll (tilt fully retracted for this
    machine, tool.tilt_rollback = retract), holds, and dumps back to full dump."""
    th, machine = bucket.histories, bucket.model.machine
    assert machine.tool.tilt_rollback == "retract"
    tilt = machine.cylinders["tilt"]
    i = list(machine.cylinders).index("tilt")
    hold = (th.t > 5.8) & (th.t < 6.9)
    assert np.all(np.abs(th.q[hold, i] - tilt.length_min) < 3e-3)
    assert abs(th.q[-1, i] - tilt.length_max) < 3e-3


def test_every_sample_satisfies_newton_euler(boom, bucket):
    """The per-sample Newton–Euler residual of the written reactions stays at round-off."""
    for res in (boom, bucket):
        r = res.histories.reactions
        assert np.max(r.residual / r.scale) < 1e-9
