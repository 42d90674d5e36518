"""Independent reference formulation of the planar linkage dynamics (maximal coordinates, DAE).

This module shares **no code** with :mod:`loadcalc`: it reads the machine YAML itself
(``yaml.safe_load``) and builds the equations of motion in plain numpy, so that the Kane's-method
model of the main package can be checked against it.

Formulation
-----------
* **Coordinates.** Every moving body ``k`` has ``q[3k:3k+3] = (x, y, θ)``: the ground-frame
  position of its body-frame origin and the orientation of its body frame (rad, CCW positive).
  A body-frame point ``s`` is at ``r + A(θ) s`` in the ground frame, ``A`` the rotation matrix.
  Order of the bodies: the ``bodies`` of the file in file order, then for each cylinder (file
  order) its barrel ``"<cyl>.barrel"`` and its rod ``"<cyl>.rod"``.
* **Cylinder parts.** The barrel frame has its origin at the barrel_end pin, the rod frame at
  the rod_end pin; both x axes point along the cylinder axis from barrel_end to rod_end. The
  barrel mass centre is at ``(+cg_distance, 0)`` of the barrel frame, the rod mass centre at
  ``(-cg_distance, 0)`` of the rod frame. Each part is given the named points ``pin`` (its origin)
  and ``cg`` (its mass centre). ``count`` multiplies each part's mass and inertia and the force.
* **Constraints** ``Φ(q) = 0`` (row order): every revolute joint of ``joints`` in file order,
  then per cylinder its barrel pin, its rod pin, and the two prismatic rows. A revolute joint
  between points ``P_1`` (first of ``between``) and ``P_2`` gives ``P_1 - P_2 = 0`` (2 rows,
  ground frame); a cylinder pin is written with the barrel/rod as the first point. The prismatic
  rows are ``θ_rod - θ_barrel = 0`` and ``n_b · (r_rod - r_barrel) = 0`` with ``n_b`` the
  barrel's y axis.
* **Cylinder length** ``L = |r_rod - r_barrel|`` (pin to pin); the driving constraints of
  :func:`assemble` and :func:`velocities` use the equivalent ``L = e_b · (r_rod - r_barrel)``
  (rod origin's x coordinate in the barrel frame), ``e_b`` the barrel's x axis.
* **Dynamics** (index-1 DAE, no driving constraints, the cylinders are force-driven)::

      [ M     Φ_qᵀ ] [ q̈ ]   [ Q ]
      [ Φ_q   0    ] [ λ  ] = [ γ ],     γ = -(Φ_q q̇)_q q̇,

  i.e. ``M q̈ + Φ_qᵀ λ = Q``: the constraint forces on the bodies are ``-Φ_qᵀ λ``. For a
  revolute joint with rows ``P_1 - P_2`` this is the force ``-λ`` applied at ``P_1`` on the first
  body and ``+λ`` at ``P_2`` on the second, so the reported reaction (force ON the first body BY
  the second, ground frame) is ``-λ`` of its two rows. ``Q`` holds gravity (along -y), the
  applied loads and the quadratic-velocity term of the origin-based coordinates.

SI units throughout: m, kg, kg·m², rad, s, N, N·m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import yaml

GROUND = "ground"
_J = np.array([[0.0, -1.0], [1.0, 0.0]])  # rotation by +90°


# --------------------------------------------------------------------------------------------
# machine
# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RefJoint:
    """A revolute joint: point ``(body1, s1)`` coincides with ``(body2, s2)``.

    ``body`` is a body index, or -1 for ground (then ``s`` is the ground-frame position). The
    reaction reported for it is the force ON ``body1`` BY ``body2``.
    """

    name: str
    body1: int
    s1: np.ndarray
    body2: int
    s2: np.ndarray


@dataclass(frozen=True)
class RefCylinder:
    """A cylinder: body indices of its barrel and rod, end points, pin-joint names, count."""

    name: str
    barrel: int
    rod: int
    count: int
    barrel_end: tuple[int, np.ndarray]  # (body index or -1, point in that body frame)
    rod_end: tuple[int, np.ndarray]
    barrel_joint: str
    rod_joint: str
    length_min: float
    length_max: float


@dataclass
class RefMachine:
    """The machine as arrays: per-body mass properties, named points, joints, cylinders.

    ``mass``/``inertia``/``mass_centre``/``angle_guess`` are indexed by body index (see the module
    docstring for the order); ``inertia`` is about the mass centre, ``mass_centre`` in the body
    frame. ``joints`` holds every revolute joint including the cylinder pins.
    """

    name: str
    gravity: float
    body_names: list[str]
    mass: np.ndarray
    inertia: np.ndarray
    mass_centre: np.ndarray  # (nb, 2)
    angle_guess: np.ndarray  # (nb,), NaN for cylinder parts (derived from the end points)
    points: list[dict[str, np.ndarray]]
    ground_points: dict[str, np.ndarray]
    joints: list[RefJoint]
    cylinders: list[RefCylinder]
    n_plain: int  # number of bodies from ``bodies`` (the first n_plain indices)
    raw: dict[str, Any] = field(repr=False, default_factory=dict)

    @property
    def n_bodies(self) -> int:
        return len(self.body_names)

    @property
    def n_coords(self) -> int:
        return 3 * self.n_bodies

    @property
    def n_constraints(self) -> int:
        return 2 * len(self.joints) + 2 * len(self.cylinders)

    def body_index(self, name: str) -> int:
        """Index of body ``name`` (``"<cyl>.barrel"``/``"<cyl>.rod"`` for cylinder parts)."""
        try:
            return self.body_names.index(name)
        except ValueError:
            raise KeyError(f"unknown body {name!r}; bodies are {self.body_names}") from None

    def cylinder(self, name: str) -> RefCylinder:
        for c in self.cylinders:
            if c.name == name:
                return c
        raise KeyError(f"unknown cylinder {name!r}")

    def joint_names(self) -> list[str]:
        return [j.name for j in self.joints]


def _vec(v: Any) -> np.ndarray:
    a = np.asarray(v, dtype=float).reshape(2)
    return a


def load_machine(path: str | Path) -> RefMachine:
    """Read a machine YAML file (docs/machine_file.md) into a :class:`RefMachine`.

    Raises ``ValueError`` for unknown point references, duplicate joint names, or a Gruebler
    mobility different from the number of cylinders.
    """
    with open(path, encoding="utf-8") as fh:
        raw = yaml.safe_load(fh)
    return machine_from_dict(raw)


def machine_from_dict(raw: dict[str, Any]) -> RefMachine:
    """Build a :class:`RefMachine` from the parsed YAML mapping (see :func:`load_machine`)."""
    gravity = float(raw.get("gravity", 9.81))
    ground_points = {k: _vec(v) for k, v in ((raw.get("ground") or {}).get("points") or {}).items()}
    bodies = raw["bodies"]
    cyls = raw.get("cylinders") or {}
    names: list[str] = []
    mass: list[float] = []
    inertia: list[float] = []
    mc: list[np.ndarray] = []
    ang: list[float] = []
    pts: list[dict[str, np.ndarray]] = []
    for bname, b in bodies.items():
        if bname == GROUND:
            raise ValueError("'ground' is reserved")
        names.append(bname)
        mass.append(float(b["mass"]))
        inertia.append(float(b["inertia"]))
        mc.append(_vec(b["mass_centre"]))
        ang.append(float(b.get("angle_guess", 0.0)))
        pts.append({k: _vec(v) for k, v in (b.get("points") or {}).items()})
    n_plain = len(names)
    for cname, c in cyls.items():
        cnt = int(c.get("count", 1))
        for part, sign in (("barrel", 1.0), ("rod", -1.0)):
            p = c[part]
            cg = float(p["cg_distance"])
            names.append(f"{cname}.{part}")
            mass.append(cnt * float(p["mass"]))
            inertia.append(cnt * float(p["inertia"]))
            mc.append(np.array([sign * cg, 0.0]))
            ang.append(math.nan)
            pts.append({"pin": np.zeros(2), "cg": np.array([sign * cg, 0.0])})

    def ref(r: str) -> tuple[int, np.ndarray]:
        body, _, point = r.partition(".")
        if body == GROUND:
            if point not in ground_points:
                raise ValueError(f"unknown ground point in {r!r}")
            return -1, ground_points[point].copy()
        if body not in bodies:
            raise ValueError(f"unknown body in {r!r}")
        k = names.index(body)
        if point not in pts[k]:
            raise ValueError(f"unknown point in {r!r}")
        return k, pts[k][point].copy()

    joints: list[RefJoint] = []
    for jname, j in (raw.get("joints") or {}).items():
        (b1, s1), (b2, s2) = ref(j["between"][0]), ref(j["between"][1])
        joints.append(RefJoint(jname, b1, s1, b2, s2))
    cylinders: list[RefCylinder] = []
    for cname, c in cyls.items():
        ib, ir = names.index(f"{cname}.barrel"), names.index(f"{cname}.rod")
        be, re_ = ref(c["barrel_end"]), ref(c["rod_end"])
        bj = c.get("barrel_joint") or f"{cname}_barrel"
        rj = c.get("rod_joint") or f"{cname}_rod"
        cylinders.append(
            RefCylinder(
                cname,
                ib,
                ir,
                int(c.get("count", 1)),
                be,
                re_,
                bj,
                rj,
                float(c["length_min"]),
                float(c["length_max"]),
            )
        )
    # cylinder pins: the barrel / rod is the first body (reaction ON the cylinder part)
    for cy in cylinders:
        joints.append(RefJoint(cy.barrel_joint, cy.barrel, np.zeros(2), *cy.barrel_end))
        joints.append(RefJoint(cy.rod_joint, cy.rod, np.zeros(2), *cy.rod_end))
    jn = [j.name for j in joints]
    dup = sorted({n for n in jn if jn.count(n) > 1})
    if dup:
        raise ValueError(f"duplicate joint names {dup}")
    m = RefMachine(
        name=str(raw.get("name", "")),
        gravity=gravity,
        body_names=names,
        mass=np.array(mass),
        inertia=np.array(inertia),
        mass_centre=np.array(mc).reshape(-1, 2),
        angle_guess=np.array(ang),
        points=pts,
        ground_points=ground_points,
        joints=joints,
        cylinders=cylinders,
        n_plain=n_plain,
        raw=raw,
    )
    mobility = m.n_coords - m.n_constraints
    if mobility != len(cylinders):
        raise ValueError(f"mobility {mobility} != number of cylinders {len(cylinders)}")
    return m


# --------------------------------------------------------------------------------------------
# kinematics helpers
# --------------------------------------------------------------------------------------------
def _rot(th: float) -> np.ndarray:
    c, s = math.cos(th), math.sin(th)
    return np.array([[c, -s], [s, c]])


def _point(q: np.ndarray, k: int, s: np.ndarray) -> np.ndarray:
    if k < 0:
        return s.copy()
    return q[3 * k : 3 * k + 2] + _rot(q[3 * k + 2]) @ s


def point_position(machine: RefMachine, q: np.ndarray, body: str, point: Any) -> np.ndarray:
    """Ground-frame position [m] of ``point`` (a name or body-frame (x, y)) of ``body``."""
    k, s = _resolve(machine, body, point)
    return _point(q, k, s)


def point_velocity(
    machine: RefMachine, q: np.ndarray, qdot: np.ndarray, body: str, point: Any
) -> np.ndarray:
    """Ground-frame velocity [m/s] of a body point."""
    k, s = _resolve(machine, body, point)
    if k < 0:
        return np.zeros(2)
    return qdot[3 * k : 3 * k + 2] + _rot(q[3 * k + 2]) @ _J @ s * qdot[3 * k + 2]


def _resolve(machine: RefMachine, body: str, point: Any) -> tuple[int, np.ndarray]:
    if body == GROUND:
        if isinstance(point, str):
            return -1, machine.ground_points[point].copy()
        return -1, _vec(point)
    k = machine.body_index(body)
    if isinstance(point, str):
        if point not in machine.points[k]:
            raise KeyError(f"unknown point {point!r} of body {body!r}")
        return k, machine.points[k][point].copy()
    return k, _vec(point)


def cylinder_lengths(machine: RefMachine, q: np.ndarray) -> dict[str, float]:
    """Pin-to-pin length ``|r_rod - r_barrel|`` [m] of every cylinder."""
    out = {}
    for c in machine.cylinders:
        d = q[3 * c.rod : 3 * c.rod + 2] - q[3 * c.barrel : 3 * c.barrel + 2]
        out[c.name] = float(np.hypot(*d))
    return out


def cylinder_length_rates(machine: RefMachine, q: np.ndarray, qdot: np.ndarray) -> dict[str, float]:
    """Length rates ``dL/dt`` [m/s] of every cylinder (positive = extending)."""
    out = {}
    for c in machine.cylinders:
        d = q[3 * c.rod : 3 * c.rod + 2] - q[3 * c.barrel : 3 * c.barrel + 2]
        dd = qdot[3 * c.rod : 3 * c.rod + 2] - qdot[3 * c.barrel : 3 * c.barrel + 2]
        out[c.name] = float(d @ dd / np.hypot(*d))
    return out


# --------------------------------------------------------------------------------------------
# constraints
# --------------------------------------------------------------------------------------------
def constraints(machine: RefMachine, q: np.ndarray) -> np.ndarray:
    """Constraint residuals ``Φ(q)`` (row order in the module docstring)."""
    phi = []
    for j in machine.joints:
        phi.extend(_point(q, j.body1, j.s1) - _point(q, j.body2, j.s2))
    for c in machine.cylinders:
        b, r = 3 * c.barrel, 3 * c.rod
        th = q[b + 2]
        n_b = np.array([-math.sin(th), math.cos(th)])
        phi.append(q[r + 2] - q[b + 2])
        phi.append(n_b @ (q[r : r + 2] - q[b : b + 2]))
    return np.array(phi)


def jacobian(machine: RefMachine, q: np.ndarray) -> np.ndarray:
    """Analytic constraint Jacobian ``Φ_q`` (n_constraints × n_coords)."""
    jac = np.zeros((machine.n_constraints, machine.n_coords))
    row = 0
    for j in machine.joints:
        for k, s, sign in ((j.body1, j.s1, 1.0), (j.body2, j.s2, -1.0)):
            if k < 0:
                continue
            jac[row : row + 2, 3 * k : 3 * k + 2] += sign * np.eye(2)
            jac[row : row + 2, 3 * k + 2] += sign * (_rot(q[3 * k + 2]) @ _J @ s)
        row += 2
    for c in machine.cylinders:
        b, r = 3 * c.barrel, 3 * c.rod
        th = q[b + 2]
        e_b = np.array([math.cos(th), math.sin(th)])
        n_b = np.array([-math.sin(th), math.cos(th)])
        d = q[r : r + 2] - q[b : b + 2]
        jac[row, r + 2] = 1.0
        jac[row, b + 2] = -1.0
        jac[row + 1, r : r + 2] = n_b
        jac[row + 1, b : b + 2] = -n_b
        jac[row + 1, b + 2] = -(e_b @ d)
        row += 2
    return jac


def gamma(machine: RefMachine, q: np.ndarray, qdot: np.ndarray) -> np.ndarray:
    """Acceleration right-hand side ``γ = -(Φ_q q̇)_q q̇`` (analytic), so ``Φ_q q̈ = γ``."""
    g = []
    for j in machine.joints:
        v = np.zeros(2)
        for k, s, sign in ((j.body1, j.s1, 1.0), (j.body2, j.s2, -1.0)):
            if k < 0:
                continue
            v += sign * (_rot(q[3 * k + 2]) @ s) * qdot[3 * k + 2] ** 2
        g.extend(v)
    for c in machine.cylinders:
        b, r = 3 * c.barrel, 3 * c.rod
        th, w = q[b + 2], qdot[b + 2]
        e_b = np.array([math.cos(th), math.sin(th)])
        n_b = np.array([-math.sin(th), math.cos(th)])
        d = q[r : r + 2] - q[b : b + 2]
        dd = qdot[r : r + 2] - qdot[b : b + 2]
        g.append(0.0)
        g.append(w * w * (n_b @ d) + 2.0 * w * (e_b @ dd))
    return np.array(g)


def _driving(machine: RefMachine, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Driving functions ``L_c = e_b·(r_rod - r_barrel)`` and their Jacobian rows."""
    val = np.zeros(len(machine.cylinders))
    jac = np.zeros((len(machine.cylinders), machine.n_coords))
    for i, c in enumerate(machine.cylinders):
        b, r = 3 * c.barrel, 3 * c.rod
        th = q[b + 2]
        e_b = np.array([math.cos(th), math.sin(th)])
        n_b = np.array([-math.sin(th), math.cos(th)])
        d = q[r : r + 2] - q[b : b + 2]
        val[i] = e_b @ d
        jac[i, r : r + 2] = e_b
        jac[i, b : b + 2] = -e_b
        jac[i, b + 2] = n_b @ d
    return val, jac


