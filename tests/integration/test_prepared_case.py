"""A run is prepared once and flows down (loadcalc.simulation.prepare): the initial pose is
assembled once and the stop geometry derived once per run, the state vector's layout
(numeric.state_layout) is the one the histories read, and the initial state holds the pose
statically: each cylinder's hydraulic force at y0 is the force that holds it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from loadcalc.config.loader import load_run
from loadcalc.mechanics import stop_geometry
from loadcalc.numeric import state_layout as sl
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.hydraulics.chamber import cylinder_force
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.initial import holding_forces
from loadcalc.simulation.prepare import initial_loads, prepare

ROOT = Path(__file__).resolve().parents[2]
BOOM = ROOT / "configs" / "runs" / "boom_cycle.yaml"
DIG = ROOT / "configs" / "runs" / "dig_table1.yaml"


def test_the_layout_names_every_state_once():
    """The four blocks and the dig states tile y without gaps or overlaps, and a block is a
    view of y (a kernel writing it writes the state)."""
    n = 3
    y = np.arange(sl.size(n, dig=True), dtype=float)
    taken = [i for k in range(sl.N_BLOCKS) for i in range(sl.size(n, False))[sl.columns(k, n)]]
    taken += [sl.travel_index(n), sl.payload_index(n)]
    assert sorted(taken) == list(range(y.size))
    view = sl.block(y, sl.P_ROD, n)
    view[:] = -1.0
    np.testing.assert_array_equal(y[sl.columns(sl.P_ROD, n)], -1.0)
    assert sl.start(sl.RATE, n) == n


def test_a_run_assembles_its_pose_once_and_derives_its_stops_once(monkeypatch):
    """run_case with a model given: one assembly (the initial pose, handed down to the solve,
    the histories and the tables) and no stop geometry derived again (the model's)."""
    run = load_run(DIG).run
    model = NumericModel(run.machine, loads=run.load_points())
    assert set(model.stops) == set(run.machine.stops) and model.stops
    calls = {"assemble": 0, "stops": 0}
    assemble = NumericModel.assemble

    def counted(self, *args, **kwargs):
        calls["assemble"] += 1
        return assemble(self, *args, **kwargs)

    derive = stop_geometry.stop_geometry

    def counted_stops(*args, **kwargs):
        calls["stops"] += 1
        return derive(*args, **kwargs)

    monkeypatch.setattr(NumericModel, "assemble", counted)
    monkeypatch.setattr(stop_geometry, "stop_geometry", counted_stops)
    for module in ("loadcalc.simulation.arrays", "loadcalc.loads.channels"):
        monkeypatch.setattr(f"{module}.stop_geometry", counted_stops, raising=False)
    res = run_case(run, model)
    assert calls == {"assemble": 1, "stops": 0}
    assert res.histories.soil is not None


@pytest.fixture(scope="module")
def boom():
    run = load_run(BOOM).run
    return run, prepare(run)


def test_the_initial_state_holds_the_pose(boom):
    """y0: the lengths of the assembled pose, at rest, and chamber pressures whose force
    A_pis·P_pis − A_rod·P_rod is each cylinder's holding force (virtual work, [W] 19)."""
    run, prep = boom
    model, y0, n = prep.model, prep.y0, prep.model.n_ind
    assert y0.size == sl.size(n, dig=False)
    np.testing.assert_array_equal(y0[sl.columns(sl.LENGTH, n)], prep.q0[:n])
    np.testing.assert_array_equal(y0[sl.columns(sl.RATE, n)], 0.0)
    held = holding_forces(model, prep.q0, initial_loads(model, run, prep.q0))
    fpar = prep.arrays.circuit.fpar
    from loadcalc.numeric.circuit_layout import FP_AP, FP_AR

    p_pis, p_rod = y0[sl.columns(sl.P_PISTON, n)], y0[sl.columns(sl.P_ROD, n)]
    force = [cylinder_force(p_pis[i], p_rod[i], fpar[i, FP_AP], fpar[i, FP_AR]) for i in range(n)]
    np.testing.assert_allclose(force, held, rtol=1e-9, atol=1e-6 * np.abs(held).max())


def test_the_histories_read_the_states_through_the_layout(boom):
    """The pressures of the histories are the P blocks of the solution's states."""
    run, prep = boom
    res = run_case(run.model_copy(update={"duration": 1.0}), prep.model)
    n = prep.model.n_ind
    y = res.solution.y
    np.testing.assert_array_equal(res.histories.pressure_piston, y[:, sl.columns(sl.P_PISTON, n)])
    np.testing.assert_array_equal(res.histories.pressure_rod, y[:, sl.columns(sl.P_ROD, n)])
    np.testing.assert_array_equal(res.histories.q[:, :n], y[:, sl.columns(sl.LENGTH, n)])
