"""Equations of motion of a planar linkage by Kane's method (sympy.physics.mechanics).

The model is derived from a :class:`~loadcalc.mechanics.topology.Topology` alone: geometry and mass
properties are symbols (numbers are bound late, by the numeric model). Coordinates are
``q = [q_ind, q_dep]`` (cylinder lengths and the flexible bodies' elastic coordinates, then
body and cylinder angles) with ``q' = u``; the
dependent speeds follow from the loop velocity constraints ``A_i·u_ind + A_d·u_dep = 0``
([W] eqs 11–14). Kane's constraint solve ``A_d⁻¹·A_i`` is left as a matrix of placeholder
symbols ``X`` that the numeric model fills by an LU solve at each call, which keeps the
expressions small (see docs/architecture.md).

Applied loads enter linearly through named channels ``lam``: gravity (its magnitude g [m/s²]),
each cylinder's axial force [N] (positive pushes the pins apart) and the external forces [N]
and moment [N·m] at the tool points. The forcing is stored as ``F0 + B·lam`` so each channel's
generalised force is a column of ``B``.

A flexible body (docs/flexible.md) contributes here its points' deflection S·η, the rest of its
body as a rigid body, its member's weight and the elastic forces −K(η + βη'); its member's
inertia is added by the compiled kernel numeric.kernels.linkage.member_inertia from the frame
motion generated here (:func:`_flexible_frames`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import sympy as sm
import sympy.physics.mechanics as me

from loadcalc.config.machine import GROUND
from loadcalc.mechanics.topology import PIN, Topology

Expr2 = tuple[sm.Expr, sm.Expr]


@dataclass
class SymbolicModel:
    """Symbolic kinematics and Kane equations; plain sympy Symbols only (no functions of t)."""

    topology: Topology
    q_ind: list[sm.Symbol]
    q_dep: list[sm.Symbol]
    u_ind: list[sm.Symbol]
    u_dep: list[sm.Symbol]
    udot: list[sm.Symbol]
    X: sm.Matrix  # placeholders for A_d⁻¹·A_i (n_dep × n_ind)
    params: list[sm.Symbol]
    param_keys: list[tuple[str, ...]]  # what each parameter is, e.g. ("point", body, pt, "x")
    loads: list[sm.Symbol]
    closure: sm.Matrix  # loop-closure residual Φ(q) [m]
    jac_dep: sm.Matrix  # ∂Φ/∂q_dep
    jac_ind: sm.Matrix  # ∂Φ/∂q_ind
    mass_matrix: sm.Matrix  # o×o: Kane rows then differentiated constraints
    forcing_free: sm.Matrix  # o×1: forcing with all load channels zero
    forcing_loads: sm.Matrix  # o×n_load: ∂forcing/∂lam
    cm_pos: list[Expr2]  # per body in topology order
    cm_vel: list[Expr2]
    cm_acc: list[Expr2]
    angle: list[sm.Expr]
    omega: list[sm.Expr]
    alpha: list[sm.Expr]
    joint_pos: list[Expr2]  # per joint in topology order (the 'on' point)
    tool_pos: list[Expr2]  # per external force channel pair point (edge, payload)
    tool_vel: list[Expr2]
    flexible: tuple = ()  # per flexible body a FlexibleFrame (docs/flexible.md eq F5)
    frame_jac: sm.Matrix | None = None  # (2·n_frame, n_q): ∂(frame origin)/∂q, body by body
    frame_acc: sm.Matrix | None = None  # (2·n_frame, 1): the origin's acceleration at u' = 0
    frame_pos: sm.Matrix | None = None  # (2·n_frame, 1): the origin's position
    wet_theta: tuple = ()  # per wet body (after the flexible ones' frames) its angle's q index
    cm_x_jac: sm.Matrix | None = None  # (n_body, n_q): ∂x_c/∂q, the mass centres' x (swing)


@dataclass(frozen=True)
class FlexibleFrame:
    """Where a flexible body's member inertia lives in the numeric model: the index of its
    frame angle and first elastic coordinate in q, its elastic coordinates, the index in the
    parameters of its particles' block (the particle mass, then each particle's 2 × (1 + n_q)
    position rows, row-major) and its particle count. The member's inertia is added to Kane's
    equations by the kernel numeric.kernels.linkage.member_inertia, not derived here."""

    theta: int
    eta: int
    n_q: int
    params: int
    n_particles: int


def _rot(th: sm.Expr, p: Expr2) -> Expr2:
    c, s = sm.cos(th), sm.sin(th)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def _add(a: Expr2, b: Expr2, k: sm.Expr = sm.S.One) -> Expr2:
    return (a[0] + k * b[0], a[1] + k * b[1])


class _Builder:
    """Places every body from the tree; holds the parameter symbols as they are created."""

    def __init__(self, topo: Topology):
        self.topo = topo
        self.params: list[sm.Symbol] = []
        self.keys: list[tuple[str, ...]] = []
        t = me.dynamicsymbols._t
        self.t = t
        self.qi = [me.dynamicsymbols(n) for n in topo.q_ind]
        self.qd = [me.dynamicsymbols(n) for n in topo.q_dep]
        self.q = self.qi + self.qd
        self.ui = [me.dynamicsymbols("u_" + n) for n in topo.q_ind]
        self.ud = [me.dynamicsymbols("u_" + n) for n in topo.q_dep]
        self.u = self.ui + self.ud
        self.angle_of: dict[str, sm.Expr] = {}
        self.speed_of: dict[str, sm.Expr] = {}
        self.origin: dict[str, Expr2] = {}
        self.point_pos: dict[tuple[str, str], Expr2] = {}
        qd_by_name = dict(zip(topo.q_dep, self.qd, strict=True))
        ud_by_name = dict(zip(topo.q_dep, self.ud, strict=True))
        for b in topo.bodies:
            key = f"th_{b.name}" if b.kind == "rigid" else f"psi_{b.cylinder}"
            self.angle_of[b.name] = qd_by_name[key]
            self.speed_of[b.name] = ud_by_name[key]
        qi_by_name = dict(zip(topo.q_ind, self.qi, strict=True))
        ui_by_name = dict(zip(topo.q_ind, self.ui, strict=True))
        self.eta_of: dict[str, list] = {}  # a flexible body's elastic coordinates
        self.turns: dict[tuple[str, str], sm.Expr] = {}  # a section's rotation ψ·η
        self.eta_speed_of: dict[str, list] = {}
        for f in topo.flexible:
            names = [f"eta_{f.body}_{k}" for k in range(f.n_q)]
            self.eta_of[f.body] = [qi_by_name[n] for n in names]
            self.eta_speed_of[f.body] = [ui_by_name[n] for n in names]

    def sym(self, *key: str) -> sm.Symbol:
        s = sm.Symbol("p_" + "_".join(key))
        self.params.append(s)
        self.keys.append(key)
        return s

    def point(self, body: str, pt: str) -> Expr2:
        if (body, pt) not in self.point_pos:
            if body != GROUND:
                raise KeyError(f"{body}.{pt} used before its body is placed")
            self.point_pos[(body, pt)] = (self.sym("ground", pt, "x"), self.sym("ground", pt, "y"))
        return self.point_pos[(body, pt)]

    def place(self) -> None:
        topo = self.topo
        local: dict[tuple[str, str], Expr2] = {}
        for b in topo.bodies:
            if b.kind == "rigid":
                for pt in topo.points[b.name]:
                    local[(b.name, pt)] = (
                        self.sym("point", b.name, pt, "x"),
                        self.sym("point", b.name, pt, "y"),
                    )
                    if b.name in self.eta_of:  # the point moves with the member's sections
                        local[(b.name, pt)] = self.deflected(b.name, pt, local[(b.name, pt)])
        cyl_index = {c: i for i, c in enumerate(topo.cylinders)}
        for edge in topo.tree:
            parent_pos = self.point(edge.parent, edge.parent_point)
            if edge.node in cyl_index:
                c = edge.node
                length = self.qi[cyl_index[c]]
                psi = self.angle_of[f"{c}_barrel"]
                e = (sm.cos(psi), sm.sin(psi))
                if edge.node_point == "barrel":
                    a, b = parent_pos, _add(parent_pos, e, length)
                else:
                    b, a = parent_pos, _add(parent_pos, e, -length)
                self.point_pos[(f"{c}_barrel", PIN)] = a
                self.point_pos[(f"{c}_rod", PIN)] = b
                self.origin[f"{c}_barrel"] = a
                self.origin[f"{c}_rod"] = b
            else:
                name = edge.node
                th = self.angle_of[name]
                origin = _add(parent_pos, _rot(th, local[(name, edge.node_point)]), -1)
                self.origin[name] = origin
                for pt in topo.points[name]:
                    self.point_pos[(name, pt)] = _add(origin, _rot(th, local[(name, pt)]))

    def deflected(self, body: str, pt: str, rest: Expr2) -> Expr2:
        """A flexible body's point in its frame: rest position + S·η, S (2 × n_q) the point's
        displacement per elastic coordinate (parameters ``shape``; docs/flexible.md eq F3)."""
        eta = self.eta_of[body]
        return tuple(
            rest[a] + sum(self.sym("shape", body, pt, axis, str(k)) * e for k, e in enumerate(eta))
            for a, axis in enumerate(("x", "y"))
        )

    def section_angle(self, body: str, pt: str) -> sm.Expr:
        """The angle of a body's section at one of its points [rad]: its frame's, plus for a
        flexible body the section's rotation ψ·η there (parameters ``turn``)."""
        th = self.angle_of[body]
        if body not in self.eta_of:
            return th
        if (body, pt) not in self.turns:  # one parameter per section, however many stops
            self.turns[(body, pt)] = sum(
                self.sym("turn", body, pt, str(k)) * e for k, e in enumerate(self.eta_of[body])
            )
        return th + self.turns[(body, pt)]

    def particle_block(self, body: str, n: int) -> int:
        """The parameters of the ``n`` particles carrying a flexible body's member inertia
        (their common mass, then particle k's position rows P_k, at o + R(θ)·P_k·[1; η]; docs/
        flexible.md eq F5): created in one block, for the kernel that adds their inertia; its
        first index."""
        start = len(self.params)
        self.sym("particle_mass", body)
        for k in range(n):
            for axis in ("x", "y"):
                for j in range(1 + len(self.eta_of[body])):
                    self.sym("particle", body, str(k), axis, str(j))
        return start

    def in_frame(self, body: str, kind: str) -> Expr2:
        """A point of a flexible body linear in its elastic coordinates, o + R(θ)·C·[1; η]
        (parameters ``kind``: the member's mass centre, or the whole body's)."""
        eta = [sm.S.One, *self.eta_of[body]]
        local = tuple(
            sum(self.sym(kind, body, axis, str(j)) * e for j, e in enumerate(eta))
            for axis in ("x", "y")
        )
        return _add(self.origin[body], _rot(self.angle_of[body], local))

    def elastic_forces(self, body: str) -> list[sm.Expr]:
        """−K·(η + β·η') on a flexible body's elastic coordinates [N or N·m]: the reduced
        stiffness K (symmetric, parameters ``stiffness``) and stiffness-proportional damping
        β [s] (parameter ``damping``; docs/flexible.md eqs F4, F6)."""
        eta, rate = self.eta_of[body], self.eta_speed_of[body]
        n = len(eta)
        k = [[None] * n for _ in range(n)]
        for i in range(n):
            for j in range(i, n):
                k[i][j] = k[j][i] = self.sym("stiffness", body, str(i), str(j))
        beta = self.sym("damping", body)
        return [-sum(k[i][j] * (eta[j] + beta * rate[j]) for j in range(n)) for i in range(n)]

    def mass_centre(self, body) -> tuple[Expr2, sm.Symbol, sm.Symbol]:
        """Mass-centre position, mass and central inertia symbols of one body (of a flexible
        body: of the part its member's particles do not carry, parameters ``rest``)."""
        if body.name in self.eta_of:
            m, inertia = self.sym("rest_mass", body.name), self.sym("rest_inertia", body.name)
            cm = (self.sym("rest_cm", body.name, "x"), self.sym("rest_cm", body.name, "y"))
            pos = _add(self.origin[body.name], _rot(self.angle_of[body.name], cm))
        elif body.kind == "rigid":
            m, inertia = self.sym("mass", body.name), self.sym("inertia", body.name)
            cm = (self.sym("cm", body.name, "x"), self.sym("cm", body.name, "y"))
            pos = _add(self.origin[body.name], _rot(self.angle_of[body.name], cm))
        else:
            m, inertia = self.sym("mass", body.name), self.sym("inertia", body.name)
            d = self.sym("cg", body.name)
            psi = self.angle_of[body.name]
            sign = 1 if body.kind == "barrel" else -1
            pos = _add(self.origin[body.name], (sm.cos(psi), sm.sin(psi)), sign * d)
        return pos, m, inertia

    def velocity(self, r: Expr2) -> Expr2:
        return tuple(
            sum(sm.diff(ri, qk) * uk for qk, uk in zip(self.q, self.u, strict=True)) for ri in r
        )


