"""Compiled stiff integrator of a run: variable-order, variable-step NDF/BDF with events.

The method is that of scipy's ``BDF`` (Shampine & Reichelt 1997, "The MATLAB ODE Suite",
SIAM J. Sci. Comput. 18: the numerical differentiation formulas of orders 1–5 in the
backward-difference form, quasi-constant step size, simplified Newton with a Jacobian reused
until Newton converges slowly, error estimate from the difference of order k + 1), written
here as compiled code so that the right-hand side is called without leaving machine code:
one call integrates a whole phase of a run. The Jacobian is by forward differences, one
right-hand side per state.

Terminal events are observables of :func:`case_observe` crossing a threshold in a given
direction (and optionally a time): the crossing is detected on the accepted states and
located on the step's interpolant by the Illinois method to 1e-10 s; where the interpolant
does not bracket it, the event is put at the step's end.

States and ``case`` are those of :func:`case_rhs`; times [s].
"""

import math

import numpy as np

from loadcalc.core.dense import lu_factor, lu_solve
from loadcalc.core.jit import inline_kernel, kernel
from loadcalc.numeric.events import crossed
from loadcalc.numeric.kernel_results import (
    STATUS_EVENT,
    STATUS_NO_PROGRESS,
    STATUS_NOT_FINITE,
    STATUS_OK,
    STATUS_STEP_TOO_SMALL,
    Integration,
)
from loadcalc.numeric.kernels.case import case_observe, case_rhs

MAX_ORDER = 5
NEWTON_MAXITER = 4
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
EPS = np.finfo(np.float64).eps
KAPPA = np.array([0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0])
GAMMA = np.array([0.0, 1.0, 1.5, 11.0 / 6.0, 25.0 / 12.0, 137.0 / 60.0])
ALPHA = (1.0 - KAPPA) * GAMMA
ERROR_CONST = KAPPA * GAMMA + 1.0 / np.arange(1, MAX_ORDER + 2)


@kernel
def _rms(x):
    return math.sqrt(np.sum(x * x) / x.size)


@kernel
def _compute_r(order, factor):
    """The matrix that rescales the differences to a step ``factor`` times the current."""
    m = np.zeros((order + 1, order + 1))
    m[0, :] = 1.0
    for i in range(1, order + 1):
        for j in range(1, order + 1):
            m[i, j] = (i - 1 - factor * j) / i
    for i in range(1, order + 1):
        for j in range(order + 1):
            m[i, j] *= m[i - 1, j]
    return m


@kernel
def _change_d(d, order, factor):
    """Rescale the backward differences d (in place) to a new step size."""
    r, u = _compute_r(order, factor), _compute_r(order, 1.0)
    m = order + 1
    ru = np.zeros((m, m))
    for i in range(m):
        for k in range(m):
            for j in range(m):
                ru[i, j] += r[i, k] * u[k, j]
    old = d[:m].copy()
    for j in range(m):
        d[j] = 0.0
        for i in range(m):
            d[j] += ru[i, j] * old[i]


@kernel
def _dense(t, t_new, h, order, d):
    """The step's interpolating polynomial at t (h signed, d after the step)."""
    y = d[0].copy()
    p = 1.0
    for j in range(1, order + 1):
        p *= (t - (t_new - h * (j - 1))) / (h * j)
        y += d[j] * p
    return y


@kernel
def _jacobian(g, t, y, f, qd, case, atol, rtol):
    """∂f/∂y by forward differences (one right-hand side per state)."""
    n = y.size
    jac = np.empty((n, n))
    for j in range(n):
        step = math.sqrt(EPS) * max(abs(y[j]), atol[j] / rtol)
        yp = y.copy()
        yp[j] += step
        step = yp[j] - y[j]
        jac[:, j] = (case_rhs(g, t, yp, qd, case) - f) / step
    return jac


