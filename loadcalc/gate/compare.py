"""Compare two result sets (a run's peaks.csv, a sweep's extremes.csv and fatigue.csv, an
envelope's worst cases worst_cases.csv) row by row: the CI gate on design loads.

A row *grew* when its magnitude rose by more than its tolerance: |cur| − |base| >
tol·max(|base|, floor), the floor being 1 % of the largest baseline magnitude of the same unit
(so rows near zero, e.g. a chamber's minimum pressure, do not trip the gate on noise). Each
row's tolerance is the default or, with a tolerances file, the first pattern that matches its
key (loadcalc.gate.tolerances). The gate fails when a row grew or a baseline row is missing
from the current results (:func:`failing`); a row only the current results have passes.

The tool rows (``tool.*``: the position, velocity and displacement of the tool's reference
point) are a motion, not a load: a reach that grew is no design-load failure. Their change is
signed, (cur − base) / max(|base|, floor), since a position's magnitude depends on the origin;
beyond the row's tolerance either way it is *moved*, which passes (:data:`MOTION`). They
neither set nor take the noise floor of the load rows (a tip position in m would otherwise
raise the floor of the stop deflections, also in m); missing, new and skipped as any row.
"""

from __future__ import annotations

import csv
import io
import math
from dataclasses import dataclass
from pathlib import Path

from loadcalc.core.bounded import read_bounded
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.gate.tolerances import DEFAULT, Tolerances
from loadcalc.loads.channels import TOOL, channel_unit
from loadcalc.store.output_dir import check_complete

FILES = ("extremes.csv", "peaks.csv", "fatigue.csv", "worst_cases.csv")
MAX_TABLE_BYTES = 64 << 20  # one row per channel and kind: a shipped table is under 200 kB
FAILING = ("grew", "missing")  # the statuses that fail the gate
MOTION = "moved"  # the status of a tool row that changed beyond its tolerance: passes


@dataclass(frozen=True)
class Change:
    file: str
    key: str  # channel and kind (or S-N exponent)
    unit: str
    baseline: float  # nan for a new row
    current: float  # nan for a missing row
    relative: float  # (|cur| − |base|) / max(|base|, floor), a tool row's (cur − base) / …;
    # nan for a missing or new row
    status: str  # "grew", "shrank", "same", "missing", "new", "skipped"; a tool row's "moved"
    tolerance: float | None = None  # the tolerance applied; None when the row is not gated
    rule: str = DEFAULT  # the tolerances-file pattern that set it, or DEFAULT


def failing(changes: list[Change]) -> list[Change]:
    """The rows that fail the gate: grown beyond their tolerance, or missing."""
    return [c for c in changes if c.status in FAILING]


def _relative(key: str, base: float, cur: float, scale: float) -> float:
    """The relative change of a row: of a load's magnitude, of a tool row's value (signed)."""
    if key.startswith(TOOL):
        return (cur - base) / scale
    return (abs(cur) - abs(base)) / scale


def _status(key: str, rel: float, tol: float) -> str:
    """A load grew, shrank or stayed the same; a tool row (a motion) moved or not, either way
    passing."""
    if key.startswith(TOOL):
        return MOTION if abs(rel) > tol else "same"
    return "grew" if rel > tol else "shrank" if rel < -tol else "same"


def _floor_group(key: str, unit: str) -> tuple[str, bool]:
    """The rows that share a noise floor: same unit, and both loads or both tool rows."""
    return unit, key.startswith(TOOL)


def _number(text: str | None, path: Path, key: str, column: str) -> float:
    try:
        value = float(text)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ConfigError(
            [Issue(str(path), f"row {key}", f"{column}: '{text}' is not a number")]
        ) from None
    if not math.isfinite(value):
        raise ConfigError([Issue(str(path), f"row {key}", f"{column}: '{text}' is not finite")])
    return value


