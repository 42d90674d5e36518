"""Kinematics of the closed-loop linkage: position solve, dependent speeds, Kane's
accelerations ([W] 11–14 and the Kane equations of the generated module)."""

import numpy as np

from loadcalc.core.dense import lu_factor, lu_solve, lu_solve_matrix, solve
from loadcalc.core.jit import kernel
from loadcalc.numeric.kernel_args import FLEX_ETA, FLEX_NPART, FLEX_NQ, FLEX_PRM, FLEX_THETA
from loadcalc.numeric.kernel_results import PositionSolve


@kernel
def member_inertia(g, q, u, x, prm, mm, f0):
    """Add the flexible members' inertia to Kane's rows (the first n_ind) of the mass matrix
    ``mm`` and the velocity forcing ``f0``, in place (docs/flexible.md eq F5). Each member is
    its particles k, of mass m, at r_k = o + R(θ)·p_k, p_k = P_k·[1; η] (the parameters'
    particle block): with the velocity Jacobian J_k = ∂r_k/∂q (the frame origin's, from the
    generated ``frames``, plus J·R·p_k on θ and R·P_k on η), its reduction by the constraints
    J̃_k = J_k·[I; −X] and the acceleration at u' = 0, a_k0 = a_o0 − ω²·R·p_k + 2ω·J·R·ṗ_k,
    Kane's generalised inertia force −m·J̃_kᵀ·(J_k·u' + a_k0) gives

        M[r, :] += m·J̃_k[:, r]ᵀ·J_k,    F0[r] −= m·J̃_k[:, r]ᵀ·a_k0.

    Numbers, not symbols: the particles never enter the symbolic derivation, whose size stays
    that of the rigid machine."""
    jo, ao, _ = g.frames(q, u, prm)
    n_dep = g.n_q - g.n_ind
    jk = np.zeros((2, g.n_q))
    jr = np.zeros((2, g.n_ind))
    for b in range(g.n_flex):
        ith, e0, nq, p0 = (
            g.flex[b, FLEX_THETA],
            g.flex[b, FLEX_ETA],
            g.flex[b, FLEX_NQ],
            g.flex[b, FLEX_PRM],
        )
        nz = nq + 1
        c, s = np.cos(q[ith]), np.sin(q[ith])
        w = u[ith]
        m = prm[p0]
        for k in range(g.flex[b, FLEX_NPART]):
            base = p0 + 1 + 2 * nz * k
            px, py = prm[base], prm[base + nz]
            vx, vy = 0.0, 0.0
            for j in range(nq):
                px += prm[base + 1 + j] * q[e0 + j]
                py += prm[base + nz + 1 + j] * q[e0 + j]
                vx += prm[base + 1 + j] * u[e0 + j]
                vy += prm[base + nz + 1 + j] * u[e0 + j]
            rpx, rpy = c * px - s * py, s * px + c * py
            rvx, rvy = c * vx - s * vy, s * vx + c * vy
            jk[0, :] = jo[2 * b]
            jk[1, :] = jo[2 * b + 1]
            jk[0, ith] -= rpy
            jk[1, ith] += rpx
            for j in range(nq):
                sx, sy = prm[base + 1 + j], prm[base + nz + 1 + j]
                jk[0, e0 + j] += c * sx - s * sy
                jk[1, e0 + j] += s * sx + c * sy
            for a in range(2):
                for r in range(g.n_ind):
                    acc = jk[a, r]
                    for d in range(n_dep):
                        acc -= jk[a, g.n_ind + d] * x[d * g.n_ind + r]
                    jr[a, r] = acc
            a0x = ao[2 * b] - w * w * rpx - 2.0 * w * rvy
            a0y = ao[2 * b + 1] - w * w * rpy + 2.0 * w * rvx
            for r in range(g.n_ind):
                f0[r] -= m * (jr[0, r] * a0x + jr[1, r] * a0y)
                for col in range(g.n_q):
                    mm[r, col] += m * (jr[0, r] * jk[0, col] + jr[1, r] * jk[1, col])


@kernel
def mass_forcing(g, q, u, x, prm):
    """Kane's mass matrix (n_q, n_q), velocity forcing F0 (n_q,) and load matrix B
    (n_q, n_load), M·u' = F0 + B·λ, x being ∂q_dep/∂q_ind flattened: the generated equations
    and, of a flexible machine, its members' inertia (:func:`member_inertia`)."""
    mm, f0, b = g.kane_mass_forcing(q, u, x, prm)
    if g.n_flex > 0:
        member_inertia(g, q, u, x, prm, mm, f0)
    return mm, f0, b