def _pad_forces(bld: _Builder, ext, lam: sm.Symbol, N, material_point) -> list:
    """A stop block's pad force lam·n (n fixed in the carrier, parameters ``stop``) at the pad:
    + on the body's material point, − on the carrier's material point coinciding with it."""
    stop = ext.name.removeprefix("Fn_")
    n_local = (bld.sym("stop", stop, "nx"), bld.sym("stop", stop, "ny"))
    if ext.body in bld.eta_of or ext.other in bld.eta_of:
        return _flexible_pad_forces(bld, ext, lam, N, (stop, n_local))
    th_c = bld.angle_of[ext.other] if ext.other is not None else sm.S.Zero
    n = _rot(th_c, n_local)
    r = bld.point_pos[(ext.body, ext.point)]
    out = [(material_point(f"P_{stop}", r), lam * (n[0] * N.x + n[1] * N.y))]
    if ext.other is not None:
        o = bld.origin[ext.other]
        v_o = bld.velocity(o)
        w = bld.speed_of[ext.other]
        vel = (v_o[0] - w * (r[1] - o[1]), v_o[1] + w * (r[0] - o[0]))
        p = me.Point(f"C_{stop}")
        p.set_vel(N, vel[0] * N.x + vel[1] * N.y)
        out.append((p, -lam * (n[0] * N.x + n[1] * N.y)))
    return out


