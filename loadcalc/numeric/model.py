"""The numeric model: generated kernels bound to one machine's numbers.

Units: lengths m, angles rad, speeds m/s and rad/s, forces N, moments N·m. Coordinates follow
:class:`~loadcalc.mechanics.topology.Topology`: ``q = [q_ind, q_dep]``, ``u = q'``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.config.machine import GROUND, Machine
from loadcalc.core.errors import AssemblyError
from loadcalc.mechanics.flexible_member import (
    BodyMember,
    MemberInertia,
    machine_member,
    member_inertia,
)
from loadcalc.mechanics.stop_geometry import StopGeometry, stop_geometry, with_members
from loadcalc.mechanics.topology import Topology, build_topology
from loadcalc.numeric.cache import CompiledModel, load_or_derive
from loadcalc.numeric.kernel_args import Linkage
from loadcalc.numeric.kernel_set import bind, generated


def parameter_vector(
    keys: tuple[tuple[str, ...], ...],
    machine: Machine,
    stops: dict[str, StopGeometry],
    members: dict[str, BodyMember] | None = None,
    inertia: dict[str, MemberInertia] | None = None,
) -> np.ndarray:
    """Numbers for the model's parameter symbols, in their order (cylinder parts × count);
    ``stops``: the geometry of the machine's stop blocks; ``members`` and ``inertia``: the
    reduced member of every flexible body and its split inertia (docs/flexible.md)."""
    members, inertia = members or {}, inertia or {}
    parts = {}
    for cname, cyl in machine.cylinders.items():
        parts[f"{cname}_barrel"] = (cyl.barrel, cyl.count)
        parts[f"{cname}_rod"] = (cyl.rod, cyl.count)
    values = []
    for key in keys:
        kind = key[0]
        if kind == "ground":
            values.append(machine.ground.points[key[1]][0 if key[2] == "x" else 1])
        elif kind == "point":
            values.append(machine.bodies[key[1]].points[key[2]][0 if key[3] == "x" else 1])
        elif kind == "cm":
            values.append(machine.bodies[key[1]].mass_centre[0 if key[2] == "x" else 1])
        elif kind in ("mass", "inertia"):
            if key[1] in parts:
                part, count = parts[key[1]]
                values.append(getattr(part, kind) * count)
            else:
                values.append(getattr(machine.bodies[key[1]], kind))
        elif kind == "cg":
            values.append(parts[key[1]][0].cg_distance)
        elif kind == "stop":  # contact normal in the carrier frame
            values.append(stops[key[1]].normal[0 if key[2] == "nx" else 1])
        elif kind == "stop_arm":  # the pad from the hinge, body frame [m]
            geo = stops[key[1]]
            values.append((geo.pad - geo.hinge_body)[0 if key[2] == "x" else 1])
        elif kind in _MEMBER_KEYS:
            values.append(_member_value(key, members[key[1]], inertia[key[1]]))
        else:  # pragma: no cover - keys come from symbolic.py
            raise KeyError(key)
    return np.array(values, dtype=float)


_MEMBER_KEYS = frozenset(
    {"shape", "turn", "particle", "particle_mass", "stiffness", "damping", "rest_mass", "rest_cm"}
    | {"rest_inertia", "member_mass", "member_centre", "centre"}
)


def section_turns(topology: Topology, members: dict[str, BodyMember]):
    """((body, point) → (n_el,) the rotation of the point's section per elastic coordinate of
    the model [rad per unit], n_el) for every point of every flexible body."""
    n_el = sum(f.n_q for f in topology.flexible)
    out, start = {}, 0
    for f in topology.flexible:
        for point, turn in members[f.body].point_turns.items():
            row = np.zeros(n_el)
            row[start : start + f.n_q] = turn
            out[(f.body, point)] = row
        start += f.n_q
    return out, n_el


def _member_value(key: tuple[str, ...], member: BodyMember, inertia: MemberInertia) -> float:
    """The number of one flexible-member parameter (mechanics.kane._Builder's keys)."""
    kind, xy = key[0], {"x": 0, "y": 1}
    if kind == "shape":  # ("shape", body, point, axis, k)
        return float(member.point_shapes[key[2]][xy[key[3]], int(key[4])])
    if kind == "turn":  # ("turn", body, point, k): the section's rotation per coordinate
        return float(member.point_turns[key[2]][int(key[3])])
    if kind == "particle":  # ("particle", body, k, axis, j)
        return float(inertia.particles[int(key[2]), xy[key[3]], int(key[4])])
    if kind == "stiffness":
        return float(member.reduced.stiffness[int(key[2]), int(key[3])])
    if kind == "damping":
        return member.damping
    if kind == "rest_cm":
        return float(inertia.rest_centre[xy[key[2]]])
    if kind in ("member_centre", "centre"):  # (kind, body, axis, j): C of o + R·C·[1; η]
        a, j = xy[key[2]], int(key[3])
        m_p, n = inertia.particle_mass, inertia.particles.shape[0]
        first = m_p * float(inertia.particles[:, a, j].sum())
        if kind == "member_centre":
            return first / (m_p * n)
        rest = inertia.rest_mass * (float(inertia.rest_centre[a]) if j == 0 else 0.0)
        return (first + rest) / (m_p * n + inertia.rest_mass)
    if kind == "member_mass":
        return inertia.particle_mass * inertia.particles.shape[0]
    return {"particle_mass": inertia.particle_mass, "rest_mass": inertia.rest_mass}.get(
        kind, inertia.rest_inertia
    )


@dataclass(frozen=True)
class BodyKinematics:
    """Mass-centre motion of every body (topology order) and joint positions, ground frame."""

    cm_pos: np.ndarray  # (n_body, 2) [m]
    cm_vel: np.ndarray  # (n_body, 2) [m/s]
    cm_acc: np.ndarray  # (n_body, 2) [m/s²]
    angle: np.ndarray  # (n_body,) [rad]
    omega: np.ndarray  # (n_body,) [rad/s]
    alpha: np.ndarray  # (n_body,) [rad/s²]
    joint_pos: np.ndarray  # (n_joint, 2) [m]
    tool_pos: np.ndarray  # (n_tool, 2) [m]: cutting edge, payload centre
    tool_vel: np.ndarray  # (n_tool, 2) [m/s]


class NumericModel:
    """Kane equations and kinematics of one machine, evaluated numerically."""

    def __init__(
        self,
        machine: Machine,
        compiled: CompiledModel | None = None,
        jit=None,
        loads: tuple[tuple[str, str, str], ...] = (),
        wet: tuple[str, ...] = (),
    ):
        """``loads``: the (name, body, point) of a run's prescribed loads and hydrodynamic
        members (Run.load_points()); ``wet``: the bodies under water (Run.wet_bodies())."""
        self.machine = machine
        self.topology: Topology = build_topology(machine, loads, wet)
        self.compiled = compiled or load_or_derive(self.topology, jit=jit)
        self.g = generated(self.compiled.module)
        """The topology's generated functions and sizes (the kernels' first argument)."""
        self.k = bind(self.g, self.compiled.jit)
        """The kernels with ``g`` bound, and the generated functions (numeric.kernel_set)."""
        self.members = {
            f.body: machine_member(machine, f.body, loads) for f in self.topology.flexible
        }
        """The reduced member of every flexible body, by name (docs/flexible.md)."""
        turns, n_el = section_turns(self.topology, self.members)
        self.stops = {
            name: with_members(stop_geometry(machine, name), machine, turns, n_el)
            for name in machine.stops
        }
        """Every stop block's geometry, by name (derived once, here)."""
        self.member_inertia = {  # the machine file's check (config.machine.Body) keeps it ≥ 0
            name: member_inertia(m, b.mass, b.mass_centre, b.inertia)
            for name, m in self.members.items()
            for b in (machine.bodies[name],)
        }
        keys = self.compiled.param_keys
        self.prm = parameter_vector(keys, machine, self.stops, self.members, self.member_inertia)
        self.n_ind = len(self.topology.q_ind)
        """Independent coordinates: the cylinder lengths, then the elastic coordinates."""
        self.n_cyl = len(self.topology.cylinders)
        self.n_el = self.n_ind - self.n_cyl
        self.n_dep = len(self.topology.q_dep)
        self.load_names = self.topology.load_names
        # the load channels are [gravity, F_<cylinder> (n_cyl), external loads (n_ext)]
        self.n_ext = len(self.load_names) - 1 - self.n_cyl
        self.newton_tol = 1e-12
        self.newton_max_iter = 25
        self._guess = self.design_pose()[self.n_ind :]

    @property
    def linkage(self) -> Linkage:
        """The machine's numbers as the kernels take them."""
        return Linkage(self.prm, self.newton_tol, self.newton_max_iter)

    # ---- poses ------------------------------------------------------------------------
    def design_pose(self) -> np.ndarray:
        """q at the design pose: body angles = angle_guess, cylinder axes through their pins,
        the members undeformed (η = 0)."""
        m = self.machine
        world = {}
        for name, body in m.bodies.items():
            c, s = np.cos(body.angle_guess), np.sin(body.angle_guess)
            for pt, (x, y) in body.points.items():
                world[(name, pt)] = np.array([c * x - s * y, s * x + c * y])
        for pt, xy in m.ground.points.items():
            world[(GROUND, pt)] = np.asarray(xy, float)
        lengths, psis = [], []
        for cyl in m.cylinders.values():
            a = world[tuple(cyl.barrel_end.split("."))]
            b = world[tuple(cyl.rod_end.split("."))]
            d = b - a
            lengths.append(np.hypot(*d))
            psis.append(np.arctan2(d[1], d[0]))
        angles = [b.angle_guess for b in m.bodies.values()]
        return np.array(lengths + [0.0] * self.n_el + angles + psis)

    def assemble(self, lengths, guess=None) -> np.ndarray:
        """Solve the loop closures at cylinder ``lengths`` [m] by Newton from ``guess``; of a
        flexible machine ``lengths`` may end with the elastic coordinates (else η = 0).

        Raises AssemblyError if Newton does not converge.
        """
        qi = np.asarray(lengths, dtype=float)
        if qi.size == self.n_cyl and self.n_el:
            qi = np.concatenate([qi, np.zeros(self.n_el)])
        qd0 = self._guess if guess is None else np.asarray(guess, dtype=float)
        try:
            pos = self.k.solve_positions(qi, qd0, self.prm, self.newton_tol, self.newton_max_iter)
            q, ok = pos.q, pos.converged
        except (np.linalg.LinAlgError, ZeroDivisionError):
            ok, q = False, None
        if not ok or not np.all(np.isfinite(q)):
            raise AssemblyError(self._why_open(qi, q))
        return q

    def _why_open(self, lengths: np.ndarray, q: np.ndarray | None) -> str:
        """One line on a failed assembly: the pose, and the loop left most open."""
        topo = self.topology
        pose = ", ".join(
            f"{c} {x:.4g} m" for c, x in zip(topo.cylinders, lengths[: self.n_cyl], strict=True)
        )
        text = f"linkage does not assemble at lengths {pose}"
        if q is None or not np.all(np.isfinite(q)):
            return text + " (the position solve diverged)"
        phi = self.k.closure(q, self.prm)[0]
        if phi.size != 2 * len(topo.cut_joints):
            return text
        gaps = np.hypot(phi[0::2], phi[1::2])
        k = int(np.argmax(gaps))
        joint = topo.joint(topo.cut_joints[k])
        return (
            f"{text}: the loop closed at joint {joint.name} ({joint.on}–{joint.by}) stays "
            f"{gaps[k]:.3g} m open"
        )

    def closure(self, q) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Loop-closure residual Φ [m] and its Jacobians ∂Φ/∂q_dep, ∂Φ/∂q_ind."""
        return self.k.closure(np.asarray(q, float), self.prm)

    def speeds(self, q, u_ind) -> np.ndarray:
        """All generalised speeds u from the independent ones (cylinder rates) [m/s, rad/s]."""
        u, _ = self.k.dependent_speeds(np.asarray(q, float), np.asarray(u_ind, float), self.prm)
        return u

    def loads(self, gravity: float | None = None, **channels: float) -> np.ndarray:
        """Load-channel vector: gravity [m/s²] (machine default), F_<cyl> [N], external."""
        lam = np.zeros(len(self.load_names))
        lam[0] = self.machine.gravity if gravity is None else gravity
        for name, value in channels.items():
            lam[self.load_names.index(name)] = value
        return lam

    def accelerations(self, q, u_ind, lam) -> tuple[np.ndarray, np.ndarray]:
        """Speed derivatives du [m/s², rad/s²] and speeds u from Kane's equations."""
        return self.k.accelerations(
            np.asarray(q, float), np.asarray(u_ind, float), self.prm, np.asarray(lam, float)
        )

    def dependent_accelerations(self, q, u_ind, du_ind) -> tuple[np.ndarray, np.ndarray]:
        """All speeds u and speed derivatives du for prescribed cylinder accelerations du_ind.

        Uses the differentiated velocity constraints (the last rows of Kane's mass matrix):
        a kinematic analysis, no loads involved.
        """
        q = np.asarray(q, float)
        u = self.speeds(q, u_ind)
        mm, f0, _ = self.mass_forcing(q, u)
        p = self.n_ind
        du = np.empty_like(u)
        du[:p] = du_ind
        du[p:] = np.linalg.solve(mm[p:, p:], f0[p:] - mm[p:, :p] @ np.asarray(du_ind, float))
        return u, du

    def mass_forcing(self, q, u) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Kane mass matrix (o×o), velocity forcing F0 (o) and load matrix B (o×n_load)."""
        q = np.asarray(q, float)
        _, x = self.k.dependent_speeds(q, np.asarray(u, float)[: self.n_ind], self.prm)
        return self.k.mass_forcing(q, np.asarray(u, float), x.ravel(), self.prm)

    def generalised_forces(self, q) -> dict[str, np.ndarray]:
        """Generalised active force on the independent coordinates per unit of each channel."""
        q = np.asarray(q, float)
        _, _, b = self.mass_forcing(q, np.zeros(q.size))
        return {name: b[: self.n_ind, k].copy() for k, name in enumerate(self.load_names)}

    def body_kinematics(self, q, u, du) -> BodyKinematics:
        out = self.k.body_kinematics(
            np.asarray(q, float), np.asarray(u, float), np.asarray(du, float), self.prm
        )
        return BodyKinematics(*out)

    def rhs_call(self, q_ind, u_ind, lam, qd_guess):
        """One mechanics right-hand side: positions, speeds, Kane solve (for benchmarks)."""
        return self.k.mechanics_rhs(
            q_ind, u_ind, qd_guess, self.prm, lam, self.newton_tol, self.newton_max_iter
        )
