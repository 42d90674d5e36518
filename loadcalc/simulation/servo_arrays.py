"""A servo operator (config.operator.Servo) packed as the kernels take it
(loadcalc.numeric.kernel_args.Servo, evaluated by loadcalc.numeric.kernels.servo): per cylinder
its stiffness, damping, the force F₀ holding the initial pose, and the reference length and
rate against time — constant (hold), or along the tool path by inverse kinematics.

The path ([H] case 1 and 2: the tip follows a prescribed digging path): the cutting edge moves
on straight segments from where it is at t = 0 through the way-points at the path's speed,
the tool body's angle turning linearly with the distance travelled. At every sample of the
reference table the cylinder lengths putting the edge there at that angle are solved on the
engine's own kinematics (loadcalc.analysis.tool_motion.inverse_lengths); the rates are their time
derivative along the table. SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.tool_motion import UnreachableError, inverse_lengths, tool_pose
from loadcalc.config.operator import Servo as ServoSpec
from loadcalc.config.operator import ServoPath
from loadcalc.numeric.kernel_args import Servo
from loadcalc.numeric.model import NumericModel


@dataclass(frozen=True)
class PathReference:
    """The tool path in time: edge position and tool angle at the reference samples."""

    time: np.ndarray  # (m,) [s]
    edge: np.ndarray  # (m, 2) cutting-edge position, ground frame [m]
    angle: np.ndarray  # (m,) tool-body angle [rad]


def path_reference(path: ServoPath, edge0, angle0: float, duration: float, dt: float):
    """Where the edge should be, and at what tool angle, every ``dt`` from 0 to ``duration``:
    at rest until ``path.start``, then along the segments at ``path.speed``, then held."""
    edge0 = np.asarray(edge0, float)
    way = np.asarray(path.points, float) + (edge0 if path.relative else 0.0)
    pts = np.vstack([edge0[None, :], way])
    if path.tool_angle_deg is None:
        angles = np.full(len(pts), angle0)
    else:
        turn = np.radians(path.tool_angle_deg) + (angle0 if path.relative else 0.0)
        angles = np.concatenate([[angle0], turn])
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    times = np.arange(0.0, duration + 0.5 * dt, dt)
    s = np.clip((times - path.start) * path.speed, 0.0, arc[-1])
    edge = np.column_stack([np.interp(s, arc, pts[:, 0]), np.interp(s, arc, pts[:, 1])])
    return PathReference(times, edge, np.interp(s, arc, angles))


def servo_arrays(
    model: NumericModel, spec: ServoSpec, q0: np.ndarray, f0: np.ndarray, duration: float
) -> tuple[Servo, PathReference | None]:
    """The kernels' Servo for a run from pose q0 held by forces f0 [N], and the path reference
    (None when the servo holds the initial lengths)."""
    names = model.topology.cylinders
    n = len(names)
    k = np.array([spec.cylinders[c].stiffness for c in names])
    c = np.array([spec.cylinders[c].damping for c in names])
    lengths0 = q0[:n].copy()
    if spec.path is None:
        t = np.zeros((n, 1))
        return Servo(
            1, k, c, np.asarray(f0, float), t, lengths0[:, None], t, np.ones(n, dtype=np.int64)
        ), None
    if n == 2 and spec.path.tool_angle_deg is not None:
        raise UnreachableError(
            "servo.path.tool_angle_deg: two cylinders set the edge only; the tool's angle "
            "follows (leave it out)"
        )
    if model.n_el:  # the path and its lengths are the rigid kinematics' (members undeformed)
        q0 = model.assemble(lengths0, q0[model.n_ind :])
    edge0, angle0 = tool_pose(model, q0)
    ref = path_reference(spec.path, edge0, angle0, duration, spec.sample_interval)
    lengths = np.empty((ref.time.size, n))
    guess = q0
    for i in range(ref.time.size):
        try:
            guess = inverse_lengths(model, ref.edge[i], ref.angle[i], guess)
        except UnreachableError as exc:
            raise UnreachableError(f"servo.path: at t = {ref.time[i]:.3f} s the {exc}") from None
        lengths[i] = guess[:n]
    rate = np.gradient(lengths, ref.time, axis=0)
    m = ref.time.size
    time = np.tile(ref.time, (n, 1))
    servo = Servo(
        1,
        k,
        c,
        np.asarray(f0, float),
        time,
        lengths.T.copy(),
        rate.T.copy(),
        np.full(n, m, dtype=np.int64),
    )
    return servo, ref
