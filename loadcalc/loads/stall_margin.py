"""Dig cycles against the relief-stall envelope: per pin, whether a sweep's pin forces lie
inside the set of a load-case catalogue's relief-stall pin forces, and by what margin.

The stall set of a pin is the convex hull H of its force vectors over every relief-stall
state, in the joint's ``on`` body frame, with the zero force (:func:`force_hull`). A pin force
inside H is a combination Σ w_i·F_i (w_i ≥ 0, Σ w_i ≤ 1) of stall forces, so in a linear FE
model of the part it stresses no point more than the worst of the stall cases at that pin:
inside H the stall cases cover it. The load ratio of a force F is the gauge
g(F) = min{s > 0 : F ∈ s·H} (∞ in a direction no stall state loads).

The dig cycles' pin forces checked are those of a sweep's extreme rows: every governing
instant's concurrent body-frame force of every pin (``joint.<j>.fx_local``, ``fy_local``), the
load cases that go to FEA. Per pin:

* load ratio r = the largest gauge over those forces, of the stall set widened by 1 % of the
  pin's largest stall force (``SLACK``: the pin of a two-force link is loaded along one line,
  and the small lateral force of the link's own weight and inertia would make every dig-cycle
  force a new direction of a zero-width set); inside: r ≤ 1; margin 1 − r;
* the resultant margin 1 − max|F_sweep| / max|F_stall| besides it, for scale.

Pure: arrays in, rows out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SLACK = 0.01  # forces within 1 % of the pin's largest stall force of its stall set count inside


def force_hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of the force vectors ``points`` (n, 2) [N] and the zero force, as its
    vertices counter-clockwise (m, 2) [N] (Andrew's monotone chain; collinear points dropped).
    A set that spans no area gives its segment's ends (2 vertices) or the origin alone."""
    pts = np.unique(np.vstack([np.asarray(points, float).reshape(-1, 2), [[0.0, 0.0]]]), axis=0)
    if len(pts) <= 2:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0.0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0.0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def distance(hull: np.ndarray, point: np.ndarray) -> float:
    """Distance [N] from ``point`` (2,) to the convex polygon ``hull`` (counter-clockwise
    vertices; 1 or 2 of them: a point or a segment); 0 inside."""
    p = np.asarray(point, float)
    a = np.asarray(hull, float)
    if len(a) == 1:
        return float(np.hypot(*(p - a[0])))
    d = np.roll(a, -1, axis=0) - a
    rel = p - a
    if len(a) >= 3 and np.all(d[:, 0] * rel[:, 1] - d[:, 1] * rel[:, 0] >= 0.0):
        return 0.0
    dd = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", rel, d) / np.where(dd > 0.0, dd, 1.0), 0.0, 1.0)
    gap = rel - t[:, None] * d
    return float(np.sqrt(np.min(np.einsum("ij,ij->i", gap, gap))))


def gauge(hull: np.ndarray, force: np.ndarray, slack: float = 0.0) -> float:
    """The load ratio g(F) = min{s > 0 : dist(F/s, H) ≤ slack} of force (2,) [N] against the
    hull H widened by ``slack`` [N] (module doc) [-]: ≤ 1 inside; inf when no scale holds it
    (a direction the stall set does not reach). Bisection on s to 1e-10 relative."""
    f = np.asarray(force, float)
    if not np.any(f) or distance(hull, f) <= slack:
        if not np.any(f):
            return 0.0
        lo, hi = 0.0, 1.0  # inside: the ratio is below 1
    else:
        lo, hi = 1.0, 2.0
        while distance(hull, f / hi) > slack:  # grow until held, or give up: a new direction
            lo, hi = hi, 2.0 * hi
            if hi > 1e12:
                return np.inf
    while hi - lo > 1e-10 * hi:
        mid = 0.5 * (lo + hi)
        if mid > 0.0 and distance(hull, f / mid) <= slack:
            hi = mid
        else:
            lo = mid
    return hi


@dataclass(frozen=True)
class PinMargin:
    joint: str
    sweep_max: float  # [N]
    stall_max: float  # [N]
    ratio: float  # load ratio r (module doc) [-]; inf: a direction no stall state loads
    row: str  # the extreme row whose force sets r
    resultant_margin: float  # 1 − sweep_max / stall_max [-]
    index: int = -1  # that row's index in the rows given

    @property
    def inside(self) -> bool:
        return self.ratio <= 1.0

    @property
    def margin(self) -> float:
        """1 − r [-]: the share of the stall set the dig cycles leave unused (< 0 outside)."""
        return 1.0 - self.ratio


def stall_margins(
    joints: tuple[str, ...],
    forces: np.ndarray,
    rows: tuple[str, ...],
    stall_joints: tuple[str, ...],
    hulls: list,
) -> list[PinMargin]:
    """Per pin, its load ratio and margins (module doc) for the forces ``forces`` (n_row,
    n_joint, 2) [N] of the extreme rows named ``rows``, against the stall hulls (one per
    ``stall_joints``). Raises ValueError when the two name different pins (other machines)."""
    if set(joints) != set(stall_joints):
        raise ValueError(
            f"the sweep's pins ({', '.join(joints)}) are not the catalogue's "
            f"({', '.join(stall_joints)}): a different machine"
        )
    out = []
    for j, name in enumerate(joints):
        hull = np.asarray(hulls[stall_joints.index(name)], float)
        stall_max = float(np.hypot(hull[:, 0], hull[:, 1]).max()) if len(hull) else 0.0
        ratios = [gauge(hull, f, SLACK * stall_max) for f in forces[:, j, :]]
        k = int(np.argmax(ratios))
        here = float(np.hypot(forces[:, j, 0], forces[:, j, 1]).max())
        resultant = 1.0 - here / stall_max if stall_max > 0.0 else -np.inf
        out.append(PinMargin(name, here, stall_max, float(ratios[k]), rows[k], resultant, k))
    return out
