"""Operator file: lever throw versus time per hydraulic function, piecewise linear ([W] §3)."""

from __future__ import annotations

from pydantic import Field, model_validator

from loadcalc.config.strict import Strict


class Lever(Strict):
    """One lever: throw −1 (full retract) … 0 (closed) … +1 (full extend) at given times."""

    time: tuple[float, ...] = Field(description="breakpoint times, increasing [s]")
    throw: tuple[float, ...] = Field(
        description="lever throw at each time [-], −1…1",
        json_schema_extra={"items": {"type": "number", "minimum": -1.0, "maximum": 1.0}},
    )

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


class DigCommands(Strict):
    """The operator of a dig cycle ([W] §3, Fig. 14), phase by phase.

    Phase 1 (crowding) keeps every lever closed. In Phase 2 (filling) the ``filling`` template
    is followed, its time counted from the start of Phase 2, while the forward speed V stays in
    ``speed_band``; outside the band each function's throw deviates from the template by
    ``band_gain`` × e, e = V_low − V below the band, V_high − V above it (0 inside), clipped
    between closed and full throw in the direction the gain acts (the operator throws a lever
    more or less, never the other way; docs/dig_cycle.md). Phase 3 (rollback) holds the
    ``rollback`` throws until full roll; then the levers return to closed over
    ``release_time``.
    The tilt function's throws here are written as *positive = roll back*, whichever way the
    machine's tilt cylinder moves to roll back (``tool.tilt_rollback``).
    """

    filling: dict[str, Lever] = Field(
        min_length=1, description="Phase 2 template, time from its start [s] (one lever at least)"
    )
    rollback: dict[str, float] = Field(
        description="Phase 3 throws held until full roll [-], −1…1",
        json_schema_extra={
            "additionalProperties": {"type": "number", "minimum": -1.0, "maximum": 1.0}
        },
    )
    speed_band: tuple[float, float] = Field(
        default=(0.25, 0.5), description="forward-speed band the operator keeps [m/s]"
    )
    band_gain: dict[str, float] = Field(
        default_factory=dict, description="throw deviation per speed error, per function [s/m]"
    )
    release_time: float = Field(
        default=0.2, gt=0.0, description="levers return from the rollback throws to closed [s]"
    )

    @model_validator(mode="after")
    def _check(self) -> DigCommands:
        lo, hi = self.speed_band
        if not 0.0 <= lo < hi:
            raise ValueError(f"speed_band {self.speed_band}: need 0 ≤ low < high [m/s]")
        bad = {k: v for k, v in self.rollback.items() if not -1.0 <= v <= 1.0}
        if bad:
            name, value = next(iter(bad.items()))
            raise ValueError(f"rollback throw {value} of '{name}' is outside −1…1")
        return self


class ServoCylinder(Strict):
    """A cylinder held by a position servo ([H] Table 1): F = F₀ + K·(L_ref − L) + c·(L̇_ref − L̇)."""

    stiffness: float = Field(gt=0.0, description="K: force per length error [N/m]")
    damping: float = Field(ge=0.0, description="c: force per rate error [N·s/m]")


class ServoPath(Strict):
    """The tool's cutting edge follows straight segments from where it is at t = 0 through
    the way-points at a constant speed, the tool's angle turning linearly along the way."""

    start: float = Field(default=0.0, ge=0.0, description="when the edge sets off [s]")
    points: tuple[tuple[float, float], ...] = Field(
        min_length=1, description="way-points of the cutting edge, ground frame [m]"
    )
    speed: float = Field(gt=0.0, description="speed along the path [m/s]")
    tool_angle_deg: tuple[float, ...] | None = Field(
        default=None,
        description="the tool body's angle at each way-point, ground frame [deg] (default: "
        "held at its angle at t = 0)",
    )
    relative: bool = Field(
        default=False,
        description="points and angles are offsets from the edge's position and the tool's "
        "angle at t = 0 (else ground-frame positions and angles)",
    )

    @model_validator(mode="after")
    def _angles(self) -> ServoPath:
        if self.tool_angle_deg is not None and len(self.tool_angle_deg) != len(self.points):
            raise ValueError(
                f"tool_angle_deg: {len(self.tool_angle_deg)} angles for {len(self.points)} points"
            )
        return self


class Servo(Strict):
    """Every cylinder a position servo instead of valves and chambers ([H] §3, Table 1 read as
    such a servo): its force is F₀ + K·(L_ref − L) + c·(L̇_ref − L̇), F₀ the force holding the
    initial pose. L_ref holds the initial length, or follows a tool path through inverse
    kinematics (docs/servo.md). Chamber pressures are not modelled (held at t = 0 values); the
    stroke-end contacts act as in a valve-driven run."""

    cylinders: dict[str, ServoCylinder] = Field(description="every cylinder of the machine")
    path: ServoPath | None = Field(default=None, description="the tool path (default: hold)")
    sample_interval: float = Field(
        default=0.005, gt=0.0, description="spacing of the reference-length tables [s]"
    )


class Operator(Strict):
    """Lever programmes, one per function (a function without a lever stays closed)."""

    name: str = Field(description="identifier of the operator programme")
    description: str = Field(default="", description="free text")
    levers: dict[str, Lever] = Field(
        default_factory=dict, description="lever programme per hydraulic function, by name"
    )
    dig: DigCommands | None = Field(default=None, description="dig-cycle commands (soil runs)")
    servo: Servo | None = Field(
        default=None, description="position servo of every cylinder instead of the valves"
    )

    @model_validator(mode="after")
    def _one_kind(self) -> Operator:
        if self.servo is not None and (self.levers or self.dig is not None):
            raise ValueError("servo: a servo operator has no levers and no dig commands")
        return self
