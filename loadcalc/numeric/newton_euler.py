"""The compiled least-squares solve of the per-body Newton–Euler equations for the pin
reactions (assembled and reduced by :mod:`loadcalc.analysis.reactions`). Forces in N, moments
in N·m, ground frame."""

import numpy as np

from loadcalc.core.dense import cholesky_solve
from loadcalc.core.jit import kernel


@kernel
def newton_euler_solve(rhs, jpos, cm, angle, joint_on, joint_by, pins):
    """Least-squares reactions of every sample: (solution (n, 2·n_joint + 2·n_cyl), residual
    norm (n,)) of A·x = rhs, rows fx, fy of every body then mz of every body.

    Unknowns: the force of every joint on its ``on`` body (``joint_on``/``joint_by``: body
    indices, −1 ground), then per cylinder (``pins``: barrel, rod, barrel pin, rod pin) the
    guide's side force along the barrel's normal and its couple, on the rod, at the pins'
    mid-point. Solved by the normal equations with the columns scaled to unit norm (cond(A)
    ≈ 10² for the loaders, so the squared condition stays small) by Cholesky, A assembled per
    sample."""
    n, m = rhs.shape
    nb, nj, nc = cm.shape[1], jpos.shape[1], pins.shape[0]
    n_unk = 2 * nj + 2 * nc
    sol = np.empty((n, n_unk))
    residual = np.empty(n)
    mat = np.zeros((m, n_unk))
    ata = np.zeros((n_unk, n_unk))
    atb = np.zeros(n_unk)
    col_scale = np.zeros(n_unk)
    nz = np.zeros(n_unk, dtype=np.int64)
    val = np.zeros(n_unk)
    for s in range(n):
        mat[:] = 0.0
        for k in range(nj):
            for side in range(2):
                body = joint_on[k] if side == 0 else joint_by[k]
                sign = 1.0 if side == 0 else -1.0
                if body < 0:
                    continue
                rx = jpos[s, k, 0] - cm[s, body, 0]
                ry = jpos[s, k, 1] - cm[s, body, 1]
                mat[2 * body, 2 * k] += sign
                mat[2 * body + 1, 2 * k + 1] += sign
                mat[2 * nb + body, 2 * k] -= sign * ry
                mat[2 * nb + body, 2 * k + 1] += sign * rx
        for c in range(nc):
            ib, ir, ja, jb = pins[c, 0], pins[c, 1], pins[c, 2], pins[c, 3]
            nx, ny = -np.sin(angle[s, ib]), np.cos(angle[s, ib])
            mx = 0.5 * (jpos[s, ja, 0] + jpos[s, jb, 0])
            my = 0.5 * (jpos[s, ja, 1] + jpos[s, jb, 1])
            col = 2 * nj + 2 * c
            for side in range(2):
                i = ir if side == 0 else ib
                sign = 1.0 if side == 0 else -1.0
                mat[2 * i, col] += sign * nx
                mat[2 * i + 1, col] += sign * ny
                mat[2 * nb + i, col] += sign * ((mx - cm[s, i, 0]) * ny - (my - cm[s, i, 1]) * nx)
                mat[2 * nb + i, col + 1] += sign
        for j in range(n_unk):
            acc = 0.0
            for r in range(m):
                acc += mat[r, j] * mat[r, j]
            col_scale[j] = np.sqrt(acc) if acc > 0.0 else 1.0
        ata[:] = 0.0
        atb[:] = 0.0
        for r in range(m):  # A is sparse: accumulate the outer products of each row's entries
            cnt = 0
            for j in range(n_unk):
                if mat[r, j] != 0.0:
                    nz[cnt] = j
                    val[cnt] = mat[r, j] / col_scale[j]
                    cnt += 1
            for a in range(cnt):
                atb[nz[a]] += val[a] * rhs[s, r]
                for b in range(cnt):
                    ata[nz[a], nz[b]] += val[a] * val[b]
        x = cholesky_solve(ata, atb)
        for j in range(n_unk):
            sol[s, j] = x[j] / col_scale[j]
        acc = 0.0
        for r in range(m):
            e = -rhs[s, r]
            for j in range(n_unk):
                e += mat[r, j] * sol[s, j]
            acc += e * e
        residual[s] = np.sqrt(acc)
    return sol, residual