def _flexible_pad_forces(bld: _Builder, ext, lam: sm.Symbol, N, stop) -> list:
    """A stop block's pad force when its body or carrier is flexible: both sides turn with
    their member's section at the hinge H they share, θ̃ = θ + ψ_H·η (parameters ``turn``);
    the normal turns with the carrier's, a flexible body's pad is at H + R(θ̃_body)·(P − H)
    (parameters ``stop_arm``), and the carrier's point coinciding with it moves with the
    carrier's hinge section, v_H + ω̃ × (P − H) (loadcalc/mechanics/stop_geometry.py; docs/
    flexible.md eq F10). The two points then separate at (ω̃_body − ω̃_carrier) × (P − H), the
    rate of the penetration the contact law is written in."""
    name, n_local = stop
    hinge = next(
        (j.on_point, j.by_point) if j.on == ext.body else (j.by_point, j.on_point)
        for j in bld.topo.joints
        if {j.on, j.by} == {ext.body, ext.other or GROUND}
    )
    h = bld.point_pos[(ext.body, hinge[0])]
    if ext.body in bld.eta_of:
        arm = (bld.sym("stop_arm", name, "x"), bld.sym("stop_arm", name, "y"))
        r = _add(h, _rot(bld.section_angle(ext.body, hinge[0]), arm))
    else:
        r = bld.point_pos[(ext.body, ext.point)]
    th_c = bld.section_angle(ext.other, hinge[1]) if ext.other is not None else sm.S.Zero
    n = _rot(th_c, n_local)
    out = [(_material_point(bld, N, f"P_{name}", r), lam * (n[0] * N.x + n[1] * N.y))]
    if ext.other is not None:
        hc = bld.point_pos[(ext.other, hinge[1])]
        v_h = bld.velocity(hc)
        w = sum(sm.diff(th_c, qk) * uk for qk, uk in zip(bld.q, bld.u, strict=True))
        vel = (v_h[0] - w * (r[1] - hc[1]), v_h[1] + w * (r[0] - hc[0]))
        p = me.Point(f"C_{name}")
        p.set_vel(N, vel[0] * N.x + vel[1] * N.y)
        out.append((p, -lam * (n[0] * N.x + n[1] * N.y)))
    return out


