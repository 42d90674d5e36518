"""One run from a resolved run file to its load tables; connects the stages, nothing more."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from loadcalc.config.run import Run
from loadcalc.numeric.model import NumericModel
from loadcalc.results.channels import Channels, channels
from loadcalc.results.peaks import PeakTable, peak_table
from loadcalc.simulation.arrays import CircuitArrays, circuit_arrays
from loadcalc.simulation.histories import TimeHistories, time_histories
from loadcalc.simulation.initial import holding_forces, static_pressures
from loadcalc.simulation.integrate import Solution, simulate


@dataclass(frozen=True)
class CaseResult:
    model: NumericModel
    arrays: CircuitArrays
    solution: Solution
    histories: TimeHistories
    channels: Channels
    peaks: PeakTable


def initial_state(model: NumericModel, run: Run) -> np.ndarray:
    """y0: the initial pose at rest with chamber pressures holding it statically."""
    lengths = np.array([run.initial_pose[c] for c in model.topology.cylinders])
    q0 = model.assemble(lengths)
    forces = holding_forces(model, q0)
    p_tank = run.machine.hydraulics.tank_pressure
    p_pis, p_rod = static_pressures(run.machine, forces, run.initial_rod_pressure, p_tank)
    return np.concatenate([lengths, np.zeros_like(lengths), p_pis, p_rod])


def run_case(
    run: Run, model: NumericModel | None = None, progress: Callable[[float], None] | None = None
) -> CaseResult:
    """Simulate ``run`` and reduce it to time histories, channels and the peak table."""
    model = model or NumericModel(run.machine)
    arrays = circuit_arrays(run.machine, run.operator)
    y0 = initial_state(model, run)
    sol = simulate(
        model, arrays, y0, run.duration, run.solver, run.output_interval, progress=progress
    )
    th = time_histories(model, arrays, sol)
    ch = channels(model, th)
    return CaseResult(model, arrays, sol, th, ch, peak_table(ch))
