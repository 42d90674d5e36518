"""Relief-stall states of a loader linkage across its workspace (docs/loadcases.md).

A relief stall is the linkage at rest with its circuits' cylinders pushing at up to their
port-relief pressure (the spool closed, the port relief valve limits the pressure an external
resistance can raise; the other chamber at tank pressure) against a blocked tool point. At rest
the equilibrium is linear in the loads, Σ_k B_k(q)·λ_k = 0 on the n = 2 independent rows of
Kane's equations (:func:`~loadcalc.simulation.initial.holding_forces`).

* **Against the cutting edge, pinned** (an edge caught under an obstacle): the edge reaction
  (F_x, F_y) follows from the two cylinder forces (F_lift, F_tilt), affinely. The states the
  machine can be in are the cylinder forces within their reliefs (each between its rod-side and
  its piston-side relief force) for which the machine stands on its wheels and does not slide
  (loadcalc.statics.support: linear in the edge force, so in the cylinder forces): a convex polygon
  in the plane of the two cylinder forces. Every pin force, component and chamber pressure is
  affine (a pressure: piecewise) in the cylinder forces, so its extremes over the polygon are at
  its vertices: those are the states, each labelled by the two conditions that meet there
  (a circuit at its port relief, both together, or an axle lifting or the tyres sliding before
  a relief cracks).
* **Against a stop block**: the bucket on its roll-back or dump block (the pose where the block
  just touches, over the lift stroke), the edge free: the pad force F_n ≥ 0 and the lift force
  follow from the tilt force, affinely; the states are the ends of the interval of tilt forces
  within relief for which F_n ≥ 0 and the lift stays within its relief.

Pose grid (edge states): ``grid`` × ``grid`` lift and tilt lengths over the strokes, ends
included, then refined around the poses of the extremes (:func:`edge_states`); poses that do
not assemble or that press a stop block are left out (the stop states cover the block).

Units: m, rad, N, Pa. Pure: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.core.errors import AssemblyError
from loadcalc.mechanics.stop_geometry import relative_rotation
from loadcalc.numeric.model import NumericModel
from loadcalc.statics.breakout import loader_tool
from loadcalc.statics.equilibrium import (
    StaticsError,
    chamber_force,
    pressed_stops,
    static_histories,
    stop_loads,
)
from loadcalc.statics.support import axle_reactions, has_chassis

AGAINST = ("edge", "stops")
SUPPORT_LIMITS = (
    "the rear axle lifts (tipping forwards)",
    "the front axle lifts",
    "the tyres slide (pushed back)",
    "the tyres slide (pulled forward)",
)


@dataclass(frozen=True)
class StaticSet:
    """Static states of one linkage: pose per state and the load-channel vector holding it."""

    poses: np.ndarray  # (m, n_q) distinct poses [m, rad]
    pose: np.ndarray  # (n,) index into poses of every state
    lam: np.ndarray  # (n, n_load) load channels (model.load_names), gravity first [m/s², N]
    mechanism: tuple[str, ...]  # (n,) what holds each state, e.g. "tilt port relief (rod) …"

    def __len__(self) -> int:
        return int(self.pose.size)


def concat(sets: list[StaticSet]) -> StaticSet:
    """One set of the states of several (their poses renumbered)."""
    poses, pose, lam, mech, offset = [], [], [], [], 0
    for s in sets:
        poses.append(s.poses)
        pose.append(s.pose + offset)
        lam.append(s.lam)
        mech += list(s.mechanism)
        offset += len(s.poses)
    return StaticSet(np.concatenate(poses), np.concatenate(pose), np.concatenate(lam), tuple(mech))


def port_relief(model: NumericModel, cylinder: str) -> float:
    """The port-relief pressure of ``cylinder``'s function [Pa]; StaticsError without one."""
    port = model.machine.hydraulics.port_relief(cylinder)
    if port is None:
        raise StaticsError(f"relief stall: the {cylinder} cylinder has no port relief")
    return port


def relief_force(model: NumericModel, cylinder: str, sense: str) -> float:
    """Cylinder force [N] with the ``sense`` chamber at port relief, the other at tank."""
    return chamber_force(model, cylinder, sense, port_relief(model, cylinder))


