"""Free-body load cases of one structural part from a peak or extreme table: every force the
part's pins and applied loads put on it, in the part's own frame, with its accelerations for
inertia relief. Pure: rows and machine in, load cases out.

Frames and signs: the part frame is the body frame of the machine file (x, y as its points are
given). A pin force is the force **on the part** at the pin (the joint reaction of
``/joints/<j>/force`` if the part is the joint's ``on`` body, its negative if it is the ``by``
body), rotated into the part frame. Moments are counter-clockwise (+z). The inertia-relief
data are the part-frame acceleration of the part frame's origin, a_O, and the angular velocity
ω and acceleration α; a point p of the part accelerates at a_O + α×p − ω²·p. The free body
closes: Σ F + m·(g − a_cm) = 0 and Σ p×F + Σ M + c×m·(g − a_cm) − I·α = 0.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import yaml

from loadcalc.config.machine import GROUND, Machine
from loadcalc.config.run import WATER_PREFIX
from loadcalc.loads.channels import MEMBER_STATE
from loadcalc.mechanics.flexible_member import (
    elastic_inertia_loads,
    machine_member,
    moved_load_couples,
)
from loadcalc.mechanics.stop_geometry import hinge_joint, pad_in_carrier, stop_geometry
from loadcalc.mechanics.topology import build_topology


@dataclass(frozen=True)
class PointLoad:
    """A force and moment on the part at a named point (part frame)."""

    name: str  # pin (joint) name, or the applied load's point
    point: tuple[float, float]  # [m]
    force: tuple[float, float]  # [N]
    moment: float  # [N·m]
    lateral: float = 0.0  # force across the plane, + to the left (−z) [N] (a run that swings)
    moment_xy: tuple[float, float] = (0.0, 0.0)  # couple about the part frame's x, y [N·m]


@dataclass(frozen=True)
class PartLoadCase:
    label: str  # e.g. "joint.J1.resultant max"
    case: str  # the sweep case (or the run)
    time: float  # [s]
    loads: tuple[PointLoad, ...]
    mass: float  # [kg]
    inertia: float  # central [kg·m²]
    mass_centre: tuple[float, float]  # part frame [m]
    gravity: tuple[float, float]  # gravity vector in the part frame [m/s²]
    accel_origin: tuple[float, float]  # a_O, part frame [m/s²]
    accel_cm: tuple[float, float]  # mass-centre acceleration, part frame [m/s²]
    omega: float  # [rad/s]
    alpha: float  # [rad/s²]
    lateral_accel: float = 0.0  # mass-centre acceleration across the plane, + to the left [m/s²]
    spin_xy: tuple[float, float] = (0.0, 0.0)  # x, y rate of angular momentum, part frame [N·m]
    phase: str = ""  # dig phase of the row ("lever cycle" without soil)
    mechanism: str = ""  # what governs the row, e.g. "pump relief tilt + stop rollback"
    governs: tuple[str, ...] = ()  # every "channel extreme" this instant governs

    @property
    def title(self) -> str:
        """What governs the case, e.g. 'J12.resultant max, J12.fx_local max (filling: soil
        loading)': the extremes, then the phase and mechanism where known."""
        what = ", ".join(g.removeprefix("joint.") for g in self.governs) or self.label
        why = ": ".join(x for x in (self.phase, self.mechanism) if x)
        return f"{what} ({why})" if why else what


def part_pins(machine: Machine, part: str) -> list[tuple[str, str, float]]:
    """(joint, point, sign) of every pin on the part: sign +1 if the part is the joint's
    ``on`` body (the reaction is the force on it), −1 if it is the ``by`` body."""
    if part not in machine.bodies:
        raise KeyError(part)
    out = []
    for j in build_topology(machine).joints:
        if j.on == part:
            out.append((j.name, j.on_point, 1.0))
        elif j.by == part:
            out.append((j.name, j.by_point, -1.0))
    return out