def _lengths_vector(machine: RefMachine, lengths: dict[str, float]) -> np.ndarray:
    names = [c.name for c in machine.cylinders]
    unknown = set(lengths) - set(names)
    missing = [n for n in names if n not in lengths]
    if unknown or missing:
        raise KeyError(f"cylinder lengths: unknown {sorted(unknown)}, missing {missing}")
    return np.array([float(lengths[n]) for n in names])


def _solve_square(a: np.ndarray, b: np.ndarray, what: str) -> np.ndarray:
    cond = np.linalg.cond(a)
    if not np.isfinite(cond) or cond > 1e13:
        raise np.linalg.LinAlgError(f"{what}: singular system (condition number {cond:.3g})")
    return np.linalg.solve(a, b)


# --------------------------------------------------------------------------------------------
# assembly and velocities
# --------------------------------------------------------------------------------------------
def design_pose(machine: RefMachine) -> np.ndarray:
    """The design pose ``q``: every body at its ``angle_guess``, cylinders between their pins.

    With the angles fixed the revolute joints of ``joints`` are linear in the body origins, which
    are found by least squares (minimum norm, so origins of the shipped files, whose points are
    the ground coordinates at the design pose, come out at (0, 0)). Each cylinder's barrel origin
    is then put at its barrel_end point and its rod origin at its rod_end point, both frames
    aligned with the axis. The pose satisfies ``Φ = 0`` when the file is consistent.
    """
    npl = machine.n_plain
    q = np.zeros(machine.n_coords)
    for k in range(npl):
        q[3 * k + 2] = machine.angle_guess[k]
    plain = [j for j in machine.joints if j.body1 < npl and j.body2 < npl]
    if npl and plain:
        a = np.zeros((2 * len(plain), 2 * npl))
        rhs = np.zeros(2 * len(plain))
        for i, j in enumerate(plain):
            for k, s, sign in ((j.body1, j.s1, 1.0), (j.body2, j.s2, -1.0)):
                if k < 0:
                    rhs[2 * i : 2 * i + 2] -= sign * s
                else:
                    a[2 * i : 2 * i + 2, 2 * k : 2 * k + 2] += sign * np.eye(2)
                    rhs[2 * i : 2 * i + 2] -= sign * (_rot(machine.angle_guess[k]) @ s)
        sol = np.linalg.lstsq(a, rhs, rcond=None)[0]
        for k in range(npl):
            q[3 * k : 3 * k + 2] = sol[2 * k : 2 * k + 2]
    for c in machine.cylinders:
        pb = _point(q, *c.barrel_end)
        pr = _point(q, *c.rod_end)
        th = math.atan2(pr[1] - pb[1], pr[0] - pb[0])
        q[3 * c.barrel : 3 * c.barrel + 3] = (pb[0], pb[1], th)
        q[3 * c.rod : 3 * c.rod + 3] = (pr[0], pr[1], th)
    return q


