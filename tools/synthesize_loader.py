"""Synthesise and check illustrative wheel-loader linkages (Powerllel-type and Z-bar).

A standalone numpy/scipy script (no loadcalc imports). It

1. defines each linkage parametrically (pins in the ground frame at one design pose),
2. assembles it with its own solver: Newton on the loop closures of the absolute angles of the
   bodies and cylinders, continued across the whole grid of lift and tilt cylinder lengths,
3. searches the pins (fixed-seed random search, then a local pattern search) against the
   design criteria, and
4. writes the machine files and prints a report.

Usage::

    python tools/synthesize_loader.py                 # search both, write configs/machines/*.yaml
    python tools/synthesize_loader.py --only zbar     # one of them
    python tools/synthesize_loader.py --check FILE    # only check a machine file, print the report

The dependent-coordinate Jacobian whose condition number is reported is the derivative of the
cut-joint closures (a spanning tree grown from ground, cylinders first, as in Worley & La
Saponara 2008: cuts J5, J7, J11, J12 for the Powerllel linkage) with respect to the absolute
angles of every body and cylinder, at fixed cylinder lengths. Lengths in metres, angles in
degrees in the report.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

GROUND = "ground"


# --------------------------------------------------------------------------------------------
# Generic planar linkage: bodies with named points, revolute joints, cylinders
# --------------------------------------------------------------------------------------------
@dataclass
class Linkage:
    """A planar linkage at its design pose; every point is given in ground coordinates.

    ``joints`` maps a name to ``((body, point), (body, point))``; ``cylinders`` maps a name to
    ``((body, point) barrel end, (body, point) rod end, length_min, length_max)``.
    """

    ground: dict[str, np.ndarray]
    bodies: dict[str, dict[str, np.ndarray]]
    joints: dict[str, tuple[tuple[str, str], tuple[str, str]]]
    cylinders: dict[str, tuple[tuple[str, str], tuple[str, str], float, float]]

    def point(self, body: str, name: str) -> np.ndarray:
        """Design-pose ground coordinates of ``body.name`` [m]."""
        pts = self.ground if body == GROUND else self.bodies[body]
        return np.asarray(pts[name], dtype=float)

    def design_length(self, cyl: str) -> float:
        """Pin-to-pin length of a cylinder at the design pose [m]."""
        barrel, rod, _, _ = self.cylinders[cyl]
        return float(np.linalg.norm(self.point(*rod) - self.point(*barrel)))


@dataclass
class _Node:
    """A node of the spanning tree: a body or a cylinder, entered from its parent at a pin."""

    name: str
    is_cyl: bool
    parent: int  # index of the parent node, -1 for ground
    entry_parent: tuple[str, str]  # (parent node name, point) the node hangs from
    entry_self: str  # point of this node at the entry ("barrel"/"rod" for a cylinder)


class Kinematics:
    """Assembly solver of a :class:`Linkage`: unknowns are the absolute angles of every body and
    cylinder, residuals the coincidence of the cut-joint pins (tree from ground, cylinders
    first), independent inputs the cylinder lengths.
    """

    def __init__(self, link: Linkage) -> None:
        self.link = link
        self.cyl_names = list(link.cylinders)
        self.names = list(link.bodies) + self.cyl_names
        self.index = {n: i for i, n in enumerate(self.names)}
        # edges: (node a, point a, node b, point b, edge name); cylinders first
        edges = []
        for c, (barrel, rod, _, _) in link.cylinders.items():
            edges.append((barrel[0], barrel[1], c, "barrel", f"{c}:barrel"))
            edges.append((rod[0], rod[1], c, "rod", f"{c}:rod"))
        for j, (a, b) in link.joints.items():
            edges.append((a[0], a[1], b[0], b[1], j))
        self.edges = edges
        self._grow_tree()

    # ---- tree ------------------------------------------------------------------------------
    def _neighbours(self, node: str) -> list[tuple[str, str, str, str, str]]:
        """Edges at ``node`` as (this point, other node, other point, edge name)."""
        out = []
        for a, pa, b, pb, name in self.edges:
            if a == node:
                out.append((pa, b, pb, name))
            elif b == node:
                out.append((pb, a, pa, name))
        return out

    def _grow_tree(self) -> None:
        """Spanning tree: every node pinned to ground hangs from ground, the rest by DFS."""
        nodes: dict[str, _Node] = {}
        order: list[str] = []
        used: set[str] = set()

        def attach(name: str, parent: str, ppt: str, spt: str, edge: str) -> None:
            pidx = -1 if parent == GROUND else self.index[parent]
            nodes[name] = _Node(name, name in self.link.cylinders, pidx, (parent, ppt), spt)
            order.append(name)
            used.add(edge)

        level1 = []
        for spt, other, opt, edge in self._neighbours(GROUND):
            if other not in nodes:
                attach(other, GROUND, spt, opt, edge)
                level1.append(other)

        def dfs(name: str) -> None:
            for spt, other, opt, edge in self._neighbours(name):
                if other != GROUND and other not in nodes and edge not in used:
                    attach(other, name, spt, opt, edge)
                    dfs(other)

        for name in level1:
            dfs(name)
        missing = set(self.names) - set(nodes)
        if missing:
            raise ValueError(f"not connected to ground: {sorted(missing)}")
        self.nodes = [nodes[n] for n in self.names]
        self.order = [self.index[n] for n in order]
        self.cuts = [e for e in self.edges if e[4] not in used]
        if 2 * len(self.cuts) != len(self.names):
            raise ValueError(
                f"{2 * len(self.cuts)} closure equations for {len(self.names)} angles: "
                "mobility is not the number of cylinders"
            )
        self.cut_names = [e[4] for e in self.cuts]

    # ---- design pose -----------------------------------------------------------------------
    def design_angles(self) -> np.ndarray:
        """Absolute angles at the design pose: bodies 0, cylinders along their axes [rad]."""
        th = np.zeros(len(self.names))
        for c in self.cyl_names:
            barrel, rod, _, _ = self.link.cylinders[c]
            d = self.link.point(*rod) - self.link.point(*barrel)
            th[self.index[c]] = math.atan2(d[1], d[0])
        return th

    def design_lengths(self) -> np.ndarray:
        """Cylinder lengths at the design pose [m]."""
        return np.array([self.link.design_length(c) for c in self.cyl_names])

    # ---- positions as sums of rotated vectors ----------------------------------------------
    def _arm(self, i: int, start: str, end: str) -> tuple[float, float, int]:
        """Vector from point ``start`` to ``end`` of node ``i`` in its frame, and the cylinder
        index (-1 for a body) whose length scales it."""
        nd = self.nodes[i]
        if nd.is_cyl:
            if start == end:
                return 0.0, 0.0, -1
            return (1.0 if end == "rod" else -1.0), 0.0, self.cyl_names.index(nd.name)
        d = self.link.point(nd.name, end) - self.link.point(nd.name, start)
        return float(d[0]), float(d[1]), -1

    def _path(self, node: str, pt: str) -> tuple[np.ndarray, list[tuple[int, float, float, int]]]:
        """Ground position of ``node.pt`` as a constant plus terms R(θ_k)·v (·L for cylinders)."""
        if node == GROUND:
            return self.link.point(GROUND, pt), []
        terms = []
        i, tip = self.index[node], pt
        while True:
            nd = self.nodes[i]
            terms.append((i, *self._arm(i, nd.entry_self, tip)))
            if nd.parent < 0:
                return self.link.point(GROUND, nd.entry_parent[1]), terms
            i, tip = nd.parent, nd.entry_parent[1]

    def _compile(self, refs: list[tuple[str, str, float]]) -> dict[str, np.ndarray]:
        """Arrays evaluating rows Σ sign·position(ref) for groups of (node, point, sign)."""
        rows = []
        for group in refs:
            const = np.zeros(2)
            terms = []
            for node, pt, sign in group:
                c0, tt = self._path(node, pt)
                const += sign * c0
                terms += [(k, sign * vx, sign * vy, cy) for k, vx, vy, cy in tt]
            rows.append((const, terms))
        flat = [(q, *t) for q, (_, terms) in enumerate(rows) for t in terms]
        n_t = len(flat)
        coef = np.zeros((len(rows), n_t))
        onehot = np.zeros((n_t, len(self.names)))
        cylhot = np.zeros((n_t, len(self.cyl_names)))
        vec = np.zeros((n_t, 2))
        for t, (q, k, vx, vy, cy) in enumerate(flat):
            coef[q, t] = 1.0
            onehot[t, k] = 1.0
            vec[t] = vx, vy
            if cy >= 0:
                cylhot[t, cy] = 1.0
        return {
            "const": np.array([c for c, _ in rows]).reshape(len(rows), 2),
            "coef": coef,
            "k": np.array([t[1] for t in flat], dtype=int),
            "vec": vec,
            "onehot": onehot,
            "cylhot": cylhot,
            "is_cyl": cylhot.any(axis=1),
        }

    def _eval(self, comp, th, lengths):
        """Rows (B, q, 2), their angle derivatives (B, q, 2, n) and length derivatives."""
        ang = th[:, comp["k"]]
        c, s = np.cos(ang), np.sin(ang)
        vx, vy = comp["vec"][:, 0], comp["vec"][:, 1]
        ux, uy = c * vx - s * vy, s * vx + c * vy  # rotated vectors before length scaling
        scale = np.where(comp["is_cyl"], lengths @ comp["cylhot"].T, 1.0)
        px, py = ux * scale, uy * scale
        pos = np.stack([px @ comp["coef"].T, py @ comp["coef"].T], axis=-1) + comp["const"]
        cw = comp["coef"][None]
        dth = np.stack([(cw * -py[:, None]) @ comp["onehot"], (cw * px[:, None]) @ comp["onehot"]], 2)
        dl = np.stack([(cw * ux[:, None]) @ comp["cylhot"], (cw * uy[:, None]) @ comp["cylhot"]], 2)
        return pos, dth, dl

    def positions(self, refs: list[tuple[str, str]], th: np.ndarray, lengths: np.ndarray):
        """Ground positions (B, len(refs), 2) of points ``(node, point)`` [m]."""
        comp = self._compile([[(n, p, 1.0)] for n, p in refs])
        return self._eval(comp, th, lengths)[0]

    # ---- closures --------------------------------------------------------------------------
    def residual(self, th: np.ndarray, lengths: np.ndarray):
        """Closures r (B, m), Jacobian dr/dθ (B, m, n) and dr/dL (B, m, ncyl) [m, m/rad]."""
        if not hasattr(self, "_cut_comp"):
            self._cut_comp = self._compile([[(a, pa, 1.0), (b, pb, -1.0)] for a, pa, b, pb, _ in self.cuts])
        pos, dth, dl = self._eval(self._cut_comp, th, lengths)
        bsz = th.shape[0]
        return pos.reshape(bsz, -1), dth.reshape(bsz, -1, th.shape[1]), dl.reshape(bsz, -1, dl.shape[-1])

    def newton(self, th, lengths, tol=1e-11, iters=12):
        """Batched Newton with one extra correction after convergence.

        Returns the angles, a converged mask and the largest correction taken [rad].
        """
        th = th.copy()
        ok = np.zeros(th.shape[0], dtype=bool)
        biggest = np.zeros(th.shape[0])
        for _ in range(iters):
            r, jac, _ = self.residual(th, lengths)
            res = np.abs(r).max(axis=1)
            done = res < tol
            if ok.all() or (done & ok).all():
                break
            ok |= done  # converged: the next step is the extra correction
            try:
                step = np.linalg.solve(jac, -r[..., None])[..., 0]
            except np.linalg.LinAlgError:
                return th, np.zeros_like(ok), np.full(th.shape[0], np.inf)
            step = np.where(np.isfinite(step), step, 0.0)
            biggest = np.maximum(biggest, np.abs(step).max(axis=1))
            th += step
        r, _, _ = self.residual(th, lengths)
        ok = np.abs(r).max(axis=1) < 1e-9
        return th, ok, biggest

    def march(self, th, l_from, l_to, cyl, n_steps):
        """Continue the assembly of a batch from lengths ``l_from`` to ``l_to`` (B, ncyl).

        Only cylinder ``cyl`` changes. Tangent predictor, Newton corrector; a step is refused
        (the state flagged) when Newton fails, corrects by more than 0.1 rad (branch jump) or the
        determinant of the Jacobian changes sign (a toggle is crossed).
        """
        th = th.copy()
        ok = np.ones(th.shape[0], dtype=bool)
        _, jac, _ = self.residual(th, l_from)
        sign0 = np.sign(np.linalg.det(jac))
        for k in range(1, n_steps + 1):
            lam0, lam1 = (k - 1) / n_steps, k / n_steps
            la = l_from + lam0 * (l_to - l_from)
            lb = l_from + lam1 * (l_to - l_from)
            _, jac, jl = self.residual(th, la)
            dl = (lb - la)[:, cyl]
            try:
                dth = -np.linalg.solve(jac, jl[:, :, cyl : cyl + 1])[..., 0] * dl[:, None]
            except np.linalg.LinAlgError:
                ok[:] = False
                break
            th, conv, big = self.newton(th + dth, lb)
            _, jac, _ = self.residual(th, lb)
            ok &= conv & (big < 0.1) & (np.sign(np.linalg.det(jac)) == sign0)
        return th, ok


def solve_grid(kin: Kinematics, lift: str, tilt: str, n_grid: int = 15, sub: int = 4):
    """Assemble on the n×n grid of (lift, tilt) lengths from length_min to length_max.

    Continuation from the design pose: first along the lift stroke at the design tilt length,
    then, for every lift length at once, along the tilt stroke. Returns the grid lengths
    (n, n, 2) in the cylinder order, angles (n, n, nangles) and a success mask (n, n).
    """
    il, it = kin.cyl_names.index(lift), kin.cyl_names.index(tilt)
    spans = {c: kin.link.cylinders[c][2:] for c in kin.cyl_names}
    lv = np.linspace(*spans[lift], n_grid)
    tv = np.linspace(*spans[tilt], n_grid)
    th0 = kin.design_angles()[None]
    l0 = kin.design_lengths()[None]
    th_lift = np.zeros((n_grid, th0.shape[1]))
    ok_lift = np.zeros(n_grid, dtype=bool)
    for direction in (1, -1):
        th, lcur, good = th0, l0.copy(), True
        idx = range(n_grid) if direction > 0 else range(n_grid - 1, -1, -1)
        for i in idx:
            if direction * (lv[i] - l0[0, il]) < 0:
                continue
            lnew = lcur.copy()
            lnew[0, il] = lv[i]
            steps = max(1, math.ceil(sub * abs(lnew[0, il] - lcur[0, il]) / (lv[1] - lv[0])))
            th, okk = kin.march(th, lcur, lnew, il, steps)
            good &= bool(okk[0])
            th_lift[i], ok_lift[i], lcur = th[0], good, lnew
    # along the tilt stroke for every lift row at once
    th_grid = np.zeros((n_grid, n_grid, th0.shape[1]))
    ok_grid = np.zeros((n_grid, n_grid), dtype=bool)
    lengths = np.zeros((n_grid, n_grid, len(kin.cyl_names)))
    for i in range(n_grid):
        for j in range(n_grid):
            lengths[i, j] = l0[0]
            lengths[i, j, il] = lv[i]
            lengths[i, j, it] = tv[j]
    base = np.repeat(l0, n_grid, axis=0)
    base[:, il] = lv
    for direction in (1, -1):
        th, lcur, good = th_lift.copy(), base.copy(), ok_lift.copy()
        idx = range(n_grid) if direction > 0 else range(n_grid - 1, -1, -1)
        for j in idx:
            if direction * (tv[j] - l0[0, it]) < 0:
                continue
            lnew = lcur.copy()
            lnew[:, it] = tv[j]
            steps = max(1, math.ceil(sub * abs(lnew[0, it] - lcur[0, it]) / (tv[1] - tv[0])))
            th, okk = kin.march(th, lcur, lnew, it, steps)
            good &= okk
            th_grid[:, j], ok_grid[:, j], lcur = th, good, lnew
    return lengths, th_grid, ok_grid


# --------------------------------------------------------------------------------------------
# Criteria over the stroke grid
# --------------------------------------------------------------------------------------------
@dataclass
class Roles:
    """Which bodies, points and cylinders play which part in the report."""

    lift: str
    tilt: str
    boom: str
    boom_pivot: str  # joint point of the boom on ground, e.g. J1
    bucket: str
    hinge: str  # bucket point at the hinge pin, e.g. J12
    lip: str  # bucket point at the cutting edge, e.g. P3
    hinge_above_floor: float  # distance of the hinge pin above the bucket floor line [m]
    transmission: list[tuple[str, tuple[str, str], tuple[str, str], tuple[str, str]]]


def _angle_between(v: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Unsigned angle at vertex v between the rays to a and to b [deg]."""
    da, db = a - v, b - v
    cross = da[..., 0] * db[..., 1] - da[..., 1] * db[..., 0]
    dot = (da * db).sum(axis=-1)
    return np.degrees(np.abs(np.arctan2(cross, dot)))