def _force_range(model: NumericModel, cylinder: str) -> tuple[float, float]:
    """(pull, push): the held cylinder's force range with its loaded chamber within relief."""
    return relief_force(model, cylinder, "rod"), relief_force(model, cylinder, "piston")


def edge_states(
    model: NumericModel, grid: int = 41, refine: int = 2, friction: float | None = None
) -> StaticSet:
    """The stall states against the pinned cutting edge (module doc; ``friction``: the tyres'
    μ_d in place of ``vehicle.tyre_friction``, e.g. for a hard floor): over the ``grid`` ×
    ``grid`` pose grid, then ``refine`` times around the pose of every pin's largest force
    and body-frame component extremes (a 9 × 9 grid over ± one spacing, a quarter of it apart),
    since the extremes lie where the limiting condition changes (a kink, not a smooth peak)."""
    tool = loader_tool(model)
    if grid < 2:
        raise StaticsError("relief stall: a grid of at least 2 lengths per cylinder is needed")
    cyl = model.topology.cylinders
    il, it = cyl.index(tool.lift_cylinder), cyl.index(tool.tilt_cylinder)
    lo = np.array([model.machine.cylinders[c].length_min for c in cyl])
    hi = np.array([model.machine.cylinders[c].length_max for c in cyl])
    step = (hi - lo) / (grid - 1)
    axes = [np.linspace(lo[k], hi[k], grid) for k in range(len(cyl))]
    sets = [_edge_states_at(model, axes[il], axes[it], model.design_pose(), friction)]
    for _ in range(refine):
        step = step / 4.0
        for q in _governing_poses(model, concat(sets)):
            sub = [np.clip(q[k] + step[k] * np.arange(-4, 5), lo[k], hi[k]) for k in (il, it)]
            sets.append(_edge_states_at(model, np.unique(sub[0]), np.unique(sub[1]), q, friction))
    out = concat(sets)
    if not len(out):
        raise StaticsError(
            "relief stall against the edge: no pose of the grid assembles clear of the stops "
            "with a state the machine stands in"
        )
    return out


def _governing_poses(model: NumericModel, states: StaticSet) -> list[np.ndarray]:
    """The distinct poses of the states that hold each pin's largest force and its body-frame
    components' extremes."""
    if not len(states):
        return []
    reac = static_histories(model, states.poses, states.pose, states.lam).reactions
    picks = set()
    for j in range(len(reac.joint_names)):
        picks.add(int(np.argmax(np.hypot(*reac.force[:, j, :].T))))
        for c in range(2):
            picks.add(int(np.argmax(reac.force_local[:, j, c])))
            picks.add(int(np.argmin(reac.force_local[:, j, c])))
    return [states.poses[k] for k in sorted({int(states.pose[i]) for i in picks})]


def _empty(model: NumericModel) -> StaticSet:
    n_q = model.n_ind + len(model.topology.q_dep)
    return StaticSet(np.zeros((0, n_q)), np.zeros(0, int), np.zeros((0, len(model.load_names))), ())


def branch_poses(model: NumericModel, lift_axis, tilt_axis, start: np.ndarray) -> list[np.ndarray]:
    """The poses of the grid lift_axis × tilt_axis [m] that assemble on the branch of pose
    ``start``: continuation from the grid point nearest to it, each pose solved from an
    assembled neighbour's (breadth first), so no pose jumps to the linkage's other branch."""
    tool = model.machine.tool
    cyl = model.topology.cylinders
    il, it = cyl.index(tool.lift_cylinder), cyl.index(tool.tilt_cylinder)
    la, ta = np.asarray(lift_axis, float), np.asarray(tilt_axis, float)
    first = (int(np.argmin(np.abs(la - start[il]))), int(np.argmin(np.abs(ta - start[it]))))
    found: dict[tuple[int, int], np.ndarray] = {}
    queue, seen = [(first, start)], {first}
    while queue:
        (i, j), guess = queue.pop(0)
        lengths = np.empty(len(cyl))
        lengths[il], lengths[it] = la[i], ta[j]
        try:
            q = model.assemble(lengths, guess[model.n_ind :])
        except AssemblyError:
            continue
        found[(i, j)] = q
        for n in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= n[0] < la.size and 0 <= n[1] < ta.size and n not in seen:
                seen.add(n)
                queue.append((n, q))
    return [found[key] for key in sorted(found)]


