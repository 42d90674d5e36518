"""One run from a resolved run file to its load tables; connects the stages, nothing more."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from loadcalc.config.run import Run
from loadcalc.errors import LoadcalcError
from loadcalc.numeric.model import NumericModel
from loadcalc.results.channels import Channels, channels
from loadcalc.results.peaks import PeakTable, peak_table
from loadcalc.simulation.arrays import CircuitArrays, circuit_arrays, stop_arrays
from loadcalc.simulation.dig import simulate_dig
from loadcalc.simulation.dig_arrays import dig_arrays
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


class InitialStateError(LoadcalcError):
    """The run's initial pose is not a valid starting state (message names the field)."""


def initial_state(model: NumericModel, run: Run) -> np.ndarray:
    """y0: the initial pose at rest with chamber pressures holding it statically.

    Raises InitialStateError when the pose presses a rotational stop (start inside the stops).
    """
    lengths = np.array([run.initial_pose[c] for c in model.topology.cylinders])
    q0 = model.assemble(lengths)
    index, par = stop_arrays(run.machine)
    for name, (i, j), (ref, lo, hi, _, _) in zip(run.machine.stops, index, par, strict=True):
        rel = q0[i] - ref - (q0[j] if j >= 0 else 0.0)
        if not lo <= rel <= hi:
            raise InitialStateError(
                f"initial_pose: stop '{name}' is at {np.degrees(rel):.1f}° there, outside "
                f"{np.degrees(lo):.1f}…{np.degrees(hi):.1f}°"
            )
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
    if run.soil is None:
        sol = simulate(
            model, arrays, y0, run.duration, run.solver, run.output_interval, progress=progress
        )
        th = time_histories(model, arrays, sol)
    else:
        dig = dig_arrays(model, run)
        sol = simulate_dig(model, arrays, dig, np.concatenate([y0, [0.0, 0.0]]), run, progress)
        th = time_histories(model, arrays, sol, dig)
    ch = channels(model, th)
    return CaseResult(model, arrays, sol, th, ch, peak_table(ch))
