"""One run from a resolved run to its load tables: prepare, solve, histories, channels,
labels, peaks. It connects the stages and adds nothing of its own.

It sits above every stage it calls (config → numeric → simulation → loads), so no stage
imports another stage above it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from loadcalc.config.run import Run
from loadcalc.loads.channels import Channels, channels
from loadcalc.loads.mechanism import SampleLabels, classify
from loadcalc.loads.peaks import PeakTable, peak_table
from loadcalc.numeric.model import NumericModel
from loadcalc.simulation.arrays import CircuitArrays
from loadcalc.simulation.dig import simulate_dig
from loadcalc.simulation.histories import TimeHistories, time_histories
from loadcalc.simulation.integrate import Solution, simulate
from loadcalc.simulation.prepare import PreparedCase, prepare
from loadcalc.simulation.servo_arrays import PathReference


@dataclass(frozen=True)
class CaseResult:
    """A simulated run: what it was prepared from, its solution and its load tables."""

    model: NumericModel
    arrays: CircuitArrays
    solution: Solution
    histories: TimeHistories
    channels: Channels
    peaks: PeakTable
    labels: SampleLabels  # phase and mechanism of every sample
    path: PathReference | None = None  # a servo operator's tool path


def solve(prepared: PreparedCase, progress: Callable[[float], None] | None = None) -> Solution:
    """The run's solution: a lever cycle in one integration, a dig cycle phase by phase."""
    if prepared.dig is None:
        return simulate(prepared, progress=progress)
    return simulate_dig(prepared, progress)


def run_case(
    run: Run, model: NumericModel | None = None, progress: Callable[[float], None] | None = None
) -> CaseResult:
    """Simulate ``run`` and reduce it to time histories, channels and the peak table."""
    prepared = prepare(run, model)
    sol = solve(prepared, progress)
    th = time_histories(prepared, sol)
    ch = channels(prepared.model, th, prepared.path)
    throw = dict(zip(prepared.model.topology.cylinders, th.throw.T, strict=True))
    transfer = run.dig.wedge_transfer_time if run.dig is not None else 0.0
    labels = classify(run.machine, ch, throw, th.soil, transfer, tuple(run.loads))
    peaks = peak_table(ch, labels=labels)
    return CaseResult(prepared.model, prepared.arrays, sol, th, ch, peaks, labels, prepared.path)