def part_load_case(
    machine: Machine,
    part: str,
    names: tuple[str, ...],
    values: np.ndarray,
    label: str,
    case: str,
    time: float,
    *,
    phase: str = "",
    mechanism: str = "",
    loads: tuple[tuple[str, str, str], ...] = (),
) -> PartLoadCase:
    """The part's free body at one instant, from the concurrent channel values of a row (and
    the row's phase and mechanism, carried into the load case's label text); ``loads`` are the
    (name, body, point) of the run's prescribed loads (Run.load_points())."""
    col = {n: i for i, n in enumerate(names)}

    def v(name: str) -> float:
        return float(values[col[name]])

    body = machine.bodies[part]
    theta = v(f"body.{part}.angle")
    c, s = np.cos(theta), np.sin(theta)
    to_part = np.array([[c, s], [-s, c]])  # world → part frame
    members = _members(machine, loads, v)

    def at(name: str, pt: str) -> tuple[float, float]:  # a point's place now, part frame
        p = np.asarray(machine.bodies[name].points[pt], float)
        if name in members:
            member, eta = members[name][0], members[name][1][0]
            p = p + member.point_shapes[pt] @ eta
        return (float(p[0]), float(p[1]))

    out_loads: list[PointLoad] = []
    rest_of: dict[str, tuple] = {}  # a flexible part's loads: where each is at rest
    for joint, pt, sign in part_pins(machine, part):
        f = to_part @ (sign * np.array([v(f"joint.{joint}.fx"), v(f"joint.{joint}.fy")]))
        out_loads.append(PointLoad(joint, at(part, pt), (f[0], f[1]), 0.0))
        rest_of[joint] = tuple(body.points[pt])
    tool = machine.tool
    if tool is not None and tool.body == part:
        for label_pt, pt in (("edge", tool.cutting_edge), ("payload", tool.payload_centre)):
            f = to_part @ np.array([v(f"load.Fx_{label_pt}"), v(f"load.Fy_{label_pt}")])
            out_loads.append(PointLoad(pt, tuple(body.points[pt]), (f[0], f[1]), 0.0))
        # the soil moment is about the cutting edge ([W] M_P3): a couple, applied there
        edge = tuple(body.points[tool.cutting_edge])
        out_loads.append(PointLoad(tool.cutting_edge, edge, (0.0, 0.0), v("load.Mz_tool")))
    for name, body_name, pt in loads:  # prescribed loads (config.run): force and couple there
        if body_name == part:
            f = to_part @ np.array([v(f"load.Fx_{name}"), v(f"load.Fy_{name}")])
            mz = v(f"load.Mz_{name}")
            out_loads.append(PointLoad(name, at(part, pt), (f[0], f[1]), mz))
            rest_of[name] = tuple(body.points[pt])
    for name, stop in machine.stops.items():  # a stop block's pad force, at the pad
        geo = stop_geometry(machine, name)
        force = np.array([v(f"stop.{name}.fx"), v(f"stop.{name}.fy")])
        if stop.body == part:
            f = to_part @ force
            pad = _on_hinge_section(machine, members, geo, stop.body, geo.pad)
            out_loads.append(PointLoad(f"stop_{name}", pad, (f[0], f[1]), 0.0))
            rest_of[f"stop_{name}"] = tuple(body.points[stop.pad])
        elif stop.relative_to == part:
            # at the block face (the pad's place at first contact, fixed in the carrier), with
            # the couple of its small offset to where the pad presses now; a flexible
            # carrier's block turns with its hinge section (mechanics.stop_geometry)
            face = pad_in_carrier(geo, geo.reference + geo.contact, 0.0)
            turn = _turn(machine, members, stop.body, geo) - _turn(machine, members, part, geo)
            now = pad_in_carrier(geo, v(f"body.{stop.body}.angle") + turn, theta)
            rest_of[f"stop_{name}"] = tuple(face)
            face = _on_hinge_section(machine, members, geo, part, face)
            now = _on_hinge_section(machine, members, geo, part, now)
            f = to_part @ -force
            couple = (now[0] - face[0]) * f[1] - (now[1] - face[1]) * f[0]
            out_loads.append(PointLoad(f"stop_{name}", face, (f[0], f[1]), couple))
    g = to_part @ np.array([0.0, -machine.gravity])
    a_cm_w = np.array([v(f"body.{part}.ax"), v(f"body.{part}.ay")])
    omega, alpha = v(f"body.{part}.omega"), v(f"body.{part}.alpha")
    to_world = np.array([[c, -s], [s, c]])
    if part in members:  # the rigid field's, and the member's inertia beyond it (eq F11)
        member, (eta, rate, acc) = members[part]
        elastic = elastic_inertia_loads(member, eta, rate, acc, omega, alpha)
        a_cm_w = a_cm_w + to_world @ elastic.forces.sum(axis=0) / body.mass
    r = to_world @ np.asarray(body.mass_centre)  # origin → cm, world
    a_o_w = a_cm_w - alpha * np.array([-r[1], r[0]]) + omega**2 * r
    a_o, a_cm = to_part @ a_o_w, to_part @ a_cm_w
    if part in members:
        out_loads += _member_loads(member, eta, elastic, a_o, omega, alpha, g, out_loads)
        rest = member.root + np.outer(member.reduced.nodes, member.axis)
        rest_of |= {f"member_{i:02d}": tuple(p) for i, p in enumerate(rest)}
        out_loads = [_at_rest(p, rest_of.get(p.name, p.point)) for p in out_loads]
    merged = _merge(out_loads, {j for j, _, _ in part_pins(machine, part)})
    across = _across_plane(machine, part, v, col, to_part, at, loads)
    if across is not None:
        merged = _with_lateral(merged, across[0])
    return PartLoadCase(
        label,
        case,
        time,
        tuple(merged),
        body.mass,
        body.inertia,
        tuple(body.mass_centre),
        (g[0], g[1]),
        (a_o[0], a_o[1]),
        (a_cm[0], a_cm[1]),
        omega,
        alpha,
        across[1] if across else 0.0,
        across[2] if across else (0.0, 0.0),
        phase,
        mechanism,
    )


