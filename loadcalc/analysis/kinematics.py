"""Position, velocity and acceleration analysis over the stroke ranges (no dynamics).

Assembly follows a path of cylinder lengths by continuation (each pose warm-starts the next,
with the step halved when Newton fails); the workspace is a grid over every cylinder's stroke.
Lengths in m, angles in rad unless a name ends in ``_deg``.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from loadcalc.config.machine import GROUND
from loadcalc.core.errors import AssemblyError
from loadcalc.numeric.model import NumericModel

COND_LIMIT = 200.0  # largest acceptable condition number of ∂Φ/∂q_dep in the workspace


def assemble_path(model: NumericModel, lengths: np.ndarray, q_start=None, max_halvings=8):
    """Poses q (n×n_q) along a path of cylinder lengths (n×n_ind) by continuation.

    Starts from ``q_start`` (default: the design pose assembled at its own lengths). Raises
    AssemblyError naming the first lengths that cannot be reached.
    """
    lengths = np.atleast_2d(np.asarray(lengths, dtype=float))
    q = model.assemble(*_start(model, q_start))
    out = np.empty((len(lengths), q.size))
    for k, target in enumerate(lengths):
        q = _reach(model, q, target, max_halvings)
        out[k] = q
    return out


def _start(model: NumericModel, q_start):
    if q_start is None:
        q0 = model.design_pose()
    else:
        q0 = np.asarray(q_start, float)
    return q0[: model.n_ind], q0[model.n_ind :]


def _reach(model: NumericModel, q: np.ndarray, target: np.ndarray, max_halvings: int):
    """Continuation from pose q to cylinder lengths ``target`` (steps ≤ 2 cm, halved on failure)."""
    start = q[: model.n_ind].copy()
    n_steps = max(1, int(np.ceil(np.max(np.abs(target - start)) / 0.02)))
    s, ds = 0.0, 1.0 / n_steps
    halvings = 0
    while s < 1.0 - 1e-12:
        s_try = min(1.0, s + ds)
        try:
            q_new = model.assemble(start + s_try * (target - start), guess=q[model.n_ind :])
        except AssemblyError:
            halvings += 1
            if halvings > max_halvings:
                raise
            ds /= 2
            continue
        q, s = q_new, s_try
    return q


def condition_number(model: NumericModel, q) -> float:
    """Condition number of the dependent-coordinate constraint Jacobian ∂Φ/∂q_dep at q."""
    _, jd, _ = model.closure(q)
    return float(np.linalg.cond(jd))


def point_velocity(model: NumericModel, q, u, joint: str) -> np.ndarray:
    """Velocity [m/s] of a joint's point (as a point of its 'on' body) for speeds u."""
    topo = model.topology
    kin = model.body_kinematics(q, u, np.zeros_like(u))
    k = topo.joints.index(topo.joint(joint))
    i = [b.name for b in topo.bodies].index(topo.joints[k].on)
    r = kin.joint_pos[k] - kin.cm_pos[i]
    w = kin.omega[i]
    return kin.cm_vel[i] + w * np.array([-r[1], r[0]])


@dataclass(frozen=True)
class Workspace:
    """Loader workspace over the lift × tilt stroke grid (a machine with exactly two cylinders,
    the tool's lift and tilt); the same numbers as :func:`workspace_table`, as 2-D arrays."""

    lift_length: np.ndarray  # (n_lift,) [m]
    tilt_length: np.ndarray  # (n_tilt,) [m]
    hinge_height: np.ndarray  # (n_lift, n_tilt) bucket hinge-pin height [m]
    bucket_angle_deg: np.ndarray  # (n_lift, n_tilt) hinge→cutting-edge line to horizontal [deg]
    lift_advantage: np.ndarray  # vertical hinge-pin force per unit lift force, tilt held [-]
    tilt_advantage: np.ndarray  # vertical cutting-edge force per unit tilt force, lift held [-]
    condition: np.ndarray  # cond(∂Φ/∂q_dep) [-]


