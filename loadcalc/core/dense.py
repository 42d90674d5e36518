"""Small dense linear algebra for the compiled kernels: LU with partial pivoting.

The matrices of a linkage are at most a few tens square (closure Jacobians, Kane's mass
matrix, the integrator's iteration matrix, the Newton–Euler normal equations): written out,
a factorisation costs a fraction of the overhead of a LAPACK call from compiled code, and the
kernels need no BLAS.
"""

import numpy as np

from loadcalc.core.jit import kernel


@kernel
def lu_factor(a):
    """LU factors with partial pivoting of a small dense matrix (a copy; a is kept)."""
    n = a.shape[0]
    lu = a.copy()
    piv = np.arange(n)
    for k in range(n):
        p = k
        big = abs(lu[k, k])
        for i in range(k + 1, n):
            if abs(lu[i, k]) > big:
                big, p = abs(lu[i, k]), i
        if p != k:
            for j in range(n):
                lu[k, j], lu[p, j] = lu[p, j], lu[k, j]
            piv[k], piv[p] = piv[p], piv[k]
        if lu[k, k] != 0.0:
            for i in range(k + 1, n):
                lu[i, k] /= lu[k, k]
                f = lu[i, k]
                for j in range(k + 1, n):
                    lu[i, j] -= f * lu[k, j]
    return lu, piv


@kernel
def lu_solve(lu, piv, b):
    """x with A·x = b from the factors of :func:`lu_factor` (b a vector)."""
    n = b.shape[0]
    x = np.empty(n)
    for i in range(n):
        x[i] = b[piv[i]]
    for i in range(n):
        for j in range(i):
            x[i] -= lu[i, j] * x[j]
    for i in range(n - 1, -1, -1):
        for j in range(i + 1, n):
            x[i] -= lu[i, j] * x[j]
        x[i] /= lu[i, i]
    return x


@kernel
def lu_solve_matrix(lu, piv, b):
    """X with A·X = B (B a matrix, column by column)."""
    x = np.empty(b.shape)
    for j in range(b.shape[1]):
        x[:, j] = lu_solve(lu, piv, np.ascontiguousarray(b[:, j]))
    return x


@kernel
def solve(a, b):
    """x with A·x = b for a small dense A (NaN where A is singular)."""
    lu, piv = lu_factor(a)
    return lu_solve(lu, piv, b)


@kernel
def cholesky_solve(a, b):
    """x with A·x = b for a symmetric positive definite A (Cholesky, A = L·Lᵀ; only the lower
    triangle of A is read)."""
    n = a.shape[0]
    low = np.zeros((n, n))
    for j in range(n):
        s = a[j, j]
        for k in range(j):
            s -= low[j, k] * low[j, k]
        d = np.sqrt(s)
        low[j, j] = d
        for i in range(j + 1, n):
            s = a[i, j]
            for k in range(j):
                s -= low[i, k] * low[j, k]
            low[i, j] = s / d
    y = np.empty(n)
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= low[i, k] * y[k]
        y[i] = s / low[i, i]
    x = np.empty(n)
    for i in range(n - 1, -1, -1):
        s = y[i]
        for k in range(i + 1, n):
            s -= low[k, i] * x[k]
        x[i] = s / low[i, i]
    return x
