"""The boom–stick–bucket chain of a backhoe by Hofstra et al. ([H]): cylinder length ↔ joint
angle by the cosine rule (eqs 1–5; the bucket through its four-bar), Denavit–Hartenberg forward
kinematics (6–7), inverse kinematics of the reduced boom + stick chain with the bucket angle as
boundary condition (8–9), and the Jacobian from joint rates to tip velocity (10) with the chain
rule on to cylinder rates. Pure functions, no I/O.

Everything is read from the machine the engine simulates: the chain is the shortest path of
revolute joints from ground to the tool body (:mod:`loadcalc.mechanics.topology`'s joints), its
link lengths and angle offsets come from the bodies' pin coordinates, and each joint's cylinder
is found among the machine's cylinders. Nothing here has a geometry of its own.

Conventions (planar, [H] Fig. 2): link i runs from joint i to joint i+1 (the last to the tool
point, the cutting edge); its *line angle* is the angle of that line. θ_1 is the first link's
line angle to the ground x axis, θ_i (i > 1) the line angle of link i relative to link i−1,
counter-clockwise positive; the tool orientation φ = θ_1 + θ_2 + θ_3 is the absolute angle of
the last link's line (hinge → cutting edge). The engine's body angle th_<body> (the rotation
of the body frame from the file's coordinates) and the line angle differ by a constant
*offset* per link. Lengths in m, angles in rad.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from loadcalc.config.machine import GROUND, Machine


class ChainError(ValueError):
    """The machine has no chain of the kind [H] describes (or a part of it is missing)."""


def _wrap(x):
    """Angle(s) to (−π, π]."""
    return np.pi - np.mod(np.pi - np.asarray(x, float), 2.0 * np.pi)


def _rot(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s], [s, c]])


def _unit(t: float) -> np.ndarray:
    return np.array([np.cos(t), np.sin(t)])


def _angle(v) -> float:
    return float(np.arctan2(v[1], v[0]))


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _perp(v) -> np.ndarray:
    """ẑ × v."""
    return np.array([-v[1], v[0]])


def cosine_rule_length(a: float, b: float, gamma):
    """Third side of a triangle with sides a, b enclosing the angle γ: √(a² + b² − 2ab·cos γ)."""
    return np.sqrt(a * a + b * b - 2.0 * a * b * np.cos(gamma))


def cosine_rule_angle(a: float, b: float, c):
    """Angle enclosed by sides a and b of a triangle whose third side is c [rad]."""
    return np.arccos(np.clip((a * a + b * b - c * c) / (2.0 * a * b), -1.0, 1.0))


@dataclass(frozen=True)
class Triangle:
    """A cylinder across a chain joint, one pin on each neighbouring link ([H] eqs 1–2).

    In the parent link's DH frame with its origin at the joint, the parent-side pin is at
    distance ``a`` and angle ``parent_angle``; in the child's, the child-side pin at ``b``,
    ``child_angle``. The triangle's angle at the joint is γ = sign·(parent_angle − θ −
    child_angle) (wrapped), and L = √(a² + b² − 2ab·cos γ)."""

    cylinder: str
    a: float
    b: float
    parent_angle: float
    child_angle: float
    sign: float  # +1 or −1, from the design pose

    def gamma(self, theta):
        return self.sign * _wrap(self.parent_angle - theta - self.child_angle)

    def length(self, theta):
        """[H] eqs (1)–(2): cylinder length at relative joint angle θ [m]."""
        return cosine_rule_length(self.a, self.b, self.gamma(theta))

    def theta(self, length, near: float):
        """Joint angle at cylinder ``length`` (the branch of the design pose) [rad]."""
        g = cosine_rule_angle(self.a, self.b, length)
        return near + _wrap(self.parent_angle - self.child_angle - self.sign * g - near)

    def rate(self, theta):
        """dL/dθ = −sign·a·b·sin γ / L [m/rad] (the cosine rule differentiated)."""
        g = self.gamma(theta)
        return -self.sign * self.a * self.b * np.sin(g) / cosine_rule_length(self.a, self.b, g)


@dataclass(frozen=True)
class FourBar:
    """A cylinder that turns the child link through a four-bar ([H] eqs 3–5): it pushes a
    rocker pivoted on the parent link, and a binary link (the H-link) joins the rocker to the
    child. Coordinates in the parent link's DH frame with its origin at the joint (O):
    cylinder pin on the parent ``base``, rocker pivot ``pivot``; rocker arms: to the H-link
    ``r``, to the cylinder pin ``c`` at ``c_angle`` from the former; H-link length ``h``;
    H-link pin on the child at ``k``, ``k_angle`` in the child's DH frame."""

    cylinder: str
    base: np.ndarray
    pivot: np.ndarray
    r: float
    c: float
    c_angle: float
    h: float
    k: float
    k_angle: float
    branch: float  # side of the rocker arm from the line pivot → H-link pin on the child
    cylinder_branch: float  # side of the rocker's cylinder pin from the line pivot → base
    hlink_branch: float  # side of the H-link pin on the child from the line O → rocker pin

    def pins(self, theta):
        """(K, R, C): H-link pin on the child, rocker–H-link pin, cylinder pin on the rocker."""
        k_pin = self.k * _unit(theta + self.k_angle)
        d = k_pin - self.pivot
        alpha = cosine_rule_angle(self.r, np.hypot(*d), self.h)  # at the pivot, [H] eq 4
        psi = _angle(d) + self.branch * alpha
        r_pin = self.pivot + self.r * _unit(psi)
        c_pin = self.pivot + self.c * _unit(psi + self.c_angle)
        return k_pin, r_pin, c_pin

    def length(self, theta):
        """[H] eqs (3)–(5): cylinder length at relative joint angle θ [m]: the H-link pin on
        the child, the rocker by the cosine rule in triangle pivot–K–R, the cylinder by the
        cosine rule in triangle base–pivot–C."""
        _, _, c_pin = self.pins(theta)
        f = np.hypot(*(self.base - self.pivot))
        at_pivot = abs(_wrap(_angle(c_pin - self.pivot) - _angle(self.base - self.pivot)))
        return cosine_rule_length(f, self.c, at_pivot)

    def theta(self, length, near: float):
        """Joint angle at cylinder ``length`` (the branch of the design pose) [rad]."""
        f = np.hypot(*(self.base - self.pivot))
        at_pivot = cosine_rule_angle(f, self.c, length)
        psi_c = _angle(self.base - self.pivot) + self.cylinder_branch * at_pivot
        r_pin = self.pivot + self.r * _unit(psi_c - self.c_angle)
        eps = cosine_rule_angle(self.k, np.hypot(*r_pin), self.h)  # at O, triangle O–R–K
        k_dir = _angle(r_pin) + self.hlink_branch * eps
        return near + _wrap(k_dir - self.k_angle - near)

    def rate(self, theta):
        """dL/dθ [m/rad]: the H-link pin moves with the child, K' = ẑ×K; the rocker turns at
        ω = ((R−K)·K')/((R−K)·ẑ×(R−P)) (the H-link keeps its length); L' = (C−B)/L·ω·ẑ×(C−P)."""
        k_pin, r_pin, c_pin = self.pins(theta)
        k_dot = _perp(k_pin)
        link = r_pin - k_pin
        omega = link @ k_dot / (link @ _perp(r_pin - self.pivot))
        axis = c_pin - self.base
        return float(axis @ (omega * _perp(c_pin - self.pivot)) / np.hypot(*axis))