def _edge_states_at(model: NumericModel, lift_axis, tilt_axis, start, friction=None) -> StaticSet:
    """Edge states (the polygon's vertices) at every pose of the grid lift_axis × tilt_axis
    on the branch of pose ``start``."""
    cyl = model.topology.cylinders
    names = list(model.load_names)
    i_fx, i_fy = names.index("Fx_edge"), names.index("Fy_edge")
    poses, pose, lam, mech = [], [], [], []
    for q in branch_poses(model, lift_axis, tilt_axis, start):
        if pressed_stops(model, q):
            continue
        vertices = edge_vertices(model, q, friction=friction)
        if not vertices:
            continue
        k = len(poses)
        poses.append(q)
        for forces, edge, what in vertices:
            row = np.zeros(len(names))
            row[0] = model.machine.gravity
            for c, f in zip(cyl, forces, strict=True):
                row[names.index(f"F_{c}")] = f
            row[i_fx], row[i_fy] = edge
            pose.append(k)
            lam.append(row)
            mech.append(what)
    if not poses:
        return _empty(model)
    return StaticSet(np.array(poses), np.array(pose, int), np.array(lam), tuple(mech))


def edge_vertices(
    model: NumericModel, q: np.ndarray, tol: float = 1e-9, friction: float | None = None
):
    """The vertices of the pinned-edge stall polygon at pose q (module doc): a list of
    (cylinder forces in topology order [N], edge force on the bucket (F_x, F_y) [N], label);
    empty when the edge cannot be held there or no state lets the machine stand; ``friction``:
    the tyres' μ_d in place of ``vehicle.tyre_friction``.

    Conditions, each linear in the cylinder forces f: the relief bounds lo_k ≤ f_k ≤ hi_k, and
    with the machine's chassis and axles given, the support's N_r ≥ 0, N_f ≥ 0 and
    μ·(N_f + N_r) ∓ T ≥ 0 (loadcalc.statics.support) for the edge force e(f) = B_e⁻¹·(r − B_c·f)."""
    cyl = model.topology.cylinders
    gen = model.generalised_forces(q)
    b_edge = np.column_stack([gen["Fx_edge"], gen["Fy_edge"]])
    if np.linalg.cond(b_edge) > 1e10:  # the edge's motion is singular: a pin cannot hold it
        return []
    b_cyl = np.column_stack([gen[f"F_{c}"] for c in cyl])
    rhs = -gen["gravity"] * model.machine.gravity
    e0 = np.linalg.solve(b_edge, rhs)  # edge force with no cylinder force
    de = -np.linalg.solve(b_edge, b_cyl)  # (2, n_cyl): its change per newton of each
    # conditions a·f + c ≥ 0, with what each means when it holds with equality
    rows, consts, labels = [], [], []
    for k, c in enumerate(cyl):
        lo, hi = _force_range(model, c)
        unit = np.zeros(len(cyl))
        unit[k] = 1.0
        rows += [unit, -unit]
        consts += [-lo, hi]
        labels += [f"{c} port relief (rod)", f"{c} port relief (piston)"]
    if has_chassis(model):
        kin = model.body_kinematics(q, np.zeros(q.size), np.zeros(q.size))

        def cond(e):
            sup = axle_reactions(model, kin.cm_pos, kin.tool_pos[0], e[0], e[1])
            n = sup.front + sup.rear
            mu = sup.friction if friction is None else friction
            return np.array([sup.rear, sup.front, mu * n - sup.traction, mu * n + sup.traction])

        c0 = cond(e0)
        grads = np.column_stack([cond(e0 + de[:, k]) - c0 for k in range(len(cyl))])
        for m in range(4):
            rows.append(grads[m])
            consts.append(c0[m])
            labels.append(SUPPORT_LIMITS[m])
    a, c = np.array(rows), np.array(consts)
    scale = np.maximum(
        np.abs(a).max(axis=1) * np.abs(np.array([_force_range(model, x)[1] for x in cyl])).max(),
        np.abs(c),
    )
    out, seen = [], []
    for i in range(len(a)):
        for j in range(i + 1, len(a)):
            m2 = a[[i, j]]
            if abs(np.linalg.det(m2)) < 1e-12 * np.abs(m2).max() ** 2:
                continue
            f = np.linalg.solve(m2, -c[[i, j]])
            if np.any(a @ f + c < -tol * scale):
                continue
            if any(np.allclose(f, g, rtol=1e-9, atol=1e-6) for g in seen):
                continue
            seen.append(f)
            what = " + ".join(sorted((labels[i], labels[j]), key=_relief_first))
            out.append((f, e0 + de @ f, f"relief stall, edge pinned: {what}"))
    return out