def _rows(path: Path) -> dict[str, tuple[float, str]]:
    """The rows of one result table by key; a table that is not one of loadcalc's (unreadable,
    a column missing, a value not a finite number, a key twice) is a ConfigError."""
    text = read_bounded(path, MAX_TABLE_BYTES)
    try:
        return _read_rows(csv.DictReader(io.StringIO(text.decode("utf-8"), newline="")), path)
    except UnicodeDecodeError:
        raise ConfigError([Issue(str(path), "", "not UTF-8 text")]) from None
    except csv.Error as exc:
        raise ConfigError([Issue(str(path), "", f"not a CSV table: {exc}")]) from None
    except OSError as exc:
        raise ConfigError([Issue(str(path), "", f"cannot read: {exc.strerror or exc}")]) from None


def _read_rows(reader: csv.DictReader, path: Path) -> dict[str, tuple[float, str]]:
    fields = reader.fieldnames or []
    fatigue = "DEL (weighted)" in fields
    need = ("channel", "unit", "m", "DEL (weighted)") if fatigue else ("channel", "kind", "value")
    absent = [c for c in need if c not in fields]
    if absent:
        what = "no header row" if not fields else f"no column {', '.join(absent)}"
        raise ConfigError([Issue(str(path), "", f"{what}: not a loadcalc result table")])
    out: dict[str, tuple[float, str]] = {}
    for line, row in enumerate(reader, start=2):
        if None in row.values():
            raise ConfigError([Issue(str(path), f"line {line}", "fewer cells than the header")])
        if fatigue:
            key = f"{row['channel']} DEL m={row['m']}"
            value, unit = _number(row["DEL (weighted)"], path, key, "DEL (weighted)"), row["unit"]
        else:
            key = f"{row['channel']} {row['kind']}"
            unit = row.get("unit") or channel_unit(row["channel"])  # older peaks.csv: none
            value = _number(row["value"], path, key, "value")
        if key in out:
            raise ConfigError([Issue(str(path), f"line {line}", f"row {key} given twice")])
        out[key] = (value, unit)
    return out


def compare(baseline: Path, current: Path, tolerance: float | Tolerances) -> list[Change]:
    """Every row of the result files the two directories share, classified with its own
    tolerance (a number: the same for every row); a directory whose writer did not finish, or
    a table that is not a loadcalc result table, is refused (ConfigError)."""
    rules = tolerance if isinstance(tolerance, Tolerances) else Tolerances(tolerance)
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
        for empty, full, other in ((base, cur, c), (cur, base, b)):
            if not empty and full:  # cut off, or only a header: nothing would be compared
                path = b if empty is base else c
                raise ConfigError(
                    [
                        Issue(
                            str(path),
                            "",
                            f"no rows, while {other} has {len(full)}: a table "
                            "cut off or emptied, not a result to compare",
                        )
                    ]
                )
        floors: dict[tuple[str, bool], float] = {}
        for key, (value, unit) in base.items():
            group = _floor_group(key, unit)
            floors[group] = max(floors.get(group, 0.0), 0.01 * abs(value))
        for key, (bv, unit) in base.items():
            tol, rule = rules.lookup(key)
            if key not in cur:
                status = "skipped" if tol is None else "missing"
                changes.append(Change(name, key, unit, bv, math.nan, math.nan, status, tol, rule))
                continue
            cv, cunit = cur[key]
            if unit and cunit and cunit != unit:
                raise ConfigError(
                    [Issue(str(c), f"row {key}", f"unit {cunit}, the baseline's is {unit}")]
                )
            scale = max(abs(bv), floors.get(_floor_group(key, unit), 0.0), 1e-30)
            rel = _relative(key, bv, cv, scale)
            status = "skipped" if tol is None else _status(key, rel, tol)
            changes.append(Change(name, key, unit or cunit, bv, cv, rel, status, tol, rule))
        for key in sorted(cur.keys() - base.keys()):
            tol, rule = rules.lookup(key)
            cv, unit = cur[key]
            status = "skipped" if tol is None else "new"
            changes.append(Change(name, key, unit, math.nan, cv, math.nan, status, tol, rule))
    if not found:
        raise ConfigError(
            [Issue(str(baseline), "", "no extremes.csv, peaks.csv or fatigue.csv to compare")]
        )
    return changes