def grid_metrics(kin: Kinematics, roles: Roles, n_grid: int = 15, sub: int = 4) -> dict:
    """Assemble over the n×n stroke grid and measure everything the criteria need.

    Floor angle: of the bucket floor line (through the lip, ``hinge_above_floor`` below the
    hinge pin), positive rolled back (lip up), negative dumped [deg]. Boom angle: of the line
    from the boom pivot to the hinge pin above horizontal [deg].
    """
    lengths, th, ok = solve_grid(kin, roles.lift, roles.tilt, n_grid, sub)
    flat_th = th.reshape(-1, th.shape[-1])
    flat_l = lengths.reshape(-1, lengths.shape[-1])
    _, jac, _ = kin.residual(flat_th, flat_l)
    with np.errstate(all="ignore"):
        cond = np.linalg.cond(jac).reshape(n_grid, n_grid)
        det = np.linalg.det(jac).reshape(n_grid, n_grid)
    refs = [
        (roles.boom, roles.boom_pivot),
        (roles.bucket, roles.hinge),
        (roles.bucket, roles.lip),
        (roles.lift, "barrel"),
        (roles.lift, "rod"),
    ]
    for _, v, a, b in roles.transmission:
        refs += [v, a, b]
    pos = kin.positions(refs, flat_th, flat_l).reshape(n_grid, n_grid, len(refs), 2)
    pivot, hinge, lip, lb, lr = (pos[:, :, i] for i in range(5))
    boom = np.degrees(np.arctan2(hinge[..., 1] - pivot[..., 1], hinge[..., 0] - pivot[..., 0]))
    d = lip - hinge
    reach = np.hypot(d[..., 0], d[..., 1])
    floor = np.degrees(np.arctan2(d[..., 1], d[..., 0]) + np.arcsin(roles.hinge_above_floor / reach))
    axis = lr - lb
    arm = np.abs(
        (pivot[..., 0] - lb[..., 0]) * axis[..., 1] - (pivot[..., 1] - lb[..., 1]) * axis[..., 0]
    ) / np.hypot(axis[..., 0], axis[..., 1])
    trans = {}
    for q, (label, _, _, _) in enumerate(roles.transmission):
        v, a, b = (pos[:, :, 5 + 3 * q + r] for r in range(3))
        trans[label] = _angle_between(v, a, b)
    il, it = kin.cyl_names.index(roles.lift), kin.cyl_names.index(roles.tilt)
    return {
        "ok": ok,
        "same_branch": bool(ok.all() and (np.sign(det) == np.sign(det[ok][0])).all()),
        "cond": np.where(ok, cond, np.inf),
        "lift": lengths[:, 0, il],
        "tilt": lengths[0, :, it],
        "hinge": hinge,
        "boom": boom,
        "floor": floor,
        "lift_arm": arm,
        "trans": trans,
    }