def _material_point(bld: _Builder, N, name: str, r: Expr2) -> me.Point:
    """A point moving with the body whose position is ``r`` (velocity from r's derivative)."""
    p = me.Point(name)
    v = bld.velocity(r)
    p.set_vel(N, v[0] * N.x + v[1] * N.y)
    return p


class _RigidBodies(NamedTuple):
    bodies: list  # sympy RigidBody of every body (of a flexible one, the rest of its member)
    forces: list  # (point, force) of every body's weight (of a member's, at its centre)
    cm_pos: list  # the mass centres' positions (a flexible body's: of it all, with η)
    frames: dict  # each body's frame, by name


class _PlainSymbols(NamedTuple):
    q: list
    u: list
    udot: list
    plain: dict  # the functions of time and their derivatives → the plain symbols


def _rigid_bodies(bld: _Builder, topo: Topology, N, g) -> _RigidBodies:
    """Every body as a sympy RigidBody with its frame, and its weight."""
    bodies, forces = [], []
    cm_pos, frames = [], {}
    for b in topo.bodies:
        pos, m, inertia = bld.mass_centre(b)
        frame = me.ReferenceFrame(f"F_{b.name}")
        frame.orient_axis(N, N.z, bld.angle_of[b.name])
        frame.set_ang_vel(N, bld.speed_of[b.name] * N.z)
        frames[b.name] = frame
        cm = me.Point(f"cm_{b.name}")
        v = bld.velocity(pos)
        cm.set_vel(N, v[0] * N.x + v[1] * N.y)
        bodies.append(
            me.RigidBody(b.name, cm, frame, m, (me.outer(frame.z, frame.z) * inertia, cm))
        )
        forces.append((cm, -m * g * N.y))
        if b.name in bld.eta_of:  # the member's weight at its (moving) mass centre
            centre = _material_point(bld, N, f"mc_{b.name}", bld.in_frame(b.name, "member_centre"))
            forces.append((centre, -bld.sym("member_mass", b.name) * g * N.y))
            pos = bld.in_frame(b.name, "centre")  # the whole body's mass centre
        cm_pos.append(pos)
    return _RigidBodies(bodies, forces, cm_pos, frames)