def _newton(machine: RefMachine, q: np.ndarray, target: np.ndarray, tol: float) -> np.ndarray:
    q = q.copy()
    for _ in range(60):
        val, djac = _driving(machine, q)
        res = np.concatenate([constraints(machine, q), val - target])
        if np.max(np.abs(res), initial=0.0) <= tol:
            return q
        jac = np.vstack([jacobian(machine, q), djac])
        q -= _solve_square(jac, res, "assembly")
    raise RuntimeError(f"assembly did not converge (residual {np.max(np.abs(res)):.3g})")


def assemble(
    machine: RefMachine,
    lengths: dict[str, float],
    guess: np.ndarray | None = None,
    max_step: float = 0.01,
    tol: float = 1e-12,
) -> np.ndarray:
    """Pose ``q`` with ``Φ(q) = 0`` and every cylinder at ``lengths[name]`` [m].

    Starts from ``guess`` (default: :func:`design_pose`), first closes the constraints at the
    start pose's own cylinder lengths, then walks to the requested lengths in steps of at most
    ``max_step`` [m] (tangent predictor from :func:`velocities`, Newton corrector on ``Φ`` plus
    the driving rows) so as to stay on the assembly branch of the start pose.
    """
    target = _lengths_vector(machine, lengths)
    q = design_pose(machine) if guess is None else np.asarray(guess, dtype=float).copy()
    start = _driving(machine, q)[0]
    q = _newton(machine, q, start, tol)
    delta = target - start
    n = max(1, math.ceil(np.max(np.abs(delta), initial=0.0) / max_step))
    for i in range(1, n + 1):
        rates = {c.name: delta[k] / n for k, c in enumerate(machine.cylinders)}
        q = q + velocities(machine, q, rates)
        q = _newton(machine, q, start + delta * i / n, tol)
    return q