def _across_plane(machine: Machine, part: str, v, col, to_part, at, loads):
    """A chain link's free body across the working plane in a run that swings (docs/swing.md,
    eq S9), or None: (its lateral point loads by name: (point, F_s, (m_x, m_y)) in the part
    frame; its mass centre's lateral acceleration; its x, y spin rate, part frame). At its
    outboard chain joint the link carries minus that section's load (``lateral.<J>.*``); the
    lateral loads on it are its own; at its inboard chain joint the load that balances them
    with its own inertia. So the members between the sections (cylinders, links: pinned,
    carrying their lateral inertia to pins the planar model cannot resolve) are left out."""
    if f"body.{part}.as" not in col:
        return None
    from loadcalc.analysis.chain import ChainError, build_chain

    try:
        chain = build_chain(machine)
    except ChainError:
        return None
    if part not in chain.bodies:
        return None
    i = chain.bodies.index(part)
    joint_in = chain.joints[i]
    joint_out = chain.joints[i + 1] if i + 1 < len(chain.joints) else None
    points = {j: p for j, p, _ in part_pins(machine, part)}
    body = machine.bodies[part]
    mass, a_s = body.mass, v(f"body.{part}.as")
    spin = to_part @ np.array([v(f"body.{part}.hx"), v(f"body.{part}.hy")])
    origin = np.asarray(at(part, points[joint_in]))
    out: dict[str, tuple] = {}

    def moment_of(point, force):  # a lateral force's (m_x, m_y) about the inboard joint
        d = np.asarray(point) - origin
        return np.array([-d[1] * force, d[0] * force])

    need_f = mass * a_s  # Σ F_s on the part = m·a_s; Σ M = r_c × m·a_s + dH/dt
    need_m = moment_of(body.mass_centre, need_f) + spin
    if joint_out is not None:
        p_out = at(part, points[joint_out])
        f = -v(f"lateral.{joint_out}.fs")
        m = to_part @ -np.array([v(f"lateral.{joint_out}.mx"), v(f"lateral.{joint_out}.my")])
        out[joint_out] = (p_out, f, (float(m[0]), float(m[1])))
        need_f -= f
        need_m -= moment_of(p_out, f) + m
    for name, body_name, pt in loads:
        if body_name == part and f"load.Fs_{name}" in col:
            f = v(f"load.Fs_{name}")
            out[name] = (at(part, pt), f, (0.0, 0.0))
            need_f -= f
            need_m -= moment_of(at(part, pt), f)
    out[joint_in] = (tuple(origin), need_f, (float(need_m[0]), float(need_m[1])))
    return out, a_s, (float(spin[0]), float(spin[1]))


def _with_lateral(loads: list[PointLoad], lateral: dict) -> list[PointLoad]:
    """The point loads with the lateral ones joined at their names (a new point load where a
    lateral load has no in-plane one)."""
    out = []
    for p in loads:
        if p.name in lateral:
            _, f, m = lateral.pop(p.name)
            p = replace(p, lateral=float(f), moment_xy=m)
        out.append(p)
    for name, (point, f, m) in lateral.items():
        out.append(PointLoad(name, tuple(point), (0.0, 0.0), 0.0, float(f), m))
    return out


def _members(machine: Machine, loads, v) -> dict:
    """Every flexible body's member and its (η, η', η'') at the row (the
    ``member.<b>.coordinate_<k>.*`` channels, loads.channels.member_channels)."""
    out = {}
    for name, b in machine.bodies.items():
        if b.flexible is None:
            continue
        member = machine_member(machine, name, loads)
        state = np.array(
            [
                [v(f"member.{name}.coordinate_{k}.{q}") for k in range(member.reduced.n_q)]
                for q in MEMBER_STATE
            ]
        )
        out[name] = (member, state)
    return out


