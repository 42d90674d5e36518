"""Breakout force of a loader (ISO 14397-2 / SAE J732, as read in docs/loadcases.md).

Breakout force: the largest sustained vertical upward force the bucket exerts at a point
100 mm behind the tip of the cutting edge, the bucket floor at the lip level, produced by one
circuit (tilt: bucket breakout; lift: lift breakout) at its relief pressure, the other
cylinder held. Here the load on the bucket is −F·ŷ at that point (the load's reaction), and

    F = (F_relief − F_0) / (∂F_cyl/∂F),

the cylinder's static force F_cyl being affine in F (statics are linear in the loads): F_0 its
holding force under gravity alone, ∂F_cyl/∂F its change per newton of breakout load. The
pose: the floor at the lip level (inclination α = θ_bucket + ``tool.bucket.edge_angle_deg`` =
0, the angle the dig kernels use) and the cutting edge at ground level (y = 0), or with the
boom lowered as far as it goes when the edge cannot reach ground level; or at a given lift
length, the floor level.

Tipping caps it: the downward load ahead of the front wheels lifts the rear axle at
F_tip = Σ m_i·g·(x_f − x_i) / (x_P − x_f) (loadcalc.statics.support, with the machine's chassis and
axles; the moment balance of the whole machine about the front wheels' ground contact). The
breakout force is min(F, F_tip), and the state is solved at it.

Units: m, rad, N, Pa. Pure: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.tool_motion import tool_jacobian, tool_pose
from loadcalc.core.errors import AssemblyError
from loadcalc.numeric.model import NumericModel
from loadcalc.statics.equilibrium import (
    StaticsError,
    StaticState,
    chamber_force,
    point_load,
    static_state,
)
from loadcalc.statics.support import axle_reactions, has_chassis

OFFSET = 0.1  # load point behind the tip of the cutting edge, along the floor [m]
CIRCUITS = ("tilt", "lift")


@dataclass(frozen=True)
class Breakout:
    """The breakout force of one circuit and the static state it produces."""

    circuit: str  # "tilt" (bucket breakout) or "lift" (lift breakout)
    cylinder: str  # that circuit's cylinder
    force: float  # the breakout force: min(hydraulic, tipping) [N]
    hydraulic: float  # F at the circuit's relief, vertical upward force on the load [N]
    tipping: float | None  # F at which the rear axle lifts [N]; None: no chassis given
    limit: str  # "relief" or "tipping": what sets ``force``
    point: np.ndarray  # load point, ground frame [m]
    edge: np.ndarray  # cutting-edge tip, ground frame [m]
    lengths: dict[str, float]  # the pose: every cylinder's pin-to-pin length [m]
    boom_lowered: bool  # the edge could not reach ground level: lift at its shortest
    pressure: float  # relief pressure of the working chamber [Pa]
    chamber: str  # "piston" or "rod": the chamber at relief
    relief_force: float  # cylinder force at relief [N]
    gravity_force: float  # the cylinder's holding force under gravity alone [N]
    influence: float  # ∂F_cyl/∂F [N/N]
    state: StaticState  # at F: cylinder forces, pressures, every pin force
    other_within_relief: bool  # the held cylinder's loaded chamber stays below its relief
    held_limit: float | None  # F at which the held cylinder's port relief cracks [N]


def floor_angle(model: NumericModel, q: np.ndarray) -> float:
    """Inclination α of the bucket floor at the lip, heel → lip, ground frame [rad]."""
    bucket = _bucket(model)
    a = tool_pose(model, q)[1] + np.radians(bucket.edge_angle_deg)
    return float((a + np.pi) % (2.0 * np.pi) - np.pi)


def load_point(model: NumericModel, q: np.ndarray, offset: float = OFFSET) -> np.ndarray:
    """The point ``offset`` [m] behind the cutting-edge tip along the floor, ground frame."""
    edge = tool_pose(model, q)[0]
    a = floor_angle(model, q)
    return edge - offset * np.array([np.cos(a), np.sin(a)])


def breakout_pose(
    model: NumericModel, lift_length: float | None = None, ground: float = 0.0
) -> tuple[np.ndarray, bool]:
    """(q, boom_lowered): the pose with the floor level and the edge at height ``ground``
    [m] (``lift_length`` None), the lift at its shortest when that is out of reach; or the
    floor level at ``lift_length`` [m]. Raises StaticsError when no pose is found."""
    tool = loader_tool(model)
    cyl = model.topology.cylinders
    i_lift, i_tilt = cyl.index(tool.lift_cylinder), cyl.index(tool.tilt_cylinder)
    lo = np.array([model.machine.cylinders[c].length_min for c in cyl])
    hi = np.array([model.machine.cylinders[c].length_max for c in cyl])
    q = model.assemble(0.5 * (lo + hi))
    if lift_length is None:
        q = _newton(model, q, [i_lift, i_tilt], ground)
        if q is not None and q[i_lift] >= lo[i_lift]:
            return _in_strokes(model, q, lo, hi), False
        lift_length, lowered = lo[i_lift], True
        q = model.assemble(0.5 * (lo + hi))
    else:
        lowered = False
    lengths = q[: model.n_ind].copy()
    lengths[i_lift] = lift_length
    try:
        q = model.assemble(lengths, q[model.n_ind :])
    except AssemblyError as exc:
        raise StaticsError(f"breakout pose: {exc}") from exc
    q = _newton(model, q, [i_tilt], None)
    if q is None:
        raise StaticsError(
            f"breakout pose: no tilt length puts the bucket floor level at lift {lift_length} m"
        )
    return _in_strokes(model, q, lo, hi), lowered


def relief_pressure(model: NumericModel, cylinder: str) -> float:
    """The pressure that limits a sustained force of ``cylinder`` [Pa]: the pump's system
    relief, capped by the port relief of the cylinder's function."""
    hyd = model.machine.hydraulics
    if hyd is None:
        raise StaticsError("breakout: the machine has no hydraulics section")
    return hyd.relief_limit(cylinder)