# --------------------------------------------------------------------------------------------
# Parametric designs and their screening sweep
# --------------------------------------------------------------------------------------------
H_LOW, H_HIGH = 0.45, 4.05  # hinge-pin height at full retraction / full extension of lift [m]
# Bucket template in its own frame: origin at the hinge pin, floor horizontal [m]
BUCKET_FLOOR = 0.45  # hinge pin above the floor line
BUCKET_LIP = (1.20, -0.45)  # cutting edge P3
BUCKET_PAYLOAD = (0.45, 0.00)  # mass centre of the SAE J742 heaped load
BUCKET_CG = (0.40, -0.18)  # mass centre of the empty bucket
COND_MAX = 50.0  # screening limit of cond(dependent Jacobian)
TRANS_RANGE = (30.0, 150.0)  # screening limits of the transmission angles [deg]
RATIO_RANGE = (1.62, 1.78)  # length_max / length_min of both cylinders
# floor-angle targets [deg]: roll-back at full retraction, dump at full retraction (at most),
# roll-back at full lift, dump at full lift (as a negative floor angle)
ROLLBACK_LOW = (38.0, 55.0)
DUMP_LOW_MAX = -15.0
ROLLBACK_HIGH = (5.0, 70.0)
DUMP_HIGH = (-75.0, -45.0)


def _rot(angle, v) -> np.ndarray:
    """Vector(s) v rotated counter-clockwise by ``angle`` [rad] (broadcasts over a batch)."""
    c, s = np.cos(angle), np.sin(angle)
    v = np.asarray(v, float)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)


def _heading(v: np.ndarray) -> np.ndarray:
    """Direction angle of vector(s) v [rad]."""
    return np.arctan2(v[..., 1], v[..., 0])


def _side(c1: np.ndarray, c2: np.ndarray, p: np.ndarray) -> float:
    """+1 if p lies left of the line c1 -> c2, else -1."""
    d, e = c2 - c1, p - c1
    return 1.0 if d[0] * e[1] - d[1] * e[0] > 0 else -1.0


