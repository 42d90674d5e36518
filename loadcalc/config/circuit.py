"""Schema of the machine file's ``hydraulics`` section ([W] §2.2, Fig. 5) and of the
mechanical extras [W] named as missing (cylinder friction, end stops). SI units: Pa, m³, m²,
m³/s, N, N·s/m, N/m."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, NonNegativeFloat, PositiveFloat, model_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Friction(_Strict):
    """Cylinder seal friction, [H] eq (16): F_f = F_c·tanh(v/v_s) + c_v·v, opposing motion."""

    coulomb: NonNegativeFloat = Field(default=0.0, description="Coulomb friction force [N]")
    viscous: NonNegativeFloat = Field(default=0.0, description="viscous coefficient [N·s/m]")
    velocity_scale: PositiveFloat = Field(
        default=1e-3, description="speed over which the Coulomb force builds up (tanh) [m/s]"
    )


class EndStop(_Strict):
    """End of stroke: a hydraulic cushion near each end, then a stiff spring-damper beyond
    length_min and length_max (the cylinder bottoms out). Values for one cylinder."""

    stiffness: PositiveFloat = Field(default=2e8, description="contact stiffness [N/m]")
    damping: NonNegativeFloat = Field(default=2e6, description="contact damping [N·s/m]")
    cushion_length: PositiveFloat = Field(default=0.05, description="cushioned stroke [m]")
    cushion_damping: NonNegativeFloat = Field(
        default=2e6, description="cushion damping at the end of stroke [N·s/m]"
    )


class Pump(_Strict):
    """Load-sensing pump: supply = highest load pressure + margin, capped by the relief."""

    relief_pressure: PositiveFloat = Field(description="system relief, maximum supply [Pa]")
    margin: PositiveFloat = Field(description="load-sensing margin ΔP above the load [Pa]")
    standby_pressure: NonNegativeFloat | None = Field(
        default=None, description="supply with no function active [Pa] (default: margin)"
    )
    max_flow: PositiveFloat | None = Field(
        default=None,
        description="largest pump flow [m³/s]; above it every function's meter-in flow is "
        "scaled by the same factor (flow sharing); default unlimited",
    )


class Function(_Strict):
    """One hydraulic function: a control valve feeding one cylinder (count in parallel)."""

    cylinder: str = Field(description="the cylinder this valve drives")
    valve_throw: tuple[float, ...] = Field(description="lever throw magnitudes, increasing [-]")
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
        if len(self.valve_throw) != len(self.valve_area) or len(self.valve_throw) < 2:
            raise ValueError("valve_throw and valve_area need the same length, at least 2")
        if any(b <= a for a, b in zip(self.valve_throw, self.valve_throw[1:], strict=False)):
            raise ValueError("valve_throw must increase")
        if self.valve_throw[0] != 0.0 or self.valve_throw[-1] != 1.0:
            raise ValueError("valve_throw must run from 0 to 1")
        return self


class Hydraulics(_Strict):
    """The circuit: fluid, pump, tank and one control valve per function."""

    oil_density: PositiveFloat = Field(default=900.0, description="oil density ρ_hyd [kg/m³]")
    bulk_modulus: PositiveFloat = Field(default=2.0e9, description="effective β_F [Pa]")
    tank_pressure: NonNegativeFloat = Field(default=0.0, description="tank pressure P_E [Pa]")
    laminar_band: PositiveFloat = Field(
        default=2e5, description="orifice Δp below which flow is laminar (regularised) [Pa]"
    )
    pump: Pump
    functions: dict[str, Function]
