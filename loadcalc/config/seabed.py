"""The seabed a backhoe dredge cuts (a run's ``seabed``): its surface, its material and the
cut the bucket's teeth make (docs/cutting.md; Miedema's cutting model, loadcalc.physics.soil.
miedema). SI units: m, Pa, kg/m³, m/s; angles in degrees in the file."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, PositiveFloat, model_validator

from loadcalc.config.strict import Strict, field_problems, table_problem


class Profile(Strict):
    """The seabed surface in the working plane: heights at increasing x, ground frame, linear
    between the points and level beyond them."""

    x: tuple[float, ...] = Field(min_length=1, description="positions, increasing [m]")
    y: tuple[float, ...] = Field(min_length=1, description="the surface's height there [m]")

    @model_validator(mode="after")
    def _table(self) -> Profile:
        why = table_problem(self.x, self.y, "x", "y")
        if why:
            raise ValueError(why)
        return self


class Seabed(Strict):
    """What the tool's cutting edge cuts where it is below the surface: sand (water-saturated,
    fully cavitating: needs the run's ``water``), clay (flow type, undrained) or rock and loose
    material by specific energy ([H] eq 14)."""

    profile: Profile = Field(description="the seabed surface")
    material: Literal["sand", "clay", "rock"] = Field(description="what is cut")
    density: float = Field(
        default=2000.0,
        ge=1100.0,
        le=3000.0,
        description="the seabed's saturated bulk density [kg/m³] (the layer's submerged weight "
        "and inertia)",
    )
    friction_angle_deg: float = Field(
        default=30.0, ge=15.0, le=45.0, description="sand: internal friction angle φ [deg]"
    )
    interface_friction_deg: float = Field(
        default=20.0, ge=0.0, le=40.0, description="sand: soil–steel friction angle δ [deg]"
    )
    cohesion: float = Field(
        default=0.0, ge=0.0, le=1.0e6, description="clay: undrained shear strength c [Pa]"
    )
    adhesion: float = Field(
        default=0.0, ge=0.0, le=1.0e6, description="clay: adhesion a on the blade [Pa]"
    )
    specific_energy: float = Field(
        default=0.0, ge=0.0, le=1.0e9, description="rock: specific cutting energy E [Pa = J/m³]"
    )
    cut_width: PositiveFloat = Field(description="width w of the cut, the bucket's [m]")
    blade_height: PositiveFloat = Field(
        description="height h_b of the teeth and lip the layer slides up [m]"
    )
    blade_angle_offset_deg: float = Field(
        default=0.0,
        ge=-60.0,
        le=60.0,
        description="the blade angle α is the angle between the tool's line (cutting edge → "
        "hinge) and the cut behind the edge, plus this [deg]",
    )
    mobilisation_speed: PositiveFloat = Field(
        default=0.02,
        description="the cut's forces rise smoothly from 0 to full as the edge's speed rises "
        "to this [m/s] (a stalled edge cuts nothing)",
    )

    @model_validator(mode="after")
    def _material(self) -> Seabed:
        problems = []
        if self.material == "clay" and self.cohesion <= 0.0:
            problems.append("cohesion: a clay needs its undrained shear strength (> 0 Pa)")
        if self.material == "rock" and self.specific_energy <= 0.0:
            problems.append("specific_energy: rock needs its specific energy (> 0 Pa)")
        if self.friction_angle_deg + self.interface_friction_deg >= 75.0:
            problems.append("interface_friction_deg: φ + δ ≥ 75° leaves no admissible shear angle")
        if problems:
            raise field_problems(problems)
        return self
