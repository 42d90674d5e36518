"""Swing: the working plane carried on a turntable about the vertical axis at the slew centre,
driven by a hydraulic motor (machine file ``swing:``; a run slews with ``swing: true``).
docs/swing.md: the yaw inertia J(q) (eq S1), the coupled equations (S2–S3), the motor's
chambers (S4–S5) and its torsional stiffness β·D²·(1/V_A + 1/V_B) (S6). SI units: m, kg·m²,
m³/rad, Pa, N·m, N·m·s/rad, rad/s.
"""

from __future__ import annotations

from pydantic import Field, NonNegativeFloat, PositiveFloat, model_validator

from loadcalc.config.circuit import check_valve_table
from loadcalc.config.strict import Strict

SWING_FUNCTION = "swing"
"""The name of the swing motor's valve: its lever in an operator file is ``levers.swing``."""


class SwingFriction(Strict):
    """Friction of the slew ring and the motors, referred to the slew axis, the cylinders' law
    ([H] eq 16) in torque: T_f = (T_c + μ_s·|T_hyd|)·tanh(ω/ω_s) + c_v·ω."""

    coulomb: NonNegativeFloat = Field(default=0.0, description="Coulomb friction torque [N·m]")
    load_coefficient: float = Field(
        default=0.0,
        ge=0.0,
        lt=1.0,
        description="μ_s: Coulomb torque per N·m of hydraulic torque D·(p_A − p_B) [-]",
    )
    viscous: NonNegativeFloat = Field(default=0.0, description="viscous coefficient [N·m·s/rad]")
    velocity_scale: PositiveFloat = Field(
        default=1e-3, description="slew rate over which the Coulomb torque builds up [rad/s]"
    )


class SwingMotor(Strict):
    """The swing drive: hydraulic motors through their gearboxes on the slew ring, one valve,
    two lines A and B. Referred to the slew axis: ``displacement`` is the oil the motors take
    per radian of slew (motor displacement per revolution × the gear ratio / 2π, all motors
    together), so the torque is D·(p_A − p_B) and the lines' flow D·ω. Throw > 0 feeds line A
    and slews positive (counter-clockwise seen from above, the tip towards +z). The chambers,
    valve, crossover relief and make-up laws are the cylinders' ([W] 15–18)."""

    displacement: PositiveFloat = Field(
        description="oil per radian of slew, all motors, through the gear [m³/rad]"
    )
    dead_volume_a: PositiveFloat = Field(
        description="oil in line A: the motors' A sides, manifold and hoses [m³]"
    )
    dead_volume_b: PositiveFloat = Field(description="oil in line B [m³]")
    valve_throw: tuple[float, ...] = Field(
        description="lever throw magnitudes, increasing from 0 to 1 [-]",
        json_schema_extra={"items": {"type": "number", "minimum": 0.0, "maximum": 1.0}},
    )
    valve_area: tuple[NonNegativeFloat, ...] = Field(description="orifice area at each throw [m²]")
    c_in: PositiveFloat = Field(default=0.7, description="discharge coefficient, meter-in [-]")
    c_out: PositiveFloat = Field(default=0.7, description="discharge coefficient, meter-out [-]")
    port_relief_pressure: PositiveFloat = Field(
        description="cracking pressure of the lines' (crossover) reliefs [Pa]"
    )
    relief_conductance: PositiveFloat = Field(
        default=1e-7, description="relief flow per Pa above cracking [m³/(s·Pa)]"
    )
    makeup_conductance: PositiveFloat = Field(
        default=1e-7, description="anti-cavitation flow per Pa below tank pressure [m³/(s·Pa)]"
    )
    leakage_area: NonNegativeFloat = Field(
        default=0.0, description="valve area at zero throw (spool leakage) [m²]"
    )
    friction: SwingFriction = Field(
        default_factory=SwingFriction, description="slew ring and motor friction"
    )

    @model_validator(mode="after")
    def _table(self) -> SwingMotor:
        check_valve_table(self.valve_throw, self.valve_area)
        return self

    def stiffness(self, bulk_modulus: float) -> float:
        """Torsional stiffness of the closed lines β·D²·(1/V_A + 1/V_B) [N·m/rad], eq S6 (the
        cylinders' β·A²/V, [H] eqs 11–13, with D for A)."""
        d = self.displacement
        return bulk_modulus * d * d * (1.0 / self.dead_volume_a + 1.0 / self.dead_volume_b)


class Swing(Strict):
    """The turntable: the machine's plane slews about the vertical through ``axis_x``."""

    axis_x: float = Field(
        description="x of the slew axis in the machine's plane (the vertical through it) [m]"
    )
    upper_inertia: NonNegativeFloat = Field(
        description="yaw inertia about the slew axis of what slews but is not a body of the "
        "linkage: house, engine, counterweight, the turntable itself [kg·m²]"
    )
    motor: SwingMotor | None = Field(
        default=None,
        description="the swing drive; none: a free turntable, no drive and no brake (for "
        "checks: the yaw angular momentum is conserved)",
    )