def _circle_meet(c1, r1: float, c2, r2: float, side: float):
    """Meeting point (B, 2) of circles (c1, r1) and (c2, r2) on ``side`` of c1 -> c2, and a mask
    of where the circles meet at all (the dyad can close)."""
    c1, c2 = np.broadcast_arrays(np.asarray(c1, float), np.asarray(c2, float))
    d = c2 - c1
    dist = np.hypot(d[..., 0], d[..., 1])
    a = (r1**2 - r2**2 + dist**2) / (2.0 * dist)
    h2 = r1**2 - a**2
    valid = h2 > 0.0
    h = np.sqrt(np.where(valid, h2, 0.0))
    ex = d / dist[..., None]
    normal = np.stack([-ex[..., 1], ex[..., 0]], axis=-1)
    return c1 + a[..., None] * ex + side * h[..., None] * normal, valid


def _dyad(c1: np.ndarray, r1: float, c2: np.ndarray, r2: float, side: float) -> np.ndarray:
    """The pin at r1 from c1 and r2 from c2 on the side sign(side); ValueError if none."""
    pin, valid = _circle_meet(c1, r1, c2, r2, 1.0 if side >= 0 else -1.0)
    if not bool(valid):
        raise ValueError("a dyad does not close at the design pose")
    return np.asarray(pin)


def _below(value: float, limit: float, scale: float) -> float:
    """Squared, scaled shortfall of ``value`` under ``limit``."""
    return (max(0.0, limit - value) / scale) ** 2


def _above(value: float, limit: float, scale: float) -> float:
    """Squared, scaled excess of ``value`` over ``limit``."""
    return (max(0.0, value - limit) / scale) ** 2


def floor_penalty(r_low: float, d_low: float, r_high: float, d_high: float) -> float:
    """Violation of the floor-angle targets at full retraction and full lift [deg based]."""
    return (
        _below(r_low, ROLLBACK_LOW[0], 4.0)
        + _above(r_low, ROLLBACK_LOW[1], 4.0)
        + _above(d_low, DUMP_LOW_MAX, 4.0)
        + _below(r_high, ROLLBACK_HIGH[0], 4.0)
        + _above(r_high, ROLLBACK_HIGH[1], 4.0)
        + _below(d_high, DUMP_HIGH[0], 4.0)
        + _above(d_high, DUMP_HIGH[1], 3.0)
    )


@dataclass
class Layout:
    """Pins of a candidate at its parametric design pose (boom at mid angle), ground frame."""

    pins: dict[str, np.ndarray]
    th_d: float  # boom-line angle J1 -> J12 at the design pose [rad]
    th_lo: float  # at full retraction of the lift cylinders [rad]
    th_hi: float  # at full extension [rad]
    lift: tuple[float, float]  # lift length_min, length_max [m]
    alpha: float  # bucket floor angle at the design pose [rad]