def _cylinder_forces(bld: _Builder, topo: Topology, N, f_cyl) -> list:
    """Each cylinder's force along its axis, on the barrel's and the rod's pins (material
    points of the two bodies: a point along the stroke would do the wrong virtual work)."""
    forces = []
    for c, fc in zip(topo.cylinders, f_cyl, strict=True):
        a = bld.point_pos[(f"{c}_barrel", PIN)]
        b = bld.point_pos[(f"{c}_rod", PIN)]
        psi = bld.angle_of[f"{c}_barrel"]
        e = sm.cos(psi) * N.x + sm.sin(psi) * N.y
        forces.append((_material_point(bld, N, f"A_{c}", a), -fc * e))
        forces.append((_material_point(bld, N, f"B_{c}", b), fc * e))
    return forces


def _external_forces(bld: _Builder, topo: Topology, N, f_ext, frames) -> tuple[list, list]:
    """The external load channels (forces at points, moments, stop pads): (forces, the tool
    points' positions, one per x-force channel)."""
    forces, tool_pos = [], []
    for ext, lam in zip(topo.external_loads, f_ext, strict=True):
        if ext.kind == "mz":
            forces.append((frames[ext.body], lam * N.z))
            continue
        if ext.kind == "pad":
            forces += _pad_forces(
                bld, ext, lam, N, lambda name, r: _material_point(bld, N, name, r)
            )
            continue
        r = bld.point_pos[(ext.body, ext.point)]
        direction = N.x if ext.kind == "fx" else N.y
        forces.append((_material_point(bld, N, f"T_{ext.name}", r), lam * direction))
        if ext.kind == "fx":
            tool_pos.append(r)
    return forces, tool_pos


def _loop_closures(bld: _Builder, topo: Topology) -> sm.Matrix:
    """Φ(q): the two position closures of every cut joint ([W] eqs 11–14)."""
    closure = []
    for jn in topo.cut_joints:
        j = topo.joint(jn)
        ra, rb = bld.point(j.on, j.on_point), bld.point(j.by, j.by_point)
        closure += [ra[0] - rb[0], ra[1] - rb[1]]
    return sm.Matrix(closure)


