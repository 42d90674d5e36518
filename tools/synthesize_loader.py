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
import math
import sys
from dataclasses import dataclass, field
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
    ancestors: set[int] = field(default_factory=set)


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
        for i in self.order:
            nd = self.nodes[i]
            nd.ancestors = {i} | (set() if nd.parent < 0 else self.nodes[nd.parent].ancestors)
        self.cuts = [e for e in self.edges if e[4] not in used]
        if 2 * len(self.cuts) != len(self.names):
            raise ValueError(
                f"{2 * len(self.cuts)} closure equations for {len(self.names)} angles: "
                "mobility is not the number of cylinders"
            )
        self.cut_names = [e[4] for e in self.cuts]

    # ---- local geometry --------------------------------------------------------------------
    def local(self, node: str, pt: str) -> np.ndarray:
        """Point of a body in its body frame (= design-pose ground coordinates) [m]."""
        return self.link.point(node, pt)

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

    # ---- poses -----------------------------------------------------------------------------
    def frames(self, th: np.ndarray, lengths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Entry-pin positions E (B, n, 2) and frame origins O (B, n, 2) of every node.

        A body's frame origin is such that its point p is at O + R(θ) p; a cylinder's origin is
        its barrel pin, its rod pin at O + L u(θ).
        """
        bsz = th.shape[0]
        ent = np.zeros((bsz, len(self.names), 2))
        org = np.zeros((bsz, len(self.names), 2))
        c, s = np.cos(th), np.sin(th)
        for i in self.order:
            nd = self.nodes[i]
            pname, ppt = nd.entry_parent
            if nd.parent < 0:
                x = np.broadcast_to(self.link.point(GROUND, ppt), (bsz, 2))
            else:
                x = self._point(nd.parent, ppt, org, c, s, lengths)
            ent[:, i] = x
            if nd.is_cyl:
                k = self.cyl_names.index(nd.name)
                u = np.stack([c[:, i], s[:, i]], axis=1)
                org[:, i] = x if nd.entry_self == "barrel" else x - lengths[:, k, None] * u
            else:
                p = self.local(nd.name, nd.entry_self)
                org[:, i] = x - np.stack(
                    [c[:, i] * p[0] - s[:, i] * p[1], s[:, i] * p[0] + c[:, i] * p[1]], axis=1
                )
        return ent, org

    def _point(self, i, pt, org, c, s, lengths) -> np.ndarray:
        """Ground position (B, 2) of point ``pt`` of node ``i`` from frame origins."""
        nd = self.nodes[i]
        if nd.is_cyl:
            if pt == "barrel":
                return org[:, i]
            k = self.cyl_names.index(nd.name)
            return org[:, i] + lengths[:, k, None] * np.stack([c[:, i], s[:, i]], axis=1)
        p = self.local(nd.name, pt)
        rp = np.stack([c[:, i] * p[0] - s[:, i] * p[1], s[:, i] * p[0] + c[:, i] * p[1]], axis=1)
        return org[:, i] + rp

    def point_position(self, node, pt, th, lengths, org=None) -> np.ndarray:
        """Ground position (B, 2) of ``node.pt`` (node may be ground) at angles ``th``."""
        if node == GROUND:
            return np.broadcast_to(self.link.point(GROUND, pt), (th.shape[0], 2))
        if org is None:
            _, org = self.frames(th, lengths)
        return self._point(self.index[node], pt, org, np.cos(th), np.sin(th), lengths)

    # ---- closures --------------------------------------------------------------------------
    def residual(self, th: np.ndarray, lengths: np.ndarray):
        """Closures r (B, m), Jacobian dr/dθ (B, m, n) and dr/dL (B, m, ncyl) [m, m/rad]."""
        ent, org = self.frames(th, lengths)
        c, s = np.cos(th), np.sin(th)
        bsz, n = th.shape
        m = 2 * len(self.cuts)
        r = np.zeros((bsz, m))
        jac = np.zeros((bsz, m, n))
        jl = np.zeros((bsz, m, len(self.cyl_names)))
        for q, (a, pa, b, pb, _) in enumerate(self.cuts):
            for node, pt, sign in ((a, pa, 1.0), (b, pb, -1.0)):
                if node == GROUND:
                    r[:, 2 * q : 2 * q + 2] += sign * self.link.point(GROUND, pt)
                    continue
                i = self.index[node]
                x = self._point(i, pt, org, c, s, lengths)
                r[:, 2 * q : 2 * q + 2] += sign * x
                # an absolute angle turns its own node about the entry pin; the nodes below
                # it translate with the pin they hang from
                k, tip = i, x
                while k >= 0:
                    d = tip - ent[:, k]
                    jac[:, 2 * q, k] += -sign * d[:, 1]
                    jac[:, 2 * q + 1, k] += sign * d[:, 0]
                    nd = self.nodes[k]
                    if nd.is_cyl and not (k == i and (pt == "barrel") == (nd.entry_self == "barrel")):
                        # extension moves the far end (and all below it) along the axis
                        kc = self.cyl_names.index(nd.name)
                        toward = 1.0 if nd.entry_self == "barrel" else -1.0
                        jl[:, 2 * q, kc] += sign * toward * c[:, k]
                        jl[:, 2 * q + 1, kc] += sign * toward * s[:, k]
                    tip, k = ent[:, k], nd.parent
        return r, jac, jl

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
