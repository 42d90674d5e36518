"""Run the compiled NDF integrator (:mod:`loadcalc.numeric.kernels.bdf`) over one segment of
a run: from a state to an end time or the first terminal event, sampled on a time grid."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.numeric.kernel_args import Case
from loadcalc.numeric.kernel_results import Events, Settings, Status
from loadcalc.numeric.model import NumericModel
from loadcalc.numeric.state_layout import LENGTH, P_PISTON, P_ROD, RATE, columns
from loadcalc.simulation.stepping import Segment

FAILURES = {
    Status.STEP_TOO_SMALL: "the step size fell below the time resolution (a load grew without "
    "bound or the linkage left its assembly)",
    Status.NOT_FINITE: "the state became NaN (the linkage left its assembly or a load grew "
    "without bound)",
    Status.NO_PROGRESS: "the run's limits.max_rhs_calls right-hand-side evaluations were "
    "spent before the end (steps far smaller than normal: a stiffness or a load the model cannot "
    "follow; raise the limit to go on)",
}
"""What a failed call of the compiled integrator means, by its status."""


@dataclass(frozen=True)
class Counters:
    """Work of one or more segments."""

    rhs: int = 0  # right-hand-side calls
    jacobians: int = 0
    factorisations: int = 0
    steps: int = 0  # accepted
    rejected: int = 0

    def __add__(self, other: Counters) -> Counters:
        return Counters(*(a + b for a, b in zip(self.astuple(), other.astuple(), strict=True)))

    def astuple(self) -> tuple[int, ...]:
        return (self.rhs, self.jacobians, self.factorisations, self.steps, self.rejected)


class IntegrationFailure(RuntimeError):
    """The compiled integrator stopped early (message: why and when; ``y`` the last state)."""

    def __init__(self, message: str, y: np.ndarray | None = None):
        super().__init__(message)
        self.y = y


def out_of_range(model: NumericModel, fpar: np.ndarray, gpar: np.ndarray, y: np.ndarray) -> str:
    """The first state of y that left its physical range, in words ('' if none did): a
    cylinder beyond its stroke, a rate above 20 m/s, a pressure below −1 MPa or above ten
    times the relief."""
    from loadcalc.numeric.circuit_layout import FP_LMAX, FP_LMIN, GP_RELIEF

    n = model.n_cyl
    names = model.topology.cylinders
    relief = gpar[GP_RELIEF]
    lengths, rates = y[columns(LENGTH, n)], y[columns(RATE, n)]
    for i, c in enumerate(names):
        length, lo, hi = lengths[i], fpar[i, FP_LMIN], fpar[i, FP_LMAX]
        if not np.isfinite(length) or not lo - 0.05 <= length <= hi + 0.05:
            return f"cylinder '{c}' length {length:.4g} m, its stroke {lo:.4g}–{hi:.4g} m"
    for i, c in enumerate(names):
        if not np.isfinite(rates[i]) or abs(rates[i]) > 20.0:
            return f"cylinder '{c}' rate {rates[i]:.4g} m/s"
    for side, k in (("piston", P_PISTON), ("rod", P_ROD)):
        for i, c in enumerate(names):
            p = y[columns(k, n)][i]
            if not np.isfinite(p) or p < -1e6 or p > 10.0 * relief:
                return f"cylinder '{c}' {side}-side pressure {p:.4g} Pa"
    return ""


def settings(solver, atol: np.ndarray, max_rhs: int) -> Settings:
    """The compiled integrator's settings from a run's ``solver`` section, the absolute
    tolerance of every state and the right-hand-side evaluations left in the run's budget."""
    return Settings(
        float(solver.rtol),
        np.asarray(atol, float),
        float(solver.max_step),
        int(solver.max_order),
        int(max_rhs),
    )


def integrate_segment(
    model: NumericModel,
    case: Case,
    qd: np.ndarray,
    t0: float,
    y0: np.ndarray,
    t_end: float,
    t_eval: np.ndarray,
    opts: Settings,
    *,
    events: tuple[tuple[int, float, int], ...] = (),
    t_event: float = np.inf,
) -> tuple[Segment, Counters]:
    """Integrate from (t0, y0) to t_end or the first event: ``events`` are (observable index
    of dig_layout.OBS_NAMES, threshold, direction); ``t_event`` a time event, reported as
    index ``len(events)``; ``opts`` (:func:`settings`) bounds the right-hand-side evaluations
    too (NO_PROGRESS beyond). ``qd`` (the warm start of the position solve) is updated.

    Raises IntegrationFailure when the integrator stops early.
    """
    ev = Events(
        np.array([e[0] for e in events], dtype=np.int64),
        np.array([e[1] for e in events], dtype=float),
        np.array([e[2] for e in events], dtype=np.int64),
        float(t_event),
    )
    y0 = np.ascontiguousarray(y0, dtype=float)
    t_eval = np.ascontiguousarray(t_eval, dtype=float)
    try:
        res = model.k.integrate_case(float(t0), y0, float(t_end), t_eval, opts, qd, case, ev)
    except (ZeroDivisionError, np.linalg.LinAlgError, ValueError) as exc:  # raised in numba
        raise IntegrationFailure(
            f"diverged after t = {t0:.4f} s: the right-hand side failed ({type(exc).__name__}: "
            f"{exc}); a state left its physical range",
            np.asarray(y0, float),
        ) from None
    counters = Counters(*(int(c) for c in res.counters))
    status = Status(int(res.status))
    if status in FAILURES:
        y_stop = np.asarray(res.y_stop)
        where = out_of_range(model, case.circuit.fpar, case.circuit.gpar, y_stop)
        where = f"; first out of range: {where}" if where else ""
        what = "no progress" if status is Status.NO_PROGRESS else "diverged"
        raise IntegrationFailure(
            f"{what} near t = {res.t_stop:.4f} s: {FAILURES[status]}{where}", y_stop
        )
    k = res.n_samples
    event = int(res.event) if status is Status.EVENT else None
    segment = Segment(
        np.asarray(t_eval[:k], float),
        res.samples[:k].copy(),
        event,
        float(res.t_stop),
        np.asarray(res.y_stop, float),
    )
    return segment, counters