@kernel
def _events(g, t, y, qd, case, ev):
    """Event functions at (t, y): observables minus thresholds, then t − the time event."""
    val = np.empty(ev.observable.size + 1)
    if ev.observable.size > 0:
        obs = case_observe(g, t, y, qd, case)
        for i in range(ev.observable.size):
            val[i] = obs[ev.observable[i]] - ev.threshold[i]
    val[ev.observable.size] = t - ev.time
    return val


@kernel
def _locate(g, i, t_old, t_new, h, order, d, qd, case, ev):
    """Time of event i's crossing within the step, on the interpolant (Illinois method)."""
    a, b = t_old, t_new
    ga = _events(g, a, _dense(a, t_new, h, order, d), qd, case, ev)[i]
    gb = _events(g, b, _dense(b, t_new, h, order, d), qd, case, ev)[i]
    if ga == 0.0:
        return t_old
    if ga * gb > 0.0:  # the interpolant does not bracket the crossing: the step's end
        return t_new
    side = 0
    for _ in range(200):
        c = b - gb * (b - a) / (gb - ga)
        gc = _events(g, c, _dense(c, t_new, h, order, d), qd, case, ev)[i]
        if gc == 0.0 or abs(b - a) < 1e-10:
            return c
        if gc * gb < 0.0:
            a, ga = b, gb
            side = 0
        else:
            if side == 1:
                ga *= 0.5
            side = 1
        b, gb = c, gc
    return b if ga * gb != 0.0 else c


