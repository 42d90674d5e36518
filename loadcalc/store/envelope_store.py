"""The result store of ``loadcalc envelope`` (docs/robustness.md); every file is written
atomically.

    DIR/worst_cases.csv     one row per governing peak: its nominal value and its worst over
                            the bands (``value``: what the CI gate compares), the excess,
                            whether it is flagged, the drivers, the mechanism and the case at
                            the worst point, its results folder, each parameter's value there
    DIR/evaluations.csv     every run of the search: its stage and case, each parameter's value
                            and every governing peak's value (the convergence record)
    DIR/robustness.json     the verdict: the margin and every flagged peak with its driver (what
                            ``report`` and the CI gate read)
    DIR/stages/<stage>/     each stage's sweep (sweep.yaml, its own store, results/)
    DIR/stages/worst/results/cases/<case>/results.h5, peaks.csv
                            the worst points' full histories (``export`` reads them)

Units: ``unit`` is the peak's; parameter values are those of their fields (SI, or degrees
where the field's name ends in _deg); excess [-].
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import yaml

from loadcalc.core.atomic import atomic_text

if TYPE_CHECKING:  # the records come from the sweep stage above; only their types here
    from loadcalc.sweep.envelope import EnvelopeResult

CSV = "worst_cases.csv"
EVALUATIONS = "evaluations.csv"
VERDICT = "robustness.json"
STAGES = "stages"


def write_stage_sweep(folder: Path, doc: dict) -> Path:
    """A stage's sweep file (its explicit cases), ``folder/sweep.yaml``."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "sweep.yaml"
    atomic_text(path, yaml.safe_dump(doc, sort_keys=False))
    return path


def _driver_text(drivers) -> str:
    return "; ".join(f"{path} (ρ = {rho:+.2f})" for path, rho in drivers)


def _relative(path, out_dir: Path) -> str:
    if path is None:
        return ""
    try:
        return str(Path(path).relative_to(out_dir))
    except ValueError:
        return str(path)


def envelope_rows(result: EnvelopeResult, out_dir: Path) -> tuple[list[str], list[list]]:
    """The header and rows of worst_cases.csv (``history``: the worst point's results folder,
    relative to ``out_dir``)."""
    header = [
        "channel",
        "kind",
        "unit",
        "nominal",
        "value",
        "excess",
        "flagged",
        "drivers",
        "mechanism",
        "case",
        "stage",
        "at_bound",
        "hypercube_worst",
        "reproduced",
        "history",
        *[f"at worst: {p.path}" for p in result.params],
    ]
    rows = []
    for w in result.worst:
        o = w.objective
        rows.append(
            [
                o.channel,
                o.kind,
                o.unit,
                repr(float(o.nominal)),
                repr(float(w.worst)),
                repr(float(w.excess)),
                int(w.excess > result.margin),
                _driver_text(w.drivers),
                w.mechanism,
                w.case,
                w.stage,
                "; ".join(w.at_bound),
                repr(float(w.lhs_worst)),
                int(result.reproduced.get(w.case, False)),
                _relative(result.histories.get(w.case), out_dir),
                *[repr(float(v)) for v in w.point],
            ]
        )
    return header, rows


def _csv(header, rows) -> str:
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buf.getvalue()


def verdict(result: EnvelopeResult, about: dict) -> dict:
    """robustness.json: the margin and each flagged governing peak."""
    flagged = [
        {
            "channel": w.objective.channel,
            "kind": w.objective.kind,
            "unit": w.objective.unit,
            "nominal": float(w.objective.nominal),
            "worst": float(w.worst),
            "excess": float(w.excess),
            "drivers": [{"path": p, "rho": r} for p, r in w.drivers],
            "mechanism": w.mechanism,
            "case": w.case,
        }
        for w in result.worst
        if w.excess > result.margin
    ]
    bands = [
        {
            "path": p.path,
            "kind": p.band.kind,
            "nominal": p.nominal,
            "low": p.low,
            "high": p.high,
            "distribution": p.band.distribution,
            "source": p.band.source,
        }
        for p in result.params
    ]
    return {
        **about,
        "bands": bands,
        "margin": result.margin,
        "runs": len(result.case_names),
        "governing_peaks": len(result.worst),
        "flagged": flagged,
        "robust": not flagged,
    }


def write_tables(out_dir: Path, result: EnvelopeResult, about: dict) -> list[str]:
    """worst_cases.csv, evaluations.csv and robustness.json; their names."""
    header, rows = envelope_rows(result, out_dir)
    atomic_text(out_dir / CSV, _csv(header, rows))
    ev = result.evaluations
    x, y = ev.x, ev.y
    head = ["stage", "case", *[p.path for p in result.params]]
    head += [f"{o.channel} {o.kind} [{o.unit}]" for o in result.objectives]
    lines = []
    for i, (stage, case) in enumerate(zip(ev.stages, result.case_names, strict=True)):
        values = [p.value(u) for p, u in zip(result.params, x[i], strict=True)]
        peaks = [o.sign * v for o, v in zip(result.objectives, y[i], strict=True)]
        lines.append([stage, case, *map(repr, map(float, values)), *map(_num, peaks)])
    atomic_text(out_dir / EVALUATIONS, _csv(head, lines))
    atomic_text(out_dir / VERDICT, json.dumps(verdict(result, about), indent=1) + "\n")
    return [CSV, EVALUATIONS, VERDICT]


def _num(v: float) -> str:
    return "" if not np.isfinite(v) else repr(float(v))


def write_figure(path: Path, fig) -> None:
    """A matplotlib figure as PNG."""
    from loadcalc.core.atomic import atomic_write

    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, format="png"))


def read_verdict(out_dir: Path) -> dict | None:
    """robustness.json of an envelope folder, or None when it has none."""
    try:
        return json.loads((Path(out_dir) / VERDICT).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
