"""Sensitivity of a run's governing peaks to the model parameters without a physical source:
which parameters to vary, the sweep cases that vary them, and the table of relative changes.

Pure: documents and peak tables in, cases and tables out (files and console: the CLI and
``store/sensitivity_store.py``). Parameters are dotted paths into the resolved run, as
``--set`` takes them; each is multiplied by every factor in turn, the others kept at base.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from difflib import get_close_matches
from typing import Any

import numpy as np

from loadcalc.core.errors import ConfigError, Issue
from loadcalc.loads.channels import channel_unit
from loadcalc.loads.peaks import PeakTable, peak_requests

# The default parameters: (dotted pattern, what it is physically). `*` matches any key of a
# section (every stop, cylinder, function). Patterns that match nothing in a run (a machine
# without stops, a run without soil, a field renamed) are skipped, so this list is edited
# freely. Why each has no physical source: docs/sensitivity.md.
CANDIDATES: tuple[tuple[str, str], ...] = (
    ("machine.stops.*.stiffness", "stop-block stiffness (plate formula, an idealisation) [N/m]"),
    ("machine.stops.*.restitution", "stop-block coefficient of restitution [-]"),
    ("machine.cylinders.*.end_stop.stiffness", "piston-to-head/cap stiffness (rod column) [N/m]"),
    ("machine.cylinders.*.end_stop.restitution", "piston-to-head/cap restitution [-]"),
    ("machine.cylinders.*.end_stop.cushion_length", "cushioned stroke at each end [m]"),
    ("machine.cylinders.*.end_stop.cushion_area_piston", "cap-end cushion groove area [m²]"),
    ("machine.cylinders.*.end_stop.cushion_area_rod", "head-end cushion groove area [m²]"),
    ("machine.hydraulics.laminar_band", "orifice Δp below which flow is laminar [Pa]"),
    ("machine.hydraulics.pump.max_flow", "largest pump flow [m³/s]"),
    ("machine.hydraulics.pump.displacement", "pump displacement (sets its flow) [m³/rev]"),
    ("machine.hydraulics.pump.relief_pressure", "system relief, maximum supply [Pa]"),
    ("machine.hydraulics.functions.*.port_relief_pressure", "port-relief cracking pressure [Pa]"),
    ("machine.hydraulics.functions.*.relief_conductance", "port-relief flow per Pa [m³/(s·Pa)]"),
    ("dig.wedge_transfer_time", "time the last soil wedge takes to join the payload [s]"),
    ("machine.tool.bucket.penetration_width_factor", "Bekker width b / edge thickness [-]"),
)
DEFAULT_FACTORS = (0.5, 2.0)
DEFAULT_THRESHOLD = 0.05  # |relative change| at or above which a peak is "sensitive" [-]
FLOOR = 0.01  # relative-change floor: this share of the largest base peak of the same unit


@dataclass(frozen=True)
class Parameter:
    """A varied parameter: its dotted path, base value (SI, as in the run) and where that
    value comes from ("run": the resolved run document, "default": the schema's default)."""

    path: str
    value: float
    source: str
    description: str = ""


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _node(tree: Any, keys: Sequence[str]) -> Any:
    for key in keys:
        if not isinstance(tree, dict) or key not in tree:
            return None
        tree = tree[key]
    return tree


def _leaf(doc: dict, validated: dict, keys: Sequence[str]) -> tuple[Any, str] | None:
    """The value at ``keys`` and its source ("run" or "default"); None when ``--set`` could not
    reach it (its section is missing from the document) or the run has no such field. The
    value is the validated one (YAML reads ``2.0e8`` as text; the schema makes it a number)."""
    parent = _node(doc, keys[:-1])
    if not isinstance(parent, dict):
        return None
    value = _node(validated, keys)
    if keys[-1] in parent:
        return (parent[keys[-1]] if value is None else value), "run"
    return (value, "default") if value is not None else None


def value_at(doc: dict, validated: dict, path: str) -> tuple[Any, str] | None:
    """The value at a dotted ``path`` of a resolved run and its source ("run" or "default");
    None where ``--set`` could not reach it."""
    return _leaf(doc, validated, path.split("."))


def _expand(doc: dict, pattern: str) -> list[list[str]]:
    """Key lists matching ``pattern`` (``*``: every key of a section of the document)."""
    paths: list[list[str]] = [[]]
    parts = pattern.split(".")
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        grown = []
        for keys in paths:
            node = _node(doc, keys)
            if part == "*":
                if isinstance(node, dict):
                    grown += [keys + [k] for k in node if last or isinstance(node[k], dict)]
            else:
                grown.append(keys + [part])
        paths = grown
    return paths


def numeric_paths(doc: dict, validated: dict) -> list[str]:
    """Every dotted path ``--set`` can reach that holds a number (in the run or by default)."""
    out: list[str] = []

    def walk(node: dict, valid: Any, keys: list[str]) -> None:
        valid = valid if isinstance(valid, dict) else {}
        for key in list(node) + [k for k in valid if k not in node]:
            if isinstance(node.get(key), dict):
                walk(node[key], valid.get(key), keys + [key])
            elif _is_number(valid.get(key, node.get(key))):
                out.append(".".join(keys + [key]))

    walk(doc, validated, [])
    return out


def default_parameters(
    doc: dict, validated: dict, candidates: Sequence[tuple[str, str]] = CANDIDATES
) -> list[Parameter]:
    """The candidates that exist in this run, hold a number and are not zero (a factor does
    not move a zero), in candidate order."""
    found: dict[str, Parameter] = {}
    for pattern, description in candidates:
        for keys in _expand(doc, pattern):
            hit = _leaf(doc, validated, keys)
            if hit is not None and _is_number(hit[0]) and hit[0] != 0:
                path = ".".join(keys)
                found.setdefault(path, Parameter(path, float(hit[0]), hit[1], description))
    return list(found.values())


def chosen_parameters(doc: dict, validated: dict, paths: Sequence[str], run_file: str) -> list:
    """The ``--param`` paths, checked: each must reach a non-zero number of the resolved run; a
    pattern (``*``) takes every non-zero number it matches and must match one. Raises
    ConfigError naming every bad path."""
    described = dict(CANDIDATES)
    issues: list[Issue] = []
    found: dict[str, Parameter] = {}
    known = numeric_paths(doc, validated)
    for text in paths:
        pattern = "*" in text
        matches = _expand(doc, text) if pattern else [text.split(".")]
        hits = [(k, _leaf(doc, validated, k)) for k in matches if all(k)]
        hits = [(k, h) for k, h in hits if h is not None]
        if pattern:  # a pattern takes the numbers it matches, like the default list
            hits = [(k, h) for k, h in hits if _is_number(h[0]) and h[0] != 0]
        if not hits:
            close = get_close_matches(text, known, n=1, cutoff=0.6)
            hint = f" (did you mean '{close[0]}'?)" if close and not pattern else ""
            what = "matches no non-zero number" if pattern else "not a field"
            issues.append(Issue("--param", text, f"{what} of the run {run_file}{hint}"))
            continue
        for keys, (value, source) in hits:
            path = ".".join(keys)
            if not _is_number(value):
                shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
                issues.append(Issue("--param", path, f"holds {shown}, not a number"))
            elif value == 0:
                issues.append(Issue("--param", path, "is 0: a factor cannot vary it"))
            else:
                desc = next((d for p, d in described.items() if _matches(p, keys)), "")
                found.setdefault(path, Parameter(path, float(value), source, desc))
    if issues:
        raise ConfigError(issues)
    return list(found.values())


def _matches(pattern: str, keys: Sequence[str]) -> bool:
    parts = pattern.split(".")
    return len(parts) == len(keys) and all(p in ("*", k) for p, k in zip(parts, keys, strict=True))


def parse_factors(text: str) -> tuple[float, ...]:
    """'0.5,2' → (0.5, 2.0), ascending; each factor finite, above 0 and not 1."""
    try:
        values = [float(v) for v in text.replace(" ", "").split(",")]
    except ValueError:
        values = []
    if not values or not all(math.isfinite(v) and v > 0 and v != 1 for v in values):
        reason = "expected factors above 0 and not 1, comma-separated (e.g. 0.5,2)"
        raise ConfigError([Issue("--factor", text, reason)])
    if len(set(values)) != len(values):
        raise ConfigError([Issue("--factor", text, "a factor is given twice")])
    return tuple(sorted(values))


def variation_cases(
    parameters: Sequence[Parameter], factors: Sequence[float], fixed: dict[str, Any]
) -> list[tuple[Parameter | None, float, dict[str, Any]]]:
    """(parameter, factor, assignments) of every case: the base first (None, 1), then each
    parameter at each factor. ``fixed`` (the ``--set`` overrides) is part of every case."""
    cases: list[tuple[Parameter | None, float, dict[str, Any]]] = [(None, 1.0, dict(fixed))]
    for p in parameters:
        for f in factors:
            cases.append((p, f, {**fixed, p.path: p.value * f}))
    return cases


@dataclass(frozen=True)
class Variation:
    """One varied case's outcome: its extreme rows, or the one-line error it failed with."""

    parameter: Parameter
    factor: float
    peaks: PeakTable | None
    error: str = ""


@dataclass(frozen=True)
class SensitivityTable:
    """Tidy rows: one per governing peak, parameter and factor. ``relative_change`` is
    (|varied| − |base|) / max(|base|, floor) [-]: + means the peak's magnitude grew; the floor is
    1 % of the largest base peak of the same unit (the rule of ``loadcalc compare``), so a peak
    near zero (a chamber's minimum pressure) does not read as sensitive on noise. NaN: the
    case failed (``error``)."""

    channel: tuple[str, ...]
    kind: tuple[str, ...]
    unit: tuple[str, ...]  # of the peak: N, Pa, N*m
    parameter: tuple[str, ...]
    factor: np.ndarray  # [-]
    parameter_base: np.ndarray  # the parameter's base value (its unit)
    parameter_value: np.ndarray  # base × factor
    base_value: np.ndarray  # the base run's peak [unit]
    varied_value: np.ndarray  # the varied run's peak [unit]; NaN when failed
    relative_change: np.ndarray  # [-]
    error: tuple[str, ...]  # "" when the case ran


def governing_rows(base: PeakTable) -> list[int]:
    """Rows of ``base`` (a case's extreme rows) that are the run's peak table (joint resultant
    maxima, cylinder force and pressure max/min, soil load maxima), in peak-table order."""
    index = {(c, k): i for i, (c, k) in enumerate(zip(base.channel, base.kind, strict=True))}
    return [index[r] for r in peak_requests(base.names) if r in index]


def untabulated(base: PeakTable) -> list[tuple[str, str]]:
    """Peak-table rows (channel, kind) that ``base``'s extreme rows do not carry."""
    have = set(zip(base.channel, base.kind, strict=True))
    return [r for r in peak_requests(base.names) if r not in have]


def _values(peaks: PeakTable | None) -> dict[tuple[str, str], float]:
    if peaks is None:
        return {}
    keys = zip(peaks.channel, peaks.kind, strict=True)
    return dict(zip(keys, map(float, peaks.value), strict=True))


def sensitivity_table(base: PeakTable, variations: Sequence[Variation]) -> SensitivityTable:
    """Relative change of every governing peak of ``base`` in every variation."""
    rows = governing_rows(base)
    units = [channel_unit(base.channel[r]) for r in rows]
    floors: dict[str, float] = {}
    for r, unit in zip(rows, units, strict=True):
        floors[unit] = max(floors.get(unit, 0.0), FLOOR * abs(base.value[r]))
    peaks = [_values(v.peaks) for v in variations]
    records = []
    for r, unit in zip(rows, units, strict=True):
        key = (base.channel[r], base.kind[r])
        b = float(base.value[r])
        scale = max(abs(b), floors[unit], 1e-30)
        for v, values in zip(variations, peaks, strict=True):
            x = float(values.get(key, math.nan))
            error = v.error or ("" if key in values else f"no row {key[0]} {key[1]} in the case")
            p = v.parameter
            records.append(
                (
                    *key,
                    unit,
                    p.path,
                    v.factor,
                    p.value,
                    p.value * v.factor,
                    b,
                    x,
                    (abs(x) - abs(b)) / scale,
                    error,
                )
            )
    fields = list(SensitivityTable.__dataclass_fields__)
    columns = list(zip(*records, strict=True)) or [()] * len(fields)
    return SensitivityTable(
        *(
            np.array(c, dtype=float) if f in _NUMERIC else tuple(c)
            for f, c in zip(fields, columns, strict=True)
        )
    )


_NUMERIC = (
    "factor",
    "parameter_base",
    "parameter_value",
    "base_value",
    "varied_value",
    "relative_change",
)


def peaks_of(table: SensitivityTable) -> list[tuple[str, str]]:
    """The governing peaks (channel, kind) in table order."""
    return list(dict.fromkeys(zip(table.channel, table.kind, strict=True)))


def tornado_data(
    table: SensitivityTable, channel: str, kind: str
) -> tuple[list[str], list[float], np.ndarray]:
    """(parameters, factors, changes (n_parameter × n_factor) [-]) of one peak, parameters
    sorted by their largest |change| over the factors, largest first (failed cases last)."""
    sel = [
        i
        for i, (c, k) in enumerate(zip(table.channel, table.kind, strict=True))
        if (c, k) == (channel, kind)
    ]
    params = list(dict.fromkeys(table.parameter[i] for i in sel))
    factors = sorted({float(table.factor[i]) for i in sel})
    changes = np.full((len(params), len(factors)), np.nan)
    for i in sel:
        changes[params.index(table.parameter[i]), factors.index(float(table.factor[i]))] = (
            table.relative_change[i]
        )
    effect = [np.nanmax(np.abs(row)) if (~np.isnan(row)).any() else -1.0 for row in changes]
    order = sorted(range(len(params)), key=lambda j: -effect[j])
    return [params[j] for j in order], factors, changes[order]


@dataclass(frozen=True)
class Verdict:
    """One governing peak's verdict: the parameters at or above the threshold, largest first,
    with their changes at each factor, and the variations that failed."""

    channel: str
    kind: str
    unit: str
    base_value: float
    sensitive: tuple[str, ...]
    changes: tuple[tuple[float, ...], ...]  # per sensitive parameter, per factor [-]
    failed: tuple[tuple[str, float], ...]  # (parameter, factor)
    largest: float  # the largest |change| over every parameter and factor [-]
    text: str


def _percent(change: float) -> str:
    return "failed" if math.isnan(change) else f"{100 * change:+.1f} %".replace("-", "−")


def verdicts(table: SensitivityTable, threshold: float) -> list[Verdict]:
    """Per governing peak: "robust" when every |change| < threshold, else "sensitive to P
    (low % / high %), …" naming the parameters at or above it, largest effect first."""
    out = []
    for channel, kind in peaks_of(table):
        params, factors, changes = tornado_data(table, channel, kind)
        i = next(
            j
            for j, (c, k) in enumerate(zip(table.channel, table.kind, strict=True))
            if (c, k) == (channel, kind)
        )
        hit = [j for j, row in enumerate(changes) if np.nanmax(np.abs(row), initial=0) >= threshold]
        failed = tuple(
            (params[j], factors[k])
            for j in range(len(params))
            for k in range(len(factors))
            if np.isnan(changes[j, k])
        )
        text = (
            "sensitive to "
            + ", ".join(f"{params[j]} ({' / '.join(map(_percent, changes[j]))})" for j in hit)
            if hit
            else "robust"
        )
        if failed:
            text += f"; {len(failed)} variation(s) failed"
        largest = float(np.nanmax(np.abs(changes), initial=0.0)) if changes.size else 0.0
        sensitive = tuple(params[j] for j in hit)
        numbers = tuple(tuple(map(float, changes[j])) for j in hit)
        base = float(table.base_value[i])
        out.append(
            Verdict(channel, kind, table.unit[i], base, sensitive, numbers, failed, largest, text)
        )
    return out


def sweep_document(name: str, base: str, cases: Sequence[dict[str, Any]], about: str) -> dict:
    """The sweep file of the cases: one explicit ``cases:`` block (``base``: the run file)."""
    return {
        "name": name,
        "description": about,
        "base": base,
        "parameters": [{"cases": [dict(c) for c in cases]}],
    }