def velocities(machine: RefMachine, q: np.ndarray, length_rates: dict[str, float]) -> np.ndarray:
    """``q̇`` with ``Φ_q q̇ = 0`` and each cylinder extending at ``length_rates[name]`` [m/s]."""
    rates = _lengths_vector(machine, length_rates)
    jac = np.vstack([jacobian(machine, q), _driving(machine, q)[1]])
    rhs = np.concatenate([np.zeros(machine.n_constraints), rates])
    return _solve_square(jac, rhs, "velocities")


# --------------------------------------------------------------------------------------------
# dynamics
# --------------------------------------------------------------------------------------------
def mass_matrix(machine: RefMachine, q: np.ndarray) -> np.ndarray:
    """Mass matrix ``M(q)`` of the origin-based coordinates (block diagonal, 3×3 per body).

    Per body, with ``c`` the mass centre in the body frame and ``B = A J``:
    ``[[m I₂, m B c], [m (B c)ᵀ, I_c + m |c|²]]``.
    """
    mm = np.zeros((machine.n_coords, machine.n_coords))
    for k in range(machine.n_bodies):
        m, c = machine.mass[k], machine.mass_centre[k]
        bc = _rot(q[3 * k + 2]) @ _J @ c
        i = 3 * k
        mm[i : i + 2, i : i + 2] = m * np.eye(2)
        mm[i : i + 2, i + 2] = m * bc
        mm[i + 2, i : i + 2] = m * bc
        mm[i + 2, i + 2] = machine.inertia[k] + m * (c @ c)
    return mm