def breakout(
    model: NumericModel,
    pose: float | None = None,
    circuit: str = "tilt",
    *,
    offset: float = OFFSET,
    pressure: float | None = None,
) -> Breakout:
    """Breakout force of ``circuit`` ('tilt' or 'lift') at the breakout pose
    (:func:`breakout_pose`; ``pose``: a lift length [m], None: edge at ground level),
    limited by ``pressure`` [Pa] (default :func:`relief_pressure`) in the chamber that resists
    the load, the other chamber at tank pressure."""
    if circuit not in CIRCUITS:
        raise StaticsError(f"breakout circuit '{circuit}': expected one of {', '.join(CIRCUITS)}")
    tool = loader_tool(model)
    cname = tool.tilt_cylinder if circuit == "tilt" else tool.lift_cylinder
    i = model.topology.cylinders.index(cname)
    q, lowered = breakout_pose(model, pose)
    point = load_point(model, q, offset)
    f0 = static_state(model, q).force
    unit = static_state(model, q, point_load(model, q, point, 0.0, -1.0)).force
    slope = unit - f0
    p_rel = relief_pressure(model, cname) if pressure is None else pressure
    chamber = "piston" if slope[i] > 0.0 else "rod"
    f_rel = chamber_force(model, cname, chamber, p_rel)
    hydraulic = (f_rel - f0[i]) / slope[i]
    if not hydraulic > 0.0:
        raise StaticsError(
            f"breakout by {circuit}: the {cname} cylinder at relief does not even hold the "
            f"pose under gravity ({f0[i]:.4g} N needed, {f_rel:.4g} N at relief)"
        )
    tipping = tipping_force(model, q, point)
    force, limit = (
        (tipping, "tipping")
        if tipping is not None and tipping < hydraulic
        else (hydraulic, "relief")
    )
    state = static_state(model, q, point_load(model, q, point, 0.0, -force))
    others = [k for k in range(model.n_ind) if k != i]
    held = all(_within_relief(model, state, k) for k in others)
    limits = [port_limit(model, k, f0[k], slope[k]) for k in others]
    limits = [x for x in limits if x is not None]
    return Breakout(
        circuit=circuit,
        cylinder=cname,
        force=float(force),
        hydraulic=float(hydraulic),
        tipping=tipping,
        limit=limit,
        point=point,
        edge=tool_pose(model, q)[0],
        lengths=dict(zip(model.topology.cylinders, map(float, q[: model.n_ind]), strict=True)),
        boom_lowered=lowered,
        pressure=p_rel,
        chamber=chamber,
        relief_force=float(f_rel),
        gravity_force=float(f0[i]),
        influence=float(slope[i]),
        state=state,
        other_within_relief=held,
        held_limit=min(limits) if limits else None,
    )


