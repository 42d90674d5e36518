"""Water around the machine: the slender members that feel it (machine file, per body) and the
water itself (run file: its level, density and current). Loads by strip theory, docs/water.md:
drag ½·ρ·C_D·D·|u_n|·u_n per unit length (eq W1), added mass ρ·C_A·A (eq W2) and buoyancy ρ·g·V
of the submerged part at its centre (eq W3). SI units: m, m², m³, kg/m³, m/s.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, NonNegativeFloat, PositiveFloat, model_validator

from loadcalc.config.strict import Strict, table_problem

Name = Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]


class HydroMember(Strict):
    """A slender part of a body under water, as a straight line of strips from ``end_a`` to
    ``end_b`` (two points of the body). The water loads of its strips act on the body; their
    resultant is reported at ``end_a`` (channels Fx/Fy/Mz_water_<member>)."""

    body: Name = Field(description="the (rigid) body the member belongs to")
    end_a: Name = Field(description="point of the body at one end of the member's line")
    end_b: Name = Field(description="point of the body at its other end")
    diameter: PositiveFloat = Field(
        description="drag width D across the line: the diameter of a tube, the width a box or "
        "a bucket shows to a flow across it [m]"
    )
    drag_coefficient: NonNegativeFloat = Field(
        default=1.0, description="C_D for flow across the line [-] ([H]: 1 where unknown)"
    )
    added_mass_coefficient: NonNegativeFloat = Field(
        default=1.0, description="C_A for motion across the line [-] ([H]: 1 where unknown)"
    )
    added_mass_area: PositiveFloat | None = Field(
        default=None,
        description="section area A the added mass ρ·C_A·A per length refers to [m²] "
        "(default π·D²/4, a circular cylinder's)",
    )
    displaced_volume: NonNegativeFloat = Field(
        description="the volume the member displaces when wholly submerged [m³]: its steel, "
        "and sealed spaces, not flooded ones"
    )
    buoyancy_centre: tuple[float, float] | None = Field(
        default=None,
        description="centre of that volume in the body frame [m] (default: the line's middle); "
        "the volume is spread evenly along a line through it parallel to the member",
    )
    strips: int = Field(default=20, ge=1, le=200, description="strips along the line [-]")

    def section_area(self) -> float:
        """A [m²]: the given area, else a circular section's π·D²/4."""
        if self.added_mass_area is not None:
            return self.added_mass_area
        return 3.141592653589793 * self.diameter**2 / 4.0


class Current(Strict):
    """A horizontal current in the working plane, its speed given over depth below the still
    water level and interpolated linearly between (held beyond the table's ends)."""

    depth: tuple[NonNegativeFloat, ...] = Field(
        min_length=1, description="depths below the still water level, increasing [m]"
    )
    speed: tuple[float, ...] = Field(
        min_length=1, description="current speed at those depths, + along x (forward) [m/s]"
    )

    @model_validator(mode="after")
    def _table(self) -> Current:
        why = table_problem(self.depth, self.speed, "depth", "speed")
        if why:
            raise ValueError(why)
        if any(abs(v) > 10.0 for v in self.speed):
            raise ValueError("speed: a current beyond 10 m/s is not a dredging site")
        return self


class Water(Strict):
    """The water the machine works in (a run's ``water``): the machine file's hydrodynamic
    members feel it below ``level``. No waves: the water's own acceleration is zero, so the
    Froude–Krylov force is the buoyancy alone (docs/water.md)."""

    level: float = Field(description="still water level, y in the ground frame [m]")
    density: float = Field(
        default=1025.0, ge=990.0, le=1300.0, description="water density ρ [kg/m³] (sea water)"
    )
    current: Current | None = Field(default=None, description="current over depth (none: still)")