def _turn(machine: Machine, members: dict, name: str | None, geo) -> float:
    """The rotation of body ``name``'s section at the stop's hinge [rad] (0 if rigid)."""
    if name not in members:
        return 0.0
    member, state = members[name]
    _, hinge_body, hinge_carrier = hinge_joint(machine, geo.body, geo.carrier or GROUND)
    point = hinge_body if name == geo.body else hinge_carrier
    return float(member.point_turns[point] @ state[0])


def _on_hinge_section(machine: Machine, members: dict, geo, name: str, point) -> tuple:
    """A point of body ``name`` near the stop's hinge H (the pad, or the block face; body
    frame at rest, or a place given) where it is now: moved and turned with the member's
    section at H, H + R(ψ·η)·(P − H) (mechanics.stop_geometry)."""
    p = np.asarray(point, float)
    if name not in members:
        return (float(p[0]), float(p[1]))
    member, state = members[name]
    _, hinge_body, hinge_carrier = hinge_joint(machine, geo.body, geo.carrier or GROUND)
    hinge = hinge_body if name == geo.body else hinge_carrier
    h = np.asarray(machine.bodies[name].points[hinge], float)
    turn = float(member.point_turns[hinge] @ state[0])
    c, s = np.cos(turn), np.sin(turn)
    d = p - h
    turned = np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
    out = h + member.point_shapes[hinge] @ state[0] + turned
    return (float(out[0]), float(out[1]))


def _member_loads(member, eta, elastic, a_o, omega, alpha, g, pins: list[PointLoad]) -> list:
    """The member's nodal loads (part frame) beyond what inertia relief gives at rest: its
    inertia relative to the frame's rigid field (mechanics.flexible_member.
    elastic_inertia_loads) at the nodes' places now, with the couples of the rigid field's and
    gravity's load on the member moved there from its rest places (moved_load_couples). A node
    where a pin is carries the pin's name (one node in the FE model)."""
    quarter = np.array([[0.0, 1.0], [-1.0, 0.0]])  # p @ quarter = (J·p)ᵀ rows

    def field(p):  # g − (a_O + α·J·p − ω²·p), part frame
        return g - (a_o + alpha * p @ quarter - omega**2 * p)

    couple = moved_load_couples(member, eta, field)
    places = {p.name: np.asarray(p.point) for p in pins}
    out = []
    for i, point in enumerate(elastic.points):
        name = next(
            (n for n, q in places.items() if np.hypot(*(q - point)) < 1e-9), f"member_{i:02d}"
        )
        force = elastic.forces[i]
        out.append(
            PointLoad(
                name,
                (float(point[0]), float(point[1])),
                (float(force[0]), float(force[1])),
                float(elastic.moments[i] + couple[i]),
            )
        )
    return out


def _at_rest(load: PointLoad, rest) -> PointLoad:
    """A load acting at a flexible part's point now, moved to the point's rest place (the FE
    model's node) with the couple (now − rest) × F: the same free body."""
    d = np.asarray(load.point) - np.asarray(rest, float)
    couple = float(d[0] * load.force[1] - d[1] * load.force[0])
    return PointLoad(load.name, (float(rest[0]), float(rest[1])), load.force, load.moment + couple)


def _merge(loads: list[PointLoad], pins: set[str]) -> list[PointLoad]:
    """One load per pin, and one per location among the applied loads (the tool's edge load
    and a prescribed load at the same point are one node in the FE model): forces and moments
    there summed, under the first one's name."""
    merged: dict[object, PointLoad] = {}
    for p in loads:
        key = p.name if p.name in pins else ("at", round(p.point[0], 9), round(p.point[1], 9))
        q = merged.get(key)
        if q is None:
            merged[key] = p
        else:
            force = (q.force[0] + p.force[0], q.force[1] + p.force[1])
            merged[key] = PointLoad(q.name, q.point, force, q.moment + p.moment)
    return list(merged.values())


def needed(kind: str, value: float) -> bool:
    """Whether an extreme row is a design load: a maximum above zero or a minimum below it.
    The minimum of a magnitude (a resultant, a pad force, a soil force that starts at zero)
    and the maximum of a channel that never turns positive are its least loads: they bound
    nothing in the part's envelope."""
    return (kind == "max" and value > 0.0) or (kind == "min" and value < 0.0)