@dataclass(frozen=True)
class Chain:
    """The serial chain ground → … → tool body, with the cylinder driving each joint."""

    bodies: tuple[str, ...]  # the links, from the base
    joints: tuple[str, ...]  # joint i at the start of link i
    tool_point: str  # the tool body's point at the end of the last link (cutting edge)
    base: np.ndarray  # joint 1 in the ground frame [m]
    a: np.ndarray  # link lengths [m]
    offset: np.ndarray  # line angle − engine body angle, per link [rad]
    drives: tuple[Triangle | FourBar | None, ...]  # the cylinder of each joint, if recognised
    theta_design: np.ndarray  # joint angles at the design pose [rad]

    @property
    def cylinders(self) -> tuple[str | None, ...]:
        return tuple(d.cylinder if d is not None else None for d in self.drives)

    @property
    def elbow(self) -> float:
        """Sign of θ_2 at the design pose: the inverse kinematics' branch (−1: the stick
        folds clockwise from the boom, a backhoe's)."""
        return 1.0 if self.theta_design[1] >= 0.0 else -1.0


class _Link(NamedTuple):
    """One joint of the chain from ground: the joint, the parent body, the joint's point on
    the parent and on the child."""

    joint: str
    parent: str
    parent_point: str
    child_point: str


class _Partner(NamedTuple):
    """A joint of a body seen from it: the other body, its point, this body's point, the joint."""

    body: str
    point: str
    own_point: str
    joint: str