@dataclass(frozen=True)
class WorkspaceTable:
    """The workspace over the N-dimensional stroke grid, one row per grid point: the rows are
    the Cartesian product of the cylinders' stroke axes, the first cylinder (file order)
    varying slowest. Every row states the length of every cylinder."""

    cylinders: tuple[str, ...]
    axes: tuple[np.ndarray, ...]  # stroke axis of each cylinder [m]
    index: np.ndarray  # (rows, N) grid index of each cylinder's length [-]
    lengths: np.ndarray  # (rows, N) cylinder lengths [m]
    hinge: np.ndarray  # (rows, 2) tool hinge-joint position [m]
    tip: np.ndarray  # (rows, 2) cutting-edge (tip) position [m]
    tool_angle_deg: np.ndarray  # (rows,) hinge → cutting-edge line to the horizontal [deg]
    advantages: dict[str, np.ndarray]  # column → (rows,) mechanical advantage [-]
    condition: np.ndarray  # (rows,) cond(∂Φ/∂q_dep) [-]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(a) for a in self.axes)

    def grid(self, values: np.ndarray) -> np.ndarray:
        """A per-row column as an array over the grid, indexed [i_cyl0, i_cyl1, …]."""
        return np.asarray(values).reshape(self.shape + np.asarray(values).shape[1:])


def stroke_grid(model: NumericModel, n: int) -> list[np.ndarray]:
    """n evenly spaced lengths from length_min to length_max for every cylinder [m]."""
    return [np.linspace(c.length_min, c.length_max, n) for c in model.machine.cylinders.values()]


def grid_poses(model: NumericModel, axes: list[np.ndarray]):
    """Assemble every combination of ``axes`` lengths, snaking through the grid.

    Returns (poses dict index→q, failures list of length tuples). A point that cannot be reached
    from its neighbour is recorded and the snake restarts from the last good pose.
    """
    shape = tuple(len(a) for a in axes)
    order = _snake(shape)
    poses: dict[tuple[int, ...], np.ndarray] = {}
    failures: list[tuple[float, ...]] = []
    q = model.assemble(*_start(model, None))
    for idx in order:
        target = np.array([axes[d][i] for d, i in enumerate(idx)])
        try:
            q = _reach(model, q, target, max_halvings=6)
            poses[idx] = q
        except AssemblyError:
            failures.append(tuple(float(x) for x in target))
    return poses, failures


def _snake(shape: tuple[int, ...]) -> list[tuple[int, ...]]:
    """Boustrophedon order through a grid, so consecutive points are neighbours."""
    if len(shape) == 1:
        return [(i,) for i in range(shape[0])]
    inner = _snake(shape[1:])
    out = []
    for i in range(shape[0]):
        seq = inner if i % 2 == 0 else inner[::-1]
        out += [(i, *rest) for rest in seq]
    return out


def advantage_columns(model: NumericModel) -> list[tuple[str, str, str]]:
    """The mechanical advantages the workspace shows: (column, cylinder, kind) where defined.

    - ``lift MA`` for the tool's lift cylinder: vertical force at the hinge pin per unit
      cylinder force, the other cylinders held (kind "hinge_y");
    - ``tilt MA`` for its tilt cylinder: vertical force at the cutting edge (kind "edge_y");
    - ``<cylinder> tip MA`` for every other cylinder: the force at the cutting edge along its
      path per unit cylinder force, the others held (kind "edge"; a backhoe's digging-force
      ratio, SAE J1179's bucket and arm digging forces per unit cylinder force).
    All by virtual work: MA = 1/|velocity| of the point per unit cylinder rate."""
    tool = model.machine.tool
    roles = {}
    if tool is not None:
        if tool.lift_cylinder is not None:
            roles[tool.lift_cylinder] = ("lift MA", "hinge_y")
        if tool.tilt_cylinder is not None:
            roles[tool.tilt_cylinder] = ("tilt MA", "edge_y")
    out = []
    for c in model.machine.cylinders:
        label, kind = roles.get(c, (f"{c} tip MA", "edge"))
        out.append((label, c, kind))
    return out


