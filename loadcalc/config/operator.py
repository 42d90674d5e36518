"""Operator file: lever throw versus time per hydraulic function, piecewise linear ([W] §3)."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, model_validator


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class Lever(_Strict):
    """One lever: throw −1 (full retract) … 0 (closed) … +1 (full extend) at given times."""

    time: tuple[float, ...] = Field(description="breakpoint times, increasing [s]")
    throw: tuple[float, ...] = Field(description="lever throw at each time [-], −1…1")

    @model_validator(mode="after")
    def _table(self) -> Lever:
        if len(self.time) != len(self.throw) or len(self.time) < 1:
            raise ValueError("time and throw need the same, non-zero length")
        if any(b <= a for a, b in zip(self.time, self.time[1:], strict=False)):
            raise ValueError("time must increase")
        bad = [x for x in self.throw if not -1.0 <= x <= 1.0]
        if bad:
            raise ValueError(f"throw {bad[0]} is outside −1…1")
        return self


class Operator(_Strict):
    """Lever programmes, one per function (a function without a lever stays closed)."""

    name: str
    description: str = ""
    levers: dict[str, Lever]
