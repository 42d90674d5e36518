"""Soil-wedge (Coulomb/Terzaghi, McKyes) cutting force, [W] eqs (20)–(28).

The tool at rake angle ρ (between the cutting edge and the pile surface, ρ = θ − α) pushes a
wedge that fails on a plane at angle β; θ is the pile's angle of repose, φ the soil's internal
friction angle, δ the soil–tool friction angle. Vectorised over NumPy arrays; angles in rad.

With D = cos(ρ+δ) + sin(ρ+δ)·cot(β+φ) = sin(β+φ+ρ+δ)/sin(β+φ), eq (24) reads

    N_γ = (cot ρ + cot β)·sin(β+φ+θ) / (2·sin(β+φ+ρ+δ)).

The wedge is *admissible* where D > 0 and sin(β+φ+θ) > 0, i.e. 0 < β < β_max with
β_max = min(π − φ − ρ − δ, π − φ − θ). β is the admissible value minimising N_γ. When
θ > ρ + δ (a pile steeper than the tool's friction allows — shallow rake with [W] Table 1
angles), N_γ has no interior minimum: it falls to 0 at β → π − φ − θ, a wedge whose weight the
failure plane carries alone. :func:`critical_beta` reports such cases as ``degenerate``.
"""

from __future__ import annotations

import numpy as np

from loadcalc.core.jit import kernel

_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


@kernel
def _cot(x):
    return 1.0 / np.tan(x)


def admissible_limit(rho, phi, delta, theta):
    """β_max [rad]: the largest admissible failure-plane angle (D > 0, sin(β+φ+θ) > 0)."""
    return np.minimum(np.pi - phi - rho - delta, np.pi - phi - theta)


@kernel
def n_gamma(beta, rho, phi, delta, theta):
    """Weight factor N_γ [-], [W] eq (24)."""
    return (
        (_cot(rho) + _cot(beta))
        * np.sin(beta + phi + theta)
        / (2.0 * np.sin(beta + phi + rho + delta))
    )


@kernel
def _d(beta, rho, phi, delta):
    return np.cos(rho + delta) + np.sin(rho + delta) * _cot(beta + phi)


@kernel
def n_cohesion(beta, rho, phi, delta):
    """Cohesion factor N_C [-], [W] eq (25)."""
    return (1.0 + _cot(beta) * _cot(beta + phi)) / _d(beta, rho, phi, delta)


@kernel
def n_adhesion(beta, rho, phi, delta):
    """Adhesion factor N_Ca [-], [W] eq (26)."""
    return (1.0 - _cot(rho) * _cot(beta + phi)) / _d(beta, rho, phi, delta)


@kernel
def n_surcharge(beta, rho, phi, delta, theta):
    """Surcharge factor N_q = 2·N_γ [-], [W] eq (27)."""
    return 2.0 * n_gamma(beta, rho, phi, delta, theta)


@kernel
def n_inertia(beta, rho, phi, delta):
    """Inertia factor N_a [-], [W] eq (28)."""
    return (np.tan(beta) + _cot(beta + phi)) / (
        _d(beta, rho, phi, delta) * (1.0 + np.tan(beta) * _cot(rho))
    )


def critical_beta(rho, phi, delta, theta, iterations: int = 60, edge: float = 1e-6):
    """(β [rad], degenerate [bool]) minimising N_γ over the admissible interval.

    Golden-section search on (edge, β_max − edge), vectorised; ``degenerate`` is True where the
    minimiser sits at the upper limit (no interior minimum, see the module docstring).
    """
    rho, phi, delta, theta = (
        np.array(x)  # contiguous, writeable copies for the compiled factors
        for x in np.broadcast_arrays(*(np.asarray(x, float) for x in (rho, phi, delta, theta)))
    )
    lo = np.full(rho.shape, edge)
    hi = admissible_limit(rho, phi, delta, theta) - edge
    a, b = lo.copy(), hi.copy()
    c = b - _GOLDEN * (b - a)
    d = a + _GOLDEN * (b - a)
    fc, fd = n_gamma(c, rho, phi, delta, theta), n_gamma(d, rho, phi, delta, theta)
    for _ in range(iterations):
        left = fc < fd
        b = np.where(left, d, b)
        a = np.where(left, a, c)
        c_new = b - _GOLDEN * (b - a)
        d_new = a + _GOLDEN * (b - a)
        fc_new = n_gamma(c_new, rho, phi, delta, theta)
        fd_new = n_gamma(d_new, rho, phi, delta, theta)
        c, d, fc, fd = c_new, d_new, fc_new, fd_new
    beta = 0.5 * (a + b)
    degenerate = hi - beta < 1e-4 * hi
    return beta, degenerate


@kernel
def wedge_force(gamma, g, d, w, cohesion, adhesion, surcharge, speed, beta, rho, phi, delta, theta):
    """Soil-wedge force F [N] on the tool, [W] eq (23).

    gamma soil density [kg/m³], g [m/s²], d cutting depth [m], w tool width [m], cohesion C and
    adhesion C_a [Pa], surcharge q [Pa], speed V of the cutting plane [m/s].
    """
    return w * (
        gamma * g * d**2 * n_gamma(beta, rho, phi, delta, theta)
        + cohesion * d * n_cohesion(beta, rho, phi, delta)
        + adhesion * d * n_adhesion(beta, rho, phi, delta)
        + surcharge * d * n_surcharge(beta, rho, phi, delta, theta)
        + gamma * speed**2 * d * n_inertia(beta, rho, phi, delta)
    )
