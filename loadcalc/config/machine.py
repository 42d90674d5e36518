"""Machine file schema (pydantic v2): rigid bodies, ground points, revolute joints, cylinders.

Every length is in metres, every mass in kilograms, every inertia in kg·m² (about the body's own
mass centre, out of the plane), every angle in radians. The ground frame has x forward (towards the
bucket) and y up; gravity acts along −y. A *point reference* is written ``body.point`` where
``body`` is a body name or ``ground``.

The structure checks here are per field (signs, ranges); cross-references (names that must
exist, degree-of-freedom count, assembly) are checked by :mod:`loadcalc.config.checks`, which
gathers every problem before reporting.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import (
    Field,
    NonNegativeFloat,
    PositiveFloat,
    model_validator,
)

from loadcalc.config.circuit import EndStop, Friction, Hydraulics
from loadcalc.config.strict import Strict, field_problems
from loadcalc.config.swing import Swing
from loadcalc.config.water import HydroMember

Vec2 = Annotated[tuple[float, float], Field(description="planar coordinates (x, y) [m]")]
PointRef = Annotated[
    str,
    Field(
        pattern=r"^[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*$",
        description="point reference 'body.point' (body may be 'ground')",
    ),
]
Name = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]

GROUND = "ground"


class Ground(Strict):
    """Fixed points of the machine frame (the inertial frame)."""

    points: dict[Name, Vec2] = Field(
        default_factory=dict, description="named points in the ground frame [m]"
    )


class MemberSection(Strict):
    """A stretch of a flexible member with one cross-section (docs/flexible.md)."""

    length: PositiveFloat = Field(description="length along the member's chord [m]")
    bending_stiffness: PositiveFloat = Field(description="E·I in the working plane [N·m²]")
    axial_stiffness: PositiveFloat = Field(description="E·A [N]")
    mass_per_length: PositiveFloat = Field(description="structural mass per length μ [kg/m]")


class FlexibleMember(Strict):
    """The body's member as an Euler–Bernoulli beam along its chord from ``root`` (clamped to
    the body's frame) to ``tip``, reduced by Craig–Bampton to the (u, w) of every jointed point
    on it and ``modes`` fixed-interface modes (docs/flexible.md). The member's structural mass
    (∫μ) is part of the body's ``mass``; the rest moves with the body's frame."""

    root: Name = Field(description="point of the body where the member is clamped")
    tip: Name = Field(description="point of the body at the member's far end")
    sections: list[MemberSection] = Field(
        min_length=1, description="the member's sections from the root; lengths sum to the chord"
    )
    modes: int = Field(default=2, ge=0, le=6, description="fixed-interface normal modes [-]")
    damping_ratio: float = Field(
        default=0.01,
        ge=0.0,
        le=0.2,
        description="structural damping: D = β·K, stiffness-proportional, with β = 2ζ/ω₁ so "
        "that the first bending mode has this damping ratio ζ [-] ([H]: ≤ 1 %)",
    )


class PlaneInertia(Strict):
    """A body's inertia tensor components on axes through its mass centre parallel to its
    frame's x and y (in the working plane); with ``inertia`` (I_zz) the whole tensor of a body
    symmetric about the plane (docs/swing.md)."""

    xx: NonNegativeFloat = Field(description="I_xx = ∫(y² + z²) dm [kg·m²]")
    yy: NonNegativeFloat = Field(description="I_yy = ∫(x² + z²) dm [kg·m²]")
    xy: float = Field(default=0.0, description="the product term I_xy = −∫x·y dm [kg·m²]")

    def tensor(self) -> tuple[float, float, float]:
        """(I_xx, I_yy, I_xy) [kg·m²]."""
        return (self.xx, self.yy, self.xy)


class Body(Strict):
    """A body of the linkage; its frame is fixed to it, points given in that frame. A body with
    ``flexible`` bends along its member (docs/flexible.md)."""

    mass: PositiveFloat = Field(description="mass [kg]")
    inertia: PositiveFloat = Field(
        description="moment of inertia about the mass centre, out-of-plane axis [kg·m²]"
    )
    mass_centre: Vec2 = Field(description="mass centre in the body frame [m]")
    points: dict[Name, Vec2] = Field(description="named points in the body frame [m]")
    angle_guess: float = Field(
        default=0.0,
        description="orientation of the body frame in the ground frame at the design pose, "
        "where assembly starts [rad]",
    )
    flexible: FlexibleMember | None = Field(
        default=None, description="the body's member bends (none: rigid)"
    )
    out_of_plane_inertia: PlaneInertia | None = Field(
        default=None,
        description="the inertia tensor's in-plane components about the mass centre; needed "
        "when a run swings: the body's yaw inertia follows its angle (docs/swing.md eq S1)",
    )

    @model_validator(mode="after")
    def _member(self) -> Body:
        if self.out_of_plane_inertia is not None:
            ixx, iyy, ixy = self.out_of_plane_inertia.tensor()
            mean, half = 0.5 * (ixx + iyy), math.hypot(0.5 * (ixx - iyy), ixy)
            low, high, izz = mean - half, mean + half, self.inertia
            if low < 0.0 or izz > low + high or high > low + izz:
                raise ValueError(
                    f"out_of_plane_inertia: principal moments {low:.4g}, {high:.4g} with "
                    f"inertia {izz:.4g} kg·m² are not a body's (each at most the sum of the "
                    "other two, none negative)"
                )
        f = self.flexible
        if f is None:
            return self
        problems = [
            f"flexible.{key}: '{name}' is not a point of the body ({', '.join(self.points)})"
            for key, name in (("root", f.root), ("tip", f.tip))
            if name not in self.points
        ]
        if problems:
            raise field_problems(problems)
        chord = math.dist(self.points[f.root], self.points[f.tip])
        given = sum(s.length for s in f.sections)
        if abs(given - chord) > 1e-3 * max(chord, 1.0):
            problems.append(
                f"flexible.sections: lengths sum to {given:g} m, the chord from {f.root} to "
                f"{f.tip} is {chord:.6g} m"
            )
        structural = sum(s.length * s.mass_per_length for s in f.sections)
        if structural > self.mass * (1.0 + 1e-9):
            problems.append(
                f"flexible.sections: the member's mass ∫μ = {structural:.6g} kg exceeds the "
                f"body's mass {self.mass:g} kg (the member is part of the body)"
            )
        elif (spare := self._rest_inertia()) < -1e-9 * max(self.inertia, 1.0):
            problems.append(
                f"inertia: the member's sections alone have {-spare:.4g} kg·m² more rotational "
                "inertia than the body about its mass centre (raise inertia or lower "
                "mass_per_length)"
            )
        if problems:
            raise field_problems(problems)
        return self

    def _rest_inertia(self) -> float:
        """The central inertia [kg·m²] left for the part of the body outside its member: the
        body's second moment about its frame origin minus the member's, as a line mass along
        the chord, ∫μ·|a + e·x|² dx, less the rest's own parallel-axis term (what
        mechanics.flexible_member.member_inertia splits off; negative when the sections cannot
        belong to this body)."""
        f = self.flexible
        a = self.points[f.root]
        b = self.points[f.tip]
        chord = math.dist(a, b)
        e = ((b[0] - a[0]) / chord, (b[1] - a[1]) / chord)
        m_mem, first, polar, x0 = 0.0, [0.0, 0.0], 0.0, 0.0
        for sec in f.sections:
            x1 = x0 + sec.length
            m = sec.mass_per_length * sec.length
            # ∫ (a + e x) dx and ∫ |a + e x|² dx over [x0, x1], |e| = 1
            mid = 0.5 * (x0 + x1)
            for k in range(2):
                first[k] += m * (a[k] + e[k] * mid)
            a_e = a[0] * e[0] + a[1] * e[1]
            polar += sec.mass_per_length * (
                (a[0] ** 2 + a[1] ** 2) * sec.length + a_e * (x1**2 - x0**2) + (x1**3 - x0**3) / 3.0
            )
            m_mem += m
            x0 = x1
        c = self.mass_centre
        rest = self.mass - m_mem
        body_polar = self.inertia + self.mass * (c[0] ** 2 + c[1] ** 2)
        if rest <= 1e-9 * self.mass:
            return body_polar - polar
        rc = [(self.mass * c[k] - first[k]) / rest for k in range(2)]
        return body_polar - polar - rest * (rc[0] ** 2 + rc[1] ** 2)


class Joint(Strict):
    """Revolute joint between two points; its reaction is the force on the first by the second."""

    between: tuple[PointRef, PointRef] = Field(
        description="the two coincident points 'on.point', 'by.point'"
    )


class CylinderPart(Strict):
    """Barrel or rod of a hydraulic cylinder, a body of its own sharing the cylinder axis."""

    mass: PositiveFloat = Field(description="mass of one cylinder's part [kg]")
    inertia: PositiveFloat = Field(
        description="moment of inertia of one cylinder's part about its mass centre [kg·m²]"
    )
    cg_distance: float = Field(
        ge=0.0,
        description="mass-centre distance from this part's own end pin, along the axis towards "
        "the other end [m]",
    )


class Cylinder(Strict):
    """Hydraulic cylinder between two points; its pin-to-pin length is an independent coordinate.

    ``count`` identical cylinders act in parallel in the plane: masses, inertias and force are
    multiplied by ``count``.
    """

    barrel_end: PointRef = Field(description="point the barrel is pinned to")
    rod_end: PointRef = Field(description="point the rod eye is pinned to")
    barrel_joint: Name | None = Field(
        default=None, description="name of the barrel-end revolute joint (default <cyl>_barrel_pin)"
    )
    rod_joint: Name | None = Field(
        default=None, description="name of the rod-end revolute joint (default <cyl>_rod_pin)"
    )
    count: int = Field(default=1, ge=1, description="identical cylinders in parallel [-]")
    bore: PositiveFloat = Field(description="piston (bore) diameter [m]")
    rod_diameter: PositiveFloat = Field(description="rod diameter [m]")
    length_min: PositiveFloat = Field(description="fully retracted pin-to-pin length [m]")
    length_max: PositiveFloat = Field(description="fully extended pin-to-pin length [m]")
    barrel: CylinderPart = Field(description="the barrel of one cylinder")
    rod: CylinderPart = Field(description="the rod of one cylinder")
    friction: Friction = Field(default_factory=Friction, description="seal friction, one cylinder")
    end_stop: EndStop = Field(
        default_factory=EndStop, description="cushion and stroke-end contact, one cylinder"
    )

    @model_validator(mode="after")
    def _ranges(self) -> Cylinder:
        if self.length_min >= self.length_max:
            raise ValueError(
                f"length_min {self.length_min} m must be below length_max {self.length_max} m"
            )
        if self.rod_diameter >= self.bore:
            raise ValueError(f"rod_diameter {self.rod_diameter} m must be below bore {self.bore} m")
        if self.end_stop.stiffness is None:  # the validated model holds the number it uses
            k = self.end_stop.rod_column_stiffness(self.rod_diameter, self.length_max)
            object.__setattr__(self, "end_stop", self.end_stop.model_copy(update={"stiffness": k}))
        return self


class Bucket(Strict):
    """Digging geometry of the bucket ([W] §2.3, Figs 9–11); needed for soil runs only."""

    width: PositiveFloat = Field(description="cutting width w [m]")
    edge_thickness: PositiveFloat = Field(description="bolt-on cutting-edge thickness [m]")
    penetration_width_factor: float = Field(
        default=0.5,
        gt=0.0,
        le=1.0,
        description="Bekker width b as a fraction of the edge thickness [-]; [W] found ½ best",
    )
    edge_angle_deg: float = Field(
        ge=-180.0,
        le=180.0,
        description="inclination of the bucket floor at the lip (heel → lip, pointing forward) "
        "in the bucket frame, i.e. at the design pose [deg]; α = this + bucket rotation",
    )
    edge_length: NonNegativeFloat = Field(description="length of the cutting-edge plate L_BOC [m]")
    floor_length: PositiveFloat = Field(
        description="curve length of the bucket floor, the critical engagement L_T,crit [m]"
    )
    heaped_capacity: PositiveFloat = Field(description="SAE J742 heaped capacity [m³]")
    rated_payload: PositiveFloat | None = Field(
        default=None, description="payload mass that ends bucket filling [kg] (none: no limit)"
    )


class Vehicle(Strict):
    """The vehicle behind the linkage, for the rimpull relation [W] (33)–(34)."""

    operating_mass: PositiveFloat = Field(description="vehicle operating mass M_vehicle [kg]")
    tyre_friction: float = Field(
        gt=0.0, le=1.5, description="dynamic tyre–ground friction coefficient μ_d [-]"
    )
    first_gear_speed: PositiveFloat = Field(description="first-gear speed V_gear1 [m/s]")
    # the chassis for the tipping load (loadcalc/statics/tipping.py): all four or none
    front_axle: Vec2 | None = Field(
        default=None,
        description="front wheels' ground contact (the front axle projected to the ground "
        "line), ground frame (x, y) [m]; the tipping line of a straight machine",
    )
    rear_axle: Vec2 | None = Field(
        default=None,
        description="rear wheels' ground contact (the rear axle projected to the ground line), "
        "ground frame (x, y) [m]; behind (−x of) front_axle",
    )
    mass_centre: Vec2 | None = Field(
        default=None,
        description="mass centre of the vehicle without the linkage (frame, engine, "
        "counterweight, cab), ground frame (x, y) [m]",
    )
    mass: PositiveFloat | None = Field(
        default=None,
        description="mass of the vehicle without the linkage [kg]; operating_mass = this + "
        "the linkage's bodies and cylinders",
    )

    @model_validator(mode="after")
    def _chassis(self) -> Vehicle:
        names = ("front_axle", "rear_axle", "mass_centre", "mass")
        given = [n for n in names if getattr(self, n) is not None]
        if given and len(given) < len(names):
            missing = ", ".join(n for n in names if n not in given)
            raise ValueError(f"{', '.join(given)} given without {missing} (all four or none)")
        if given and not self.front_axle[0] > self.rear_axle[0]:
            raise ValueError(
                f"front_axle x = {self.front_axle[0]:g} m is not ahead (+x) of rear_axle "
                f"x = {self.rear_axle[0]:g} m"
            )
        if given and not self.mass < self.operating_mass:
            raise ValueError(
                f"mass {self.mass:g} kg (without the linkage) is not below operating_mass "
                f"{self.operating_mass:g} kg"
            )
        return self


class Tool(Strict):
    """The working tool (bucket): which body it is and its named points."""

    body: Name = Field(description="the tool body (the bucket)")
    hinge_joint: Name = Field(description="the joint the tool rotates about (bucket hinge pin)")
    cutting_edge: Name = Field(description="point of the tool body at the cutting edge (P3)")
    payload_centre: Name = Field(description="point of the tool body at the payload mass centre")
    lift_cylinder: Name | None = Field(default=None, description="cylinder that lifts the boom")
    tilt_cylinder: Name | None = Field(default=None, description="cylinder that tilts the tool")
    tilt_rollback: Literal["extend", "retract"] = Field(
        default="extend", description="which tilt-cylinder motion rolls the bucket back (curls)"
    )
    bucket: Bucket | None = Field(default=None, description="digging geometry (soil runs)")


class StopBlock(Strict):
    """A stop block: a pad point of ``body`` meets a block face on ``relative_to`` (the two
    share a revolute joint, e.g. the bucket and the boom at the hinge pin), as a unilateral
    Hunt–Crossley contact (``loadcalc/physics/contact.py``).

    The pad swings about the shared hinge. Contact begins when the rotation of ``body``
    relative to ``relative_to``, from the design pose, passes ``contact_angle_deg`` in the
    direction ``closes``; the block face is the line through the pad's position at that
    instant along the hinge–pad radius, so the pad force acts perpendicular to that radius,
    at the pad, on both bodies (+ on ``body``, − on ``relative_to``). The pad barely slides on
    the face (its motion is normal to it), so friction does no work there and is not modelled.
    """

    body: Name = Field(description="the body carrying the pad (the bucket)")
    relative_to: Name = Field(description="the body carrying the block (the boom) or ground")
    pad: Name = Field(description="point of ``body`` that touches the block [body frame]")
    contact_angle_deg: float = Field(
        ge=-180.0, le=180.0, description="relative rotation from the design pose at contact [deg]"
    )
    closes: Literal["increasing", "decreasing"] = Field(
        description="contact when the relative rotation rises above (increasing: e.g. a "
        "roll-back stop) or falls below (decreasing: a dump stop) contact_angle_deg"
    )
    pad_area: PositiveFloat = Field(description="contact face area of the block [m²]")
    block_height: PositiveFloat = Field(description="height of the block, in compression [m]")
    plate_thickness: PositiveFloat = Field(
        description="thickness of the plates the block and the pad are welded to [m]"
    )
    plate_radius: PositiveFloat = Field(
        description="free radius of those plates around the block, to their stiffeners [m]"
    )
    elastic_modulus: PositiveFloat = Field(default=2.1e11, description="steel [Pa]")
    poisson_ratio: float = Field(default=0.3, ge=0.0, lt=0.5, description="steel [-]")
    stiffness: PositiveFloat | None = Field(
        default=None,
        description="contact stiffness [N/m]; default from the block and plate geometry "
        "(structural_stiffness)",
    )
    restitution: float = Field(
        default=0.5, gt=0.0, le=1.0, description="coefficient of restitution at reference_speed [-]"
    )
    reference_speed: PositiveFloat = Field(
        default=0.2, description="pad impact speed at which the restitution holds [m/s]"
    )

    @model_validator(mode="after")
    def _stiffness(self) -> StopBlock:
        if self.stiffness is None:  # the validated model always holds the number it uses
            object.__setattr__(self, "stiffness", self.structural_stiffness())
        return self

    def structural_stiffness(self) -> float:
        """Stiffness from the structure [N/m]: the block column E·A/h in series with the two
        plates it presses (boom side, bucket side), each a clamped circular plate under a
        central load, k = 16·π·D/a², D = E·t³/(12·(1 − ν²)) (Roark's Formulas for Stress and
        Strain, flat circular plate with fixed edge and central load)."""
        e, t, a = self.elastic_modulus, self.plate_thickness, self.plate_radius
        plate = 16.0 * 3.141592653589793 * e * t**3 / (12.0 * (1.0 - self.poisson_ratio**2))
        plate /= a**2
        column = e * self.pad_area / self.block_height
        return 1.0 / (1.0 / column + 2.0 / plate)


MAX_BODIES = 24  # four times the largest shipped linkage (6 bodies)
MAX_CYLINDERS = 12


def too_large(data) -> str | None:
    """Why machine-file data is beyond the size a machine may have (None: it is not), checked
    before anything else: the equations of motion grow about as the cube of the bodies (a
    6-body loader with 2 cylinders derives in 3 s), so a machine beyond the bound would be
    silent for many minutes and then of no use."""
    if isinstance(data, dict):
        for key, limit in (("bodies", MAX_BODIES), ("cylinders", MAX_CYLINDERS)):
            given = data.get(key)
            if isinstance(given, dict) and len(given) > limit:
                return (
                    f"{key}: {len(given)} {key}, more than the {limit} a machine may have "
                    "(its equations of motion would take hours to derive)"
                )
    return None


class Machine(Strict):
    """A planar linkage machine: the whole machine file."""

    name: Name = Field(description="identifier of the machine")
    description: str = Field(default="", description="free text")
    gravity: PositiveFloat = Field(default=9.81, description="gravity, along −y [m/s²]")
    ground: Ground = Field(default_factory=Ground, description="fixed pivots of the machine frame")
    bodies: dict[Name, Body] = Field(description="rigid bodies of the linkage, by name")
    joints: dict[Name, Joint] = Field(default_factory=dict, description="revolute joints, by name")
    cylinders: dict[Name, Cylinder] = Field(
        default_factory=dict, description="hydraulic cylinders, by name"
    )
    tool: Tool | None = Field(default=None, description="the working tool (the bucket)")
    hydraulics: Hydraulics | None = Field(
        default=None, description="the hydraulic circuit (needed by `loadcalc run`)"
    )
    stops: dict[Name, StopBlock] = Field(default_factory=dict, description="stop blocks, by name")
    vehicle: Vehicle | None = Field(default=None, description="vehicle (soil runs)")
    hydrodynamics: dict[Name, HydroMember] = Field(
        default_factory=dict,
        description="slender members that feel the water of a run with ``water`` (docs/water.md)",
    )
    swing: Swing | None = Field(
        default=None,
        description="the turntable and its drive (docs/swing.md); a run slews with ``swing: true``",
    )
    poses: dict[Name, dict[Name, PositiveFloat]] = Field(
        default_factory=dict,
        description="named poses, each the pin-to-pin length of every cylinder [m] "
        "(`loadcalc kinematics --pose`, the figures); none: derived from the strokes",
    )

    @model_validator(mode="before")
    @classmethod
    def _size(cls, data):
        why = too_large(data)
        if why:
            raise ValueError(why)
        return data

    @model_validator(mode="after")
    def _poses(self) -> Machine:
        problems = []
        for pname, lengths in self.poses.items():
            missing = [c for c in self.cylinders if c not in lengths]
            if missing:
                problems.append(f"poses.{pname}: no length for cylinder(s) {', '.join(missing)}")
            for cname, length in lengths.items():
                cyl = self.cylinders.get(cname)
                if cyl is None:
                    problems.append(f"poses.{pname}.{cname}: unknown cylinder")
                elif not cyl.length_min <= length <= cyl.length_max:
                    problems.append(
                        f"poses.{pname}.{cname}: {length} m is outside the stroke "
                        f"{cyl.length_min}…{cyl.length_max} m"
                    )
        if problems:
            raise field_problems(problems)
        return self