def _relief_first(label: str) -> tuple[int, str]:
    return (0 if "relief" in label else 1, label)


def stop_pose(model: NumericModel, stop: str, lift_length: float) -> np.ndarray | None:
    """The pose at ``lift_length`` [m] where ``stop``'s block just touches: the first change
    from clear to pressed along 33 tilt lengths over the stroke (followed by continuation from
    mid-stroke, on the machine's assembly branch), then bisection on the tilt length to
    1e-11 m (the pose on the clear side); None when the tilt stroke does not reach it."""
    tool = loader_tool(model)
    cyl = model.topology.cylinders
    il, it = cyl.index(tool.lift_cylinder), cyl.index(tool.tilt_cylinder)
    t = model.machine.cylinders[tool.tilt_cylinder]
    geo = model.stops[stop]
    lengths = np.empty(len(cyl))
    lengths[il] = lift_length

    def gap(tilt, guess=None):
        lengths[it] = tilt
        q = model.assemble(lengths, guess)
        angle = dict(zip(model.topology.q_dep, q[model.n_ind :], strict=True))
        rel = relative_rotation(geo, angle[f"th_{geo.body}"], angle.get(f"th_{geo.carrier}", 0.0))
        return geo.sign * (rel - geo.contact), q

    mid = 0.5 * (t.length_min + t.length_max)
    try:
        start = gap(mid, model.assemble(_mid_lengths(model, il, lift_length))[model.n_ind :])
    except AssemblyError:
        return None
    samples = [(mid, *start)]
    for end in (t.length_max, t.length_min):  # continuation from mid-stroke to either end
        side, guess = [], start[1]
        for x in np.linspace(mid, end, 17)[1:]:
            try:
                v, guess = gap(x, guess[model.n_ind :])
            except AssemblyError:
                break
            side.append((x, v, guess))
        samples = samples + side if end == t.length_max else side[::-1] + samples
    for s0, s1 in zip(samples[:-1], samples[1:], strict=True):
        if s0 is None or s1 is None or (s0[1] > 0.0) == (s1[1] > 0.0):
            continue
        (a, _, qa), (b, _, _) = (s0, s1) if s0[1] <= 0.0 else (s1, s0)
        while abs(b - a) > 1e-11:
            m = 0.5 * (a + b)
            try:
                v, qm = gap(m, qa[model.n_ind :])
            except AssemblyError:
                break
            if v > 0.0:
                b = m
            else:
                a, qa = m, qm
        return qa
    return None


def _mid_lengths(model: NumericModel, i_lift: int, lift_length: float) -> np.ndarray:
    """Every cylinder at mid-stroke but the lift, at ``lift_length``."""
    cyls = [model.machine.cylinders[c] for c in model.topology.cylinders]
    lengths = np.array([0.5 * (c.length_min + c.length_max) for c in cyls])
    lengths[i_lift] = lift_length
    return lengths


def stop_states(model: NumericModel, grid: int = 41, refine: int = 2) -> StaticSet:
    """The stall states against each stop block of the tool (module doc), over ``grid`` lift
    lengths: the ends of the interval of tilt forces within relief for which the pad presses
    (F_n ≥ 0) and the lift stays within its relief. Where the block comes into or out of the
    tilt stroke's reach between two lengths, the length where it does is found by bisection
    (1e-9 m); then ``refine`` times around the poses of the extremes, as for the edge."""
    tool = loader_tool(model)
    lift = model.machine.cylinders[tool.lift_cylinder]
    il = model.topology.cylinders.index(tool.lift_cylinder)
    stops = [s for s, b in model.machine.stops.items() if b.body == tool.body]
    axis = np.linspace(lift.length_min, lift.length_max, grid)
    step = (lift.length_max - lift.length_min) / (grid - 1)
    sets = []
    for stop in stops:
        reach = [stop_pose(model, stop, float(x)) is not None for x in axis]
        lengths = list(axis)
        for k in range(grid - 1):
            if reach[k] != reach[k + 1]:
                lo, hi = (axis[k], axis[k + 1]) if reach[k] else (axis[k + 1], axis[k])
                while abs(hi - lo) > 1e-9:  # lo reaches the block, hi does not
                    mid = 0.5 * (lo + hi)
                    lo, hi = (mid, hi) if stop_pose(model, stop, mid) is not None else (lo, mid)
                lengths.append(lo)
        sets.append(_stop_states_at(model, stop, lengths))
    h = step
    for _ in range(refine):
        h = h / 4.0
        extra = []
        for q in _governing_poses(model, concat(sets)):
            sub = np.clip(q[il] + h * np.arange(-4, 5), lift.length_min, lift.length_max)
            extra += [_stop_states_at(model, stop, sub) for stop in stops]
        sets += extra
    out = concat(sets)
    if not len(out):
        raise StaticsError("relief stall against the stops: no stop is reached within the strokes")
    return out