def workspace_table(model: NumericModel, n: int = 5, axes=None) -> WorkspaceTable:
    """Hinge and tip positions, tool angle, mechanical advantages and conditioning at every
    point of the stroke grid (``n`` points per stroke, or the given ``axes``) [m, deg, -].

    Raises AssemblyError naming the first lengths where the linkage does not assemble."""
    tool = model.machine.tool
    if tool is None:
        raise ValueError("the machine has no tool section (hinge joint and cutting edge)")
    names = tuple(model.machine.cylinders)
    axes = stroke_grid(model, n) if axes is None else axes
    axes = tuple(np.asarray(a, float) for a in axes)
    poses, failures = grid_poses(model, list(axes))
    if failures:
        raise AssemblyError(f"linkage does not assemble at lengths {failures[0]} m")
    index = np.array(list(itertools.product(*(range(len(a)) for a in axes))), dtype=int)
    rows = len(index)
    lengths = np.column_stack([axes[d][index[:, d]] for d in range(len(axes))])
    hinge, tip = np.empty((rows, 2)), np.empty((rows, 2))
    angle, cond = np.empty(rows), np.empty(rows)
    columns = advantage_columns(model)
    adv = {label: np.empty(rows) for label, _, _ in columns}
    topo = model.topology
    k_hinge = topo.joints.index(topo.joint(tool.hinge_joint))
    for r, idx in enumerate(index):
        q = poses[tuple(idx)]
        kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
        hinge[r] = kin.joint_pos[k_hinge]
        tip[r] = kin.tool_pos[0]
        d = tip[r] - hinge[r]
        angle[r] = np.degrees(np.arctan2(d[1], d[0]))
        cond[r] = condition_number(model, q)
        for label, c, kind in columns:
            e = np.zeros(model.n_ind)
            e[names.index(c)] = 1.0
            u = model.speeds(q, e)
            if kind == "hinge_y":
                adv[label][r] = 1.0 / abs(point_velocity(model, q, u, tool.hinge_joint)[1])
            else:
                v = model.body_kinematics(q, u, np.zeros_like(u)).tool_vel[0]
                adv[label][r] = 1.0 / (abs(v[1]) if kind == "edge_y" else np.hypot(*v))
    return WorkspaceTable(names, axes, index, lengths, hinge, tip, angle, adv, cond)


def workspace(model: NumericModel, n: int = 7) -> Workspace:
    """The loader workspace (lift × tilt arrays) of a two-cylinder machine whose tool names its
    lift and tilt cylinders; for any other machine use :func:`workspace_table`."""
    tool = model.machine.tool
    if tool is None or tool.lift_cylinder is None or tool.tilt_cylinder is None:
        raise ValueError("the machine has no tool section with lift and tilt cylinders")
    names = list(model.machine.cylinders)
    if len(names) != 2:
        raise ValueError(
            f"the machine has {len(names)} cylinders: its workspace is N-dimensional "
            "(workspace_table), not lift × tilt"
        )
    ws = workspace_table(model, n)
    il, it = names.index(tool.lift_cylinder), names.index(tool.tilt_cylinder)

    def grid(values):
        return np.moveaxis(ws.grid(values), (il, it), (0, 1))

    return Workspace(
        ws.axes[il],
        ws.axes[it],
        grid(ws.hinge[:, 1]),
        grid(ws.tool_angle_deg),
        grid(ws.advantages["lift MA"]),
        grid(ws.advantages["tilt MA"]),
        grid(ws.condition),
    )


def check_workspace(model: NumericModel, n: int = 9, cond_limit: float = COND_LIMIT) -> list[str]:
    """Problems of the assembled linkage over the stroke grid, each as one sentence.

    Reports lengths where it does not assemble, where ∂Φ/∂q_dep is near singular
    (condition number above ``cond_limit``), and where its determinant changes sign between
    neighbouring grid points (the linkage passes a toggle or jumps assembly branch).
    """
    axes = stroke_grid(model, n)
    poses, failures = grid_poses(model, axes)
    names = list(model.machine.cylinders)

    def at(lengths) -> str:
        return ", ".join(f"{n} = {x:.3f} m" for n, x in zip(names, lengths, strict=True))

    problems = [f"does not assemble at {at(f)}" for f in failures[:3]]
    if len(failures) > 3:
        problems.append(f"... and at {len(failures) - 3} more grid points")
    worst, where = 0.0, None
    signs = {}
    for idx, q in poses.items():
        _, jd, _ = model.closure(q)
        c = float(np.linalg.cond(jd))
        signs[idx] = np.sign(np.linalg.det(jd))
        if c > worst:
            worst, where = c, q[: model.n_ind]
    if worst > cond_limit:
        problems.append(
            f"constraint Jacobian near singular: condition number {worst:.0f} > {cond_limit:.0f} "
            f"at {at(where)}"
        )
    for idx, s in signs.items():
        for d in range(len(axes)):
            nb = tuple(i + (1 if k == d else 0) for k, i in enumerate(idx))
            if nb in signs and signs[nb] != s:
                a = [axes[k][i] for k, i in enumerate(idx)]
                b = [axes[k][i] for k, i in enumerate(nb)]
                problems.append(f"passes a toggle (singular) position between {at(a)} and {at(b)}")
                return problems
    return problems


