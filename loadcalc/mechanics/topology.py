"""Topology of a planar linkage: bodies, pin joints, spanning tree, cut joints and coordinates.

Coordinates (see docs/nomenclature.md):
- independent ``q_ind``: every cylinder's pin-to-pin length ``L_<cyl>`` [m], then the elastic
  coordinates ``eta_<body>_<k>`` of every flexible body (docs/flexible.md; m or rad);
- dependent ``q_dep``: every rigid body's absolute angle ``th_<body>`` [rad], then every
  cylinder's axis angle ``psi_<cyl>`` [rad] (barrel and rod share it).

A spanning tree from ground places every body; each joint left out of the tree (a *cut joint*)
closes a loop and contributes two scalar closure equations. The topology holds names and
structure only, no numbers: it is what the symbolic model is derived from and what its cache
key hashes.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field

from loadcalc.config.machine import GROUND, Machine
from loadcalc.mechanics.flexible_member import member_interfaces, turning_interfaces

PIN = "pin"  # name of the single point of a cylinder barrel or rod body


@dataclass(frozen=True)
class BodyInfo:
    """A moving body: a rigid body of the file, or a cylinder's barrel or rod."""

    name: str
    kind: str  # "rigid", "barrel" or "rod"
    cylinder: str | None = None


@dataclass(frozen=True)
class PinJoint:
    """A revolute joint; its reaction is the force on ``on`` exerted by ``by`` (may be ground)."""

    name: str
    on: str
    on_point: str
    by: str
    by_point: str


@dataclass(frozen=True)
class TreeEdge:
    """How the tree reaches a node (rigid body or cylinder) from an already placed body."""

    node: str  # rigid body name or cylinder name
    via: str  # joint name
    node_point: str  # for a rigid body its point; for a cylinder "barrel" or "rod" end
    parent: str
    parent_point: str


@dataclass(frozen=True)
class ExternalLoad:
    """An applied load channel at a tool point: force component (ground frame) or moment."""

    name: str
    kind: str  # "fx", "fy" [N], "mz" [N·m] on body, or "pad" (stop block: normal force [N]
    # at the pad point, + on body, − on other; see loadcalc/mechanics/stop_geometry.py)
    body: str
    point: str | None
    other: str | None = None


@dataclass(frozen=True)
class FlexibleInfo:
    """A flexible body's structure: how many elastic coordinates, and how many particles carry
    its member's inertia (:func:`loadcalc.mechanics.flexible_member.equivalent_particles`)."""

    body: str
    n_q: int
    n_particles: int


@dataclass(frozen=True)
class Topology:
    """Structure of the linkage; no numbers."""

    machine: str
    bodies: tuple[BodyInfo, ...]
    joints: tuple[PinJoint, ...]
    cylinders: tuple[str, ...]
    tree: tuple[TreeEdge, ...]
    cut_joints: tuple[str, ...]
    points: dict[str, tuple[str, ...]] = field(hash=False)  # referenced points per body
    ground_points: tuple[str, ...] = ()
    external_loads: tuple[ExternalLoad, ...] = ()
    flexible: tuple[FlexibleInfo, ...] = ()
    wet: tuple[str, ...] = ()  # bodies under water: the model gives their frames' motion

    @property
    def q_ind(self) -> tuple[str, ...]:
        return tuple(f"L_{c}" for c in self.cylinders) + self.q_elastic

    @property
    def q_elastic(self) -> tuple[str, ...]:
        """The elastic coordinates, flexible body by flexible body."""
        return tuple(f"eta_{f.body}_{k}" for f in self.flexible for k in range(f.n_q))

    @property
    def q_dep(self) -> tuple[str, ...]:
        rigid = tuple(f"th_{b.name}" for b in self.bodies if b.kind == "rigid")
        return rigid + tuple(f"psi_{c}" for c in self.cylinders)

    @property
    def load_names(self) -> tuple[str, ...]:
        """Named generalised-force channels: gravity, cylinder forces, external loads."""
        return (
            "gravity",
            *(f"F_{c}" for c in self.cylinders),
            *(e.name for e in self.external_loads),
        )

    def joint(self, name: str) -> PinJoint:
        return next(j for j in self.joints if j.name == name)

    def body(self, name: str) -> BodyInfo:
        return next(b for b in self.bodies if b.name == name)

    def digest(self) -> str:
        """sha256 of the structure: the key of the derived-model cache."""
        structure = asdict(self)
        structure.pop("machine")
        if not structure["flexible"]:  # a rigid machine keeps the key it always had
            structure.pop("flexible")
        if not structure["wet"]:  # and so does a dry one
            structure.pop("wet")
        payload = json.dumps(structure, sort_keys=True, default=str)
        return hashlib.sha256(payload.encode()).hexdigest()


def cylinder_joint_names(machine: Machine) -> dict[str, tuple[str, str]]:
    """Names of each cylinder's two pin joints: {cylinder: (barrel-end name, rod-end name)}."""
    return {
        name: (cyl.barrel_joint or f"{name}_barrel_pin", cyl.rod_joint or f"{name}_rod_pin")
        for name, cyl in machine.cylinders.items()
    }


