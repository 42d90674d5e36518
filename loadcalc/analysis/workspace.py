"""The workspace: a grid over every cylinder's stroke, assembled by continuation through it;
the workspace table (hinge and edge positions, tool angle, mechanical advantages by virtual
work, conditioning) and the validation of assembly and conditioning over the strokes.
Lengths in m, angles in rad unless a name ends in ``_deg``."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.assembly import condition_number, point_velocity, reach_lengths, start_pose
from loadcalc.core.errors import AssemblyError
from loadcalc.numeric.model import NumericModel

COND_LIMIT = 200.0  # largest acceptable condition number of ∂Φ/∂q_dep in the workspace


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
    q = model.assemble(*start_pose(model, None))
    for idx in order:
        target = np.array([axes[d][i] for d, i in enumerate(idx)])
        try:
            q = reach_lengths(model, q, target, max_halvings=6)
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

    problems = []
    if failures:  # one line: the first three poses that do not, and how many in all
        listed = "; ".join(at(f) for f in failures[:3])
        more = " …" if len(failures) > 3 else ""
        total = len(poses) + len(failures)
        problems.append(
            f"does not assemble at {listed}{more} ({len(failures)} of the {total} grid points)"
        )
    worst, where = 0.0, None
    signs = {}
    for idx, q in poses.items():
        _, jd, _ = model.closure(q)
        c = float(np.linalg.cond(jd))
        signs[idx] = np.sign(np.linalg.det(jd))
        if c > worst:
            worst, where = c, q[: model.n_cyl]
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
