"""Load-case catalogue schema: the standard static cases a loader is signed off against, one
machine, each case with the standard it follows and a design factor (docs/loadcases.md).

    name: powerllel_standard_cases
    machine: ../machines/powerllel_loader.yaml      # relative to the catalogue file
    cases:
      - {name: breakout_tilt, kind: breakout, circuit: tilt, standard: "ISO 14397-2"}
      - {name: stall_edge, kind: relief_stall, against: edge, standard: "...", design_factor: 1}

Kinds: ``breakout`` (loadcalc.statics.breakout, capped by tipping), ``tipping`` (the static tipping
load at the tipping pose, loadcalc.statics.tipping), ``rated_load`` (``fraction`` of it, the rated
operating capacity), ``lift_capacity`` (the hydraulic lift capacity's governing pose),
``relief_stall`` (loadcalc.statics.stall, against the pinned ``edge`` or the ``stops``), ``static``
(a ``pose`` and ``loads`` on the bucket). Every case's loads are multiplied by its
``design_factor`` (loadcalc.statics.equilibrium.static_histories).
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, PositiveFloat, model_validator

from loadcalc.config.machine import Machine, Name, Vec2
from loadcalc.config.strict import Strict
from loadcalc.core.errors import ConfigError, Issue

KINDS = ("breakout", "tipping", "rated_load", "lift_capacity", "relief_stall", "static")


class BucketLoad(Strict):
    """A force on the bucket at one of its points (ground frame)."""

    point: Name = Field(description="a point of the tool body (machine file), e.g. P3 [-]")
    fx: float = Field(default=0.0, description="force on the bucket, +x (forwards) [N]")
    fy: float = Field(default=0.0, description="force on the bucket, +y (up) [N]")


class CatalogueCase(Strict):
    """One load case of the catalogue."""

    name: Name = Field(description="case name (a file name in the results) [-]")
    kind: Literal[KINDS] = Field(description="what the case computes (module doc) [-]")
    standard: str = Field(
        min_length=1, description="the standard or practice the case follows, as cited [-]"
    )
    design_factor: float = Field(
        default=1.0,
        gt=0.0,
        le=5.0,
        description="factor on every load of the case, self-weight included [-]",
    )
    description: str = Field(default="", description="free text [-]")
    circuit: Literal["tilt", "lift"] | None = Field(
        default=None, description="breakout: the circuit at relief [-]"
    )
    offset: PositiveFloat = Field(
        default=0.1, description="breakout: load point behind the cutting-edge tip [m]"
    )
    lift_length: PositiveFloat | None = Field(
        default=None,
        description="breakout: lift-cylinder length of the pose (default: edge at ground) [m]",
    )
    fraction: float = Field(
        default=0.5,
        gt=0.0,
        le=1.0,
        description="rated_load: fraction of the static tipping load (ISO 14397-1: 0.5) [-]",
    )
    against: Literal["edge", "stops"] | None = Field(
        default=None, description="relief_stall: the pinned cutting edge or the stop blocks [-]"
    )
    grid: int = Field(
        default=41,
        ge=2,
        le=401,
        description="relief_stall: lengths per cylinder stroke of the pose grid [-]",
    )
    refine: int = Field(
        default=2,
        ge=0,
        le=5,
        description="relief_stall: refinements around the governing poses [-]",
    )
    tyre_friction: float | None = Field(
        default=None,
        gt=0.0,
        le=1.5,
        description="relief_stall: the tyres' friction coefficient μ_d on this case's floor, "
        "in place of the machine file's vehicle.tyre_friction [-]",
    )
    pose: Name | dict[Name, PositiveFloat] | None = Field(
        default=None,
        description="static: a named pose of the machine file, or every cylinder's length [m]",
    )
    edge: Vec2 | None = Field(
        default=None,
        description="static: the cutting edge's position, ground frame, instead of a pose: "
        "the cylinder lengths by inverse kinematics [m]",
    )
    loads: list[BucketLoad] = Field(default_factory=list, description="static: bucket loads")

    @model_validator(mode="after")
    def _fields(self) -> CatalogueCase:
        need = {"breakout": ("circuit",), "relief_stall": ("against",)}
        missing = [f for f in need.get(self.kind, ()) if getattr(self, f) is None]
        if missing:
            raise ValueError(f"a {self.kind} case needs {', '.join(missing)}")
        if self.kind == "static" and (self.pose is None) == (self.edge is None):
            raise ValueError("a static case needs a pose or an edge position, one of them")
        return self


class Catalogue(Strict):
    """A load-case catalogue file."""

    name: Name = Field(description="catalogue name [-]")
    description: str = Field(default="", description="free text [-]")
    machine: str = Field(description="machine file, relative to the catalogue file [-]")
    cases: list[CatalogueCase] = Field(min_length=1, description="the load cases")

    @model_validator(mode="after")
    def _unique(self) -> Catalogue:
        names = [c.name for c in self.cases]
        twice = sorted({n for n in names if names.count(n) > 1})
        if twice:
            raise ValueError(f"case names given twice: {', '.join(twice)}")
        return self


def load_catalogue(path: str | Path) -> tuple[Catalogue, Machine, dict]:
    """(catalogue, its machine, the machine file's data) from a catalogue file; ConfigError
    naming the file and the field on bad input (a static case's pose checked against the
    machine's cylinders and poses)."""
    from loadcalc.config.loader import machine_from_data, parse_model, read_yaml, rigid_only

    path = Path(path)
    cat = parse_model(Catalogue, read_yaml(path), str(path))
    machine_file = path.parent / cat.machine
    if not machine_file.is_file():
        raise ConfigError([Issue(str(path), "machine", f"file not found: {cat.machine}")])
    data = read_yaml(machine_file)
    machine = machine_from_data(data, str(machine_file))
    if rigid_only(machine, str(machine_file)):
        raise ConfigError(rigid_only(machine, str(machine_file)))
    issues = []
    for k, case in enumerate(cat.cases):
        if isinstance(case.pose, str) and case.pose not in machine.poses:
            known = ", ".join(machine.poses) or "none"
            why = f"no pose '{case.pose}' (the machine has: {known})"
            issues.append(Issue(str(path), f"cases[{k}].pose", why))
        elif isinstance(case.pose, dict):
            for c in machine.cylinders:
                if c not in case.pose:
                    issues.append(Issue(str(path), f"cases[{k}].pose", f"no length for {c}"))
            for c in case.pose:
                if c not in machine.cylinders:
                    issues.append(Issue(str(path), f"cases[{k}].pose.{c}", "unknown cylinder"))
        tool = machine.tool
        for j, load in enumerate(case.loads):
            if tool is None or load.point not in machine.bodies[tool.body].points:
                issues.append(
                    Issue(
                        str(path),
                        f"cases[{k}].loads[{j}].point",
                        f"'{load.point}' is not a point of the tool body",
                    )
                )
    if issues:
        raise ConfigError(issues)
    return cat, machine, data