def prescribed_points(config: str) -> tuple[tuple[str, str, str], ...]:
    """(name, body, point) of the prescribed loads of a resolved run (its YAML text) and, in
    water, of its machine's hydrodynamic members (water_<member> at end_a), as
    Run.load_points() gives them."""
    doc = (yaml.safe_load(config) or {}) if config else {}
    loads = doc.get("loads") or {}
    points = tuple((name, ld["body"], ld["point"]) for name, ld in loads.items())
    if not doc.get("water"):
        return points
    members = (doc.get("machine") or {}).get("hydrodynamics") or {}
    return points + tuple((WATER_PREFIX + n, m["body"], m["end_a"]) for n, m in members.items())


def part_cases(table, part: str, *, every: bool = False) -> list[PartLoadCase]:
    """The load cases of one part from a peak or extreme table (store_read.TableRows): the rows
    that govern the part (:func:`governs_part`), without the ones no envelope needs
    (:func:`needed`) unless ``every``; rows at the same instant of the same case are one load
    case (identical concurrent values), which lists every extreme it governs. Cases in the
    order of their first row. Raises KeyError for a part that is not a body of a row's machine
    or a channel missing from the table."""
    groups: dict[tuple[str, float], list[int]] = {}
    for r in range(len(table.channel)):
        machine = table.machines[table.case[r]]
        if part not in machine.bodies:
            raise KeyError(part)
        if not governs_part(machine, part, table.channel[r]):
            continue
        if not every and not needed(table.kind[r], float(table.value[r])):
            continue
        groups.setdefault((table.case[r], float(table.time[r])), []).append(r)
    points = {case: prescribed_points(table.configs.get(case, "")) for case, _ in groups}
    cases = []
    for (case, time), rows in groups.items():
        r = rows[0]
        governs = tuple(f"{table.channel[i]} {table.kind[i]}" for i in rows)
        lc = part_load_case(
            table.machines[case],
            part,
            table.names,
            table.concurrent[r],
            governs[0],
            case,
            time,
            phase=table.phase[r],
            mechanism=table.mechanism[r],
            loads=points[case],
        )
        cases.append(replace(lc, governs=governs))
    return cases


def governs_part(machine: Machine, part: str, channel: str) -> bool:
    """Rows that load this part: its pins' channels, its stop blocks' pad forces, a flexible
    part's own section forces and deflections (and the soil channels for the tool)."""
    joints = {j for j, _, _ in part_pins(machine, part)}
    kind, _, rest = channel.partition(".")
    if kind == "joint":
        return rest.split(".")[0] in joints
    if kind == "member":
        return rest.split(".")[0] == part
    if kind == "stop":
        stop = machine.stops.get(rest.split(".")[0])
        return stop is not None and part in (stop.body, stop.relative_to)
    if kind == "lateral":  # a chain section's load across the plane: the links either side
        return rest.split(".")[0] in joints
    return kind == "soil" and machine.tool is not None and machine.tool.body == part


def lateral_residual(lc: PartLoadCase) -> tuple[float, np.ndarray]:
    """Free-body residual across the plane (F_s [N], (m_x, m_y) about the part origin [N·m]):
    Σ F_s − m·a_s and Σ (−y·F_s, x·F_s) + Σ M − r_c × m·a_s − dH/dt; zero if balanced."""
    f = sum(p.lateral for p in lc.loads) - lc.mass * lc.lateral_accel
    m = sum(np.array([-p.point[1] * p.lateral, p.point[0] * p.lateral]) for p in lc.loads)
    m = m + sum(np.asarray(p.moment_xy) for p in lc.loads)
    inertial = lc.mass * lc.lateral_accel
    c = np.asarray(lc.mass_centre)
    m = m - np.array([-c[1] * inertial, c[0] * inertial]) - np.asarray(lc.spin_xy)
    return float(f), m


def residual(lc: PartLoadCase) -> tuple[np.ndarray, float]:
    """Free-body residual (force [N], moment about the part origin [N·m]); zero if balanced."""
    inertial = lc.mass * (np.asarray(lc.gravity) - np.asarray(lc.accel_cm))
    force = sum(np.asarray(p.force) for p in lc.loads) + inertial
    c = np.asarray(lc.mass_centre)
    moment = sum(p.point[0] * p.force[1] - p.point[1] * p.force[0] + p.moment for p in lc.loads)
    moment += c[0] * inertial[1] - c[1] * inertial[0] - lc.inertia * lc.alpha
    return force, float(moment)