class Design:
    """Base of a parametric loader linkage: a boom lifted by cylinders, a bucket, a tilt side.

    Parameters are pins in the *boom frame* of the design pose (origin J1, x along J1 -> J12;
    the boom is at mid angle, near horizontal) unless noted.
    """

    name = ""
    boom_params = [
        ("j1x", -0.9, 0.0),  # boom pivot J1, ground frame [m]
        ("j1y", 2.0, 2.4),
        ("boom_len", 2.55, 2.95),  # J1 to J12 [m]
        ("s5", 0.6, 1.7),  # lift rod pin J5 (boom frame) [m]
        ("n5", -0.7, 0.1),
        ("x3", -0.4, 1.1),  # lift barrel pin J3, ground frame [m]
        ("y3", 0.5, 1.6),
        ("alpha", -0.5, 0.7),  # bucket floor angle at the design pose [rad]
        ("u10", -0.35, 0.35),  # link pin J10 on the bucket (bucket frame) [m]
        ("v10", 0.35, 0.85),
    ]
    params: list[tuple[str, float, float]] = []

    # ---- parameters ------------------------------------------------------------------------
    def bounds(self) -> list[tuple[float, float]]:
        """Search box of every parameter."""
        return [(lo, hi) for _, lo, hi in self.boom_params + self.params]

    def names(self) -> list[str]:
        """Parameter names, in vector order."""
        return [n for n, _, _ in self.boom_params + self.params]

    def layout(self, x: np.ndarray) -> Layout:
        """Pins of parameter vector ``x``; ValueError when the boom cannot reach the targets."""
        p = dict(zip(self.names(), (float(v) for v in x), strict=True))
        j1 = np.array([p["j1x"], p["j1y"]])
        big = p["boom_len"]
        lo, hi = (H_LOW - j1[1]) / big, (H_HIGH - j1[1]) / big
        if abs(lo) >= 1.0 or abs(hi) >= 1.0:
            raise ValueError("hinge-pin heights out of reach of the boom")
        th_lo, th_hi = math.asin(lo), math.asin(hi)
        th_d = 0.5 * (th_lo + th_hi)

        def tg(s: float, n: float) -> np.ndarray:
            return j1 + _rot(th_d, (s, n))

        pins = {"J1": j1, "J3": np.array([p["x3"], p["y3"]]), "J5": tg(p["s5"], p["n5"])}
        pins["J12"] = tg(big, 0.0)
        pins["J10"] = pins["J12"] + _rot(p["alpha"], (p["u10"], p["v10"]))
        pins["P3"] = pins["J12"] + _rot(p["alpha"], BUCKET_LIP)
        pins["payload"] = pins["J12"] + _rot(p["alpha"], BUCKET_PAYLOAD)
        self.tilt_pins(p, tg, th_d, pins)
        sweep = [j1 + _rot(t - th_d, pins["J5"] - j1) - pins["J3"] for t in (th_lo, th_hi)]
        lift = tuple(float(np.linalg.norm(v)) for v in sweep)
        return Layout(pins, th_d, th_lo, th_hi, lift, p["alpha"])

    # ---- to be filled by each linkage ------------------------------------------------------
    def tilt_pins(self, p: dict, tg, th_d: float, pins: dict) -> None:
        """Add the tilt-side pins of parameters ``p`` to ``pins`` (tg: boom frame -> ground)."""
        raise NotImplementedError

    def linkage(self, lay: Layout, tilt: tuple[float, float]) -> Linkage:
        """The linkage of a layout with tilt stroke ``tilt``."""
        raise NotImplementedError

    def pose_tilt(self, lay: Layout, phi: np.ndarray, psi: np.ndarray, boom: dict) -> tuple:
        """Closed-form pose of the tilt side for boom rotation ``phi`` and bucket rotation
        ``psi`` relative to the boom (both from the design pose): (angles, tilt length, valid)."""
        raise NotImplementedError

    def roles(self) -> Roles:
        """Report roles."""
        raise NotImplementedError

    # ---- screening -------------------------------------------------------------------------
    def pose(self, lay: Layout, phi: np.ndarray, psi: np.ndarray):
        """Closed-form pose for boom rotation ``phi`` and relative bucket rotation ``psi``:
        absolute angles of every body and cylinder (dict), lengths (dict), a validity mask."""
        pins = lay.pins
        boom = {k: pins["J1"] + _rot(phi, pins[k] - pins["J1"]) for k in ("J5", "J12", *self.on_boom)}
        ang, tilt_len, valid = self.pose_tilt(lay, phi, psi, boom)
        d5 = boom["J5"] - pins["J3"]
        ang["boom"], ang["bucket"] = phi, phi + psi
        ang["lift"] = _heading(d5)
        lengths = {"lift": np.hypot(d5[..., 0], d5[..., 1]), "tilt": tilt_len}
        return ang, lengths, valid

    on_boom: tuple[str, ...] = ()

    def geometry_penalty(self, lay: Layout) -> float:
        """Pins of one body closer than 0.25 m, ground pins closer than 0.2 m."""
        pen = 0.0
        link = self.linkage(lay, (1.0, 2.0))
        for pts in [link.ground, *link.bodies.values()]:
            vals = [v for k, v in pts.items() if k.startswith("J")]
            for i, a in enumerate(vals):
                for b in vals[i + 1 :]:
                    pen += _below(float(np.linalg.norm(a - b)), 0.25, 0.05)
        return pen

    def screen(self, x: np.ndarray, n_rows: int = 7, n_psi: int = 120):
        """Penalty of parameter vector ``x`` (about 0 when every criterion is met) and the
        chosen tilt stroke.

        Sweeps boom angle (n_rows, full lift range) and bucket angle relative to the boom
        (n_psi, a full turn) in closed form; marks where the linkage closes with
        cond <= COND_MAX, transmission angles within TRANS_RANGE and the design's assembly
        branch; takes on every row the longest good run over which the tilt length grows with
        roll-back; the tilt stroke must fit inside all of them.
        """
        try:
            lay = self.layout(x)
        except ValueError:
            return 1e4, None
        pen = self.geometry_penalty(lay)
        ratio = lay.lift[1] / lay.lift[0]
        pen += _below(ratio, RATIO_RANGE[0], 0.02) + _above(ratio, RATIO_RANGE[1], 0.02)
        pen += _below(lay.lift[0], 1.1, 0.05)
        pen += _below(math.degrees(lay.th_hi - lay.th_lo), 80.0, 2.0)
        if not lay.lift[1] > lay.lift[0]:
            return 1e4, None
        for t in np.linspace(lay.th_lo, lay.th_hi, 9):
            j5 = lay.pins["J1"] + _rot(t - lay.th_d, lay.pins["J5"] - lay.pins["J1"])
            axis = j5 - lay.pins["J3"]
            r = lay.pins["J1"] - lay.pins["J3"]
            arm = abs(r[0] * axis[1] - r[1] * axis[0]) / float(np.linalg.norm(axis))
            pen += _below(arm, 0.35, 0.05) / 9.0
        kin = Kinematics(self.linkage(lay, (1.0, 2.0)))
        roles = self.roles()
        phis = np.linspace(lay.th_lo, lay.th_hi, n_rows) - lay.th_d
        psis = np.linspace(-math.pi, math.pi, n_psi, endpoint=False)
        phi, psi = (a.ravel() for a in np.meshgrid(phis, psis, indexing="ij"))
        ang, lengths, valid = self.pose(lay, phi, psi)
        th = np.stack([np.where(valid, ang[n], 0.0) for n in kin.names], axis=1)
        ll = np.stack([np.where(valid, lengths[c], 1.0) for c in kin.cyl_names], axis=1)
        _, jac, _ = kin.residual(th, ll)
        _, jac0, _ = kin.residual(kin.design_angles()[None], kin.design_lengths()[None])
        with np.errstate(all="ignore"):
            cond = np.linalg.cond(jac)
            same = np.sign(np.linalg.det(jac)) == np.sign(np.linalg.det(jac0))[0]
        good = valid & same & (cond <= COND_MAX)
        refs = [(roles.bucket, roles.hinge), (roles.bucket, roles.lip)]
        for _, v, a, b in roles.transmission:
            refs += [v, a, b]
        pos = kin.positions(refs, th, ll)
        worst = np.full(phi.shape, 90.0)
        for q in range(len(roles.transmission)):
            mu = _angle_between(pos[:, 2 + 3 * q], pos[:, 3 + 3 * q], pos[:, 4 + 3 * q])
            worst = np.minimum(worst, np.minimum(mu - TRANS_RANGE[0], TRANS_RANGE[1] - mu))
        good &= worst >= 0.0
        d = pos[:, 1] - pos[:, 0]
        floor = np.degrees(_heading(d) + np.arcsin(BUCKET_FLOOR / np.hypot(d[:, 0], d[:, 1])))
        shape = (n_rows, n_psi)
        good, lt = good.reshape(shape), lengths["tilt"].reshape(shape)
        floor, cond, worst = floor.reshape(shape), cond.reshape(shape), worst.reshape(shape)
        runs = []
        for r in range(n_rows):
            step = good[r, :-1] & good[r, 1:] & (np.diff(lt[r]) > 0.0)
            best, start = None, None
            for j, flag in enumerate([*step, False]):
                if flag and start is None:
                    start = j
                elif not flag and start is not None:
                    if best is None or lt[r, j] - lt[r, start] > lt[r, best[1]] - lt[r, best[0]]:
                        best = (start, j)
                    start = None
            runs.append(None if best is None else slice(best[0], best[1] + 1))
        missing = sum(r is None for r in runs)
        if missing:
            return pen + 200.0 + 100.0 * missing / n_rows - 50.0 * good.mean(), None
        lo = max(lt[r, s.start] for r, s in enumerate(runs))
        hi = min(lt[r, s.stop - 1] for r, s in enumerate(runs))
        if hi <= 1.05 * lo:
            return pen + 150.0 + 100.0 * (1.05 * lo - hi) / lo, None
        avail = hi / lo
        if avail < RATIO_RANGE[0]:  # graded: the floor targets still count
            pen += 5.0 + 100.0 * (RATIO_RANGE[0] - avail)
            ratios = [avail]
        else:
            ratios = np.linspace(RATIO_RANGE[0], min(RATIO_RANGE[1], avail), 5)

        def fl(r: int, length: float) -> float:
            s = runs[r]
            return float(np.interp(length, lt[r, s], floor[r, s]))

        best = (np.inf, None)
        for ratio in ratios:
            for lmin in np.linspace(lo, hi / ratio, 9):
                lmax = ratio * lmin
                f = floor_penalty(fl(0, lmax), fl(0, lmin), fl(-1, lmax), fl(-1, lmin))
                f += 0.002 * ((fl(0, lmax) - 45.0) ** 2 + (fl(-1, lmin) + 55.0) ** 2) / 25.0
                f += _below(lmin, 1.0, 0.05)
                if f < best[0]:
                    best = (f, (float(lmin), float(lmax)))
        tilt = best[1]
        inside = np.zeros(shape, dtype=bool)
        for r, s in enumerate(runs):
            seg = np.zeros(n_psi, dtype=bool)
            seg[s] = True
            inside[r] = seg & (lt[r] >= tilt[0] - 0.05) & (lt[r] <= tilt[1] + 0.05)
        pen += best[0]
        pen += 0.05 * cond[inside].max() / COND_MAX + 0.05 * max(0.0, 15.0 - worst[inside].min()) / 15.0
        return pen, tilt