def _forces(
    machine: RefMachine,
    q: np.ndarray,
    cylinder_forces: dict[str, float],
    point_forces: dict[str, tuple],
    body_moments: dict[str, float],
    gravity: float,
) -> list[tuple[int, np.ndarray, np.ndarray, float]]:
    """Applied loads as ``(body, ground-frame point, force, pure moment)``."""
    out = []
    for k in range(machine.n_bodies):
        pc = _point(q, k, machine.mass_centre[k])
        out.append((k, pc, np.array([0.0, -machine.mass[k] * gravity]), 0.0))
    names = {c.name for c in machine.cylinders}
    unknown = set(cylinder_forces) - names
    if unknown:
        raise KeyError(f"unknown cylinders {sorted(unknown)}")
    for c in machine.cylinders:
        f = c.count * float(cylinder_forces.get(c.name, 0.0))
        pb, pr = q[3 * c.barrel : 3 * c.barrel + 2], q[3 * c.rod : 3 * c.rod + 2]
        e = (pr - pb) / np.hypot(*(pr - pb))
        out.append((c.rod, pr.copy(), f * e, 0.0))
        out.append((c.barrel, pb.copy(), -f * e, 0.0))
    for body, point, fx, fy in point_forces.values():
        k, s = _resolve(machine, body, point)
        if k < 0:
            continue  # a load on ground does nothing
        out.append((k, _point(q, k, s), np.array([float(fx), float(fy)]), 0.0))
    for body, mz in body_moments.items():
        k = machine.body_index(body)
        out.append((k, _point(q, k, machine.mass_centre[k]), np.zeros(2), float(mz)))
    return out