def _rigid_path(machine: Machine, target: str) -> list[_Link]:
    """Shortest path of revolute joints from ground to ``target``: (joint, parent, parent
    point, child point) per step."""
    edges = []
    for jname, j in machine.joints.items():
        (b0, p0), (b1, p1) = (ref.split(".") for ref in j.between)
        edges.append((jname, (b0, p0), (b1, p1)))
    previous: dict[str, _Link] = {}
    frontier, seen = [GROUND], {GROUND}
    while frontier and target not in seen:
        nxt = []
        for node in frontier:
            for jname, end0, end1 in edges:
                for (child, cp), (parent, pp) in ((end0, end1), (end1, end0)):
                    if parent == node and child not in seen:
                        seen.add(child)
                        previous[child] = _Link(jname, parent, pp, cp)
                        nxt.append(child)
        frontier = nxt
    if target not in seen:
        raise ChainError(f"no chain of revolute joints from ground to '{target}'")
    path, node = [], target
    while node != GROUND:
        path.append(previous[node])
        node = previous[node].parent
    return path[::-1]


def build_chain(machine: Machine) -> Chain:
    """The chain of ``machine`` from its joints, pins and cylinders (see the module notes).

    A joint's drive is a :class:`Triangle` when a cylinder joins its two links, a
    :class:`FourBar` when a cylinder on the parent pushes a rocker pivoted on the parent that
    a binary link joins to the child, else None (the cylinder-length relations then raise)."""
    tool = machine.tool
    if tool is None:
        raise ChainError("the machine has no tool section (the chain ends at the tool body)")
    steps = _rigid_path(machine, tool.body)
    bodies = [step.parent for step in steps[1:]] + [tool.body]

    def pt(body: str, point: str) -> np.ndarray:
        if body == GROUND:
            return np.asarray(machine.ground.points[point], float)
        return np.asarray(machine.bodies[body].points[point], float)

    starts = [step.child_point for step in steps]  # joint point on each link
    ends = [step.parent_point for step in steps[1:]] + [tool.cutting_edge]
    a, offset = [], []
    for body, s, e in zip(bodies, starts, ends, strict=True):
        d = pt(body, e) - pt(body, s)
        a.append(float(np.hypot(*d)))
        offset.append(_angle(d))
    base = pt(GROUND, steps[0].parent_point)
    line = [machine.bodies[b].angle_guess + o for b, o in zip(bodies, offset, strict=True)]
    theta_design = _wrap(np.diff(np.concatenate([[0.0], line])))

    def local(body: str, origin_point: str, point_xy: np.ndarray, link: int) -> np.ndarray:
        """A point of ``body`` in link ``link``'s DH frame with origin at ``origin_point``
        (link −1: the ground frame)."""
        if link < 0:
            return point_xy - pt(GROUND, origin_point)
        return _rot(-offset[link]) @ (point_xy - pt(body, origin_point))

    drives = []
    for i, step in enumerate(steps):
        parent, ppoint, cpoint = step.parent, step.parent_point, step.child_point
        child = bodies[i]
        drives.append(
            _triangle(machine, i, parent, ppoint, child, cpoint, local, pt, theta_design)
            or _four_bar(machine, i, parent, ppoint, child, cpoint, local, pt, theta_design)
        )
    return Chain(
        bodies=tuple(bodies),
        joints=tuple(step.joint for step in steps),
        tool_point=tool.cutting_edge,
        base=base,
        a=np.array(a),
        offset=np.array(offset),
        drives=tuple(drives),
        theta_design=np.asarray(theta_design),
    )