class ZBar(Design):
    """Conventional Z-bar: bellcrank on the boom, tilt cylinder from the frame to the bellcrank
    top, tilt link from the bellcrank bottom to the bucket. Tilt extension rolls back."""

    name = "zbar_loader"
    on_boom = ("J7",)
    params = [
        ("d7", 0.5, 1.6),  # bellcrank pivot J7: distance from J12 [m]
        ("g7", 1.9, 3.5),  # and direction from J12 in the boom frame [rad]
        ("b6", 0.35, 1.2),  # bellcrank lower arm J7-J6 [m]
        ("c6", 0.35, 1.2),  # tilt link J6-J10 [m]
        ("side6", -1.0, 1.0),  # which side of J7 -> J10 the pin J6 lies (sign)
        ("e8", 0.35, 1.1),  # bellcrank upper arm J7-J8 [m]
        ("del8", 1.6, 4.7),  # angle of J7 -> J8 from J7 -> J6 [rad]
        ("x2", -1.4, 0.6),  # tilt barrel pin J2 (boom frame at the design pose) [m]
        ("y2", -1.2, 0.6),
    ]

    def tilt_pins(self, p: dict, tg, th_d: float, pins: dict) -> None:
        """Bellcrank pins J7, J6, J8 (the dyad J7-J6-J10 closed by construction), barrel J2."""
        pins["J7"] = pins["J12"] + _rot(th_d + p["g7"], (p["d7"], 0.0))
        pins["J6"] = _dyad(pins["J7"], p["b6"], pins["J10"], p["c6"], p["side6"])
        arm = pins["J6"] - pins["J7"]
        pins["J8"] = pins["J7"] + _rot(p["del8"], arm * p["e8"] / np.linalg.norm(arm))
        pins["J2"] = tg(p["x2"], p["y2"])

    def linkage(self, lay: Layout, tilt: tuple[float, float]) -> Linkage:
        """Z-bar linkage: bodies boom, bellcrank, tilt_link, bucket."""
        q = lay.pins

        def sub(*names):
            return {n: q[n] for n in names}

        return Linkage(
            ground=sub("J1", "J2", "J3"),
            bodies={
                "boom": sub("J1", "J5", "J7", "J12"),
                "bellcrank": sub("J6", "J7", "J8"),
                "tilt_link": sub("J6", "J10"),
                "bucket": sub("J10", "J12", "P3", "payload"),
            },
            joints={
                "J1": (("boom", "J1"), (GROUND, "J1")),
                "J6": (("bellcrank", "J6"), ("tilt_link", "J6")),
                "J7": (("bellcrank", "J7"), ("boom", "J7")),
                "J10": (("tilt_link", "J10"), ("bucket", "J10")),
                "J12": (("bucket", "J12"), ("boom", "J12")),
            },
            cylinders={
                "lift": ((GROUND, "J3"), ("boom", "J5"), *lay.lift),
                "tilt": ((GROUND, "J2"), ("bellcrank", "J8"), *tilt),
            },
        )

    def pose_tilt(self, lay: Layout, phi, psi, boom: dict) -> tuple:
        """Bucket -> tilt link -> bellcrank (a dyad on J7 and J10) -> tilt cylinder."""
        q = lay.pins
        j10 = boom["J12"] + _rot((phi + psi), q["J10"] - q["J12"])
        side = _side(q["J7"], q["J10"], q["J6"])
        r6, r10 = np.linalg.norm(q["J6"] - q["J7"]), np.linalg.norm(q["J10"] - q["J6"])
        j6, valid = _circle_meet(boom["J7"], r6, j10, r10, side)
        crank = _heading(j6 - boom["J7"]) - _heading(q["J6"] - q["J7"])
        j8 = boom["J7"] + _rot(crank, q["J8"] - q["J7"])
        d8 = j8 - q["J2"]
        ang = {
            "bellcrank": crank,
            "tilt_link": _heading(j10 - j6) - _heading(q["J10"] - q["J6"]),
            "tilt": _heading(d8),
        }
        return ang, np.hypot(d8[..., 0], d8[..., 1]), valid

    def roles(self) -> Roles:
        """Report roles of the Z-bar linkage."""
        return zbar_roles()


def zbar_roles() -> Roles:
    """Report roles of the Z-bar linkage."""
    return Roles(
        "lift",
        "tilt",
        "boom",
        "J1",
        "bucket",
        "J12",
        "P3",
        BUCKET_FLOOR,
        [
            ("J5 lift-boom", ("boom", "J5"), ("lift", "barrel"), ("boom", "J1")),
            ("J8 tilt-bellcrank", ("bellcrank", "J8"), ("tilt", "barrel"), ("bellcrank", "J7")),
            ("J6 bellcrank-tilt_link", ("bellcrank", "J6"), ("bellcrank", "J7"), ("tilt_link", "J10")),
            ("J10 tilt_link-bucket", ("bucket", "J10"), ("tilt_link", "J6"), ("bucket", "J12")),
        ],
    )


class Powerllel(Design):
    """John Deere Powerllel-type linkage (Worley & La Saponara 2008, Fig. 2): the bellcrank
    pivots on a Y-link grounded in the frame; the bucket link from the bellcrank to the bucket
    is guided by a guide link on the boom. Tilt extension rolls back."""

    name = "powerllel_loader"
    on_boom = ("J11",)
    params = [
        ("d11", 0.4, 1.6),  # guide-link pivot J11: distance from J12 [m]
        ("g11", 1.6, 3.6),  # and direction from J12 in the boom frame [rad]
        ("b9", 0.35, 1.3),  # guide link J11-J9 [m]
        ("c9", 0.3, 1.3),  # bucket link J9-J10 [m]
        ("side9", -1.0, 1.0),  # which side of J11 -> J10 the pin J9 lies (sign)
        ("x6", -1.2, 1.0),  # bellcrank-to-bucket-link pin J6 (boom frame) [m]
        ("y6", 0.1, 1.5),
        ("x4", -1.2, 0.9),  # Y-link ground pivot J4 (boom frame at the design pose) [m]
        ("y4", -1.0, 1.4),
        ("r4", 0.3, 1.2),  # Y-link J4-J7 [m]
        ("r6", 0.3, 1.2),  # bellcrank J6-J7 [m]
        ("side7", -1.0, 1.0),  # which side of J4 -> J6 the pin J7 lies (sign)
        ("e8", 0.3, 1.2),  # bellcrank J7-J8 [m]
        ("del8", 0.3, 6.0),  # angle of J7 -> J8 from J7 -> J6 [rad]
        ("x2", -1.6, 0.6),  # tilt barrel ground pin J2 (boom frame at the design pose) [m]
        ("y2", -1.2, 1.2),
    ]

    def tilt_pins(self, p: dict, tg, th_d: float, pins: dict) -> None:
        """Guide, bucket-link, Y-link, bellcrank and tilt barrel pins (dyads closed)."""
        pins["J11"] = pins["J12"] + _rot(th_d + p["g11"], (p["d11"], 0.0))
        pins["J9"] = _dyad(pins["J11"], p["b9"], pins["J10"], p["c9"], p["side9"])
        pins["J6"] = tg(p["x6"], p["y6"])
        pins["J4"] = tg(p["x4"], p["y4"])
        pins["J7"] = _dyad(pins["J4"], p["r4"], pins["J6"], p["r6"], p["side7"])
        crank = pins["J6"] - pins["J7"]
        pins["J8"] = pins["J7"] + _rot(p["del8"], crank * p["e8"] / np.linalg.norm(crank))
        pins["J2"] = tg(p["x2"], p["y2"])

    def linkage(self, lay: Layout, tilt: tuple[float, float]) -> Linkage:
        """Powerllel linkage: boom, bellcrank, bucket_link, bucket, guide_link, y_link."""
        q = lay.pins

        def sub(*names):
            return {n: q[n] for n in names}

        return Linkage(
            ground=sub("J1", "J2", "J3", "J4"),
            bodies={
                "boom": sub("J1", "J5", "J11", "J12"),
                "bellcrank": sub("J6", "J7", "J8"),
                "bucket_link": sub("J6", "J9", "J10"),
                "bucket": sub("J10", "J12", "P3", "payload"),
                "guide_link": sub("J9", "J11"),
                "y_link": sub("J4", "J7"),
            },
            joints={
                "J1": (("boom", "J1"), (GROUND, "J1")),
                "J4": (("y_link", "J4"), (GROUND, "J4")),
                "J6": (("bellcrank", "J6"), ("bucket_link", "J6")),
                "J7": (("bellcrank", "J7"), ("y_link", "J7")),
                "J9": (("guide_link", "J9"), ("bucket_link", "J9")),
                "J10": (("bucket_link", "J10"), ("bucket", "J10")),
                "J11": (("guide_link", "J11"), ("boom", "J11")),
                "J12": (("bucket", "J12"), ("boom", "J12")),
            },
            cylinders={
                "lift": ((GROUND, "J3"), ("boom", "J5"), *lay.lift),
                "tilt": ((GROUND, "J2"), ("bellcrank", "J8"), *tilt),
            },
        )

    def pose_tilt(self, lay: Layout, phi, psi, boom: dict) -> tuple:
        """Bucket -> guide/bucket-link dyad -> Y-link/bellcrank dyad -> tilt cylinder."""
        q = lay.pins
        j10 = boom["J12"] + _rot((phi + psi), q["J10"] - q["J12"])
        r9, r10 = np.linalg.norm(q["J9"] - q["J11"]), np.linalg.norm(q["J10"] - q["J9"])
        j9, ok9 = _circle_meet(boom["J11"], r9, j10, r10, _side(q["J11"], q["J10"], q["J9"]))
        link = _heading(j10 - j9) - _heading(q["J10"] - q["J9"])
        j6 = j9 + _rot(link, q["J6"] - q["J9"])
        r4, r6 = np.linalg.norm(q["J7"] - q["J4"]), np.linalg.norm(q["J7"] - q["J6"])
        j7, ok7 = _circle_meet(q["J4"], r4, j6, r6, _side(q["J4"], q["J6"], q["J7"]))
        crank = _heading(j7 - j6) - _heading(q["J7"] - q["J6"])
        j8 = j6 + _rot(crank, q["J8"] - q["J6"])
        d8 = j8 - q["J2"]
        ang = {
            "bellcrank": crank,
            "bucket_link": link,
            "guide_link": _heading(j9 - boom["J11"]) - _heading(q["J9"] - q["J11"]),
            "y_link": _heading(j7 - q["J4"]) - _heading(q["J7"] - q["J4"]),
            "tilt": _heading(d8),
        }
        return ang, np.hypot(d8[..., 0], d8[..., 1]), ok9 & ok7

    def roles(self) -> Roles:
        """Report roles of the Powerllel linkage."""
        return powerllel_roles()