class _KaneEquations(NamedTuple):
    mass_matrix: sm.Matrix  # o×o: Kane rows, then the differentiated constraints
    forcing: sm.Matrix  # o×1, with the elastic forces on the η rows
    X: sm.Matrix  # the placeholders of A_d⁻¹·A_i
    fr: sm.Matrix  # the generalised active forces (Kane rows): where the loads enter


def _kane(bld: _Builder, N, closure: sm.Matrix, bodies, forces) -> _KaneEquations:
    """KanesMethod with the dependent speeds' solve left as placeholder symbols X (filled
    numerically by an LU solve each call)."""
    t = bld.t
    vel_constraints = closure.jacobian(sm.Matrix(bld.q)) * sm.Matrix(bld.u)
    X = sm.Matrix(len(bld.qd), len(bld.qi), lambda i, j: sm.Symbol(f"X_{i}_{j}"))
    km = me.KanesMethod(
        N,
        q_ind=bld.qi,
        u_ind=bld.ui,
        kd_eqs=[qk.diff(t) - uk for qk, uk in zip(bld.q, bld.u, strict=True)],
        q_dependent=bld.qd,
        configuration_constraints=list(closure),
        u_dependent=bld.ud,
        velocity_constraints=list(vel_constraints),
        constraint_solver=lambda _a, _b: X,
    )
    fr, _ = km.kanes_equations(bodies, forces)
    forcing = km.forcing
    for body, eta in bld.eta_of.items():  # generalised forces acting on η alone
        for e, q_el in zip(bld.elastic_forces(body), eta, strict=True):
            row = bld.qi.index(q_el)
            forcing[row] = forcing[row] + e
    return _KaneEquations(km.mass_matrix, forcing, X, fr)


def _plain_symbols(bld: _Builder) -> _PlainSymbols:
    """q, u, u' as plain symbols, and the substitution of the functions of time by them."""
    t = bld.t
    qs = [sm.Symbol(str(f.func)) for f in bld.q]
    us = [sm.Symbol(str(f.func)) for f in bld.u]
    uds = [sm.Symbol("d" + str(f.func)) for f in bld.u]
    plain = dict(zip([f.diff(t) for f in bld.u], uds, strict=True))
    plain.update(zip(bld.u, us, strict=True))
    plain.update(zip(bld.q, qs, strict=True))
    return _PlainSymbols(qs, us, uds, plain)


def _accelerations(bld: _Builder, velocities) -> list:
    """The time derivative of each velocity pair through q' = u and u'."""
    t = bld.t
    out = []
    for v in velocities:
        acc = tuple(
            sum(sm.diff(vi, qk) * uk for qk, uk in zip(bld.q, bld.u, strict=True))
            + sum(sm.diff(vi, uk) * uk.diff(t) for uk in bld.u)
            for vi in v
        )
        out.append(acc)
    return out