def generalized_forces(
    machine: RefMachine,
    q: np.ndarray,
    qdot: np.ndarray,
    cylinder_forces: dict[str, float] | None = None,
    point_forces: dict[str, tuple] | None = None,
    body_moments: dict[str, float] | None = None,
    gravity: float | None = None,
) -> np.ndarray:
    """``Q``: applied loads projected on ``q`` plus the quadratic-velocity term ``m A c θ̇²``."""
    g = machine.gravity if gravity is None else float(gravity)
    loads = _forces(machine, q, cylinder_forces or {}, point_forces or {}, body_moments or {}, g)
    qv = np.zeros(machine.n_coords)
    for k, p, f, mz in loads:
        i = 3 * k
        arm = p - q[i : i + 2]  # = A s: lever from the body origin
        qv[i : i + 2] += f
        qv[i + 2] += arm[0] * f[1] - arm[1] * f[0] + mz
    for k in range(machine.n_bodies):
        i = 3 * k
        qv[i : i + 2] += (
            machine.mass[k] * (_rot(q[i + 2]) @ machine.mass_centre[k]) * qdot[i + 2] ** 2
        )
    return qv


class AccelResult(NamedTuple):
    """Result of :func:`accelerations`.

    qddot: ``q̈``. lam: multipliers ``λ`` (``M q̈ + Φ_qᵀ λ = Q``). length_acc: ``L̈`` [m/s²] per
    cylinder (second derivative of the pin distance). reactions: joint name → ``(Fx, Fy)`` [N],
    ground frame, force ON the first body BY the second (cylinder pins: ON the barrel/rod BY the
    body it is pinned to). prismatic: cylinder → ``(Fx, Fy, Mz)``, the force [N] and couple [N·m]
    ON the rod BY the barrel, the force acting at the rod pin (the barrel gets the opposite at the
    same point). The hydraulic force itself is not included in ``prismatic``.
    """

    qddot: np.ndarray
    lam: np.ndarray
    length_acc: dict[str, float]
    reactions: dict[str, tuple[float, float]]
    prismatic: dict[str, tuple[float, float, float]]


