"""Step a scipy ODE solver to the first terminal event, sampling on a time grid.

``solve_ivp`` locates events with ``brentq`` on the step's interpolant and fails ("f(a) and
f(b) must have different signs") when the interpolant does not reproduce the accepted states
at the step's ends, which LSODA's interpolant can miss for stiff steps. Here the sign change
is detected on the accepted states themselves and then located on the interpolant; where the
interpolant does not bracket it, the event is put at the step's end (an error below one step,
≤ ``max_step``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from loadcalc.numeric.events import crossed


@dataclass(frozen=True)
class Segment:
    """Samples up to the end of the segment, and the event that ended it (if any)."""

    t: np.ndarray  # (ns,) [s]
    y: np.ndarray  # (ns, n_state)
    event: int | None  # index into the events, None: reached t_end
    t_end: float  # event time, or t_end
    y_end: np.ndarray


def integrate_to_event(
    fun: Callable,
    t0: float,
    y0: np.ndarray,
    t_end: float,
    t_eval: np.ndarray,
    events: Sequence[Callable],
    *,
    method: str,
    rtol: float,
    atol: np.ndarray,
    max_step: float,
) -> Segment:
    """Integrate from (t0, y0) until ``t_end`` or the first event whose function (with
    attribute ``direction``) crosses zero; samples at the ``t_eval`` times up to there.

    Raises RuntimeError when the solver fails (message from scipy).
    """
    import scipy.integrate  # only the scipy methods need it (0.5 s to import)

    solver = getattr(scipy.integrate, method)(
        fun, t0, y0, t_end, rtol=rtol, atol=atol, max_step=max_step
    )
    g_old = [float(e(t0, y0)) for e in events]
    ts: list[np.ndarray] = []
    ys: list[np.ndarray] = []
    k = 0  # next t_eval index
    while solver.status == "running":
        solver.step()
        if solver.status == "failed":
            raise RuntimeError(f"at t = {solver.t:.4f} s: step failed")
        t_old, t_new, y_new = solver.t_old, solver.t, solver.y
        dense = solver.dense_output()
        g_new = [float(e(t_new, y_new)) for e in events]
        hits = []
        for i, e in enumerate(events):
            if crossed(g_old[i], g_new[i], getattr(e, "direction", 0)):
                hits.append((_locate(e, dense, t_old, t_new), i))
        stop = min(hits) if hits else None
        t_stop = stop[0] if stop else t_new
        j = k
        while j < t_eval.size and t_eval[j] <= t_stop:
            j += 1
        if j > k:
            ts.append(t_eval[k:j])
            ys.append(np.atleast_2d(dense(t_eval[k:j]).T))
            k = j
        if stop:
            y_stop = y_new if t_stop == t_new else dense(t_stop)
            return _segment(ts, ys, y0.size, stop[1], t_stop, np.asarray(y_stop, float))
        g_old = g_new
    return _segment(ts, ys, y0.size, None, solver.t, np.asarray(solver.y, float))


def _locate(event: Callable, dense, t_old: float, t_new: float) -> float:
    a, b = float(event(t_old, dense(t_old))), float(event(t_new, dense(t_new)))
    if a == 0.0:
        return t_old
    if a * b > 0.0:  # the interpolant does not bracket the crossing: take the step's end
        return t_new
    from scipy.optimize import brentq

    return brentq(lambda t: float(event(t, dense(t))), t_old, t_new, xtol=1e-9, rtol=1e-12)


def _segment(ts, ys, n, event, t_end, y_end) -> Segment:
    t = np.concatenate(ts) if ts else np.empty(0)
    y = np.concatenate(ys) if ys else np.empty((0, n))
    return Segment(t, y, event, float(t_end), y_end)
