"""Schema of the machine file's ``hydraulics`` section ([W] §2.2, Fig. 5) and of the
mechanical extras [W] named as missing (cylinder friction, end stops). SI units: Pa, m³, m²,
m³/s, N, N·s/m, N/m."""

from __future__ import annotations

from pydantic import Field, NonNegativeFloat, PositiveFloat, model_validator

from loadcalc.config.strict import Strict


def check_valve_table(throw, area) -> None:
    """A spool's area table: as long as its throws, two rows at least, throws increasing from
    0 to 1 (raises ValueError saying which)."""
    if len(throw) != len(area) or len(throw) < 2:
        raise ValueError("valve_throw and valve_area need the same length, at least 2")
    if any(b <= a for a, b in zip(throw, throw[1:], strict=False)):
        raise ValueError("valve_throw must increase")
    if throw[0] != 0.0 or throw[-1] != 1.0:
        raise ValueError("valve_throw must run from 0 to 1")


class Friction(Strict):
    """Cylinder seal friction, [H] eq (16): F_f = (F_c + μ_s·|F_hyd|)·tanh(v/v_s) + c_v·v,
    opposing motion; F_hyd = A_pis·P_pis − A_rod·P_rod, the hydraulic force ([W] 19), is the
    seal's normal load F_N (loadcalc/hydraulics/cylinder.py)."""

    coulomb: NonNegativeFloat = Field(default=0.0, description="Coulomb friction force [N]")
    load_coefficient: float = Field(
        default=0.0,
        ge=0.0,
        lt=1.0,
        description="μ_s of [H] eq (16): Coulomb friction per newton of hydraulic force [-]",
    )
    viscous: NonNegativeFloat = Field(default=0.0, description="viscous coefficient [N·s/m]")
    velocity_scale: PositiveFloat = Field(
        default=1e-3, description="speed over which the Coulomb force builds up (tanh) [m/s]"
    )


class EndStop(Strict):
    """End of stroke, values for one cylinder: the cushion, then the piston meeting the head
    (beyond length_max) or the cap (beyond length_min) as a Hunt–Crossley contact
    (``loadcalc/physics/contact.py``).

    Cushion ([W] names none; the physical device of mobile cylinders): over the last
    ``cushion_length`` of stroke a spear or collar closes the main exhaust port and the oil of
    the outflow chamber leaves through a groove (``cushion_area_piston`` at the cap end,
    ``cushion_area_rod`` at the head end), an orifice in series
    with the control valve (orifice law of the circuit, [W] eq 15). The throttle closes over
    the first ``cushion_entry`` of the cushion (the spear's chamfer). Inflow into the chamber
    bypasses the throttle through the cushion's check valve.
    """

    stiffness: PositiveFloat | None = Field(
        default=None,
        description="contact stiffness [N/m]; default (filled in by the cylinder) the rod "
        "column's axial stiffness E·(π·d²/4)/length_max, the softest member in the load path "
        "of a bottoming piston",
    )
    elastic_modulus: PositiveFloat = Field(
        default=2.1e11, description="Young's modulus of the rod for the default stiffness [Pa]"
    )
    restitution: float = Field(
        default=0.5, gt=0.0, le=1.0, description="coefficient of restitution at reference_speed [-]"
    )
    reference_speed: PositiveFloat = Field(
        default=0.1, description="impact speed at which the restitution holds [m/s]"
    )
    cushion_length: NonNegativeFloat = Field(
        default=0.0, description="cushioned stroke at each end [m] (0: no cushion)"
    )
    cushion_entry: PositiveFloat = Field(
        default=0.005, description="stroke over which the cushion throttle closes [m]"
    )
    cushion_area_piston: PositiveFloat | None = Field(
        default=None,
        description="groove (throttle) area of the cap-end cushion, piston side exhausting "
        "near length_min [m²]",
    )
    cushion_area_rod: PositiveFloat | None = Field(
        default=None,
        description="groove (throttle) area of the head-end cushion, rod side exhausting near "
        "length_max [m²]",
    )

    @model_validator(mode="after")
    def _cushion(self) -> EndStop:
        areas = (self.cushion_area_piston, self.cushion_area_rod)
        if self.cushion_length > 0.0 and None in areas:
            raise ValueError(
                "a cushion (cushion_length > 0) needs cushion_area_piston and cushion_area_rod"
            )
        if self.cushion_length > 0.0 and self.cushion_entry > self.cushion_length:
            raise ValueError("cushion_entry must not exceed cushion_length")
        return self

    def rod_column_stiffness(self, rod_diameter: float, length_max: float) -> float:
        """Axial stiffness of the rod column E·(π·d²/4)/length_max [N/m], the default."""
        return self.elastic_modulus * 0.25 * 3.141592653589793 * rod_diameter**2 / length_max


