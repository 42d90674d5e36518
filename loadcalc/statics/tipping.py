"""Static tipping load, rated operating capacity and hydraulic lift capacity of a straight
(non-articulated) loader (ISO 14397-1 / ISO 8313 style, as read in docs/loadcases.md).

Static tipping load: the vertical load W at the payload centre (``tool.payload_centre``, the
load's centre of gravity in the bucket) that brings the rear axle's reaction to zero. With the
front wheels' ground contact x_f the tipping line, the moment balance of the whole machine about
it (loadcalc.statics.support) — gravity on the chassis (``vehicle.mass`` at ``vehicle.mass_centre``)
and on every linkage body (the engine's mass centres at the pose), the load — gives, at
R_rear = 0,

    W·(x_W − x_f) = Σ_i m_i·g·(x_f − x_i).

The pin and cylinder forces are internal to the machine and drop out. Pose (``tipping_pose``):
the boom pivot–hinge line horizontal (the hinge pin at the boom pivot's height, the bucket's
largest forward reach) and the bucket rolled back fully.

Rated operating capacity: 50 % of the static tipping load (ISO 14397-1 for wheel loaders with a
bucket takes 50 % of the *full-turn* tipping load; the machine here is straight, so this value
is an upper bound of the full-turn one).

Hydraulic lift capacity: at each lift length of a grid of the stroke, the bucket rolled back
fully, the largest vertical load at the payload centre for which the lift cylinder reaches its
relief (:func:`loadcalc.statics.breakout.relief_pressure`) with the tilt cylinder held within its
port relief; statics are linear in the load, as in :mod:`loadcalc.statics.breakout`. The lift
capacity is the smallest over the grid.

Units: m, kg, N, Pa. Pure: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.core.errors import AssemblyError
from loadcalc.numeric.model import NumericModel
from loadcalc.statics.breakout import loader_tool, port_limit, relief_pressure
from loadcalc.statics.equilibrium import (
    StaticsError,
    StaticState,
    chamber_force,
    point_load,
    pressed_stops,
    static_state,
)
from loadcalc.statics.support import axle_reactions

ROC_FRACTION = 0.5  # ISO 14397-1, wheel loaders with a bucket: 50 % of the tipping load


@dataclass(frozen=True)
class Tipping:
    """The static tipping load at a pose and the moments it balances."""

    load: float  # W, tipping load as a mass [kg]
    force: float  # W·g [N]
    rated_operating_capacity: float  # ROC_FRACTION · load [kg] (straight machine: upper bound)
    lengths: dict[str, float]  # the pose: every cylinder's pin-to-pin length [m]
    payload: np.ndarray  # payload centre, ground frame [m]
    front_axle: np.ndarray  # tipping line (front wheels' ground contact) [m]
    restoring: float  # Σ m_i·g·(x_f − x_i) over chassis and linkage [N·m]
    linkage_mass: float  # Σ of the linkage's bodies and cylinder parts [kg]
    rear_reaction: float  # rear axle's reaction without load [N]
    front_reaction: float  # front axle's reaction without load [N]


@dataclass(frozen=True)
class LiftPoint:
    """The hydraulic lift capacity at one lift length, bucket rolled back fully."""

    lift_length: float  # [m]
    tilt_length: float  # [m]
    load: float  # W, largest load as a mass [kg]
    force: float  # W·g [N]
    limit: str  # "lift" (its relief) or "tilt" (its port relief cracks first)
    lift_limit: float  # load at which the lift reaches its relief [N]
    tilt_limit: float | None  # load at which the tilt's port relief cracks [N]; None: never
    payload: np.ndarray  # payload centre [m]


@dataclass(frozen=True)
class LiftCapacity:
    """The hydraulic lift capacity over the lift range: the smallest of the grid."""

    load: float  # [kg]
    force: float  # [N]
    at: LiftPoint  # the grid point that limits it
    points: tuple[LiftPoint, ...]  # every grid point, lift length ascending
    pressure: float  # lift relief pressure [Pa]
    state: StaticState  # at ``at``, under ``force``: cylinder forces, pressures, pin forces


def _vehicle(model: NumericModel):
    v = model.machine.vehicle
    if v is None or v.front_axle is None:
        raise StaticsError("tipping load needs vehicle.front_axle, rear_axle, mass_centre and mass")
    return v


def _payload(model: NumericModel, q: np.ndarray) -> np.ndarray:
    zero = np.zeros(q.size)
    return model.body_kinematics(q, zero, zero).tool_pos[1].copy()  # edge, then payload


def _lengths(model: NumericModel, q: np.ndarray) -> dict[str, float]:
    return dict(zip(model.topology.cylinders, map(float, q[: model.n_ind]), strict=True))


def tipping_load(model: NumericModel, q) -> Tipping:
    """The static tipping load at pose q: W·(x_W − x_f) = Σ m_i·(x_f − x_i) [kg·m]."""
    v = _vehicle(model)
    q = np.asarray(q, float)
    zero = np.zeros(q.size)
    cm = model.body_kinematics(q, zero, zero).cm_pos
    mass, _ = body_mass_properties(model)
    g = model.machine.gravity
    x_f, x_r = v.front_axle[0], v.rear_axle[0]
    point = _payload(model, q)
    unloaded = axle_reactions(
        model, cm, point, 0.0, 0.0
    )  # loadcalc.statics.support: the one balance
    rear, front = float(unloaded.rear), float(unloaded.front)
    restoring = rear * (x_f - x_r)  # Σ m_i·g·(x_f − x_i)
    arm = point[0] - x_f
    if not arm > 0.0:
        raise StaticsError(
            f"tipping load: the payload centre (x = {point[0]:.4g} m) is not ahead of the "
            f"front axle (x = {x_f:.4g} m)"
        )
    if not restoring > 0.0:
        raise StaticsError("tipping load: the unloaded machine already tips about the front axle")
    force = restoring / arm
    return Tipping(
        load=force / g,
        force=force,
        rated_operating_capacity=ROC_FRACTION * force / g,
        lengths=_lengths(model, q),
        payload=point,
        front_axle=np.asarray(v.front_axle, float),
        restoring=restoring,
        linkage_mass=float(mass.sum()),
        rear_reaction=rear,
        front_reaction=front,
    )


def rolled_back(model: NumericModel, lift_length: float, guess=None) -> np.ndarray:
    """The pose at ``lift_length`` [m] with the bucket rolled back fully: the tilt cylinder at
    its roll-back end of stroke (``tool.tilt_rollback``), or where the roll-back stop block
    just touches when it closes first (by bisection, the pose on the clear side)."""
    tool = loader_tool(model)
    cyl = model.topology.cylinders
    i_lift, i_tilt = cyl.index(tool.lift_cylinder), cyl.index(tool.tilt_cylinder)
    t = model.machine.cylinders[tool.tilt_cylinder]
    end = t.length_max if tool.tilt_rollback == "extend" else t.length_min
    strokes = [model.machine.cylinders[c] for c in cyl]  # in topology order, as q
    lengths = np.array([0.5 * (c.length_min + c.length_max) for c in strokes])
    lengths[i_lift] = lift_length

    def pose(tilt, qd):
        lengths[i_tilt] = tilt
        return model.assemble(lengths, qd)

    try:
        start = 0.5 * (t.length_min + t.length_max)
        q = pose(start, None if guess is None else guess[model.n_ind :])
        if pressed_stops(model, q):
            raise StaticsError(f"rolled-back pose: lift {lift_length} m, mid tilt presses a stop")
        a, qa = start, q
        for tilt in np.linspace(start, end, 9)[1:]:  # continuation towards the stroke end
            q = pose(tilt, qa[model.n_ind :])
            if pressed_stops(model, q):
                break
            a, qa = tilt, q
        else:
            return qa
        b = tilt
        while abs(b - a) > 1e-11:
            m = 0.5 * (a + b)
            qm = pose(m, qa[model.n_ind :])
            if pressed_stops(model, qm):
                b = m
            else:
                a, qa = m, qm
        return qa
    except AssemblyError as exc:
        raise StaticsError(f"rolled-back pose: {exc}") from exc


def tipping_pose(model: NumericModel) -> np.ndarray:
    """The tipping pose: the hinge pin at the height of the boom pivot (the boom's pivot–hinge
    line horizontal), the bucket rolled back fully. Raises StaticsError when out of the
    stroke."""
    tool = loader_tool(model)
    topo = model.topology
    hinge = topo.joint(tool.hinge_joint)
    names = [j.name for j in topo.joints]
    boom = next(b for b in (hinge.on, hinge.by) if b != tool.body)
    pivot = next(j for j in topo.joints if {j.on, j.by} == {boom, "ground"})
    i_h, i_p = names.index(hinge.name), names.index(pivot.name)
    lift = model.machine.cylinders[tool.lift_cylinder]

    def height(length):
        q = rolled_back(model, length)
        zero = np.zeros(q.size)
        jp = model.body_kinematics(q, zero, zero).joint_pos
        return jp[i_h, 1] - jp[i_p, 1]

    lo, hi = lift.length_min, lift.length_max
    h_lo, h_hi = height(lo), height(hi)
    if h_lo * h_hi > 0.0:
        raise StaticsError("tipping pose: the hinge pin does not pass the boom pivot's height")
    for _ in range(60):
        m = 0.5 * (lo + hi)
        h_m = height(m)
        if (h_m > 0.0) == (h_hi > 0.0):
            hi, h_hi = m, h_m
        else:
            lo = m
        if hi - lo < 1e-11:
            break
    return rolled_back(model, 0.5 * (lo + hi))


def lift_point(model: NumericModel, q) -> tuple[LiftPoint, np.ndarray, np.ndarray]:
    """The hydraulic lift capacity at pose q (a vertical load −W·ŷ at the payload centre), with
    the gravity-only cylinder forces F_0 and their change per newton of load, ∂F_cyl/∂W."""
    tool = loader_tool(model)
    q = np.asarray(q, float)
    cyl = model.topology.cylinders
    i_lift, i_tilt = cyl.index(tool.lift_cylinder), cyl.index(tool.tilt_cylinder)
    point = _payload(model, q)
    f0 = static_state(model, q).force
    slope = static_state(model, q, point_load(model, q, point, 0.0, -1.0)).force - f0
    chamber = "piston" if slope[i_lift] > 0.0 else "rod"
    f_rel = chamber_force(
        model, tool.lift_cylinder, chamber, relief_pressure(model, tool.lift_cylinder)
    )
    w_lift = float((f_rel - f0[i_lift]) / slope[i_lift])
    if not w_lift > 0.0:
        raise StaticsError(
            f"lift capacity: the {tool.lift_cylinder} cylinder at relief does not hold the "
            f"rolled-back pose at lift {q[i_lift]:.4g} m under gravity"
        )
    w_tilt = port_limit(model, i_tilt, f0[i_tilt], slope[i_tilt])
    force, limit = (w_tilt, "tilt") if w_tilt is not None and w_tilt < w_lift else (w_lift, "lift")
    g = model.machine.gravity
    pt = LiftPoint(
        lift_length=float(q[i_lift]),
        tilt_length=float(q[i_tilt]),
        load=force / g,
        force=force,
        limit=limit,
        lift_limit=w_lift,
        tilt_limit=w_tilt,
        payload=point,
    )
    return pt, f0, slope


def lift_capacity(model: NumericModel, n: int = 41) -> LiftCapacity:
    """The hydraulic lift capacity over the lift stroke (``n`` equally spaced lift lengths,
    ends included), the bucket rolled back fully at each: the smallest of the grid."""
    tool = loader_tool(model)
    if model.machine.hydraulics is None:
        raise StaticsError("lift capacity: the machine has no hydraulics section")
    lift = model.machine.cylinders[tool.lift_cylinder]
    points, poses, q = [], [], None
    for length in np.linspace(lift.length_min, lift.length_max, n):
        q = rolled_back(model, float(length), q)
        points.append(lift_point(model, q)[0])
        poses.append(q)
    k = int(np.argmin([p.force for p in points]))
    at = points[k]
    state = static_state(model, poses[k], point_load(model, poses[k], at.payload, 0.0, -at.force))
    return LiftCapacity(
        load=at.load,
        force=at.force,
        at=at,
        points=tuple(points),
        pressure=relief_pressure(model, tool.lift_cylinder),
        state=state,
    )
