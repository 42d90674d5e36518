"""One run from a resolved run file to its load tables; connects the stages, nothing more.

It sits above every stage (config → model → numeric → simulation → results), so no stage
imports another stage above it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from loadcalc.config.run import Run
from loadcalc.core.errors import LoadcalcError
from loadcalc.loads.channels import Channels, channels
from loadcalc.loads.mechanism import SampleLabels, classify
from loadcalc.loads.peaks import PeakTable, peak_table
from loadcalc.mechanics.stop_geometry import relative_rotation, stop_geometry
from loadcalc.numeric.model import NumericModel
from loadcalc.simulation.arrays import CircuitArrays, circuit_arrays
from loadcalc.simulation.dig import simulate_dig
from loadcalc.simulation.dig_arrays import dig_arrays
from loadcalc.simulation.histories import TimeHistories, time_histories
from loadcalc.simulation.initial import holding_forces, static_pressures
from loadcalc.simulation.integrate import Solution, simulate
from loadcalc.simulation.load_arrays import prescribed_arrays
from loadcalc.simulation.servo_arrays import PathReference, servo_arrays


@dataclass(frozen=True)
class CaseResult:
    model: NumericModel
    arrays: CircuitArrays
    solution: Solution
    histories: TimeHistories
    channels: Channels
    peaks: PeakTable
    labels: SampleLabels  # phase and mechanism of every sample
    path: PathReference | None = None  # a servo operator's tool path


class InitialStateError(LoadcalcError):
    """The run's initial pose is not a valid starting state (message names the field)."""


def initial_pose(model: NumericModel, run: Run) -> np.ndarray:
    """q at the run's initial cylinder lengths (assembled once per run and handed on)."""
    return model.assemble([run.initial_pose[c] for c in model.topology.cylinders])


def initial_state(model: NumericModel, run: Run, q0: np.ndarray | None = None) -> np.ndarray:
    """y0: the initial pose q0 (default: :func:`initial_pose`) at rest with chamber pressures
    holding it statically.

    Raises InitialStateError when the pose presses a stop block (start clear of the stops).
    """
    q0 = initial_pose(model, run) if q0 is None else q0
    lengths = q0[: model.n_ind].copy()
    angle = dict(zip(model.topology.q_dep, q0[model.n_ind :], strict=True))
    for name in run.machine.stops:
        geo = stop_geometry(run.machine, name)
        rel = relative_rotation(geo, angle[f"th_{geo.body}"], angle.get(f"th_{geo.carrier}", 0.0))
        if geo.sign * (rel - geo.contact) > 0.0:
            side = "above" if geo.sign > 0 else "below"
            raise InitialStateError(
                f"initial_pose: stop '{name}' is at {np.degrees(rel):.1f}° there, {side} its "
                f"contact angle {np.degrees(geo.contact):.1f}°"
            )
    forces = holding_forces(model, q0, initial_loads(model, run, q0))
    p_tank = run.machine.hydraulics.tank_pressure
    p_pis, p_rod = static_pressures(run.machine, forces, run.initial_rod_pressure, p_tank)
    return np.concatenate([lengths, np.zeros_like(lengths), p_pis, p_rod])


def initial_loads(model: NumericModel, run: Run, q0: np.ndarray) -> np.ndarray | None:
    """The external-load vector at t = 0 [N, N·m] of a run's prescribed loads (their value
    at t = 0, turned with the body at q0 when in its frame), or None without loads."""
    if not run.loads:
        return None
    ext = np.zeros(len(model.load_names) - 1 - model.n_ind)
    return model.k.prescribed_loads(0.0, q0, prescribed_arrays(model, run.loads), ext)


def run_model(run: Run) -> NumericModel:
    """The numeric model a run needs: its machine, with its prescribed loads' points."""
    return NumericModel(run.machine, loads=run.load_points())


def run_arrays(model: NumericModel, run: Run, q0: np.ndarray | None = None):
    """The circuit, lever, prescribed-load and servo tables of a run from pose q0 (default:
    :func:`initial_pose`), and the servo's tool path (None without one)."""
    arrays = circuit_arrays(run.machine, run.operator)
    if run.loads:
        arrays = replace(arrays, loads=prescribed_arrays(model, run.loads))
    servo = run.operator.servo
    if servo is None:
        return arrays, None
    q0 = initial_pose(model, run) if q0 is None else q0
    f0 = holding_forces(model, q0, initial_loads(model, run, q0))
    packed, path = servo_arrays(model, servo, q0, f0, run.duration)
    return replace(arrays, servo=packed), path


def run_case(
    run: Run, model: NumericModel | None = None, progress: Callable[[float], None] | None = None
) -> CaseResult:
    """Simulate ``run`` and reduce it to time histories, channels and the peak table."""
    model = model or run_model(run)
    q0 = initial_pose(model, run)
    arrays, path = run_arrays(model, run, q0)
    y0 = initial_state(model, run, q0)
    if run.soil is None:
        sol = simulate(
            model, arrays, y0, run.duration, run.solver, run.output_interval, progress=progress,
            q0=q0,
        )  # fmt: skip
        th = time_histories(model, arrays, sol, q0=q0)
    else:
        dig = dig_arrays(model, run, q0)
        y0 = np.concatenate([y0, [0.0, 0.0]])
        sol = simulate_dig(model, arrays, dig, y0, run, progress, q0=q0)
        th = time_histories(model, arrays, sol, dig, q0=q0)
    ch = channels(model, th, path)
    throw = dict(zip(model.topology.cylinders, th.throw.T, strict=True))
    transfer = run.dig.wedge_transfer_time if run.dig is not None else 0.0
    labels = classify(run.machine, ch, throw, th.soil, transfer, tuple(run.loads))
    return CaseResult(model, arrays, sol, th, ch, peak_table(ch, labels=labels), labels, path)