def _stop_states_at(model: NumericModel, stop: str, lift_lengths) -> StaticSet:
    """Stop states at each of ``lift_lengths`` [m] where the tilt stroke reaches the block."""
    tool = model.machine.tool
    names = list(model.load_names)
    i_lift, i_n = names.index(f"F_{tool.lift_cylinder}"), names.index(f"Fn_{stop}")
    tilt = tool.tilt_cylinder
    lo_l, hi_l = _force_range(model, tool.lift_cylinder)
    lo_t, hi_t = _force_range(model, tilt)
    poses, pose, lam, mech = [], [], [], []
    for a in lift_lengths:
        q = stop_pose(model, stop, float(a))
        if q is None:
            continue
        # (F_lift, F_n) are affine in F_tilt (statics.stop_loads): value at 0 and slope
        at0, at1 = (stop_loads(model, q, stop, {tilt: f}) for f in (0.0, 1.0))
        x0 = at0[[i_lift, i_n]]
        dx = at1[[i_lift, i_n]] - x0
        conds = [  # conditions on F_tilt: c0 + c1·F_tilt ≥ 0
            (x0[1], dx[1], f"the pad leaves stop {stop}"),
            (x0[0] - lo_l, dx[0], f"{tool.lift_cylinder} port relief (rod)"),
            (hi_l - x0[0], -dx[0], f"{tool.lift_cylinder} port relief (piston)"),
        ]
        ends = _interval(lo_t, hi_t, conds, tool.tilt_cylinder)
        if not ends:
            continue
        k = len(poses)
        poses.append(q)
        for f_t, why in ends:
            row = stop_loads(model, q, stop, {tilt: f_t})
            row[i_n] = max(row[i_n], 0.0)  # where the pad just unloads: round-off
            pose.append(k)
            lam.append(row)
            mech.append(f"relief stall against stop {stop}: {why}")
    if not poses:
        return _empty(model)
    return StaticSet(np.array(poses), np.array(pose, int), np.array(lam), tuple(mech))


def _interval(lo: float, hi: float, conds, name: str) -> list[tuple[float, str]]:
    """The ends of {x ∈ [lo, hi] : c0 + c1·x ≥ 0 for every (c0, c1, label)}, each with what
    limits it ([] when empty)."""
    a, a_why = lo, f"{name} port relief (rod)"
    b, b_why = hi, f"{name} port relief (piston)"
    for c0, c1, label in conds:
        if c1 > 0.0 and -c0 / c1 > a:
            a, a_why = -c0 / c1, label
        elif c1 < 0.0 and -c0 / c1 < b:
            b, b_why = -c0 / c1, label
        elif c1 == 0.0 and c0 < 0.0:
            return []
    if a > b:
        return []
    return [(a, a_why), (b, b_why)] if b > a else [(a, a_why)]


def stall_states(
    model: NumericModel,
    against: str = "edge",
    grid: int = 41,
    refine: int = 2,
    friction: float | None = None,
) -> StaticSet:
    """The relief-stall states ``against`` the pinned edge or the stop blocks, over ``grid``
    lengths of each cylinder's stroke (the lift's only, against the stops)."""
    if model.machine.hydraulics is None:
        raise StaticsError("relief stall: the machine has no hydraulics section")
    if against == "edge":
        return edge_states(model, grid, refine, friction)
    if against == "stops":
        return stop_states(model, grid, refine)
    raise StaticsError(f"relief stall against '{against}': expected one of {', '.join(AGAINST)}")