def _ends(cyl) -> tuple[tuple[str, str], tuple[str, str]]:
    return tuple(cyl.barrel_end.split(".")), tuple(cyl.rod_end.split("."))


def _triangle(machine, i, parent, ppoint, child, cpoint, local, pt, theta_design):
    for cname, cyl in machine.cylinders.items():
        ends = _ends(cyl)
        bodies = {ends[0][0], ends[1][0]}
        if bodies != {parent, child}:
            continue
        p_end = next(e for e in ends if e[0] == parent)
        c_end = next(e for e in ends if e[0] == child)
        v = local(parent, ppoint, pt(*p_end), i - 1)
        w = local(child, cpoint, pt(*c_end), i)
        g = _wrap(_angle(v) - theta_design[i] - _angle(w))
        return Triangle(
            cname,
            float(np.hypot(*v)),
            float(np.hypot(*w)),
            _angle(v),
            _angle(w),
            1.0 if g >= 0.0 else -1.0,
        )
    return None


def _four_bar(machine, i, parent, ppoint, child, cpoint, local, pt, theta_design):
    if i == 0:
        return None
    joints = [(jn, *(r.split(".") for r in j.between)) for jn, j in machine.joints.items()]

    def partners(body: str) -> list[_Partner]:
        """Each joint of ``body`` seen from it."""
        out = []
        for jn, (b0, p0), (b1, p1) in joints:
            if b0 == body:
                out.append(_Partner(b1, p1, p0, jn))
            elif b1 == body:
                out.append(_Partner(b0, p0, p1, jn))
        return out

    for cname, cyl in machine.cylinders.items():
        ends = _ends(cyl)
        on_parent = [e for e in ends if e[0] == parent]
        if len(on_parent) != 1:
            continue
        rocker, rocker_cyl_pt = next(e for e in ends if e[0] != parent)
        pivots = [p for p in partners(rocker) if p.body == parent]
        links = [p for p in partners(rocker) if p.body not in (parent, GROUND)]
        for link in links:
            hlink, h_at_rocker, rocker_h_pt = link.body, link.point, link.own_point
            h_joints = partners(hlink)
            to_child = [p for p in h_joints if p.body == child]
            if len(h_joints) != 2 or not to_child or not pivots:
                continue
            parent_pivot_pt, rocker_pivot_pt = pivots[0].point, pivots[0].own_point
            child_k_pt, h_at_child = to_child[0].point, to_child[0].own_point
            rp = pt(rocker, rocker_pivot_pt)
            r_vec = pt(rocker, rocker_h_pt) - rp
            c_vec = pt(rocker, rocker_cyl_pt) - rp
            h = float(np.hypot(*(pt(hlink, h_at_child) - pt(hlink, h_at_rocker))))
            base = local(parent, ppoint, pt(*on_parent[0]), i - 1)
            pivot = local(parent, ppoint, pt(parent, parent_pivot_pt), i - 1)
            kv = local(child, cpoint, pt(child, child_k_pt), i)
            # the branches of the design pose, in the parent's DH frame at the joint
            k_pin = float(np.hypot(*kv)) * _unit(theta_design[i] + _angle(kv))
            r_pin = _point_in_parent(machine, parent, ppoint, rocker, rocker_h_pt, i, local)
            c_pin = _point_in_parent(machine, parent, ppoint, rocker, rocker_cyl_pt, i, local)
            return FourBar(
                cylinder=cname,
                base=base,
                pivot=pivot,
                r=float(np.hypot(*r_vec)),
                c=float(np.hypot(*c_vec)),
                c_angle=float(_wrap(_angle(c_vec) - _angle(r_vec))),
                h=h,
                k=float(np.hypot(*kv)),
                k_angle=_angle(kv),
                branch=1.0 if _cross(k_pin - pivot, r_pin - pivot) >= 0.0 else -1.0,
                cylinder_branch=1.0 if _cross(base - pivot, c_pin - pivot) >= 0.0 else -1.0,
                hlink_branch=1.0 if _cross(r_pin, k_pin) >= 0.0 else -1.0,
            )
    return None