def all_point_positions(model: NumericModel, q) -> dict[tuple[str, str], np.ndarray]:
    """Ground-frame position [m] of every named point of every body (for drawing)."""
    m = model.machine
    kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
    topo = model.topology
    out: dict[tuple[str, str], np.ndarray] = {
        (GROUND, p): np.asarray(xy, float) for p, xy in m.ground.points.items()
    }
    for k, j in enumerate(topo.joints):
        out[(j.on, j.on_point)] = kin.joint_pos[k]
    for i, b in enumerate(topo.bodies):
        if b.kind != "rigid":
            continue
        body = m.bodies[b.name]
        # body-frame origin from the mass centre: r_o = c − R·cm_local
        th = kin.angle[i]
        rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        origin = kin.cm_pos[i] - rot @ np.asarray(body.mass_centre)
        for p, xy in body.points.items():
            out[(b.name, p)] = origin + rot @ np.asarray(xy)
    return out


# ---- named poses -------------------------------------------------------------------------------

DESIGN = "design"


def named_poses(machine) -> dict[str, np.ndarray]:
    """The machine's poses, name → cylinder lengths (file order) [m]: the file's ``poses`` if
    it declares any (a backhoe: reach, digging, curled), else derived from the strokes:
    every cylinder retracted, at mid stroke, extended."""
    names = list(machine.cylinders)
    if machine.poses:
        return {p: np.array([lengths[c] for c in names]) for p, lengths in machine.poses.items()}
    lo = np.array([c.length_min for c in machine.cylinders.values()])
    hi = np.array([c.length_max for c in machine.cylinders.values()])
    return {"retracted": lo, "mid_stroke": 0.5 * (lo + hi), "extended": hi}


def resolve_pose(model: NumericModel, spec: str | None = None) -> tuple[str, np.ndarray]:
    """(name, lengths [m]) of a pose given by name (a named pose, or ``design``: the file's
    coordinates), or as ``cyl=L,cyl=L`` (cylinders not named keep their design length).
    The default is the pose ``digging`` when the machine names one, else the design pose.
    Raises ValueError naming the choices."""
    poses = named_poses(model.machine)
    design = model.design_pose()[: model.n_ind]
    if spec is None:
        spec = "digging" if "digging" in poses else DESIGN
    if spec == DESIGN:
        return DESIGN, design
    if spec in poses:
        return spec, poses[spec]
    if "=" not in spec:
        choices = ", ".join([*poses, DESIGN])
        raise ValueError(f"unknown pose '{spec}': choose {choices}, or give cyl=L,cyl=L [m]")
    names = list(model.machine.cylinders)
    lengths = design.copy()
    for item in spec.split(","):
        cname, _, value = item.partition("=")
        cname = cname.strip()
        if cname not in names:
            raise ValueError(f"pose '{spec}': unknown cylinder '{cname}' (cylinders: "
                             f"{', '.join(names)})")  # fmt: skip
        try:
            lengths[names.index(cname)] = float(value)
        except ValueError:
            raise ValueError(f"pose '{spec}': '{value}' is not a length [m]") from None
    for cname, x in zip(names, lengths, strict=True):
        cyl = model.machine.cylinders[cname]
        if not cyl.length_min <= x <= cyl.length_max:
            raise ValueError(
                f"pose '{spec}': {cname} {x} m is outside its stroke "
                f"{cyl.length_min}…{cyl.length_max} m"
            )
    return spec, lengths


def assemble_pose(model: NumericModel, lengths) -> np.ndarray:
    """The assembled pose q at cylinder ``lengths`` [m], by continuation from the design pose."""
    return assemble_path(model, np.asarray(lengths, float))[0]