@inline_kernel
def _initial_step(g, t, y, f, qd, case, atol, rtol, interval, max_step, count):
    """First step size (Hairer, Nørsett & Wanner, as scipy's select_initial_step, order 1)."""
    scale = atol + rtol * np.abs(y)
    d0, d1 = _rms(y / scale), _rms(f / scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    f1 = case_rhs(g, t + h0, y + h0 * f, qd, case)
    count[0] += 1
    d2 = _rms((f1 - f) / scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.5
    return min(100.0 * h0, h1, interval, max_step)


@inline_kernel
def _predict(d, order):
    """The predictor Σ d_j (j ≤ order) and ψ = Σ γ_j·d_j / α_order (j ≥ 1) of the NDF step."""
    n = d.shape[1]
    y_pred = np.zeros(n)
    for j in range(order + 1):
        y_pred += d[j]
    psi = np.zeros(n)
    for j in range(1, order + 1):
        psi += d[j] * GAMMA[j]
    psi /= ALPHA[order]
    return y_pred, psi


@inline_kernel
def _update_differences(d, dd, order):
    """The backward differences after an accepted step with correction dd (in place):
    d^{j+1} y_n = d^j y_n − d^j y_{n−1}."""
    d[order + 2] = dd - d[order + 1]
    d[order + 1] = dd
    for j in range(order, -1, -1):
        d[j] += d[j + 1]


@inline_kernel
def _new_order(d, order, max_order, error_norm, scale, safety):
    """(order change −1, 0 or +1, step factor) from the error estimates of the orders around
    the current one, after order + 1 steps of equal size."""
    em = math.inf
    ep = math.inf
    if order > 1:
        em = _rms(ERROR_CONST[order - 1] * d[order] / scale)
    if order < max_order:
        ep = _rms(ERROR_CONST[order + 1] * d[order + 2] / scale)
    norms = np.array([em, error_norm, ep])
    best, delta = -1.0, 0
    for j in range(3):
        fac = norms[j] ** (-1.0 / (order + j)) if norms[j] > 0.0 else math.inf
        if fac > best:
            best, delta = fac, j - 1
    return delta, min(MAX_FACTOR, safety * best)


@inline_kernel
def _first_event(g, g_old, g_new, t_old, t, h, order, d, qd, case, ev):
    """(index, time) of the earliest event crossed in the step from t_old to t, located on
    the step's interpolant; (−1, t) when none was."""
    hit, t_stop = -1, t
    for i in range(g_new.size):
        direction = ev.direction[i] if i < ev.observable.size else 1
        if crossed(g_old[i], g_new[i], direction):
            ti = _locate(g, i, t_old, t, h, order, d, qd, case, ev)
            if hit < 0 or ti < t_stop:
                hit, t_stop = i, ti
    return hit, t_stop


@inline_kernel
def _fill(out, k_out, t_eval, t_until, t, h, order, d):
    """Samples of the interpolant at every t_eval up to t_until; returns the rows filled."""
    while k_out < t_eval.size and t_eval[k_out] <= t_until:
        out[k_out] = _dense(t_eval[k_out], t, h, order, d)
        k_out += 1
    return k_out


@kernel
def integrate_case(g, t0, y0, t_end, t_eval, opts, qd, case, ev):
    """Integrate case_rhs from (t0, y0) to t_end or the first terminal event.

    t_eval: sample times (ascending; those in [t0, stop] are filled); ``opts`` a
    :class:`~loadcalc.numeric.kernel_results.Settings`, ``ev`` the terminal
    :class:`~loadcalc.numeric.kernel_results.Events`. qd is the warm start of the position
    solve (updated in place). Returns an :class:`~loadcalc.numeric.kernel_results.Integration`.

    The step attempts and their simplified Newton iteration stay in this one loop: as
    functions of their own (even inlined) they cost 5 % of a run's integration time, in the
    reference counting of the arrays they pass (docs/solver.md).
    """
    atol, rtol, max_step = opts.atol, opts.rtol, opts.max_step
    n = y0.size
    count = np.zeros(5, dtype=np.int64)
    out = np.empty((t_eval.size, n))
    k_out = 0
    while k_out < t_eval.size and t_eval[k_out] <= t0:
        out[k_out] = y0
        k_out += 1
    t = t0
    y = y0.copy()
    f = case_rhs(g, t, y, qd, case)
    count[0] += 1
    if not np.all(np.isfinite(f)):
        return Integration(out, k_out, STATUS_NOT_FINITE, -1, t, y, count)
    g_old = _events(g, t, y, qd, case, ev)
    h_abs = _initial_step(g, t, y, f, qd, case, atol, rtol, t_end - t0, max_step, count)
    newton_tol = max(10.0 * EPS / rtol, min(0.03, rtol**0.5))
    d = np.zeros((MAX_ORDER + 3, n))
    d[0] = y
    d[1] = f * h_abs
    order = 1
    n_equal = 0
    jac = _jacobian(g, t, y, f, qd, case, atol, rtol)
    count[0] += n
    count[1] += 1
    lu = np.empty((n, n))
    piv = np.arange(n)
    lu_ok = False
    eta = 1.0  # rate / (1 − rate) of the last Newton solve's contraction
    h_step, order_step, d_step = h_abs, order, d[: order + 1].copy()
    while t < t_end:
        if count[0] >= opts.max_rhs:  # a bound on the work, which a compiled loop can count
            return Integration(out, k_out, STATUS_NO_PROGRESS, -1, t, y, count)
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if t_end - t <= min_step:  # a last sliver below the time resolution: done
            break
        h_clamped = max_step if h_abs > max_step else (min_step if h_abs < min_step else h_abs)
        if h_clamped != h_abs:
            _change_d(d, order, h_clamped / h_abs)
            h_abs = h_clamped
            n_equal = 0
        current_jac = False
        accepted = False
        y_new = y
        dd = np.zeros(n)
        n_iter = 0
        t_new = t
        scale = atol.copy()
        error_norm, safety = 0.0, 0.0
        while not accepted:
            if h_abs < min_step:
                return Integration(out, k_out, STATUS_STEP_TOO_SMALL, -1, t, y, count)
            t_new = t + h_abs
            if t_new > t_end:
                t_new = t_end
                _change_d(d, order, (t_new - t) / h_abs)
                n_equal = 0
                lu_ok = False
            h = t_new - t
            h_abs = h
            y_pred, psi = _predict(d, order)
            scale = atol + rtol * np.abs(y_pred)
            c = h / ALPHA[order]
            converged = False
            while not converged:
                if not lu_ok:
                    lu, piv = lu_factor(np.eye(n) - c * jac)
                    count[2] += 1
                    lu_ok = True
                # simplified Newton on the NDF equations
                y_new = y_pred.copy()
                dd = np.zeros(n)
                norm_old = -1.0
                n_iter = 0
                for it in range(NEWTON_MAXITER):
                    n_iter = it + 1
                    fk = case_rhs(g, t_new, y_new, qd, case)
                    count[0] += 1
                    if not np.all(np.isfinite(fk)):
                        break
                    dy = lu_solve(lu, piv, c * fk - psi - dd)
                    norm = _rms(dy / scale)
                    rate = norm / norm_old if norm_old > 0.0 else -1.0
                    if rate >= 0.0 and (
                        rate >= 1.0
                        or rate ** (NEWTON_MAXITER - it) / (1.0 - rate) * norm > newton_tol
                    ):
                        break
                    y_new += dy
                    dd += dy
                    # the contraction rate of the last Newton solve stands in for the first
                    # iteration's (Hairer & Wanner, RADAU5's FACCON): a step whose first
                    # correction is already small needs no second right-hand side
                    if rate < 0.0 and eta * norm < newton_tol:
                        converged = True
                        eta = max(eta, EPS) ** 0.8
                        break
                    if norm == 0.0 or (rate >= 0.0 and rate / (1.0 - rate) * norm < newton_tol):
                        converged = True
                        if rate > 0.0:
                            eta = rate / (1.0 - rate)
                        break
                    norm_old = norm
                if not converged:
                    eta = 1.0
                    if current_jac:
                        break
                    fp = case_rhs(g, t_new, y_pred, qd, case)
                    count[0] += 1
                    if not np.all(np.isfinite(fp)):
                        break
                    jac = _jacobian(g, t_new, y_pred, fp, qd, case, atol, rtol)
                    count[0] += n
                    count[1] += 1
                    lu_ok = False
                    current_jac = True
            if not converged:
                h_abs *= 0.5
                _change_d(d, order, 0.5)
                n_equal = 0
                lu_ok = False
                count[4] += 1
                continue
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            scale = atol + rtol * np.abs(y_new)
            error_norm = _rms(ERROR_CONST[order] * dd / scale)
            if error_norm > 1.0:
                factor = max(MIN_FACTOR, safety * error_norm ** (-1.0 / (order + 1)))
                h_abs *= factor
                _change_d(d, order, factor)
                n_equal = 0
                count[4] += 1
            else:
                accepted = True
        count[3] += 1
        n_equal += 1
        t_old, t, y = t, t_new, y_new
        _update_differences(d, dd, order)
        h_step, order_step = h_abs, order
        d_step = d[: order + 1].copy()
        if n_equal >= order + 1:
            delta, factor = _new_order(d, order, opts.max_order, error_norm, scale, safety)
            order += delta
            h_abs *= factor
            _change_d(d, order, factor)
            n_equal = 0
            lu_ok = False
            h_step, order_step = h_abs, order
            d_step = d[: order + 1].copy()
        # events on the accepted states, located on the interpolant
        g_new = _events(g, t, y, qd, case, ev)
        hit, t_stop = _first_event(
            g, g_old, g_new, t_old, t, h_step, order_step, d_step, qd, case, ev
        )
        g_old = g_new
        k_out = _fill(out, k_out, t_eval, t_stop, t, h_step, order_step, d_step)
        if not np.all(np.isfinite(y)):
            return Integration(out, k_out, STATUS_NOT_FINITE, -1, t, y, count)
        if hit >= 0:
            y_stop = y if t_stop == t else _dense(t_stop, t, h_step, order_step, d_step)
            return Integration(out, k_out, STATUS_EVENT, hit, t_stop, y_stop, count)
    k_out = _fill(out, k_out, t_eval, t_end, t, h_step, order_step, d_step)
    return Integration(out, k_out, STATUS_OK, -1, t, y, count)
