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

from typing import Annotated, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    NonNegativeFloat,
    PositiveFloat,
    model_validator,
)

from loadcalc.config.circuit import EndStop, Friction, Hydraulics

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


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Ground(_Strict):
    """Fixed points of the machine frame (the inertial frame)."""

    points: dict[Name, Vec2] = Field(
        default_factory=dict, description="named points in the ground frame [m]"
    )


class Body(_Strict):
    """A rigid body of the linkage; its frame is fixed to it, points given in that frame."""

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


class Joint(_Strict):
    """Revolute joint between two points; its reaction is the force on the first by the second."""

    between: tuple[PointRef, PointRef] = Field(
        description="the two coincident points 'on.point', 'by.point'"
    )


class CylinderPart(_Strict):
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


class Cylinder(_Strict):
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
    barrel: CylinderPart
    rod: CylinderPart
    friction: Friction = Field(default_factory=Friction)
    end_stop: EndStop = Field(default_factory=EndStop)

    @model_validator(mode="after")
    def _ranges(self) -> Cylinder:
        if self.length_min >= self.length_max:
            raise ValueError(
                f"length_min {self.length_min} m must be below length_max {self.length_max} m"
            )
        if self.rod_diameter >= self.bore:
            raise ValueError(f"rod_diameter {self.rod_diameter} m must be below bore {self.bore} m")
        return self


class Bucket(_Strict):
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


class Vehicle(_Strict):
    """The vehicle behind the linkage, for the rimpull relation [W] (33)–(34)."""

    operating_mass: PositiveFloat = Field(description="vehicle operating mass M_vehicle [kg]")
    tyre_friction: float = Field(
        gt=0.0, le=1.5, description="dynamic tyre–ground friction coefficient μ_d [-]"
    )
    first_gear_speed: PositiveFloat = Field(description="first-gear speed V_gear1 [m/s]")


class Tool(_Strict):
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


class RotationalStop(_Strict):
    """A stop block limiting one body's rotation relative to another (bucket roll-back and dump
    stops on the boom). Angles are the change of the relative angle from the design pose."""

    body: Name = Field(description="the body whose rotation is limited (the bucket)")
    relative_to: Name = Field(description="the body carrying the stop blocks (boom) or ground")
    angle_min_deg: float = Field(description="lowest relative rotation from the design pose [deg]")
    angle_max_deg: float = Field(description="highest relative rotation from the design pose [deg]")
    stiffness: PositiveFloat = Field(default=5e7, description="contact stiffness [N·m/rad]")
    damping: float = Field(default=5e5, ge=0.0, description="contact damping [N·m·s/rad]")

    @model_validator(mode="after")
    def _range(self) -> RotationalStop:
        if self.angle_min_deg >= self.angle_max_deg:
            raise ValueError("angle_min_deg must be below angle_max_deg")
        return self


class Machine(_Strict):
    """A planar linkage machine: the whole machine file."""

    name: Name
    description: str = ""
    gravity: PositiveFloat = Field(default=9.81, description="gravity, along −y [m/s²]")
    ground: Ground = Field(default_factory=Ground)
    bodies: dict[Name, Body]
    joints: dict[Name, Joint] = Field(default_factory=dict)
    cylinders: dict[Name, Cylinder] = Field(default_factory=dict)
    tool: Tool | None = None
    hydraulics: Hydraulics | None = None
    stops: dict[Name, RotationalStop] = Field(default_factory=dict)
    vehicle: Vehicle | None = Field(default=None, description="vehicle (soil runs)")