def derive(topo: Topology) -> SymbolicModel:
    """Form the Kane equations of ``topo`` (seconds; never simplifies, see SOLVER_NOTES)."""
    bld = _Builder(topo)
    bld.place()
    N = me.ReferenceFrame("N")
    t = bld.t

    g = sm.Symbol("lam_gravity")
    f_cyl = [sm.Symbol(f"lam_F_{c}") for c in topo.cylinders]
    f_ext = [sm.Symbol(f"lam_{e.name}") for e in topo.external_loads]
    loads = [g, *f_cyl, *f_ext]

    rigid = _rigid_bodies(bld, topo, N, g)
    cm_pos = rigid.cm_pos
    forces = rigid.forces + _cylinder_forces(bld, topo, N, f_cyl)
    ext_forces, tool_pos = _external_forces(bld, topo, N, f_ext, rigid.frames)
    forces += ext_forces
    closure = _loop_closures(bld, topo)
    eqs = _kane(bld, N, closure, rigid.bodies, forces)
    mass_matrix, forcing, X = eqs.mass_matrix, eqs.forcing, eqs.X
    n_ind = len(bld.qi)
    sym = _plain_symbols(bld)
    qs, us, uds, plain = sym.q, sym.u, sym.udot, sym.plain

    def p(expr):
        return sm.sympify(expr).xreplace(plain)

    mass_matrix = mass_matrix.xreplace(plain)
    forcing = forcing.xreplace(plain)
    zero = dict.fromkeys(loads, 0)
    forcing_free = forcing.xreplace(zero)
    if topo.flexible:  # the loads enter through Fr alone: its Jacobian, much the smaller
        rows = eqs.fr.xreplace(plain).jacobian(loads)
        forcing_loads = rows.col_join(sm.zeros(forcing.shape[0] - rows.shape[0], len(loads)))
    else:
        forcing_loads = forcing.jacobian(loads)

    cm_vel = [bld.velocity(r) for r in cm_pos]
    cm_acc = _accelerations(bld, cm_vel)
    angles = [bld.angle_of[b.name] for b in topo.bodies]
    omegas = [bld.speed_of[b.name] for b in topo.bodies]
    alphas = [w.diff(t) for w in omegas]
    joint_pos = [bld.point(j.on, j.on_point) for j in topo.joints]
    tool_vel = [bld.velocity(r) for r in tool_pos]
    flex, wet_theta, frame = _frames(bld, topo)

    def p2(pairs):
        return [(p(a), p(b)) for a, b in pairs]

    return SymbolicModel(
        topology=topo,
        q_ind=qs[:n_ind],
        q_dep=qs[n_ind:],
        u_ind=us[:n_ind],
        u_dep=us[n_ind:],
        udot=uds,
        X=X,
        params=bld.params,
        param_keys=bld.keys,
        loads=loads,
        closure=closure.xreplace(plain),
        jac_dep=closure.jacobian(bld.qd).xreplace(plain),
        jac_ind=closure.jacobian(bld.qi).xreplace(plain),
        mass_matrix=mass_matrix,
        forcing_free=forcing_free,
        forcing_loads=forcing_loads,
        cm_pos=p2(cm_pos),
        cm_vel=p2(cm_vel),
        cm_acc=p2(cm_acc),
        angle=[p(a) for a in angles],
        omega=[p(w) for w in omegas],
        alpha=[p(a) for a in alphas],
        joint_pos=p2(joint_pos),
        tool_pos=p2(tool_pos),
        tool_vel=p2(tool_vel),
        flexible=flex,
        frame_jac=frame.jac.xreplace(plain),
        frame_acc=frame.acc.xreplace(plain),
        frame_pos=frame.pos.xreplace(plain),
        wet_theta=wet_theta,
        cm_x_jac=sm.Matrix([p(r[0]) for r in cm_pos]).jacobian(qs),
    )


class _Frames(NamedTuple):
    jac: sm.Matrix  # (2·n, n_q): ∂o/∂q of every frame origin o, two rows a body
    acc: sm.Matrix  # (2·n, 1): (∂(∂o/∂q·u)/∂q)·u, the origin's acceleration at u' = 0
    pos: sm.Matrix  # (2·n, 1): o


def _frames(bld: _Builder, topo: Topology):
    """The frames whose motion the kernels need: per flexible body its :class:`FlexibleFrame`,
    per wet body (topology.wet, the water loads) its angle's index in q, and of them all, in
    that order, the origin's position, velocity Jacobian ∂o/∂q and acceleration at u' = 0
    (:class:`_Frames`; two zero rows when there are none, never read)."""
    q, u = sm.Matrix(bld.q), sm.Matrix(bld.u)
    names = list(topo.q_ind) + list(topo.q_dep)
    frames, jac, acc, pos = [], [], [], []

    def frame_of(body: str) -> None:
        o = sm.Matrix(bld.origin[body])
        j = o.jacobian(q)
        pos.append(o)
        jac.append(j)
        acc.append((j * u).jacobian(q) * u)

    for info in topo.flexible:
        start = bld.particle_block(info.body, info.n_particles)
        frame_of(info.body)
        frames.append(
            FlexibleFrame(
                names.index(f"th_{info.body}"),
                names.index(f"eta_{info.body}_0"),
                info.n_q,
                start,
                info.n_particles,
            )
        )
    for body in topo.wet:
        frame_of(body)
    wet_theta = tuple(names.index(f"th_{b}") for b in topo.wet)
    if not jac:
        return (), (), _Frames(sm.zeros(2, len(bld.q)), sm.zeros(2, 1), sm.zeros(2, 1))
    stack = sm.Matrix.vstack
    return tuple(frames), wet_theta, _Frames(stack(*jac), stack(*acc), stack(*pos))