def _design_rel(vec, body, machine):
    """A body-frame vector rotated to the ground frame at the design pose."""
    return _rot(machine.bodies[body].angle_guess) @ vec


def _point_in_parent(machine, parent, ppoint, body, point, i, local):
    """A point of ``body`` at the design pose, in the parent link's DH frame at the joint."""
    ground_xy = _design_rel(np.asarray(machine.bodies[body].points[point], float), body, machine)
    p = machine.bodies[parent]
    in_parent_body = _rot(-p.angle_guess) @ ground_xy
    return local(parent, ppoint, in_parent_body, i - 1)


# ---- relations of [H] ------------------------------------------------------------------------


def joint_angles(chain: Chain, body_angles) -> np.ndarray:
    """θ_i from the engine's body angles th_<body> of the chain's links (in chain order):
    line angle = body angle + offset, θ_1 absolute, θ_i relative to link i−1 [rad]."""
    line = np.asarray(body_angles, float) + chain.offset
    return _wrap(np.diff(np.concatenate([[0.0], line])))


def engine_joint_angles(chain: Chain, model, q) -> np.ndarray:
    """θ_i at the engine's pose q (``model`` a :class:`~loadcalc.numeric.model.NumericModel`:
    its coordinates th_<body> of the chain's links) [rad]."""
    names = model.topology.q_dep
    idx = [model.n_ind + names.index(f"th_{b}") for b in chain.bodies]
    return joint_angles(chain, np.asarray(q, float)[idx])


def dh_matrix(theta: float, a: float) -> np.ndarray:
    """[H] eq (6), planar: A = Rot(z, θ)·Trans(x, a), a 4×4 homogeneous transform."""
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s, 0.0, a * c], [s, c, 0.0, a * s], [0.0, 0.0, 1.0, 0.0], [0, 0, 0, 1.0]])


def _base(chain: Chain) -> np.ndarray:
    t = np.eye(4)
    t[:2, 3] = chain.base
    return t


def forward(chain: Chain, theta) -> tuple[np.ndarray, float]:
    """[H] eq (7): the "hand" matrix T = Trans(J1)·A_1·A_2·A_3; returns the tool point (x, y)
    [m] and the tool orientation φ = θ_1 + θ_2 + θ_3 [rad]."""
    t = _base(chain)
    for th, a in zip(theta, chain.a, strict=True):
        t = t @ dh_matrix(th, a)
    return t[:2, 3].copy(), float(np.arctan2(t[1, 0], t[0, 0]))


def joint_positions(chain: Chain, theta) -> np.ndarray:
    """Joint 1 … n and the tool point in the ground frame [m], ((n+1)×2)."""
    t = _base(chain)
    out = [t[:2, 3].copy()]
    for th, a in zip(theta, chain.a, strict=True):
        t = t @ dh_matrix(th, a)
        out.append(t[:2, 3].copy())
    return np.array(out)