def accelerations(
    machine: RefMachine,
    q: np.ndarray,
    qdot: np.ndarray,
    cylinder_forces: dict[str, float],
    point_forces: dict[str, tuple] | None = None,
    body_moments: dict[str, float] | None = None,
    gravity: float | None = None,
) -> AccelResult:
    """Solve the index-1 DAE for ``q̈`` and ``λ`` with force-driven cylinders.

    ``cylinder_forces[name]``: force of ONE cylinder [N], positive pushes the pins apart
    (multiplied by ``count``; missing cylinders exert 0): ``+F e`` on the rod origin and ``-F e``
    on the barrel origin, ``e`` the unit axis barrel→rod. ``point_forces[label] = (body, point,
    Fx, Fy)``: ground-frame force [N] at ``point`` (a point name, or body-frame (x, y)) of
    ``body``. ``body_moments[body] = Mz`` [N·m], CCW positive. ``gravity`` [m/s²] along -y,
    default the machine's.
    """
    q = np.asarray(q, dtype=float)
    qdot = np.asarray(qdot, dtype=float)
    n, m = machine.n_coords, machine.n_constraints
    jac = jacobian(machine, q)
    kkt = np.zeros((n + m, n + m))
    kkt[:n, :n] = mass_matrix(machine, q)
    kkt[:n, n:] = jac.T
    kkt[n:, :n] = jac
    rhs = np.concatenate(
        [
            generalized_forces(
                machine, q, qdot, cylinder_forces, point_forces, body_moments, gravity
            ),
            gamma(machine, q, qdot),
        ]
    )
    sol = _solve_square(kkt, rhs, "accelerations")
    qdd, lam = sol[:n], sol[n:]
    reactions = {}
    row = 0
    for j in machine.joints:
        reactions[j.name] = (float(-lam[row]), float(-lam[row + 1]))
        row += 2
    prismatic = {}
    lacc = {}
    for c in machine.cylinders:
        la, lp = lam[row], lam[row + 1]
        th = q[3 * c.barrel + 2]
        n_b = np.array([-math.sin(th), math.cos(th)])
        prismatic[c.name] = (float(-lp * n_b[0]), float(-lp * n_b[1]), float(-la))
        row += 2
        b, r = 3 * c.barrel, 3 * c.rod
        d = q[r : r + 2] - q[b : b + 2]
        dd = qdot[r : r + 2] - qdot[b : b + 2]
        ddd = qdd[r : r + 2] - qdd[b : b + 2]
        length = np.hypot(*d)
        ldot = d @ dd / length
        lacc[c.name] = float((dd @ dd + d @ ddd - ldot * ldot) / length)
    return AccelResult(qdd, lam, lacc, reactions, prismatic)