def powerllel_roles() -> Roles:
    """Report roles of the Powerllel linkage."""
    return Roles(
        "lift",
        "tilt",
        "boom",
        "J1",
        "bucket",
        "J12",
        "P3",
        BUCKET_FLOOR,
        [
            ("J5 lift-boom", ("boom", "J5"), ("lift", "barrel"), ("boom", "J1")),
            ("J8 tilt-bellcrank", ("bellcrank", "J8"), ("tilt", "barrel"), ("bellcrank", "J7")),
            ("J7 y_link-bellcrank", ("bellcrank", "J7"), ("y_link", "J4"), ("bellcrank", "J8")),
            ("J6 bellcrank-bucket_link", ("bellcrank", "J6"), ("bellcrank", "J7"), ("bucket_link", "J9")),
            ("J9 guide_link-bucket_link", ("bucket_link", "J9"), ("guide_link", "J11"), ("bucket_link", "J10")),
            ("J10 bucket_link-bucket", ("bucket", "J10"), ("bucket_link", "J9"), ("bucket", "J12")),
        ],
    )

# --------------------------------------------------------------------------------------------
# Reading a machine file
# --------------------------------------------------------------------------------------------
def linkage_from_yaml(path: str | Path, hinge_above_floor: float) -> tuple[Linkage, Roles]:
    """The linkage and report roles of a machine file (design-pose ground coordinates)."""
    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    ground = {k: np.array(v, float) for k, v in data.get("ground", {}).get("points", {}).items()}
    bodies = {}
    for name, body in data["bodies"].items():
        if abs(float(body.get("angle_guess", 0.0))) > 0.0:
            raise ValueError(f"body {name}: --check needs angle_guess 0 (ground-frame points)")
        bodies[name] = {k: np.array(v, float) for k, v in body["points"].items()}

    def ref(text: str) -> tuple[str, str]:
        body, point = text.split(".")
        return body, point

    joints = {n: (ref(j["between"][0]), ref(j["between"][1])) for n, j in data["joints"].items()}
    cylinders = {
        n: (ref(c["barrel_end"]), ref(c["rod_end"]), float(c["length_min"]), float(c["length_max"]))
        for n, c in data["cylinders"].items()
    }
    link = Linkage(ground, bodies, joints, cylinders)
    for name, (a, b) in joints.items():
        if np.linalg.norm(link.point(*a) - link.point(*b)) > 1e-9:
            raise ValueError(f"joint {name}: its two points differ at the design pose")
    tool = data["tool"]
    bucket = tool["body"]
    (hb, hp), (ob, op) = joints[tool["hinge_joint"]]
    hinge_pt, boom = (hp, ob) if hb == bucket else (op, hb)
    pivots = [a[1] for a, b in joints.values() if a[0] == boom and b[0] == GROUND]
    names = set(bodies)
    if names == {"boom", "bellcrank", "bucket_link", "bucket", "guide_link", "y_link"}:
        trans = powerllel_roles().transmission
    elif names == {"boom", "bellcrank", "tilt_link", "bucket"}:
        trans = zbar_roles().transmission
    else:
        trans = []
    roles = Roles(
        tool["lift_cylinder"],
        tool["tilt_cylinder"],
        boom,
        pivots[0],
        bucket,
        hinge_pt,
        tool["cutting_edge"],
        hinge_above_floor,
        trans,
    )
    return link, roles


def report(link: Linkage, roles: Roles, n_grid: int = 15, sub: int = 4) -> tuple[list[str], dict]:
    """Report lines of a linkage over the n×n stroke grid, and the metrics."""
    kin = Kinematics(link)
    m = grid_metrics(kin, roles, n_grid, sub)
    ok = m["ok"]
    lift, tilt = link.cylinders[roles.lift], link.cylinders[roles.tilt]
    lines = [
        f"grid {n_grid}x{n_grid} (x{sub} sub-steps): assembled {int(ok.sum())}/{ok.size}, "
        f"one branch, no toggle: {m['same_branch']}; cut joints {', '.join(kin.cut_names)}",
        f"lift {lift[2]:.3f}-{lift[3]:.3f} m (ratio {lift[3] / lift[2]:.3f}), "
        f"tilt {tilt[2]:.3f}-{tilt[3]:.3f} m (ratio {tilt[3] / tilt[2]:.3f})",
    ]
    if not ok.all():
        return lines + ["NOT ASSEMBLED over the whole grid"], m
    h = m["hinge"][..., 1]
    floor, boom = m["floor"], m["boom"]
    rel = floor - boom
    steps = np.diff(floor, axis=1)
    sense = "rolls back" if (steps > 0).all() else "dumps" if (steps < 0).all() else "NOT MONOTONIC"
    lines += [
        f"hinge pin {roles.hinge}: height {h[-1].min():.3f}-{h[-1].max():.3f} m at full lift, "
        f"{h[0].min():.3f}-{h[0].max():.3f} m at full retraction; "
        f"x {m['hinge'][0, :, 0].mean():.3f} m at full retraction",
        f"boom angle {boom.min():.1f} to {boom.max():.1f} deg (range {np.ptp(boom):.1f} deg)",
        f"bucket floor angle (+ rolled back): {floor[0].min():.1f} to {floor[0].max():.1f} deg "
        f"at full retraction, {floor[-1].min():.1f} to {floor[-1].max():.1f} deg at full lift",
        f"  full roll-back at full lift {floor[-1].max():.1f} deg, full dump at full lift "
        f"{-floor[-1].min():.1f} deg below horizontal; bucket relative to boom "
        f"{rel.min():.1f} to {rel.max():.1f} deg",
        f"  tilt extension {sense} the bucket; at fixed tilt, full lift changes the floor angle "
        f"by {(floor[-1] - floor[0]).min():.1f} to {(floor[-1] - floor[0]).max():.1f} deg",
        f"max cond(dependent Jacobian) {m['cond'].max():.1f} (median {np.median(m['cond']):.1f})",
        f"lift-cylinder moment arm about {roles.boom_pivot}: {m['lift_arm'].min():.3f}-"
        f"{m['lift_arm'].max():.3f} m",
    ]
    if m["trans"]:
        lo = min(v.min() for v in m["trans"].values())
        hi = max(v.max() for v in m["trans"].values())
        lines.append(f"transmission angles {lo:.1f} to {hi:.1f} deg overall:")
        for label, v in m["trans"].items():
            lines.append(f"  {label:28s} {v.min():6.1f} to {v.max():6.1f} deg")
    return lines, m