# ---- reach envelope ----------------------------------------------------------------------------


@dataclass(frozen=True)
class ReachEnvelope:
    """The tool tip over the stroke box: its positions on the box's 2-faces (two cylinders
    over their strokes, the others at an end) and the outer boundary of their image."""

    faces: tuple[np.ndarray, ...]  # per 2-face: (m, m, 2) tip positions [m]
    outline: np.ndarray  # (k, 2) closed outer boundary [m]
    resolution: float  # pixel of the rasterised union the outline is traced on [m]


def stroke_faces(model: NumericModel, m: int) -> list[list[np.ndarray]]:
    """The 2-faces of the stroke box as stroke axes: two cylinders over m points of their
    strokes, every other cylinder at one end (one face per choice). One cylinder: its stroke."""
    cyl = list(model.machine.cylinders.values())
    full = [np.linspace(c.length_min, c.length_max, m) for c in cyl]
    ends = [np.array([c.length_min, c.length_max]) for c in cyl]
    n = len(cyl)
    if n < 2:
        return [full]
    faces = []
    for pair in itertools.combinations(range(n), 2):
        others = [d for d in range(n) if d not in pair]
        for pick in itertools.product(*(range(2) for _ in others)):
            axes = [full[d] for d in range(n)]
            for d, k in zip(others, pick, strict=True):
                axes[d] = ends[d][k : k + 1]
            faces.append(axes)
    return faces


def reach_envelope(model: NumericModel, m: int = 25, pixels: int = 700) -> ReachEnvelope:
    """Tip positions on every 2-face of the stroke box and the outer boundary of their union.

    Where the tip's Jacobian ∂(x, y)/∂L has rank 2 an interior point of the box maps to an
    interior point of the reach, so the boundary of the reach lies in the image of the faces;
    the reach need not be convex (a convex hull would claim unreachable ground). The faces'
    images are triangulated, rasterised on ``pixels`` cells across the larger extent and the
    boundary of the union traced (contourpy): the outline is good to about one cell."""
    faces = []
    for axes in stroke_faces(model, m):
        poses, failures = grid_poses(model, axes)
        if failures:
            raise AssemblyError(f"linkage does not assemble at lengths {failures[0]} m")
        shape = tuple(len(a) for a in axes)
        tips = np.empty((*shape, 2))
        for idx, q in poses.items():
            tips[idx] = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q)).tool_pos[0]
        faces.append(tips.reshape(-1 if len(axes) == 1 else m, m if len(axes) > 1 else 1, 2))
    outline, h = _outline(faces, pixels)
    return ReachEnvelope(tuple(faces), outline, h)


def _outline(faces: list[np.ndarray], pixels: int) -> tuple[np.ndarray, float]:
    import contourpy

    pts = np.concatenate([f.reshape(-1, 2) for f in faces])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    h = float(np.max(hi - lo)) / pixels
    lo = lo - 3 * h
    nx, ny = (np.ceil((hi - lo) / h).astype(int) + 4).tolist()
    xs, ys = lo[0] + h * np.arange(nx), lo[1] + h * np.arange(ny)
    mask = np.zeros((ny, nx))
    tris = []
    for f in faces:
        if f.shape[1] == 1:  # a curve (one cylinder): its polyline, one cell thick
            tris += [np.array([a, b, b]) for a, b in zip(f[:-1, 0], f[1:, 0], strict=True)]
            continue
        for i in range(f.shape[0] - 1):
            for j in range(f.shape[1] - 1):
                a, b, c, d = f[i, j], f[i + 1, j], f[i + 1, j + 1], f[i, j + 1]
                tris += [np.array([a, b, c]), np.array([a, c, d])]
    for t in tris:
        i0, j0 = np.floor((t.min(axis=0) - lo) / h).astype(int) - 1
        i1, j1 = np.ceil((t.max(axis=0) - lo) / h).astype(int) + 1
        gx, gy = np.meshgrid(xs[i0:i1], ys[j0:j1])
        mask[j0:j1, i0:i1] = np.maximum(mask[j0:j1, i0:i1], _inside(t, gx, gy, h))
    lines = contourpy.contour_generator(xs, ys, mask).lines(0.5)
    outline = max(lines, key=len)
    return outline, h