@kernel
def newton_closure(g, q_ind, qd_guess, prm, tol, max_iter):
    """Newton on the loop closures for the dependent coordinates, warm-started at qd_guess.

    After convergence one extra correction is taken, so the result is smooth in q_ind (a
    stopping test alone leaves noise that implicit integrators turn into many extra steps).
    Returns (q, converged, iterations, last step size, and the LU factors of ∂Φ/∂q_dep and
    ∂Φ/∂q_ind of the last correction, at q to within ``tol``).
    """
    q = np.empty(g.n_q)
    q[: g.n_ind] = q_ind
    q[g.n_ind :] = qd_guess
    step = np.inf
    lu, piv = lu_factor(np.eye(g.n_q - g.n_ind))
    ji = np.zeros((g.n_q - g.n_ind, g.n_ind))
    for it in range(max_iter):
        phi, jd, ji = g.closure(q, prm)
        lu, piv = lu_factor(jd)
        dq = lu_solve(lu, piv, -phi)
        q[g.n_ind :] += dq
        step = np.max(np.abs(dq))
        if step < tol:
            phi, jd, ji = g.closure(q, prm)
            lu, piv = lu_factor(jd)
            q[g.n_ind :] += lu_solve(lu, piv, -phi)
            return q, True, it + 1, step, lu, piv, ji
    return q, False, max_iter, step, lu, piv, ji


@kernel
def solve_positions(g, q_ind, qd_guess, prm, tol, max_iter):
    """The assembled pose at q_ind (a :class:`~loadcalc.numeric.kernel_results.PositionSolve`)."""
    q, ok, it, step, lu, piv, ji = newton_closure(g, q_ind, qd_guess, prm, tol, max_iter)
    return PositionSolve(q, ok, it, step)


@kernel
def speeds_from(g, x, u_ind):
    """u = [u_ind, −X·u_ind] ([W] 11–14) for X = ∂q_dep/∂q_ind written as A_d⁻¹·A_i."""
    u = np.empty(g.n_q)
    u[: g.n_ind] = u_ind
    for i in range(g.n_q - g.n_ind):
        u[g.n_ind + i] = 0.0
        for j in range(g.n_ind):
            u[g.n_ind + i] -= x[i, j] * u_ind[j]
    return u


@kernel
def dependent_speeds(g, q, u_ind, prm):
    """All speeds from the independent ones: u_dep = -A_d⁻¹·A_i·u_ind ([W] 11–14); also X."""
    phi, jd, ji = g.closure(q, prm)
    lu, piv = lu_factor(jd)
    x = lu_solve_matrix(lu, piv, ji)
    return speeds_from(g, x, u_ind), x


@kernel
def positions_speeds(g, q_ind, u_ind, qd_guess, prm, tol, max_iter):
    """Position solve and dependent speeds in one: (q, u, X, converged). X comes from the
    closure Jacobians of Newton's last correction (at q to within ``tol``)."""
    q, ok, it, step, lu, piv, ji = newton_closure(g, q_ind, qd_guess, prm, tol, max_iter)
    x = lu_solve_matrix(lu, piv, ji)
    return q, speeds_from(g, x, u_ind), x, ok


@kernel
def forcing(f0, b, lam):
    """Right-hand side of Kane's equations M·u' = F0 + B·λ."""
    out = f0.copy()
    for i in range(b.shape[0]):
        for k in range(b.shape[1]):
            out[i] += b[i, k] * lam[k]
    return out


@kernel
def accelerations(g, q, u_ind, prm, lam):
    """All speed derivatives from Kane's equations with the load channels lam; also u."""
    u, x = dependent_speeds(g, q, u_ind, prm)
    mm, f0, b = mass_forcing(g, q, u, x.ravel(), prm)
    return solve(mm, forcing(f0, b, lam)), u


@kernel
def mechanics_rhs(g, q_ind, u_ind, qd_guess, prm, lam, tol, max_iter):
    """Position solve, dependent speeds, mass matrix and forcing: one right-hand-side call."""
    pos = solve_positions(g, q_ind, qd_guess, prm, tol, max_iter)
    du, u = accelerations(g, pos.q, u_ind, prm, lam)
    return du, pos.q, u, pos.converged