class Pump(Strict):
    """Load-sensing, positive-displacement pump ([W] §2.2): supply = highest load pressure +
    margin, capped by the relief; its flow is at most displacement × shaft speed × volumetric
    efficiency (or ``max_flow``). Above that flow the margin collapses and every function's
    meter-in flow is scaled by the same factor (flow sharing). Unlimited flow only with
    ``unlimited_flow: true``."""

    relief_pressure: PositiveFloat = Field(description="system relief, maximum supply [Pa]")
    margin: PositiveFloat = Field(description="load-sensing margin ΔP above the load [Pa]")
    standby_pressure: NonNegativeFloat | None = Field(
        default=None, description="supply with no function active [Pa] (default: margin)"
    )
    max_flow: PositiveFloat | None = Field(
        default=None, description="largest pump flow [m³/s] (instead of displacement × speed)"
    )
    displacement: PositiveFloat | None = Field(
        default=None, description="pump displacement per shaft revolution [m³/rev]"
    )
    shaft_speed: PositiveFloat | None = Field(
        default=None, description="pump shaft speed at the rated engine speed [rev/s]"
    )
    volumetric_efficiency: float = Field(
        default=0.95, gt=0.0, le=1.0, description="delivered / displaced flow [-]"
    )
    unlimited_flow: bool = Field(
        default=False, description="true: no flow limit (an idealised pump; say so explicitly)"
    )

    @model_validator(mode="after")
    def _flow(self) -> Pump:
        by_speed = self.displacement is not None or self.shaft_speed is not None
        if by_speed and (self.displacement is None or self.shaft_speed is None):
            raise ValueError("displacement and shaft_speed go together")
        given = sum([self.max_flow is not None, by_speed, self.unlimited_flow])
        if given != 1:
            raise ValueError(
                "state the pump flow once: max_flow, or displacement with shaft_speed, "
                "or unlimited_flow: true"
            )
        return self

    def flow_limit(self) -> float:
        """Largest delivered flow [m³/s] (inf when unlimited)."""
        if self.unlimited_flow:
            return float("inf")
        if self.max_flow is not None:
            return self.max_flow
        return self.displacement * self.shaft_speed * self.volumetric_efficiency


class Function(Strict):
    """One hydraulic function: a control valve feeding one cylinder (count in parallel)."""

    cylinder: str = Field(description="the cylinder this valve drives")
    valve_throw: tuple[float, ...] = Field(
        description="lever throw magnitudes, increasing from 0 to 1 [-]",
        json_schema_extra={"items": {"type": "number", "minimum": 0.0, "maximum": 1.0}},
    )
    valve_area: tuple[NonNegativeFloat, ...] = Field(description="orifice area at each throw [m²]")
    c1_in: PositiveFloat = Field(default=0.7, description="discharge coeff., piston side in [-]")
    c1_out: PositiveFloat = Field(default=0.7, description="discharge coeff., piston side out [-]")
    c2_in: PositiveFloat = Field(default=0.7, description="discharge coeff., rod side in [-]")
    c2_out: PositiveFloat = Field(default=0.7, description="discharge coeff., rod side out [-]")
    dead_volume_piston: PositiveFloat = Field(
        description="piston-side oil at full retraction plus hose and pipe volume [m³]"
    )
    dead_volume_rod: PositiveFloat = Field(
        description="rod-side oil at full extension plus hose and pipe volume [m³]"
    )
    port_relief_pressure: PositiveFloat = Field(
        description="cracking pressure of port reliefs [Pa]"
    )
    relief_conductance: PositiveFloat = Field(
        default=1e-7, description="port-relief flow per Pa above cracking [m³/(s·Pa)]"
    )
    makeup_conductance: PositiveFloat = Field(
        default=1e-7, description="anti-cavitation flow per Pa below tank pressure [m³/(s·Pa)]"
    )
    leakage_area: NonNegativeFloat = Field(
        default=0.0, description="valve area at zero throw (spool leakage) [m²]"
    )

    @model_validator(mode="after")
    def _table(self) -> Function:
        check_valve_table(self.valve_throw, self.valve_area)
        return self


class Hydraulics(Strict):
    """The circuit: fluid, pump, tank and one control valve per function."""

    oil_density: PositiveFloat = Field(default=900.0, description="oil density ρ_hyd [kg/m³]")
    bulk_modulus: PositiveFloat = Field(default=2.0e9, description="effective β_F [Pa]")
    tank_pressure: NonNegativeFloat = Field(default=0.0, description="tank pressure P_E [Pa]")
    laminar_band: PositiveFloat = Field(
        default=2e5, description="orifice Δp below which flow is laminar (regularised) [Pa]"
    )
    pump: Pump = Field(description="the load-sensing pump")
    functions: dict[str, Function] = Field(description="one control valve per function, by name")

    def function_of(self, cylinder: str) -> Function | None:
        """The function whose valve drives ``cylinder`` (at most one: config.checks), or None."""
        return next((f for f in self.functions.values() if f.cylinder == cylinder), None)

    def port_relief(self, cylinder: str) -> float | None:
        """The cracking pressure of ``cylinder``'s port reliefs [Pa]: the one lookup of it
        (None: no valve drives the cylinder)."""
        function = self.function_of(cylinder)
        return None if function is None else function.port_relief_pressure

    def relief_limit(self, cylinder: str) -> float:
        """The pressure that limits a sustained force of ``cylinder`` [Pa]: the pump's relief,
        capped by the cylinder's port relief where a valve drives it."""
        port = self.port_relief(cylinder)
        return self.pump.relief_pressure if port is None else min(self.pump.relief_pressure, port)