def _inside(t: np.ndarray, gx: np.ndarray, gy: np.ndarray, h: float) -> np.ndarray:
    """1 where a cell centre lies in triangle t or within half a cell of it, else 0."""
    (x0, y0), (x1, y1), (x2, y2) = t
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if abs(area) < 1e-300:
        near = np.zeros_like(gx)
        for p, r in ((t[0], t[1]), (t[1], t[2])):
            near = np.maximum(near, _near_segment(p, r, gx, gy, h))
        return near
    w0 = ((x1 - gx) * (y2 - gy) - (x2 - gx) * (y1 - gy)) / area
    w1 = ((x2 - gx) * (y0 - gy) - (x0 - gx) * (y2 - gy)) / area
    w2 = 1.0 - w0 - w1
    tol = 0.5 * h / max(np.sqrt(abs(area)), h)
    return ((w0 >= -tol) & (w1 >= -tol) & (w2 >= -tol)).astype(float)


def _near_segment(p, r, gx, gy, h):
    d = r - p
    s = np.clip(((gx - p[0]) * d[0] + (gy - p[1]) * d[1]) / max(d @ d, 1e-300), 0.0, 1.0)
    dist = np.hypot(gx - p[0] - s * d[0], gy - p[1] - s * d[1])
    return (dist <= 0.75 * h).astype(float)


# ---- hydraulic stiffness and the clamped linkage's modes ([H] eqs 11–13) ----------------------


@dataclass(frozen=True)
class CylinderStiffness:
    """Closed-valve oil-column stiffness of one cylinder (its ``count`` in parallel)."""

    cylinder: str
    function: str
    area_piston: float  # A_p [m²]
    area_rod: float  # A_r [m²]
    volume_piston: float  # V_p at the pose, dead and hose volume included [m³]
    volume_rod: float  # V_r [m³]
    k_piston: float  # β·A_p²/V_p [N/m]
    k_rod: float  # β·A_r²/V_r [N/m]

    @property
    def k(self) -> float:
        """K = β·(A_p²/V_p + A_r²/V_r) [N/m], the two chambers in parallel."""
        return self.k_piston + self.k_rod


def hydraulic_stiffness(model: NumericModel, lengths) -> list[CylinderStiffness]:
    """[H] eqs (11)–(13) per cylinder at cylinder ``lengths`` [m]: the chamber volumes are the
    solver's (loadcalc/hydraulics/chamber.py: stroke × area + dead volume, hoses included).
    Needs a hydraulics section with a function for every cylinder (ValueError)."""
    from loadcalc.physics.hydraulics.chamber import (
        chamber_stiffness,
        piston_area,
        piston_volume,
        rod_side_area,
        rod_volume,
    )

    hyd = model.machine.hydraulics
    if hyd is None:
        raise ValueError("the machine has no hydraulics section (chamber volumes, bulk modulus)")
    by_cylinder = {f.cylinder: (name, f) for name, f in hyd.functions.items()}
    out = []
    for (cname, cyl), length in zip(model.machine.cylinders.items(), lengths, strict=True):
        if cname not in by_cylinder:
            raise ValueError(f"cylinder '{cname}' has no hydraulic function (no chamber volumes)")
        fname, f = by_cylinder[cname]
        a_p = piston_area(cyl.bore) * cyl.count
        a_r = rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count
        stroke, full = float(length) - cyl.length_min, cyl.length_max - cyl.length_min
        v_p = piston_volume(stroke, a_p, f.dead_volume_piston)
        v_r = rod_volume(stroke, full, a_r, f.dead_volume_rod)
        k_p = chamber_stiffness(hyd.bulk_modulus, a_p, v_p)
        k_r = chamber_stiffness(hyd.bulk_modulus, a_r, v_r)
        out.append(CylinderStiffness(cname, fname, a_p, a_r, v_p, v_r, k_p, k_r))
    return out


def speed_basis(model: NumericModel, q) -> np.ndarray:
    """T = ∂u/∂u_ind (o×p): all generalised speeds per unit rate of each cylinder."""
    eye = np.eye(model.n_ind)
    return np.column_stack([model.speeds(q, e) for e in eye])


