"""The return level of a load over a service life from the per-cycle maxima of a sweep
(docs/robustness.md, "Return levels"): a generalized extreme value distribution fitted to the
cases' maxima by weighted maximum likelihood, its fit checked, and the load exceeded with a
given probability over a number of cycles, with a bootstrap confidence interval.

GEV (Coles, *An Introduction to Statistical Modeling of Extreme Values*, Springer 2001, §3.1):

    F(x) = exp(−[1 + ξ·(x − μ)/σ]^(−1/ξ)),   1 + ξ·(x − μ)/σ > 0            (E1)

(Gumbel at ξ = 0: F = exp(−exp(−(x − μ)/σ))). scipy.stats.genextreme writes it with c = −ξ.
Each case i of the sweep is one work cycle of its family, drawn with probability w_i (the
sweep's weights, Σw = 1), so the per-cycle maximum has the mixture distribution Σ w_i·1(x_i ≤ x)
whose smooth estimate the GEV is; the log-likelihood is Σ w_i·n_eff·log f(x_i), n_eff =
1/Σw_i² the effective number of cases (equal weights: the plain likelihood). The load
exceeded with probability p in N independent cycles is the F-quantile

    x_N,p = F⁻¹((1 − p)^(1/N))                                                  (E2)

Pure: numbers in, numbers out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from scipy import optimize, stats

TOO_FEW = 30  # effective cases below which a return level is not to be trusted
POOR_PPCC = 0.97  # probability-plot correlation below which the fit is poor
XI_MIN = -1.0  # below it the likelihood has no maximum (Smith 1985): ξ is held above it
XI_REGULAR = -0.5  # above it the maximum-likelihood estimates are regular (Smith 1985)


@dataclass(frozen=True)
class GevFit:
    """A fitted GEV (E1): shape ξ (Coles' sign: ξ > 0 a heavy upper tail), location μ, scale
    σ, in the unit of the data; the covariance of (ξ, μ, σ) from the observed information."""

    xi: float
    mu: float
    sigma: float
    covariance: np.ndarray  # (3, 3)
    n_eff: float  # effective number of cases, 1/Σw²
    loglik: float

    @property
    def frozen(self):
        return stats.genextreme(-self.xi, loc=self.mu, scale=self.sigma)

    def quantile(self, q: float) -> float:
        return float(self.frozen.ppf(q))

    def standard_errors(self) -> np.ndarray:
        return np.sqrt(np.clip(np.diag(self.covariance), 0.0, np.inf))


def _weights(x: np.ndarray, w: np.ndarray | None) -> np.ndarray:
    w = np.full(x.size, 1.0 / x.size) if w is None else np.asarray(w, float)
    return w / w.sum()


def gev_logpdf(x: np.ndarray, xi: float, mu: float, sigma: float) -> np.ndarray:
    """log f of E1 [−log of the data's unit] (−inf outside the support); ξ within 1e-9 of 0
    is the Gumbel limit."""
    z = (x - mu) / sigma
    with np.errstate(over="ignore", invalid="ignore"):  # far outside: −inf, a refused trial
        if abs(xi) < 1e-9:
            return -np.log(sigma) - z - np.exp(-z)
        t = 1.0 + xi * z
        out = np.full(x.shape, -np.inf)
        ok = t > 0.0
        lt = np.log(t[ok])
        out[ok] = -np.log(sigma) - (1.0 + 1.0 / xi) * lt - np.exp(-lt / xi)
    return out


def _nll(theta, x, weight):
    xi, mu, log_sigma = theta
    if xi < XI_MIN:
        return 1e300
    logpdf = gev_logpdf(x, xi, mu, np.exp(log_sigma))
    if not np.all(np.isfinite(logpdf)):
        return 1e300
    return -float(np.sum(weight * logpdf))


def _minimise(fun, start, args):
    return optimize.minimize(
        fun,
        start,
        args=args,
        method="Nelder-Mead",
        options={"xatol": 1e-9, "fatol": 1e-11, "maxiter": 4000, "maxfev": 8000},
    )


def fit_gev(x, w=None) -> GevFit:
    """Weighted maximum likelihood of (ξ, μ, σ) (Nelder–Mead from the Gumbel moments with
    ξ = 0.1 and −0.1, the better kept; then the observed information by central differences
    for the covariance)."""
    x = np.asarray(x, float)
    p = _weights(x, w)
    n_eff = 1.0 / np.sum(p**2)
    weight = p * n_eff  # Σ = n_eff: the likelihood of n_eff cases
    mean = np.sum(p * x)
    sd = np.sqrt(np.sum(p * (x - mean) ** 2))
    sigma0 = max(sd * np.sqrt(6.0) / np.pi, 1e-12 * max(abs(mean), 1.0))
    best = None
    for xi0 in (0.1, -0.1):
        start = np.array([xi0, mean - 0.5772 * sigma0, np.log(sigma0)])
        res = _minimise(_nll, start, (x, weight))
        if best is None or res.fun < best.fun:
            best = res
    xi, mu, log_sigma = best.x
    sigma = float(np.exp(log_sigma))
    cov = _covariance(np.array([xi, mu, sigma]), x, weight)
    return GevFit(float(xi), float(mu), sigma, cov, float(n_eff), -float(best.fun))


def _covariance(theta: np.ndarray, x, weight) -> np.ndarray:
    """The inverse of the observed information −∂²ℓ/∂θ² at θ = (ξ, μ, σ) by central
    differences (nan where it is singular)."""

    def nll(t):
        return _nll(np.array([t[0], t[1], np.log(t[2])]), x, weight)

    h = np.array([1e-4, 1e-4 * theta[2], 1e-4 * theta[2]])
    hess = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            ei, ej = np.eye(3)[i] * h[i], np.eye(3)[j] * h[j]
            hess[i, j] = (
                nll(theta + ei + ej)
                - nll(theta + ei - ej)
                - nll(theta - ei + ej)
                + nll(theta - ei - ej)
            ) / (4.0 * h[i] * h[j])
    try:
        return np.linalg.inv(hess)
    except np.linalg.LinAlgError:
        return np.full((3, 3), np.nan)


def cycle_quantile(probability: float, cycles: float) -> float:
    """The per-cycle non-exceedance probability whose N-cycle maximum is exceeded with
    probability p: (1 − p)^(1/N) (E2), computed as exp(log1p(−p)/N) to keep its digits."""
    return float(np.exp(np.log1p(-probability) / cycles))


def return_level(fit: GevFit, probability: float, cycles: float) -> float:
    """x_N,p of E2 [the data's unit]: μ + σ·((−ln q)^(−ξ) − 1)/ξ with −ln q = −ln(1 − p)/N
    taken as such (q itself, 1 − 1e-8 for a 1 % chance in 1e6 cycles, has few digits left)."""
    y = -np.log1p(-probability) / cycles
    if fit.xi == 0.0:
        return float(fit.mu - fit.sigma * np.log(y))
    return float(fit.mu + fit.sigma * np.expm1(-fit.xi * np.log(y)) / fit.xi)


def profile_interval(
    fit: GevFit, x, w, probability: float, cycles: float, *, level: float = 0.90
) -> tuple[float, float]:
    """The profile-likelihood interval of x_N,p (Coles §3.3.3, the interval for a long return
    period that the delta method's symmetric one is not): μ written through x_N,p, the
    log-likelihood maximised over (ξ, σ) at each x_N,p, the interval where it is within
    χ²₁(level)/2 of the maximum; nan at an end the likelihood does not close within ten
    standard deviations of the estimate, and at both ends where ξ̂ < −0.5 (the estimates are
    not regular there, Smith 1985, and the χ² reading does not hold)."""
    if fit.xi < XI_REGULAR:
        return float("nan"), float("nan")
    x = np.asarray(x, float)
    p = _weights(x, w)
    weight = p / np.sum(p**2)
    y = -np.log1p(-probability) / cycles
    best = return_level(fit, probability, cycles)
    drop = 0.5 * stats.chi2.ppf(level, 1)
    starts = (np.array([fit.xi, np.log(fit.sigma)]), np.array([0.0, np.log(fit.sigma)]))

    def profile(level_x: float) -> float:  # a function of level_x alone (fixed starts)
        def nll(theta, *_):
            xi, log_sigma = theta
            sigma = np.exp(log_sigma)
            shift = -np.log(y) if abs(xi) < 1e-9 else np.expm1(-xi * np.log(y)) / xi
            return _nll(np.array([xi, level_x - sigma * shift, log_sigma]), x, weight)

        return -min(_minimise(nll, s, ()).fun for s in starts)

    top = fit.loglik
    grad = _level_gradient(fit, y)
    spread = float(np.sqrt(max(grad @ fit.covariance @ grad, 0.0)))
    spread = spread if np.isfinite(spread) and spread > 0 else abs(best) * 0.1 + 1e-12

    def gap(v: float) -> float:
        return top - profile(v) - drop

    ends = []
    for direction in (-1.0, 1.0):
        inner, outer = best, best + direction * spread
        while gap(outer) < 0.0 and abs(outer - best) < 10.0 * spread:
            inner, outer = outer, outer + direction * spread
        if gap(outer) < 0.0 or gap(inner) >= 0.0:
            ends.append(float("nan"))
            continue
        ends.append(float(optimize.brentq(gap, inner, outer, xtol=1e-8 * spread)))
    return ends[0], ends[1]


def _level_gradient(fit: GevFit, y: float) -> np.ndarray:
    """∂x_N,p/∂(ξ, μ, σ) by central differences (the delta method's gradient, used to size the
    profile's search)."""
    out = np.empty(3)
    theta = np.array([fit.xi, fit.mu, fit.sigma])
    for i, h in enumerate((1e-6, 1e-6 * fit.sigma, 1e-6 * fit.sigma)):
        up, dn = theta.copy(), theta.copy()
        up[i] += h
        dn[i] -= h

        def level(t):
            xi, mu, sigma = t
            if abs(xi) < 1e-12:
                return mu - sigma * np.log(y)
            return mu + sigma * np.expm1(-xi * np.log(y)) / xi

        out[i] = (level(up) - level(dn)) / (2.0 * h)
    return out


@dataclass(frozen=True)
class FitCheck:
    """How well the GEV fits: the probability-plot correlation of the sorted data with the
    fitted quantiles at their weighted plotting positions, and the weighted Kolmogorov–Smirnov
    distance."""

    ppcc: float
    ks: float
    positions: np.ndarray  # plotting positions of the sorted data (weighted Hazen)
    sorted_x: np.ndarray
    fitted_x: np.ndarray  # the fitted quantiles there


def check_fit(fit: GevFit, x, w=None) -> FitCheck:
    x = np.asarray(x, float)
    p = _weights(x, w)
    order = np.argsort(x)
    xs, ps = x[order], p[order]
    cum = np.cumsum(ps)
    positions = cum - 0.5 * ps  # weighted Hazen positions
    fitted = fit.frozen.ppf(positions)
    ppcc = float(np.corrcoef(xs, fitted)[0, 1]) if np.ptp(xs) > 0 else float("nan")
    cdf = fit.frozen.cdf(xs)
    ks = float(max(np.max(np.abs(cum - cdf)), np.max(np.abs(cum - ps - cdf))))
    return FitCheck(ppcc, ks, positions, xs, fitted)


def trust(fit: GevFit, check: FitCheck) -> str:
    """Why the extrapolation is not to be trusted ('' when nothing is against it)."""
    why = []
    if fit.n_eff < TOO_FEW:
        why.append(f"too few cases ({fit.n_eff:.0f} effective, fewer than {TOO_FEW})")
    if not check.ppcc >= POOR_PPCC:
        why.append(f"poor fit (probability-plot correlation {check.ppcc:.3f} < {POOR_PPCC})")
    if fit.xi > 0.5:
        why.append(f"a very heavy tail (ξ = {fit.xi:.2f} > 0.5)")
    if fit.xi < XI_REGULAR:
        end = fit.mu - fit.sigma / fit.xi
        why.append(
            f"a bounded tail (ξ = {fit.xi:.2f} < {XI_REGULAR}): the maxima sit against a limit "
            f"(a relief, a stall) whose fitted end is {end:.6g}; the sweep's largest value is the "
            "load, and the extrapolation adds nothing to it"
        )
    return "; ".join(why)


class ReturnLevel(NamedTuple):
    """One channel's return level (E2) and how far to trust it."""

    channel: str
    values: np.ndarray  # the per-case maxima fitted [the channel's unit]
    weights: np.ndarray  # their probability weights
    fit: GevFit
    check: FitCheck
    level: float  # x_N,p
    low: float  # the profile interval's ends (nan: not given)
    high: float
    why: str  # why the extrapolation is not to be trusted ('' when nothing is against it)


def channel_return_level(
    channel: str, x, w, probability: float, cycles: float, level: float = 0.90
) -> ReturnLevel:
    """Fit, check and extrapolate one channel's per-case maxima (its finite values)."""
    x, w = np.asarray(x, float), np.asarray(w, float)
    ok = np.isfinite(x)
    if ok.sum() < 3 or np.ptp(x[ok]) <= 0.0:  # nothing to fit: the largest value is all
        nan = float("nan")
        fit = GevFit(nan, nan, nan, np.full((3, 3), nan), float(ok.sum()), nan)
        empty = np.zeros(0)
        check = FitCheck(nan, nan, empty, empty, empty)
        top = float(np.max(x[ok])) if ok.any() else nan
        return ReturnLevel(
            channel,
            x[ok],
            w[ok],
            fit,
            check,
            top,
            nan,
            nan,
            "no spread to fit (fewer than 3 cases, or all alike): the largest value is the load",
        )
    fit = fit_gev(x[ok], w[ok])
    check = check_fit(fit, x[ok], w[ok])
    low, high = profile_interval(fit, x[ok], w[ok], probability, cycles, level=level)
    return ReturnLevel(
        channel,
        x[ok],
        w[ok],
        fit,
        check,
        return_level(fit, probability, cycles),
        low,
        high,
        trust(fit, check),
    )
