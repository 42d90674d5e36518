"""Assembly of the linkage: poses at given cylinder lengths by continuation along a path
(each pose warm-starts the next, the step halved when Newton fails), a pose on the design
pose's assembly branch, the machine's named
poses, point positions and velocities, the constraint Jacobian's conditioning. Lengths in m,
angles in rad."""

from __future__ import annotations

import numpy as np

from loadcalc.config.machine import GROUND
from loadcalc.core.errors import AssemblyError
from loadcalc.numeric.model import NumericModel


def assemble_path(model: NumericModel, lengths: np.ndarray, q_start=None, max_halvings=8):
    """Poses q (n×n_q) along a path of cylinder lengths (n×n_ind) by continuation.

    Starts from ``q_start`` (default: the design pose assembled at its own lengths). Raises
    AssemblyError naming the first lengths that cannot be reached.
    """
    lengths = np.atleast_2d(np.asarray(lengths, dtype=float))
    q = model.assemble(*start_pose(model, q_start))
    out = np.empty((len(lengths), q.size))
    for k, target in enumerate(lengths):
        q = reach_lengths(model, q, target, max_halvings)
        out[k] = q
    return out


def assemble_on_design_branch(model: NumericModel, lengths) -> np.ndarray:
    """q at cylinder ``lengths`` [m] on the design pose's branch. Newton from the design pose;
    far from it (the dredge's bucket 13 m below the deck) Newton can converge on another
    assembly of the loops (a boom folded down, a four-bar crossed), which shows as the other
    sign of det(∂Φ/∂q_dep): the branches meet only where it vanishes. Then the pose is
    continued along the straight line of lengths from the design pose's (analysis.assembly),
    which stays on its branch. Raises AssemblyError when neither assembles. A flexible
    machine takes Newton's pose (its members' coordinates are not on the line)."""
    design = model.design_pose()
    try:
        direct = model.assemble(lengths)
    except AssemblyError:
        if model.n_el:
            raise
        direct = None
    if model.n_el or (direct is not None and _same_branch(model, direct, design)):
        return direct
    path = np.linspace(design[: model.n_cyl], np.asarray(lengths, float), 50)
    try:
        return assemble_path(model, path, q_start=design)[-1]
    except AssemblyError:
        if direct is None:
            raise
        return direct


def _same_branch(model: NumericModel, q: np.ndarray, design: np.ndarray) -> bool:
    """Is q on the design pose's assembly branch: the same sign of det(∂Φ/∂q_dep)?"""
    jd_q, jd_design = model.closure(q)[1], model.closure(design)[1]
    if jd_q.size == 0:  # an open chain: one assembly
        return True
    return np.sign(np.linalg.det(jd_q)) == np.sign(np.linalg.det(jd_design))


def start_pose(model: NumericModel, q_start):
    """(lengths, dependent-angle guess) to assemble a continuation's first pose from: q_start's,
    or the machine's design pose."""
    if q_start is None:
        q0 = model.design_pose()
    else:
        q0 = np.asarray(q_start, float)
    return q0[: model.n_cyl], q0[model.n_ind :]


def reach_lengths(model: NumericModel, q: np.ndarray, target: np.ndarray, max_halvings: int):
    """Continuation from pose q to cylinder lengths ``target`` (steps ≤ 2 cm, halved on
    failure); a flexible machine's members undeformed (η = 0) along it."""
    start = q[: model.n_cyl].copy()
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
            raise ValueError(
                f"pose '{spec}': unknown cylinder '{cname}' (cylinders: {', '.join(names)})"
            )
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