def tipping_force(model: NumericModel, q: np.ndarray, point) -> float | None:
    """The vertical downward load [N] at ``point`` at which the rear axle lifts at pose q
    (the rear reaction is affine in it, loadcalc.statics.support); None without the chassis given,
    or when the load does not unload the rear axle (the point behind the front wheels)."""
    if not has_chassis(model):
        return None
    zero = np.zeros(q.size)
    cm = model.body_kinematics(q, zero, zero).cm_pos
    r0 = float(axle_reactions(model, cm, point, 0.0, 0.0).rear)
    r1 = float(axle_reactions(model, cm, point, 0.0, -1.0).rear) - r0
    if not r1 < 0.0:
        return None
    return -r0 / r1


def _within_relief(model: NumericModel, state: StaticState, k: int) -> bool:
    """Cylinder k's loaded chamber at or below its port relief (no hydraulics: True)."""
    hyd = model.machine.hydraulics
    port = hyd.port_relief(model.topology.cylinders[k])
    if state.pressure_piston is None or port is None:
        return True
    return bool(max(state.pressure_piston[k], state.pressure_rod[k]) <= port)


def port_limit(model: NumericModel, k: int, f0: float, slope: float) -> float | None:
    """Bucket load F [N] at which cylinder k's loaded chamber reaches its port relief (the
    other chamber at tank) when its force is f0 + slope·F, None without a port relief or when
    the load unloads it."""
    cname = model.topology.cylinders[k]
    port = model.machine.hydraulics.port_relief(cname)
    if port is None or slope == 0.0:
        return None
    f_lim = chamber_force(model, cname, "piston" if slope > 0.0 else "rod", port)
    force = (f_lim - f0) / slope
    return float(force) if force > 0.0 else None


def loader_tool(model: NumericModel):
    """The tool of a two-cylinder loader linkage (lift and tilt cylinders, a bucket); raises
    StaticsError naming what a loader procedure needs when the machine is not one."""
    tool = model.machine.tool
    if tool is None or tool.lift_cylinder is None or tool.tilt_cylinder is None:
        raise StaticsError("breakout needs a tool with lift_cylinder and tilt_cylinder")
    if model.n_ind != 2:
        raise StaticsError(
            f"breakout is defined for a two-cylinder loader linkage, not {model.n_ind} cylinders"
        )
    _bucket(model)
    return tool


def _bucket(model: NumericModel):
    tool = model.machine.tool
    if tool is None or tool.bucket is None:
        raise StaticsError("breakout needs tool.bucket (edge_angle_deg: the floor at the lip)")
    return tool.bucket


def _newton(model: NumericModel, q, free: list[int], ground: float | None, tol: float = 1e-12):
    """Newton on the lengths ``free`` for floor angle 0 (and edge height ``ground``)."""
    for _ in range(40):
        r = [floor_angle(model, q)]
        if ground is not None:
            r.insert(0, tool_pose(model, q)[0][1] - ground)
        r = np.array(r)
        if np.max(np.abs(r)) < tol:
            return q
        jac = tool_jacobian(model, q)
        rows = [1, 2] if ground is not None else [2]
        step = np.linalg.solve(jac[np.ix_(rows, free)], -r)
        step *= min(1.0, 0.05 / np.max(np.abs(step)))
        lengths = q[: model.n_ind].copy()
        lengths[free] += step
        try:
            q = model.assemble(lengths, q[model.n_ind :])
        except AssemblyError:
            return None
    return None


def _in_strokes(model: NumericModel, q, lo, hi) -> np.ndarray:
    bad = [
        f"{c} {q[k]:.4g} m (stroke {lo[k]:.4g}…{hi[k]:.4g} m)"
        for k, c in enumerate(model.topology.cylinders)
        if not lo[k] - 1e-9 <= q[k] <= hi[k] + 1e-9
    ]
    if bad:
        raise StaticsError(f"breakout pose needs cylinder lengths outside the strokes: {bad}")
    return q
