"""Soil file schema ([W] §2.3, Table 1): wedge, adhesion, pile and Bekker parameters.

Angles in degrees in the file (``*_deg``), everything else SI.
"""

from __future__ import annotations

from pydantic import Field, NonNegativeFloat, PositiveFloat, model_validator

from loadcalc.config.strict import Strict


class Soil(Strict):
    """One soil with its source."""

    name: str = Field(description="identifier of the soil")
    source: str = Field(description="where the values come from, and which were chosen how")
    moisture_pct: NonNegativeFloat | None = Field(default=None, description="moisture [%]")
    density: PositiveFloat = Field(description="total (bulk) soil density γ [kg/m³]")
    phi_deg: float = Field(gt=0.0, lt=90.0, description="internal friction angle φ [deg]")
    delta_deg: float = Field(ge=0.0, lt=90.0, description="soil–tool friction angle δ [deg]")
    cohesion: NonNegativeFloat = Field(description="soil cohesion C [Pa]")
    adhesion: NonNegativeFloat = Field(description="soil–tool adhesion C_a [Pa]")
    surcharge: NonNegativeFloat = Field(default=0.0, description="surcharge q [Pa]")
    repose_deg: float = Field(gt=0.0, lt=90.0, description="pile angle of repose θ [deg]")
    bekker_n: PositiveFloat = Field(description="Bekker sinkage exponent n [-]")
    bekker_kc: NonNegativeFloat = Field(description="Bekker cohesive modulus k_c [N/m^(n+1)]")
    bekker_kphi: NonNegativeFloat = Field(description="Bekker frictional modulus k_φ [N/m^(n+2)]")

    @model_validator(mode="after")
    def _friction(self) -> Soil:
        if self.delta_deg > self.phi_deg:
            raise ValueError(
                f"delta_deg {self.delta_deg} exceeds phi_deg {self.phi_deg}: soil–tool friction "
                "cannot exceed the soil's internal friction"
            )
        return self
