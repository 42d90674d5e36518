"""Sweep file schema: a base run and the parameters to vary (any dotted path of the resolved
run, as ``--set``), combined block by block.

Each block of ``parameters`` is one of

- ``grid: {path: [v1, v2, ...], ...}`` — every combination (product);
- ``zip: {path: [...], ...}`` — the i-th values together (lists of equal length);
- ``latin_hypercube: {samples: n, seed: s, ranges: {path: [low, high], ...}}`` — n samples,
  reproducible by seed (scipy.stats.qmc);
- ``cases: [{path: value, ...}, ...]`` — explicit cases.

The sweep's cases are the product of its blocks. The paths ``machine``, ``operator`` and
``soil`` take file paths (relative to the sweep file; an entry with ``*`` is a glob, e.g. the
whole soil library); the path ``weight`` is not an override but the case's probability weight
(multiplied across blocks, normalised over the sweep; default 1).
"""

from __future__ import annotations

from typing import Any

from pydantic import Field, PositiveFloat, PositiveInt, model_validator

from loadcalc.config.strict import Strict


class LatinHypercube(Strict):
    samples: PositiveInt = Field(description="number of samples [-]")
    seed: int = Field(description="random seed (the same seed gives the same samples) [-]")
    ranges: dict[str, tuple[float, float]] = Field(
        description="path → [low, high], in the unit of the field at that path"
    )

    @model_validator(mode="after")
    def _ranges(self) -> LatinHypercube:
        for path, (lo, hi) in self.ranges.items():
            if not lo < hi:
                raise ValueError(f"range of '{path}': low {lo} must be below high {hi}")
        return self


class Block(Strict):
    """One parameter block: exactly one of grid, zip, latin_hypercube, cases."""

    grid: dict[str, list[Any]] | None = Field(
        default=None, description="path → values: every combination"
    )
    zip: dict[str, list[Any]] | None = Field(
        default=None, description="path → values: the i-th values together (equal lengths)"
    )
    latin_hypercube: LatinHypercube | None = Field(
        default=None, description="Latin hypercube samples over ranges"
    )
    cases: list[dict[str, Any]] | None = Field(
        default=None, description="explicit cases, each path → value"
    )

    @model_validator(mode="after")
    def _one(self) -> Block:
        given = [k for k in ("grid", "zip", "latin_hypercube", "cases") if getattr(self, k)]
        if len(given) != 1:
            raise ValueError(
                "a parameter block has exactly one of grid, zip, latin_hypercube, cases"
                f" (got {', '.join(given) or 'none'})"
            )
        return self


class Fatigue(Strict):
    """Damage-equivalent loads: S-N slope(s) and cycle counts."""

    wohler_exponents: tuple[PositiveFloat, ...] = Field(
        default=(4.0, 10.0),
        description="S-N (Wöhler) exponents m [-]: 3–5 welds/steel, 8–12 cast",
    )
    reference_cycles: PositiveFloat = Field(
        default=1.0e6, description="N_ref of the damage-equivalent load [cycles]"
    )
    design_cycles: PositiveFloat = Field(
        default=1.0,
        description="work cycles the weighted case mix stands for [cycles] (1: per work cycle)",
    )


class Sweep(Strict):
    """A sweep file."""

    name: str = Field(description="identifier of the sweep")
    description: str = Field(default="", description="free text")
    base: str = Field(description="the base run file (relative to the sweep file)")
    parameters: list[Block] = Field(
        default_factory=list, description="parameter blocks, combined as their product"
    )
    fatigue: Fatigue = Field(default_factory=Fatigue, description="damage-equivalent loads")
    histories: bool = Field(default=False, description="write every case's full results.h5")
    max_cases: int = Field(
        default=100_000,
        gt=0,
        description="most cases the sweep may expand to [-] (checked before expanding; raise "
        "it on purpose)",
    )