def reduced_mass_matrix(model: NumericModel, q) -> np.ndarray:
    """The mass matrix in the cylinder lengths (the engine's independent coordinates) [kg]:
    Kane's dynamical rows (p×o, the constrained partial velocities) times T = ∂u/∂u_ind,
    symmetrised (it is symmetric to round-off)."""
    q = np.asarray(q, float)
    mm, _, _ = model.mass_forcing(q, np.zeros(q.size))
    m = mm[: model.n_ind] @ speed_basis(model, q)
    return 0.5 * (m + m.T)


def tip_per_length(model: NumericModel, q) -> np.ndarray:
    """∂(x, y)_tip/∂L (2×p) [m/m]: the tool tip's velocity per unit rate of each cylinder."""
    t = speed_basis(model, q)
    zero = np.zeros(t.shape[0])
    return np.column_stack(
        [model.body_kinematics(q, t[:, k], zero).tool_vel[0] for k in range(t.shape[1])]
    )


@dataclass(frozen=True)
class ClampedModes:
    """Linearised free vibration of the linkage with every valve closed: M·δL'' + K·δL = 0."""

    frequency_hz: np.ndarray  # (p,) ascending [Hz]
    shapes: np.ndarray  # (p, p) column k: cylinder-length ratios of mode k, largest |·| = 1 [-]
    tip: np.ndarray  # (2, p) tip motion per unit of the normalised mode shape [m/m]
    mass: np.ndarray  # (p, p) reduced mass matrix [kg]
    stiffness: np.ndarray  # (p, p) K: the oil columns' (diagonal), plus gravity's if asked [N/m]
    vectors: np.ndarray  # (p, p) mass-normalised eigenvectors (φᵀ·M·φ = I) [1/√kg]


def gravity_stiffness(model: NumericModel, q, step: float = 1e-5) -> np.ndarray:
    """∂²V/∂L² (p×p) [N/m]: the change of gravity's generalised force on the cylinder lengths
    with the pose, −∂Q_g/∂L, by central differences (``step`` [m]) over assembled poses,
    symmetrised. Of order m·g·(lever ratio)²/L: ~1 % of the oil columns' K on a dredge."""
    q = np.asarray(q, float)
    lengths = q[: model.n_ind]
    g = model.machine.gravity
    out = np.empty((model.n_ind, model.n_ind))
    for j in range(model.n_ind):
        e = np.zeros(model.n_ind)
        e[j] = step
        qa = assemble_path(model, lengths + e, q_start=q)[0]
        qb = assemble_path(model, lengths - e, q_start=q)[0]
        qg_a = model.generalised_forces(qa)["gravity"] * g
        qg_b = model.generalised_forces(qb)["gravity"] * g
        out[:, j] = -(qg_a - qg_b) / (2.0 * step)
    return 0.5 * (out + out.T)


def clamped_modes(model: NumericModel, q, stiffness=None, gravity: bool = True) -> ClampedModes:
    """Natural frequencies and mode shapes of the hydraulically clamped linkage at pose q:
    the generalized eigenproblem K·φ = ω²·M·φ (scipy.linalg.eigh) with M the mass matrix
    reduced to the cylinder lengths and K = diag(β·(A_p²/V_p + A_r²/V_r)) ([H] eq 13), plus,
    with ``gravity``, gravity's stiffness ∂²V/∂L² (:func:`gravity_stiffness`; [H]'s springs
    alone with ``gravity=False``). Linear about a static equilibrium at q: the seal friction
    and the port reliefs are left out (closed valves, small motion)."""
    from scipy.linalg import eigh

    q = np.asarray(q, float)
    if stiffness is None:
        stiffness = [s.k for s in hydraulic_stiffness(model, q[: model.n_ind])]
    k = np.diag(np.asarray(stiffness, float))
    if gravity:
        k = k + gravity_stiffness(model, q)
    m = reduced_mass_matrix(model, q)
    w2, vec = eigh(k, m)
    shapes = vec / vec[np.argmax(np.abs(vec), axis=0), np.arange(vec.shape[1])]
    return ClampedModes(
        frequency_hz=np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi),
        shapes=shapes,
        tip=tip_per_length(model, q) @ shapes,
        mass=m,
        stiffness=k,
        vectors=vec,
    )
