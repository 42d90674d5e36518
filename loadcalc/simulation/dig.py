"""Integrate a dig cycle phase by phase ([W] §2.3, Fig. 7): crowding, filling, rollback, then
a short settling time with the levers released. Each phase is one integration whose terminal
events are the phase's exits (``loadcalc.physics.soil.phases``), detected on the accepted steps and
located on the step's interpolant (:mod:`loadcalc.simulation.stepping`); the state at the
event is where the next phase starts, so a transition is located to the integrator's accuracy,
not to an output sample. The compiled NDF integrator does both inside one call per phase.

States y = [L, dL/dt, P_pis, P_rod (n each), s, P]: cylinder lengths [m], rates [m/s], chamber
pressures [Pa], vehicle travel [m] and payload area [m²] (loadcalc.physics.soil.accumulation).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from loadcalc.config.run import Run
from loadcalc.numeric.dig_layout import OBS_NAMES
from loadcalc.numeric.kernel_args import Case
from loadcalc.physics.soil.cutting import RAKE_MIN
from loadcalc.physics.soil.phases import (
    CROWDING,
    FILLING,
    FILLING_PAYLOAD,
    ROLLBACK,
    SETTLE,
    SETTLING,
    Crowding,
    Filling,
    Rollback,
)
from loadcalc.simulation.integrate import (
    Budget,
    SimulationError,
    Solution,
    counted_rhs,
    failure_message,
    tolerances,
)
from loadcalc.simulation.ndf import IntegrationFailure, integrate_segment, settings
from loadcalc.simulation.prepare import PreparedCase
from loadcalc.simulation.stepping import integrate_to_event

PHASE_NAMES = ("approach", Crowding.name, Filling.name, Rollback.name, "settle")
_OBS = {name: i for i, name in enumerate(OBS_NAMES)}


@dataclass(frozen=True)
class Transition:
    """A phase change: when, from which phase to which, and the exit that fired."""

    time: float  # [s]
    from_phase: int
    to_phase: int
    reason: str


@dataclass(frozen=True)
class DigSolution(Solution):
    """Sampled states of a dig cycle with each sample's phase."""

    phase: np.ndarray  # (ns,) phase code (1 crowding, 2 filling, 3 rollback, 4 settle)
    phase_start: np.ndarray  # (ns,) start time of the sample's phase [s]
    wedge_end: np.ndarray  # (ns,) wedge area at the end of filling [m²] (0 before)
    t_end: np.ndarray  # (ns,) time filling ended [s] (0 before)
    transitions: tuple[Transition, ...]
    end_reason: str


def rake_limit(run: Run) -> float:
    """Phase 2 ends below this rake [rad]: the run's value, else the lowest rake of the wedge
    factors, max(θ − δ, 10°) (under θ − δ the wedge of (24) has no interior minimum)."""
    if run.dig.rake_limit_deg is not None:
        return float(np.radians(run.dig.rake_limit_deg))
    return float(max(np.radians(run.soil.repose_deg - run.soil.delta_deg), RAKE_MIN))


def _exit(phase, name: str, observable: str, threshold: float, direction: int):
    """One terminal event of ``phase`` (a class of loadcalc.physics.soil.phases), by its exit
    name."""
    if name not in phase.exits:  # pragma: no cover - a programming error
        raise KeyError(f"{phase.name} has no exit {name!r}")
    return name, observable, threshold, direction


def _exits(run: Run) -> dict[int, list[tuple[str, str, float, int]]]:
    """Per phase: (exit name, observable, threshold, direction) of its terminal events."""
    bucket, dig = run.machine.tool.bucket, run.dig
    filling = [
        _exit(Filling, "rake_limit", "rake", rake_limit(run), -1),
        _exit(Filling, "volume_limit", "volume", bucket.heaped_capacity, 1),
        _exit(Filling, "breakout", "depth", 0.0, -1),
        _exit(Filling, "full_roll", "roll_margin", 0.0, -1),
    ]
    if bucket.rated_payload is not None:
        filling.insert(1, _exit(Filling, "mass_limit", "mass", bucket.rated_payload, 1))
    return {
        CROWDING: [
            _exit(Crowding, "critical_speed", "vehicle_speed", dig.critical_speed, -1),
            _exit(Crowding, "critical_engagement", "engaged_length", bucket.floor_length, 1),
        ],
        FILLING: filling,
        ROLLBACK: [_exit(Rollback, "full_roll", "roll_margin", 0.0, -1)],
        SETTLE: [],
    }