def check_newton_euler(
    machine: RefMachine,
    q: np.ndarray,
    qdot: np.ndarray,
    result: AccelResult,
    cylinder_forces: dict[str, float],
    point_forces: dict[str, tuple] | None = None,
    body_moments: dict[str, float] | None = None,
    gravity: float | None = None,
) -> dict[str, np.ndarray]:
    """Per-body Newton–Euler residuals ``(m a_c - ΣF, I_c α - ΣM_c)`` [N, N, N·m].

    Uses only physical quantities: the mass-centre accelerations from ``q̈``/``q̇``, the applied
    loads (same arguments as :func:`accelerations`), and the reported ``reactions`` and
    ``prismatic`` forces of ``result`` (not ``λ``), each applied at its physical point. Moments
    are taken about each body's mass centre. All residuals ~0 means the reported reactions are
    the physical forces.
    """
    g = machine.gravity if gravity is None else float(gravity)
    loads = _forces(machine, q, cylinder_forces, point_forces or {}, body_moments or {}, g)
    for j in machine.joints:
        f = np.array(result.reactions[j.name])
        if j.body1 >= 0:
            loads.append((j.body1, _point(q, j.body1, j.s1), f, 0.0))
        if j.body2 >= 0:
            loads.append((j.body2, _point(q, j.body2, j.s2), -f, 0.0))
    for c in machine.cylinders:
        fx, fy, mz = result.prismatic[c.name]
        p = q[3 * c.rod : 3 * c.rod + 2].copy()
        loads.append((c.rod, p, np.array([fx, fy]), mz))
        loads.append((c.barrel, p, -np.array([fx, fy]), -mz))
    qdd = result.qddot
    res = {}
    for k, name in enumerate(machine.body_names):
        i = 3 * k
        ac = machine.mass_centre[k]
        a_c = (
            qdd[i : i + 2]
            + _rot(q[i + 2]) @ _J @ ac * qdd[i + 2]
            - _rot(q[i + 2]) @ ac * qdot[i + 2] ** 2
        )
        pc = _point(q, k, ac)
        fsum = np.zeros(2)
        msum = 0.0
        for kb, p, f, mz in loads:
            if kb != k:
                continue
            arm = p - pc
            fsum += f
            msum += arm[0] * f[1] - arm[1] * f[0] + mz
        res[name] = np.array(
            [*(machine.mass[k] * a_c - fsum), machine.inertia[k] * qdd[i + 2] - msum]
        )
    return res


# --------------------------------------------------------------------------------------------
# energies
# --------------------------------------------------------------------------------------------
def kinetic_energy(machine: RefMachine, q: np.ndarray, qdot: np.ndarray) -> float:
    """Kinetic energy ``½ q̇ᵀ M q̇`` [J] (cylinder parts counted ``count`` times)."""
    qdot = np.asarray(qdot, dtype=float)
    return float(0.5 * qdot @ mass_matrix(machine, q) @ qdot)


def potential_energy(machine: RefMachine, q: np.ndarray, gravity: float | None = None) -> float:
    """Gravitational potential ``Σ m g y_c`` [J], zero at y = 0 of the ground frame."""
    g = machine.gravity if gravity is None else float(gravity)
    return float(
        sum(
            machine.mass[k] * g * _point(q, k, machine.mass_centre[k])[1]
            for k in range(machine.n_bodies)
        )
    )