def _cylinder_pins(machine: Machine) -> list[PinJoint]:
    pins = []
    names = cylinder_joint_names(machine)
    for cname, cyl in machine.cylinders.items():
        barrel_name, rod_name = names[cname]
        b_body, b_point = cyl.barrel_end.split(".")
        r_body, r_point = cyl.rod_end.split(".")
        pins.append(PinJoint(barrel_name, f"{cname}_barrel", PIN, b_body, b_point))
        pins.append(PinJoint(rod_name, f"{cname}_rod", PIN, r_body, r_point))
    return pins


def build_topology(
    machine: Machine, loads: tuple[tuple[str, str, str], ...] = (), wet: tuple[str, ...] = ()
) -> Topology:
    """Bodies, joints, spanning tree (breadth first from ground, file order) and cut joints.

    ``loads``: (name, body, point) of a run's prescribed loads (config.run.PrescribedLoad) and
    hydrodynamic members (Run.load_points()), each three channels Fx_<name>, Fy_<name> (ground
    frame, at the point) and Mz_<name>, after the tool's and before the stop blocks' (which
    stay last). ``wet``: the bodies under water (Run.wet_bodies()), whose frames' motion the
    model then gives (mechanics.kane, the water loads of numeric.kernels.water)."""
    bodies = [BodyInfo(name, "rigid") for name in machine.bodies]
    for cname in machine.cylinders:
        bodies += [
            BodyInfo(f"{cname}_barrel", "barrel", cname),
            BodyInfo(f"{cname}_rod", "rod", cname),
        ]

    joints = [
        PinJoint(jn, *j.between[0].split("."), *j.between[1].split("."))
        for jn, j in machine.joints.items()
    ]
    joints += _cylinder_pins(machine)

    # graph edges between tree nodes: rigid bodies, cylinders (as one node) and ground
    edges = [
        (jn, tuple(j.between[0].split(".")), tuple(j.between[1].split(".")))
        for jn, j in machine.joints.items()
    ]
    for cname, (barrel_pin, rod_pin) in cylinder_joint_names(machine).items():
        cyl = machine.cylinders[cname]
        edges.append((barrel_pin, (cname, "barrel"), tuple(cyl.barrel_end.split("."))))
        edges.append((rod_pin, (cname, "rod"), tuple(cyl.rod_end.split("."))))

    placed = {GROUND}
    tree: list[TreeEdge] = []
    used: set[str] = set()
    frontier = [GROUND]
    while frontier:
        nxt = []
        for parent in frontier:
            for jname, end_a, end_b in edges:
                if jname in used:
                    continue
                for (node, node_pt), (par, par_pt) in ((end_a, end_b), (end_b, end_a)):
                    if par == parent and node not in placed:
                        tree.append(TreeEdge(node, jname, node_pt, par, par_pt))
                        placed.add(node)
                        used.add(jname)
                        nxt.append(node)
                        break
        frontier = nxt
    cut = tuple(j.name for j in joints if j.name not in used)

    points: dict[str, set[str]] = {b.name: set() for b in bodies}
    ground_points: set[str] = set()
    for j in joints:
        for body, pt in ((j.on, j.on_point), (j.by, j.by_point)):
            (ground_points.add(pt) if body == GROUND else points[body].add(pt))

    external: list[ExternalLoad] = []
    if machine.tool is not None:
        tb = machine.tool.body
        for label, pt in (
            ("edge", machine.tool.cutting_edge),
            ("payload", machine.tool.payload_centre),
        ):
            points[tb].add(pt)
            external.append(ExternalLoad(f"Fx_{label}", "fx", tb, pt))
            external.append(ExternalLoad(f"Fy_{label}", "fy", tb, pt))
        external.append(ExternalLoad("Mz_tool", "mz", tb, None))
    for name, body, pt in loads:
        points[body].add(pt)
        external.append(ExternalLoad(f"Fx_{name}", "fx", body, pt))
        external.append(ExternalLoad(f"Fy_{name}", "fy", body, pt))
        external.append(ExternalLoad(f"Mz_{name}", "mz", body, None))
    for sname, stop in machine.stops.items():
        other = None if stop.relative_to == GROUND else stop.relative_to
        points[stop.body].add(stop.pad)
        external.append(ExternalLoad(f"Fn_{sname}", "pad", stop.body, stop.pad, other))

    flexible = tuple(
        _flexible_info(machine, name, loads) for name, b in machine.bodies.items() if b.flexible
    )
    return Topology(
        machine=machine.name,
        bodies=tuple(bodies),
        joints=tuple(joints),
        cylinders=tuple(machine.cylinders),
        tree=tuple(tree),
        cut_joints=cut,
        points={b: tuple(sorted(p)) for b, p in points.items()},
        ground_points=tuple(sorted(ground_points)),
        external_loads=tuple(external),
        flexible=flexible,
        wet=tuple(b for b in machine.bodies if b in wet),
    )


def _flexible_info(machine: Machine, name: str, loads=()) -> FlexibleInfo:
    """The elastic coordinates of a flexible body: two per interface point beyond the root
    (:func:`member_interfaces`), one more at a stop block's hinge (:func:`turning_interfaces`)
    and its modes; two particles per coordinate and two for the chord (docs/flexible.md)."""
    interfaces = member_interfaces(machine, name, loads)
    n_q = 2 * len(interfaces) + len(turning_interfaces(machine, name, interfaces))
    n_q += machine.bodies[name].flexible.modes
    return FlexibleInfo(name, n_q, 2 * (1 + n_q))
