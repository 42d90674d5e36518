"""Tolerance file schema: the bands within which the real machines, soils and operators lie
about a run's nominal values (docs/robustness.md). Each band is on a dotted path of the
resolved run, as ``--set`` and a sweep's parameters are (``machine.stops.rollback.
contact_angle_deg``, ``soil.phi_deg``, ...), with its kind and where it comes from:

- ``offset``: the nominal value plus [low, high] (a stop angle ±2°);
- ``scale``: the nominal value times [low, high] (a cushion groove ×0.7…1.3);
- ``interval``: [low, high] itself (a soil's φ over its published range).

A band may say how its values are distributed within it (``distribution``: ``uniform``, or
``normal`` about the nominal with standard deviation ``sd`` in the band's units); the worst
case is searched over the whole band either way.
"""

from __future__ import annotations

from typing import Literal

from pydantic import Field, PositiveFloat, model_validator

from loadcalc.config.strict import Strict


class Band(Strict):
    """One field's band."""

    kind: Literal["offset", "scale", "interval"] = Field(
        description="offset: nominal + [low, high]; scale: nominal × [low, high]; interval: "
        "[low, high] in the field's unit"
    )
    low: float = Field(description="lower end, in the kind's terms (the field's unit, or [-])")
    high: float = Field(description="upper end, in the kind's terms (the field's unit, or [-])")
    distribution: Literal["uniform", "normal"] = Field(
        default="uniform",
        description="how the values are spread within the band, where it is known",
    )
    sd: PositiveFloat | None = Field(
        default=None,
        description="standard deviation of a normal distribution about the nominal, in the "
        "kind's terms (the field's unit, or [-] for scale)",
    )
    source: str = Field(
        min_length=1, description="where the band comes from: a drawing, a standard, a paper"
    )

    @model_validator(mode="after")
    def _band(self) -> Band:
        if not self.low < self.high:
            raise ValueError(f"low {self.low:g} must be below high {self.high:g}")
        if self.kind == "scale" and self.low <= 0.0:
            raise ValueError(f"a scale band's low end must be above 0, got {self.low:g}")
        if (self.distribution == "normal") != (self.sd is not None):
            raise ValueError("a normal distribution needs sd, and only it")
        return self

    def limits(self, nominal: float) -> tuple[float, float]:
        """The band's ends in the field's unit about ``nominal``."""
        if self.kind == "offset":
            return nominal + self.low, nominal + self.high
        if self.kind == "scale":
            a, b = nominal * self.low, nominal * self.high
            return (a, b) if a <= b else (b, a)
        return self.low, self.high


class ToleranceFile(Strict):
    """A tolerance file: named bands on the fields of a run (docs/robustness.md)."""

    name: str = Field(description="identifier of the tolerance set")
    description: str = Field(default="", description="free text")
    bands: dict[str, Band] = Field(
        min_length=1,
        description="dotted path of the resolved run → its band (one band a field)",
    )
