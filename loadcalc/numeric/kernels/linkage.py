"""Kinematics of the closed-loop linkage: position solve, dependent speeds, Kane's
accelerations ([W] 11–14 and the Kane equations of the generated module)."""

import numpy as np

from loadcalc.core.dense import lu_factor, lu_solve, lu_solve_matrix, solve
from loadcalc.numeric.kernel_results import PositionSolve
from loadcalc.numeric.kernels.generated import N_IND, N_Q, closure, mass_forcing, njit


@njit(cache=True)
def newton_closure(q_ind, qd_guess, prm, tol, max_iter):
    """Newton on the loop closures for the dependent coordinates, warm-started at qd_guess.

    After convergence one extra correction is taken, so the result is smooth in q_ind (a
    stopping test alone leaves noise that implicit integrators turn into many extra steps).
    Returns (q, converged, iterations, last step size, and the LU factors of ∂Φ/∂q_dep and
    ∂Φ/∂q_ind of the last correction, at q to within ``tol``).
    """
    q = np.empty(N_Q)
    q[:N_IND] = q_ind
    q[N_IND:] = qd_guess
    step = np.inf
    lu, piv = lu_factor(np.eye(N_Q - N_IND))
    ji = np.zeros((N_Q - N_IND, N_IND))
    for it in range(max_iter):
        phi, jd, ji = closure(q, prm)
        lu, piv = lu_factor(jd)
        dq = lu_solve(lu, piv, -phi)
        q[N_IND:] += dq
        step = np.max(np.abs(dq))
        if step < tol:
            phi, jd, ji = closure(q, prm)
            lu, piv = lu_factor(jd)
            q[N_IND:] += lu_solve(lu, piv, -phi)
            return q, True, it + 1, step, lu, piv, ji
    return q, False, max_iter, step, lu, piv, ji


@njit(cache=True)
def solve_positions(q_ind, qd_guess, prm, tol, max_iter):
    """The assembled pose at q_ind (a :class:`~loadcalc.numeric.kernel_results.PositionSolve`)."""
    q, ok, it, step, lu, piv, ji = newton_closure(q_ind, qd_guess, prm, tol, max_iter)
    return PositionSolve(q, ok, it, step)


@njit(cache=True)
def speeds_from(x, u_ind):
    """u = [u_ind, −X·u_ind] ([W] 11–14) for X = ∂q_dep/∂q_ind written as A_d⁻¹·A_i."""
    u = np.empty(N_Q)
    u[:N_IND] = u_ind
    for i in range(N_Q - N_IND):
        u[N_IND + i] = 0.0
        for j in range(N_IND):
            u[N_IND + i] -= x[i, j] * u_ind[j]
    return u


@njit(cache=True)
def dependent_speeds(q, u_ind, prm):
    """All speeds from the independent ones: u_dep = -A_d⁻¹·A_i·u_ind ([W] 11–14); also X."""
    phi, jd, ji = closure(q, prm)
    lu, piv = lu_factor(jd)
    x = lu_solve_matrix(lu, piv, ji)
    return speeds_from(x, u_ind), x


@njit(cache=True)
def positions_speeds(q_ind, u_ind, qd_guess, prm, tol, max_iter):
    """Position solve and dependent speeds in one: (q, u, X, converged). X comes from the
    closure Jacobians of Newton's last correction (at q to within ``tol``)."""
    q, ok, it, step, lu, piv, ji = newton_closure(q_ind, qd_guess, prm, tol, max_iter)
    x = lu_solve_matrix(lu, piv, ji)
    return q, speeds_from(x, u_ind), x, ok


@njit(cache=True)
def forcing(f0, b, lam):
    """Right-hand side of Kane's equations M·u' = F0 + B·λ."""
    out = f0.copy()
    for i in range(b.shape[0]):
        for k in range(b.shape[1]):
            out[i] += b[i, k] * lam[k]
    return out


@njit(cache=True)
def accelerations(q, u_ind, prm, lam):
    """All speed derivatives from Kane's equations with the load channels lam; also u."""
    u, x = dependent_speeds(q, u_ind, prm)
    mm, f0, b = mass_forcing(q, u, x.ravel(), prm)
    return solve(mm, forcing(f0, b, lam)), u


@njit(cache=True)
def mechanics_rhs(q_ind, u_ind, qd_guess, prm, lam, tol, max_iter):
    """Position solve, dependent speeds, mass matrix and forcing: one right-hand-side call."""
    pos = solve_positions(q_ind, qd_guess, prm, tol, max_iter)
    du, u = accelerations(pos.q, u_ind, prm, lam)
    return du, pos.q, u, pos.converged
