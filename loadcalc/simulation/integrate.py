"""Integrate the hydraulically driven linkage over a run: the compiled NDF integrator
(:mod:`loadcalc.simulation.ndf`), or scipy's ``solve_ivp`` for reference.

States y are laid out by :mod:`loadcalc.numeric.state_layout` (lengths, rates, piston and
rod pressures of the n cylinders in topology order; m, m/s, Pa, Pa). The dependent coordinates are
solved by Newton inside every right-hand-side call (warm-started, see
:func:`loadcalc.numeric.kernels.case.case_rhs`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from loadcalc.config.run import Solver
from loadcalc.core.errors import LoadcalcError
from loadcalc.numeric.kernel_args import Case, no_dig
from loadcalc.simulation.ndf import IntegrationFailure, integrate_segment, settings
from loadcalc.simulation.prepare import PreparedCase


class SimulationError(LoadcalcError):
    """The integrator failed (diverged, or the linkage left its assembly)."""


@dataclass(frozen=True)
class Solution:
    """Sampled states of a run."""

    t: np.ndarray  # (n,) [s]
    y: np.ndarray  # (n, 4·n_cyl)
    n_rhs: int  # right-hand-side evaluations
    wall_time: float  # [s]


def failure_message(exc: Exception, t: float) -> str:
    """One line on why the integration stopped near time t [s]."""
    if "NaN" in str(exc) or "nan" in str(exc):
        return (
            f"diverged near t = {t:.4f} s: the state became NaN (the linkage left its assembly "
            "or a load grew without bound)"
        )
    return f"failed near t = {t:.4f} s: {exc}"


def tolerances(
    n_cyl: int, solver: Solver, n_el: int = 0, dig: bool = False, swing: bool = False
) -> np.ndarray:
    """Absolute tolerance per state: lengths, rates, pressures, (``dig``) the travel and the
    payload area, (``swing``) the slew angle, its rate and the motor's line pressures with the
    length, velocity and pressure tolerances, then the elastic coordinates and their rates
    (``n_el`` each) with the length and velocity tolerances. On [H] case 1 of the flexible
    dredge a thousandth of them took 17× the right-hand-side calls for a tip path 8 µm and
    cylinder-force peaks 1.2e-6 closer (docs/flexible.md)."""
    parts = [
        np.full(n_cyl, solver.atol_length),
        np.full(n_cyl, solver.atol_velocity),
        np.full(2 * n_cyl, solver.atol_pressure),
    ]
    if dig:
        parts.append(np.full(2, solver.atol_length))
    if swing:
        parts.append(np.array([solver.atol_length, solver.atol_velocity]))
        parts.append(np.full(2, solver.atol_pressure))
    if n_el:
        parts += [np.full(n_el, solver.atol_length)]
        parts += [np.full(n_el, solver.atol_velocity)]
    return np.concatenate(parts)


@dataclass
class Budget:
    """How much work one run may take before it is ended as making no progress
    (``limits.max_rhs_calls`` and ``limits.max_wall_time``; docs/errors.md)."""

    max_rhs: int  # right-hand-side evaluations, every phase together
    max_wall: float  # wall-clock seconds of integration by a scipy method
    start: float = 0.0  # perf_counter at the start of the integration

    @classmethod
    def of(cls, limits) -> Budget:
        return cls(int(limits.max_rhs_calls), float(limits.max_wall_time), time.perf_counter())

    def check(self, calls: int, t: float, duration: float) -> None:
        """Raise SimulationError when the calls are spent, the wall-clock bound is passed, or
        (after a tenth of it) the pace so far would take more than ten times the bound."""
        if calls >= self.max_rhs:
            raise SimulationError(
                f"no progress: {calls:,} right-hand-side evaluations (limits.max_rhs_calls) "
                f"reached only t = {t:.4g} s of {duration:g} s"
            )
        wall = time.perf_counter() - self.start
        pace = wall * duration / t if t > 0.0 else math.inf
        if wall > self.max_wall or (wall > 0.1 * self.max_wall and pace > 10.0 * self.max_wall):
            raise SimulationError(
                f"no progress: t = {t:.4g} s of {duration:g} s after {wall:.0f} s of wall "
                f"time (limits.max_wall_time {self.max_wall:g} s; at this pace the run would "
                f"take {pace / 3600.0:.3g} h): the steps are far smaller than normal, a stiffness "
                "the method cannot follow (the compiled NDF can) or a load without bound"
            )


def counted_rhs(
    k, case, qd, count: list, now: list, progress, duration: float, last=None, budget=None
):
    """The compiled right-hand side as a function of (t, y) for scipy's methods: it counts its
    calls in ``count[0]``, keeps the last time asked in ``now[0]`` (for a failure's message),
    reports ``progress(t)`` every 1 % of ``duration`` after ``last[0]`` (shared by the phases
    of a dig cycle) and, every 200 calls, holds the run to its :class:`Budget`."""
    last = [0.0] if last is None else last

    def fun(t, y):
        count[0] += 1
        now[0] = t
        if progress is not None and t - last[0] > 0.01 * duration:
            last[0] = t
            progress(t)
        if budget is not None and count[0] % 200 == 0:
            budget.check(count[0], t, duration)
        return k.case_rhs(t, np.ascontiguousarray(y), qd, case)

    return fun


def simulate(
    prepared: PreparedCase,
    external: np.ndarray | None = None,
    progress: Callable[[float], None] | None = None,
) -> Solution:
    """Integrate a lever cycle from its initial state over [0, duration] and sample every
    ``output_interval``; ``external`` holds the external load channels constant (default 0)."""
    model, arrays, y0, run = prepared.model, prepared.arrays, prepared.y0, prepared.run
    duration, solver, output_interval = run.duration, run.solver, run.output_interval
    k = model.k
    n = model.n_cyl
    qd = prepared.q0[model.n_ind :].copy()
    ext = np.zeros(model.n_ext) if external is None else external
    ext = np.asarray(ext, float)
    case = Case(
        model.linkage,
        arrays.circuit,
        arrays.levers,
        ext,
        no_dig(n),
        arrays.loads,
        arrays.servo_args,
        arrays.water,
        arrays.seabed,
        arrays.swing,
    )
    count, now = [0], [0.0]
    budget = Budget.of(run.limits)
    fun = counted_rhs(k, case, qd, count, now, progress, duration, budget=budget)

    t_eval = np.arange(0.0, duration + 0.5 * output_interval, output_interval)
    t_eval = t_eval[t_eval <= duration]
    atol = tolerances(n, solver, model.n_el, dig=run.seabed is not None, swing=run.swing)
    start = time.perf_counter()
    if solver.method == "NDF":
        try:
            seg, counters = integrate_segment(
                model,
                case,
                qd,
                0.0,
                y0,
                duration,
                t_eval,
                settings(solver, atol, budget.max_rhs),
            )
        except IntegrationFailure as exc:
            raise SimulationError(str(exc)) from None
        if progress is not None:
            progress(duration)
        return Solution(seg.t, seg.y, counters.rhs, time.perf_counter() - start)
    from scipy.integrate import solve_ivp  # the reference methods only (0.5 s to import)

    try:
        sol = solve_ivp(
            fun,
            (0.0, duration),
            y0,
            method=solver.method,
            t_eval=t_eval,
            rtol=solver.rtol,
            atol=atol,
            max_step=solver.max_step,
        )
    except (ValueError, np.linalg.LinAlgError, ZeroDivisionError) as exc:
        raise SimulationError(failure_message(exc, now[0])) from None
    wall = time.perf_counter() - start
    if not sol.success or not np.all(np.isfinite(sol.y)):
        t_fail = sol.t[-1] if sol.t.size else 0.0
        raise SimulationError(f"solver diverged at t = {t_fail:.4f} s: {sol.message}")
    if progress is not None:
        progress(duration)
    return Solution(sol.t, sol.y.T.copy(), count[0], wall)
