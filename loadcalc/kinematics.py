"""Position, velocity and acceleration analysis over the stroke ranges (no dynamics).

Assembly follows a path of cylinder lengths by continuation (each pose warm-starts the next,
with the step halved when Newton fails); the workspace is a grid over every cylinder's stroke.
Lengths in m, angles in rad unless a name ends in ``_deg``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.config.machine import GROUND
from loadcalc.errors import AssemblyError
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
    """Loader workspace over the lift × tilt stroke grid (loaders with a ``tool`` section)."""

    lift_length: np.ndarray  # (n_lift,) [m]
    tilt_length: np.ndarray  # (n_tilt,) [m]
    hinge_height: np.ndarray  # (n_lift, n_tilt) bucket hinge-pin height [m]
    bucket_angle_deg: np.ndarray  # (n_lift, n_tilt) hinge→cutting-edge line to horizontal [deg]
    lift_advantage: np.ndarray  # vertical hinge-pin force per unit lift force, tilt held [-]
    tilt_advantage: np.ndarray  # vertical cutting-edge force per unit tilt force, lift held [-]
    condition: np.ndarray  # cond(∂Φ/∂q_dep) [-]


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


def workspace(model: NumericModel, n: int = 7) -> Workspace:
    """Hinge height, bucket angle, mechanical advantages and conditioning over the stroke grid."""
    tool = model.machine.tool
    if tool is None or tool.lift_cylinder is None or tool.tilt_cylinder is None:
        raise ValueError("the machine has no tool section with lift and tilt cylinders")
    names = list(model.machine.cylinders)
    il, it = names.index(tool.lift_cylinder), names.index(tool.tilt_cylinder)
    axes = stroke_grid(model, n)
    poses, failures = grid_poses(model, axes)
    if failures:
        raise AssemblyError(f"linkage does not assemble at lengths {failures[0]} m")
    shape = (n, n)
    out = {k: np.full(shape, np.nan) for k in ("h", "a", "ml", "mt", "c")}
    topo = model.topology
    hinge = topo.joints.index(topo.joint(tool.hinge_joint))
    for idx, q in poses.items():
        key = (idx[il], idx[it])
        kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
        out["h"][key] = kin.joint_pos[hinge, 1]
        d = kin.tool_pos[0] - kin.joint_pos[hinge]
        out["a"][key] = np.degrees(np.arctan2(d[1], d[0]))
        e_lift = np.zeros(model.n_ind)
        e_lift[il] = 1.0
        e_tilt = np.zeros(model.n_ind)
        e_tilt[it] = 1.0
        v_hinge = point_velocity(model, q, model.speeds(q, e_lift), tool.hinge_joint)
        u_t = model.speeds(q, e_tilt)
        v_edge = model.body_kinematics(q, u_t, np.zeros_like(u_t)).tool_vel[0]
        out["ml"][key] = 1.0 / abs(v_hinge[1])
        out["mt"][key] = 1.0 / abs(v_edge[1])
        out["c"][key] = condition_number(model, q)
    return Workspace(axes[il], axes[it], out["h"], out["a"], out["ml"], out["mt"], out["c"])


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
