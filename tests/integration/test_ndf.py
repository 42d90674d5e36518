"""The compiled NDF integrator against scipy's LSODA (an independent implementation: Adams /
BDF switching, Fortran ODEPACK) on the same compiled right-hand side, and the layouts it
reads the kernels' outputs by."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.config.loader import load_run
from loadcalc.numeric import dig_layout
from loadcalc.physics.soil import cutting
from loadcalc.pipeline.case import run_case
from tests.conftest import DATA, ROOT

RUN = DATA / "pendulum_run.yaml"
LEVERS = (
    "operator.levers.lift.time=[0.0, 0.2, 1.5, 1.7]",
    "operator.levers.lift.throw=[0.0, 1.0, 1.0, 0.0]",
    "duration=3.0",
)
TIGHT = "atol_length: 1.0e-12, atol_velocity: 1.0e-10, atol_pressure: 1.0e-3"


def _states(method: str, rtol: float) -> np.ndarray:
    run = load_run(RUN, (*LEVERS, f"solver={{method: {method}, rtol: {rtol}, {TIGHT}}}")).run
    return run_case(run).solution.y


def test_ndf_converges_to_the_lsoda_solution():
    """Raise, hold and settle the test arm: at tight tolerances the NDF states agree with
    LSODA's at every output sample to 3e-5 of each state's range: the lever table's corners
    (0.2, 1.5, 1.7 s) are kinks of the right-hand side that neither integrator steps onto, and
    the velocity just after a corner differs by ~1e-5 of its range. At the default rtol the
    difference stays below 1e-3 of the range."""
    ref = _states("LSODA", 1e-10)
    span = np.ptp(ref, axis=0) + 1e-12
    tight = _states("NDF", 1e-10)
    assert tight.shape == ref.shape
    assert np.max(np.abs(tight - ref) / span) < 3e-5
    loose = _states("NDF", 1e-6)
    assert np.max(np.abs(loose - ref) / span) < 1e-3


def test_dig_transitions_agree_with_lsoda():
    """The phase events located inside the compiled integrator (on its interpolant) agree with
    scipy's LSODA stepped from Python (events on its own interpolant) to 2 ms, the same exits
    firing, on the [W] Table 1 dig cycle."""
    path = ROOT / "configs" / "runs" / "dig_table1.yaml"
    ndf = run_case(load_run(path).run)
    lsoda = run_case(load_run(path, ("solver={method: LSODA, rtol: 1.0e-8}",)).run)
    a = ndf.histories.soil.transitions
    b = lsoda.histories.soil.transitions
    assert [(x.from_phase, x.to_phase, x.reason) for x in a] == [
        (x.from_phase, x.to_phase, x.reason) for x in b
    ]
    for x, y in zip(a, b, strict=True):
        assert x.time == pytest.approx(y.time, abs=2e-3)


def test_output_positions_are_those_of_the_names():
    """The kernels write edge_state's outputs and the event observables at named positions:
    each name's position is its index in the published names."""
    for i, name in enumerate(cutting.OUT_NAMES):
        assert getattr(cutting, f"O_{name.upper()}") == i
    short = {"vehicle_speed": "SPEED", "engaged_length": "ENGAGED", "wedge_area": "WEDGE"}
    for i, name in enumerate(dig_layout.OBS_NAMES):
        assert getattr(dig_layout, f"OB_{short.get(name, name.upper())}") == i
