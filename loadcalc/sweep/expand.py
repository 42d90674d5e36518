"""Expand a sweep into its cases: stable names, overrides, file references and weights."""

from __future__ import annotations

import glob
import hashlib
import itertools
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import qmc

from loadcalc.config.loader import FILE_KEYS  # the run file's references, swept as files
from loadcalc.config.sweep import Block, Sweep
from loadcalc.core.errors import ConfigError, Issue


@dataclass(frozen=True)
class Case:
    """One load case of a sweep."""

    index: int
    name: str  # stable: index and a hash of its parameters
    assignments: dict[str, Any]  # dotted path → value (overrides of the resolved run)
    references: dict[str, str]  # machine/operator/soil → absolute file path
    weight: float  # probability weight, normalised over the sweep


def _files(value: Any, root: Path, where: str, file: str) -> list[str]:
    items = value if isinstance(value, list) else [value]
    out: list[str] = []
    for item in items:
        if not isinstance(item, str):
            raise ConfigError([Issue(file, where, f"expected file paths, got {item!r}")])
        pattern = str((root / item).resolve()) if not Path(item).is_absolute() else item
        found = sorted(glob.glob(pattern)) if "*" in item else [pattern]
        if not found or not all(Path(f).exists() for f in found):
            raise ConfigError([Issue(file, where, f"no file matches '{item}'")])
        out += found
    return out


def _block_cases(
    block: Block, k: int, root: Path, file: str, max_cases: int
) -> list[dict[str, Any]]:
    where = f"parameters[{k}]"
    if block.grid:
        keys = list(block.grid)
        values = [
            _files(block.grid[key], root, f"{where}.grid.{key}", file)
            if key in FILE_KEYS
            else block.grid[key]
            for key in keys
        ]
        return [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*values)]
    if block.zip:
        keys = list(block.zip)
        values = {
            key: (
                _files(block.zip[key], root, f"{where}.zip.{key}", file)
                if key in FILE_KEYS
                else block.zip[key]
            )
            for key in keys
        }
        lengths = {key: len(v) for key, v in values.items()}
        if len(set(lengths.values())) > 1:
            text = ", ".join(f"{key} has {n}" for key, n in lengths.items())
            raise ConfigError([Issue(file, f"{where}.zip", f"lists differ in length: {text}")])
        n = next(iter(lengths.values()))
        return [{key: values[key][i] for key in keys} for i in range(n)]
    if block.latin_hypercube:
        lhs = block.latin_hypercube
        if lhs.samples > max_cases:  # before the samples are drawn
            raise ConfigError(
                [
                    Issue(
                        file,
                        f"{where}.latin_hypercube.samples",
                        f"{lhs.samples:,} samples, more than max_cases ({max_cases:,}; raise "
                        "it on purpose)",
                    )
                ]
            )
        keys = list(lhs.ranges)
        unit = qmc.LatinHypercube(d=len(keys), seed=lhs.seed).random(lhs.samples)
        lo = np.array([lhs.ranges[key][0] for key in keys])
        hi = np.array([lhs.ranges[key][1] for key in keys])
        points = qmc.scale(unit, lo, hi)
        return [{key: float(p[i]) for i, key in enumerate(keys)} for p in points]
    out = []
    for i, case in enumerate(block.cases or []):
        entry = {}
        for key, value in case.items():
            if key in FILE_KEYS:
                paths = _files(value, root, f"{where}.cases[{i}].{key}", file)
                if len(paths) != 1:
                    raise ConfigError(
                        [Issue(file, f"{where}.cases[{i}].{key}", "one file per explicit case")]
                    )
                value = paths[0]
            entry[key] = value
        out.append(entry)
    return out


def _label(value: Any) -> Any:
    return Path(value).stem if isinstance(value, str) and value.endswith(".yaml") else value


def _bad_weight(value: Any) -> str | None:
    """Why a case weight is unusable (None: it is a finite number ≥ 0)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f"expected a number ≥ 0, got {value!r}"
    if not math.isfinite(value) or value < 0:
        return f"must be finite and ≥ 0, got {value}"
    return None


def expand(sweep: Sweep, sweep_file: str | Path) -> list[Case]:
    """The sweep's cases in a fixed order (blocks multiplied in file order)."""
    root = Path(sweep_file).resolve().parent
    file = str(sweep_file)
    blocks = [
        _block_cases(b, k, root, file, sweep.max_cases) for k, b in enumerate(sweep.parameters)
    ] or [[{}]]
    issues = [
        Issue(file, f"parameters[{k}]", "has no cases (an empty list of values?)")
        for k, b in enumerate(blocks)
        if not b
    ]
    if issues:
        raise ConfigError(issues)
    size = math.prod(len(b) for b in blocks)
    if size > sweep.max_cases:
        raise ConfigError(
            [
                Issue(
                    file,
                    "parameters",
                    f"expands to {size:,} cases, more than max_cases ({sweep.max_cases:,}; "
                    "raise it on purpose)",
                )
            ]
        )
    for k, b in enumerate(blocks):
        for i, part in enumerate(b):
            if "weight" in part:
                why = _bad_weight(part["weight"])
                if why:
                    issues.append(Issue(file, f"parameters[{k}].weight[{i}]", why))
    if issues:
        raise ConfigError(issues)
    combos = []
    for parts in itertools.product(*blocks):
        merged: dict[str, Any] = {}
        weight = 1.0
        for part in parts:
            for key, value in part.items():
                if key == "weight":
                    weight *= float(value)
                else:
                    merged[key] = value
        combos.append((merged, weight))
    total = sum(w for _, w in combos)
    if total <= 0:
        raise ConfigError([Issue(file, "parameters", "case weights must sum to more than 0")])
    cases = []
    for i, (merged, weight) in enumerate(combos):
        refs = {k: v for k, v in merged.items() if k in FILE_KEYS}
        assignments = {k: v for k, v in merged.items() if k not in FILE_KEYS}
        text = json.dumps({k: _label(v) for k, v in sorted(merged.items())}, sort_keys=True)
        digest = hashlib.sha1(text.encode()).hexdigest()[:8]
        cases.append(Case(i, f"c{i:04d}-{digest}", assignments, refs, weight / total))
    return cases


def describe(case: Case) -> str:
    """Short text of a case's parameters (files by stem)."""
    items = {**case.references, **case.assignments}
    return ", ".join(f"{k}={_label(v)}" for k, v in sorted(items.items())) or "base"