# --------------------------------------------------------------------------------------------
# Writing a machine file
# --------------------------------------------------------------------------------------------
BODY_MASS = {  # [kg]
    "boom": 2250.0,
    "bellcrank": 300.0,
    "bucket_link": 260.0,
    "guide_link": 75.0,
    "y_link": 170.0,
    "tilt_link": 110.0,
    "bucket": 1450.0,
}
BUCKET_INERTIA = 430.0  # about its mass centre [kg·m²]
CYLINDERS = {  # bore, rod diameter [m]; barrel, rod mass of one cylinder [kg]; count
    "lift": (0.125, 0.075, 120.0, 60.0, 2),
    "tilt": (0.160, 0.095, 145.0, 75.0, 1),
}


def _fmt(v) -> str:
    """A point as YAML flow sequence with millimetre resolution."""
    return f"[{v[0]:.3f}, {v[1]:.3f}]"


def rounded(link: Linkage) -> Linkage:
    """The linkage with every point and stroke rounded to the millimetre."""

    def r(pts):
        return {k: np.round(np.asarray(v, float), 3) for k, v in pts.items()}

    cyl = {
        n: (a, b, round(lmin, 3), round(lmax, 3)) for n, (a, b, lmin, lmax) in link.cylinders.items()
    }
    return Linkage(r(link.ground), {n: r(p) for n, p in link.bodies.items()}, link.joints, cyl)


def mass_properties(name: str, pts: dict[str, np.ndarray]):
    """Plausible mass [kg], inertia about the mass centre [kg·m²] and mass centre [m]."""
    mass = BODY_MASS[name]
    if name == "bucket":
        d = pts["P3"] - pts["J12"]
        angle = _heading(d) + math.asin(BUCKET_FLOOR / float(np.linalg.norm(d)))
        return mass, BUCKET_INERTIA, pts["J12"] + _rot(angle, BUCKET_CG)
    pins = np.array([pts[k] for k in pts if k.startswith("J")])
    if name == "boom":
        # two boom arms and a cross tube: mass centre 45 % along J1-J12, a little below the line
        axis = pts["J12"] - pts["J1"]
        normal = np.array([-axis[1], axis[0]]) / np.linalg.norm(axis)
        centre = pts["J1"] + 0.45 * axis - 0.08 * normal
        span = float(np.linalg.norm(axis)) + 0.4
        return mass, mass * (span**2 + 0.5**2) / 12.0, centre
    centre = pins.mean(axis=0)
    span = max(float(np.linalg.norm(a - b)) for a in pins for b in pins) + 0.25
    width = 0.25 if len(pins) == 2 else 0.45
    return mass, mass * (span**2 + width**2) / 12.0, centre


def machine_yaml(link: Linkage, roles: Roles, name: str, header: str, description: str) -> str:
    """Text of the machine file: the comment header, then the schema of docs/machine_file.md."""
    out = [header.rstrip(), f"name: {name}", f"description: {json.dumps(description)}"]
    out += ["gravity: 9.81", "ground:", "  points:"]
    out += [f"    {k}: {_fmt(v)}" for k, v in link.ground.items()]
    out.append("bodies:")
    for body, pts in link.bodies.items():
        mass, inertia, centre = mass_properties(body, pts)
        out += [
            f"  {body}:",
            f"    mass: {mass:.1f}",
            f"    inertia: {inertia:.1f}",
            f"    mass_centre: {_fmt(centre)}",
            "    points:",
        ]
        out += [f"      {k}: {_fmt(v)}" for k, v in pts.items()]
        out.append("    angle_guess: 0.0")
    out.append("joints:")
    for joint, (a, b) in link.joints.items():
        out.append(f"  {joint}: {{between: [{a[0]}.{a[1]}, {b[0]}.{b[1]}]}}")
    out.append("cylinders:")
    for cyl, (barrel, rod, lmin, lmax) in link.cylinders.items():
        bore, rod_d, m_barrel, m_rod, count = CYLINDERS[cyl]
        barrel_len = lmin - 0.10  # tube with end cap and eye
        rod_len = lmax - lmin + 0.25  # rod with piston and eye
        out += [
            f"  {cyl}:",
            f"    barrel_end: {barrel[0]}.{barrel[1]}",
            f"    rod_end: {rod[0]}.{rod[1]}",
            f"    barrel_joint: {barrel[1]}",
            f"    rod_joint: {rod[1]}",
            f"    count: {count}",
            f"    bore: {bore:.3f}",
            f"    rod_diameter: {rod_d:.3f}",
            f"    length_min: {lmin:.3f}",
            f"    length_max: {lmax:.3f}",
            f"    barrel: {{mass: {m_barrel:.1f}, inertia: {m_barrel * barrel_len**2 / 12:.1f}, "
            f"cg_distance: {0.45 * barrel_len:.3f}}}",
            f"    rod: {{mass: {m_rod:.1f}, inertia: {m_rod * rod_len**2 / 12:.1f}, "
            f"cg_distance: {0.40 * rod_len:.3f}}}",
        ]
    out += [
        "tool:",
        f"  body: {roles.bucket}",
        f"  hinge_joint: {roles.hinge}",
        f"  cutting_edge: {roles.lip}",
        "  payload_centre: payload",
        f"  lift_cylinder: {roles.lift}",
        f"  tilt_cylinder: {roles.tilt}",
    ]
    return "\n".join(out) + "\n"


def repose(link: Linkage, roles: Roles) -> Linkage:
    """The same linkage with its design pose moved to mid stroke of both cylinders."""
    kin = Kinematics(link)
    th = kin.design_angles()[None]
    lengths = kin.design_lengths()[None]
    for cyl in (roles.lift, roles.tilt):
        k = kin.cyl_names.index(cyl)
        target = lengths.copy()
        target[0, k] = 0.5 * (link.cylinders[cyl][2] + link.cylinders[cyl][3])
        th, ok = kin.march(th, lengths, target, k, 60)
        if not ok.all():
            raise RuntimeError(f"cannot move the design pose to mid stroke of {cyl}")
        lengths = target
    bodies = {}
    for body, pts in link.bodies.items():
        xy = kin.positions([(body, p) for p in pts], th, lengths)[0]
        bodies[body] = dict(zip(pts, xy, strict=True))
    return Linkage(link.ground, bodies, link.joints, link.cylinders)
