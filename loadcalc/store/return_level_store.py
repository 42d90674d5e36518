"""The inputs and result store of ``loadcalc return-level`` (docs/robustness.md, "Return
levels"): the per-case maxima of a sweep, and the return-level table. Every file is written
atomically.

    DIR/return_levels.csv   one row per channel: its cases, the fitted GEV (ξ, μ, σ and their
                            standard errors), the sweep's largest value, the return level and its
                            interval, the fit's checks and whether to trust the extrapolation
    DIR/probability.png     probability plots with the fitted return-level curves and bands
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import NamedTuple

import numpy as np

from loadcalc.core.atomic import atomic_text, atomic_write
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.store.sweep_store import load_outcome, read_manifest

CSV = "return_levels.csv"
FIGURE = "probability.png"


class CaseMaxima(NamedTuple):
    """A sweep's finished cases and their maxima."""

    names: list[str]
    weights: np.ndarray  # (n_case,) probability weights
    values: np.ndarray  # (n_case, n_row) each case's value of each row (nan: none)
    families: list[str]  # each case's family ('' without --family)


def case_maxima(
    sweep_dir: Path, rows: list[tuple[str, str]], family: str | None = None
) -> CaseMaxima:
    """(case names, weights, values (n_case, n_row), families) of a sweep's finished cases:
    each case's value of every (channel, kind) row of its extreme table (nan where it has
    none), and its value at the dotted path ``family`` of its resolved run (text; '' without
    one)."""
    import yaml

    manifest = read_manifest(sweep_dir)
    if manifest is None:
        raise ConfigError([Issue(str(sweep_dir), "", "no manifest.json: not a sweep's results")])
    names, weights, values, families = [], [], [], []
    for name, entry in manifest["cases"].items():
        if entry.get("status") != "done":
            continue
        outcome = load_outcome(sweep_dir, name)
        table = outcome.extremes
        if family:
            node = yaml.safe_load(outcome.config) or {}
            for key in family.split("."):
                node = node.get(key) if isinstance(node, dict) else None
            if node is None or isinstance(node, dict | list):
                raise ConfigError(
                    [Issue("--family", family, f"case {name} has no single value there")]
                )
            families.append(str(node))
        else:
            families.append("")
        index = {(c, k): i for i, (c, k) in enumerate(zip(table.channel, table.kind, strict=True))}
        names.append(name)
        weights.append(float(entry.get("weight", 1.0)))
        values.append([table.value[index[r]] if r in index else np.nan for r in rows])
    if not names:
        raise ConfigError([Issue(str(sweep_dir), "", "no finished case")])
    return CaseMaxima(names, np.array(weights), np.array(values, float), families)


def write_table(out_dir: Path, header: list[str], rows: list[list]) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    atomic_text(out_dir / CSV, buf.getvalue())


def write_figure(path: Path, fig) -> None:
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, format="png"))