def simulate_dig(
    prepared: PreparedCase, progress: Callable[[float], None] | None = None
) -> DigSolution:
    """Integrate the dig cycle from its initial state until full roll plus the settling time
    (or the run's duration, whichever comes first) and sample every ``run.output_interval``."""
    model, arrays, dig, run = prepared.model, prepared.arrays, prepared.dig, prepared.run
    y0 = prepared.y0
    k, n, solver = model.k, model.n_cyl, run.solver
    duration, dt = run.duration, run.output_interval
    qd = prepared.q0[model.n_ind :].copy()
    ext = np.zeros(model.n_ext)
    atol = tolerances(n, solver, model.n_el, dig=True, swing=run.swing)
    grid = np.arange(0.0, duration + 0.5 * dt, dt)
    grid = grid[grid <= duration]
    exits = _exits(run)
    template_length = max(lever.time[-1] for lever in run.operator.dig.filling.values())
    count = [0]
    last = [0.0]
    now = [0.0]
    samples = _PhaseSamples()
    transitions: list[Transition] = []
    phase, t, y, t0 = CROWDING, 0.0, np.asarray(y0, float), 0.0
    wedge_end, t_filled = 0.0, 0.0
    end_reason = "duration"
    start_wall = time.perf_counter()
    budget = Budget.of(run.limits)
    while True:
        case = Case(
            model.linkage,
            arrays.circuit,
            dig.levers(phase),
            ext,
            dig.phase(phase, t0, wedge_end, t_filled),
            arrays.loads,
            arrays.servo_args,
            arrays.water,
            arrays.seabed,
            arrays.swing,
        )
        fun, observe = _callbacks(k, case, qd, count, now, last, progress, duration, budget)
        events = [_event(observe, *spec[1:]) for spec in exits[phase]]
        names = [spec[0] for spec in exits[phase]]
        if FILLING_PAYLOAD[phase]:
            events.append(_time_event(t0 + template_length))
            names.append(_exit(Filling, "template_end", "", 0.0, 1)[0])
        fired = _already(events, names, t, y)
        t_end = min(duration, t + run.dig.settle_time) if SETTLING[phase] else duration
        if fired is None and t_end > t:
            mask = (grid > t) | ((grid == 0.0) & (t == 0.0))
            t_eval = grid[mask & (grid <= t_end)]
            ev = tuple((_OBS[s[1]], s[2], s[3]) for s in exits[phase])
            t_event = t0 + template_length if FILLING_PAYLOAD[phase] else np.inf
            try:
                seg = _phase_segment(
                    model,
                    case,
                    qd,
                    solver,
                    atol,
                    t,
                    y,
                    t_end,
                    t_eval,
                    ev,
                    t_event,
                    fun,
                    events,
                    count,
                    progress,
                    budget.max_rhs - count[0],
                )
            except IntegrationFailure as exc:
                raise SimulationError(f"{PHASE_NAMES[phase]}: {exc}") from None
            except (ValueError, RuntimeError, np.linalg.LinAlgError, ZeroDivisionError) as exc:
                message = failure_message(exc, now[0])
                raise SimulationError(f"{PHASE_NAMES[phase]}: {message}") from None
            if not (np.all(np.isfinite(seg.y)) and np.all(np.isfinite(seg.y_end))):
                raise SimulationError(
                    f"solver diverged before t = {seg.t_end:.4f} s in {PHASE_NAMES[phase]}"
                )
            samples.add(seg, phase, t0, wedge_end, t_filled)
            if seg.event is not None:
                fired = (names[seg.event], seg.t_end, seg.y_end)
            else:
                t, y = seg.t_end, seg.y_end
        if fired is None:
            end_reason = "settled" if SETTLING[phase] else "duration"
            break
        reason, t, y = fired[0], float(fired[1]), np.asarray(fired[2], float)
        new = phase + 1
        if FILLING_PAYLOAD[phase]:
            wedge_end, t_filled = float(observe(t, y)[_OBS["wedge_area"]]), t
        transitions.append(Transition(t, phase, new, reason))
        phase, t0 = new, t
    wall = time.perf_counter() - start_wall
    if progress is not None:
        progress(duration)
    return samples.solution(count[0], wall, tuple(transitions), end_reason)


