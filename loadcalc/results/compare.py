"""Compare two result sets (a run's peaks.csv or a sweep's extremes.csv and fatigue.csv) row by
row: the CI gate on design loads.

A row *grew* when its magnitude rose by more than the tolerance: |cur| − |base| >
tol·max(|base|, floor), the floor being 1 % of the largest baseline magnitude of the same unit
(so rows near zero, e.g. a chamber's minimum pressure, do not trip the gate on noise).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

from loadcalc.errors import ConfigError, Issue
from loadcalc.results.channels import channel_unit
from loadcalc.results.output_dir import check_complete

FILES = ("extremes.csv", "peaks.csv", "fatigue.csv")


@dataclass(frozen=True)
class Change:
    file: str
    key: str  # channel and kind (or S-N exponent)
    unit: str
    baseline: float
    current: float
    relative: float  # (|cur| − |base|) / max(|base|, floor)
    status: str  # "grew", "shrank", "same", "missing", "new"


def _rows(path: Path) -> dict[str, tuple[float, str]]:
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        out = {}
        for row in reader:
            if "DEL (weighted)" in row:
                key = f"{row['channel']} DEL m={row['m']}"
                out[key] = (float(row["DEL (weighted)"]), row["unit"])
            else:
                unit = row.get("unit") or channel_unit(row["channel"])  # peaks.csv has none
                out[f"{row['channel']} {row['kind']}"] = (float(row["value"]), unit)
        return out


def compare(baseline: Path, current: Path, tolerance: float) -> list[Change]:
    """Every row of the result files both directories share, classified; a directory whose
    writer did not finish is refused (loadcalc.results.output_dir)."""
    for where in (baseline, current):
        check_complete(where)
    changes: list[Change] = []
    found = False
    for name in FILES:
        b, c = baseline / name, current / name
        if not b.exists() and not c.exists():
            continue
        for where, p in ((baseline, b), (current, c)):
            if not p.exists():
                raise ConfigError([Issue(str(where), name, "missing (the other side has it)")])
        found = True
        base, cur = _rows(b), _rows(c)
        floors: dict[str, float] = {}
        for value, unit in base.values():
            floors[unit] = max(floors.get(unit, 0.0), 0.01 * abs(value))
        for key, (bv, unit) in base.items():
            if key not in cur:
                changes.append(Change(name, key, unit, bv, float("nan"), float("nan"), "missing"))
                continue
            cv = cur[key][0]
            scale = max(abs(bv), floors.get(unit, 0.0), 1e-30)
            rel = (abs(cv) - abs(bv)) / scale
            status = "grew" if rel > tolerance else "shrank" if rel < -tolerance else "same"
            changes.append(Change(name, key, unit, bv, cv, rel, status))
        for key in cur.keys() - base.keys():
            changes.append(
                Change(name, key, cur[key][1], float("nan"), cur[key][0], float("nan"), "new")
            )
    if not found:
        raise ConfigError(
            [Issue(str(baseline), "", "no extremes.csv, peaks.csv or fatigue.csv to compare")]
        )
    return changes


def parse_tolerance(text: str) -> float:
    """'5%' → 0.05, '0.05' → 0.05; a bare number ≥ 1 ('5') is refused as ambiguous."""
    t = text.strip()
    try:
        value = float(t[:-1]) / 100.0 if t.endswith("%") else float(t)
    except ValueError:
        raise ConfigError([Issue("--tolerance", t, "expected a number or a percentage")]) from None
    if not math.isfinite(value) or value < 0:
        raise ConfigError([Issue("--tolerance", t, "must be a finite number ≥ 0")])
    if not t.endswith("%") and value >= 1.0:  # '5' could mean 5 % or 500 %
        raise ConfigError(
            [Issue("--tolerance", t, f"ambiguous: write {t}% for a percentage, or a fraction < 1")]
        )
    return value