def jacobian(chain: Chain, theta) -> np.ndarray:
    """[H] eq (10): ∂(x, y, φ)/∂θ (3×n), the DH product differentiated factor by factor:
    ∂A_j/∂θ_j = Q·A_j with Q the generator of rotations about z."""
    q = np.zeros((4, 4))
    q[0, 1], q[1, 0] = -1.0, 1.0
    mats = [dh_matrix(th, a) for th, a in zip(theta, chain.a, strict=True)]
    out = np.zeros((3, len(mats)))
    for j in range(len(mats)):
        t = _base(chain)
        for k, m in enumerate(mats):
            t = t @ (q @ m if k == j else m)
        out[:2, j] = t[:2, 3]
        out[2, j] = 1.0
    return out


def inverse(chain: Chain, tip, phi: float, elbow: float | None = None) -> np.ndarray:
    """[H] eqs (8)–(9): joint angles that put the tool point at ``tip`` [m] with orientation
    φ [rad]. The bucket is the boundary condition: the stick's end (the bucket hinge) must be
    at W = tip − a_3·(cos φ, sin φ), which the reduced boom + stick chain reaches by the
    two-link solution cos θ_2 = (|W−J1|² − a_1² − a_2²)/(2·a_1·a_2), θ_2 on the ``elbow``
    branch (default the machine's, :attr:`Chain.elbow`), θ_1 = atan2(W−J1) −
    atan2(a_2·sin θ_2, a_1 + a_2·cos θ_2), θ_3 = φ − θ_1 − θ_2. Raises ChainError when W is
    out of the reduced chain's reach."""
    if len(chain.a) != 3:
        raise ChainError(f"inverse kinematics needs a 3-link chain, this one has {len(chain.a)}")
    a1, a2, a3 = chain.a
    w = np.asarray(tip, float) - a3 * _unit(phi) - chain.base
    c2 = (w @ w - a1 * a1 - a2 * a2) / (2.0 * a1 * a2)
    if abs(c2) > 1.0:
        raise ChainError(
            f"tip {tuple(np.round(tip, 3))} m at φ = {np.degrees(phi):.1f}° is out "
            "of the boom and stick's reach"
        )
    th2 = (chain.elbow if elbow is None else elbow) * np.arccos(c2)
    th1 = _angle(w) - np.arctan2(a2 * np.sin(th2), a1 + a2 * np.cos(th2))
    th3 = _wrap(phi - th1 - th2)
    return np.array([_wrap(th1), th2, th3])


def _drive(chain: Chain, i: int):
    d = chain.drives[i]
    if d is None:
        raise ChainError(
            f"joint {chain.joints[i]} has no cylinder across it or through a four-bar on its "
            "links: its length relation is not one of [H]'s"
        )
    return d


def cylinder_lengths(chain: Chain, theta) -> np.ndarray:
    """[H] eqs (1)–(5): each joint's cylinder length at joint angles θ [m]."""
    return np.array([_drive(chain, i).length(th) for i, th in enumerate(theta)])


def joint_angles_from_lengths(chain: Chain, lengths) -> np.ndarray:
    """The cosine-rule relations inverted: joint angles at cylinder lengths (chain order),
    on the design pose's branches [rad]."""
    return np.array(
        [_drive(chain, i).theta(x, chain.theta_design[i]) for i, x in enumerate(lengths)]
    )


def length_rates(chain: Chain, theta) -> np.ndarray:
    """dL_i/dθ_i [m/rad] of each joint's cylinder (each cylinder turns its own joint only)."""
    return np.array([_drive(chain, i).rate(th) for i, th in enumerate(theta)])


def tip_jacobian_lengths(chain: Chain, theta) -> np.ndarray:
    """∂(x, y, φ)/∂L (3×n): [H] eq (10) with the chain rule θ̇_i = L̇_i / (dL_i/dθ_i)."""
    return jacobian(chain, theta) / length_rates(chain, theta)