class _PhaseSamples:
    """The output samples of the phases as they are integrated, each with its phase."""

    def __init__(self):
        self.t, self.y, self.phase, self.start, self.wedge, self.end = [], [], [], [], [], []

    def add(self, seg, phase: int, t0: float, wedge_end: float, t_filled: float) -> None:
        self.t.append(seg.t)
        self.y.append(seg.y)
        self.phase.append(np.full(seg.t.size, phase, dtype=np.int64))
        self.start.append(np.full(seg.t.size, t0))
        self.wedge.append(np.full(seg.t.size, wedge_end))
        self.end.append(np.full(seg.t.size, t_filled))

    def solution(self, n_rhs: int, wall: float, transitions, end_reason: str) -> DigSolution:
        return DigSolution(
            t=np.concatenate(self.t),
            y=np.ascontiguousarray(np.concatenate(self.y)),
            n_rhs=n_rhs,
            wall_time=wall,
            phase=np.concatenate(self.phase),
            phase_start=np.concatenate(self.start),
            wedge_end=np.concatenate(self.wedge),
            t_end=np.concatenate(self.end),
            transitions=transitions,
            end_reason=end_reason,
        )


def _callbacks(k, case, qd, count, now, last, progress, duration, budget):
    """The right-hand side and the event observables of one phase as functions of (t, y), for
    the scipy methods; the right-hand side counts its calls and reports progress."""
    fun = counted_rhs(k, case, qd, count, now, progress, duration, last, budget)
    memo: dict = {}

    def observe(tt, yy):
        # the events of a step all ask at the same (t, y): evaluate once
        key = (tt, yy.tobytes())
        if memo.get("key") != key:
            memo["key"] = key
            memo["obs"] = k.case_observe(tt, np.ascontiguousarray(yy), qd, case)
        return memo["obs"]

    return fun, observe


def _phase_segment(
    model,
    case,
    qd,
    solver,
    atol,
    t,
    y,
    t_end,
    t_eval,
    ev,
    t_event,
    fun,
    events,
    count,
    progress,
    max_rhs,
):
    """One phase's integration from (t, y) to t_end or its first exit: by the compiled NDF
    (the exits ``ev`` as (observable, threshold, direction), and the time event), or by a
    scipy method stepped to the events of ``events``."""
    if solver.method == "NDF":
        seg, counters = integrate_segment(
            model,
            case,
            qd,
            t,
            y,
            t_end,
            t_eval,
            settings(solver, atol, max_rhs),
            events=ev,
            t_event=t_event,
        )
        count[0] += counters.rhs
        if progress is not None:
            progress(seg.t_end)
        return seg
    return integrate_to_event(
        fun,
        t,
        y,
        t_end,
        t_eval,
        events,
        method=solver.method,
        rtol=solver.rtol,
        atol=atol,
        max_step=solver.max_step,
    )


def _event(observe, observable: str, threshold: float, direction: int):
    index = _OBS[observable]

    def event(t, y):
        return float(observe(t, y)[index] - threshold)

    event.terminal = True
    event.direction = direction
    return event


def _time_event(t_stop: float):
    def event(t, y):
        return float(t - t_stop)

    event.terminal = True
    event.direction = 1
    return event


def _already(events, names, t, y):
    """An exit whose condition holds at the start of the phase fires at once."""
    for event, name in zip(events, names, strict=True):
        value = event(t, y)
        if (event.direction < 0 and value <= 0.0) or (event.direction > 0 and value >= 0.0):
            return name, t, y
    return None
