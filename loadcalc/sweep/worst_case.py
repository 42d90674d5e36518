"""The worst case of several outputs over a box of parameters: a space-filling Latin hypercube,
then a bounded compass (pattern) search from the worst samples (docs/robustness.md). Pure: the
outputs are evaluated by a caller's ``evaluate(points) -> values`` over a batch of points (so a
batch can run in parallel), nothing here runs a model.

Points live in the unit cube [0, 1]^d (the caller maps them to the bands); each output k is to
be maximised (a ``min`` row of a peak table is passed negated). The compass search moves one
start at a time along ±h·e_i, every probe of an iteration evaluated in one batch; a start whose
probes improve its output moves to the best one, else its step halves, down to ``min_step``
(Kolda, Lewis & Torczon, *Optimization by direct search*, SIAM Review 45, 2003: a generating set
search, convergent to a stationary point of a smooth output, and on a kink or a step the probes
still close in on it). Every point ever evaluated counts for every output.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.stats import qmc


@dataclass
class Evaluations:
    """Every point evaluated, in order, and its outputs; the stage that asked for it."""

    points: list[np.ndarray] = field(default_factory=list)  # each (d,) in [0, 1]^d
    values: list[np.ndarray] = field(default_factory=list)  # each (n_out,), nan: failed
    stages: list[str] = field(default_factory=list)

    def add(self, points: np.ndarray, values: np.ndarray, stage: str) -> None:
        for p, v in zip(points, values, strict=True):
            self.points.append(np.asarray(p, float))
            self.values.append(np.asarray(v, float))
            self.stages.append(stage)

    @property
    def x(self) -> np.ndarray:
        return np.array(self.points)

    @property
    def y(self) -> np.ndarray:
        return np.array(self.values)

    def best(self, k: int) -> int:
        """Index of the evaluation with the largest output k (nan: never)."""
        return int(np.nanargmax(self.y[:, k]))

    def running_max(self, k: int) -> np.ndarray:
        """Output k's largest value after each evaluation (the convergence record)."""
        return np.fmax.accumulate(np.nan_to_num(self.y[:, k], nan=-np.inf))


def latin_hypercube(n: int, d: int, seed: int) -> np.ndarray:
    """n points of a Latin hypercube in [0, 1]^d (scipy.stats.qmc, as a sweep's
    ``latin_hypercube`` block draws them), reproducible by seed."""
    return qmc.LatinHypercube(d=d, seed=seed).random(n)


@dataclass
class _Start:
    x: np.ndarray  # current point
    value: float  # its output
    output: int  # the output it climbs
    step: float  # current step, in the unit cube


def compass_search(
    evaluate: Callable[[np.ndarray], np.ndarray],
    evaluations: Evaluations,
    starts: Sequence[tuple[int, int]],
    *,
    step: float = 0.25,
    min_step: float = 1.0 / 64.0,
    max_iterations: int = 12,
) -> None:
    """Climb from each (evaluation index, output) start until every step is below
    ``min_step`` or ``max_iterations`` batches have run; adds every probe to ``evaluations``."""
    y = evaluations.y
    live = [_Start(evaluations.points[i].copy(), float(y[i, k]), k, step) for i, k in starts]
    d = live[0].x.size if live else 0
    for it in range(max_iterations):
        live = [s for s in live if s.step >= min_step]
        if not live:
            return
        probes, owner = [], []
        for j, s in enumerate(live):
            for i in range(d):
                for sign in (1.0, -1.0):
                    p = s.x.copy()
                    p[i] = np.clip(p[i] + sign * s.step, 0.0, 1.0)
                    if p[i] != s.x[i]:
                        probes.append(p)
                        owner.append(j)
        if not probes:
            return
        batch = np.array(probes)
        values = np.asarray(evaluate(batch), float)
        evaluations.add(batch, values, f"refine_{it + 1:02d}")
        owner_arr = np.array(owner)
        for j, s in enumerate(live):
            mine = np.flatnonzero(owner_arr == j)
            got = values[mine, s.output]
            if got.size and np.nanmax(got) > s.value:
                b = mine[int(np.nanargmax(got))]
                s.x, s.value = batch[b].copy(), float(values[b, s.output])
            else:
                s.step *= 0.5


def refinement_starts(
    evaluations: Evaluations, outputs: Sequence[int], per_output: int = 1
) -> list[tuple[int, int]]:
    """(evaluation index, output) of the ``per_output`` best evaluations of each output, one
    start per distinct point (an output whose best point another output already climbs from
    shares that start)."""
    out, seen = [], set()
    y = evaluations.y
    for k in outputs:
        col = np.nan_to_num(y[:, k], nan=-np.inf)
        for i in np.argsort(-col, kind="stable")[:per_output]:
            if int(i) not in seen and np.isfinite(col[i]):
                seen.add(int(i))
                out.append((int(i), k))
    return out


def drivers(
    x: np.ndarray, y: np.ndarray, names: Sequence[str], alpha: float = 0.01
) -> list[tuple[str, float]]:
    """The parameters that drive an output over a space-filling sample: Spearman's rank
    correlation ρ of each with it, those whose ρ differs from 0 at significance ``alpha``
    (scipy.stats.spearmanr's test), largest |ρ| first; none when no parameter does (too few
    samples, or an output the bands do not move)."""
    from scipy.stats import spearmanr

    ok = np.isfinite(y)
    out = []
    for i, name in enumerate(names):
        xi = x[ok, i]
        if np.ptp(xi) > 0 and np.ptp(y[ok]) > 0:
            res = spearmanr(xi, y[ok])
            if np.isfinite(res.statistic) and res.pvalue < alpha:
                out.append((name, float(res.statistic)))
    out.sort(key=lambda t: -abs(t[1]))
    return out
