"""The result store of ``loadcalc sensitivity``; every file is written atomically.

    DIR/sweep/sweep.yaml      the sweep of the base case and every variation (cases: block)
    DIR/sweep/...             that sweep's own store (store/sweep_store.py)
    DIR/sensitivity.csv       tidy: one row per governing peak, parameter and factor
    DIR/sensitivity.h5        /sensitivity (the same rows), /parameters, /verdicts; units as
                              attributes; root attributes of the sweep (sweep_store.sweep_attrs)
                              and of the study (run_file, factors, threshold)
    DIR/tornado/<channel>.<kind>.png   one tornado chart per governing peak

Units: ``unit`` is the peak's (N, Pa, N*m); factors and relative changes are [-]; parameter
values are SI, as in the run file. Strings are variable-length UTF-8.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import TYPE_CHECKING

import h5py
import numpy as np
import yaml

from loadcalc.core.atomic import atomic_text, atomic_write
from loadcalc.store.run_store import LIBVER, text_array, write_root_attrs
from loadcalc.store.sweep_store import sweep_attrs

if TYPE_CHECKING:  # the records come from the sweep stage above; only their types here
    from loadcalc.sweep.sensitivity import Parameter, SensitivityTable, Verdict

CSV = "sensitivity.csv"
HDF5 = "sensitivity.h5"
SWEEP = Path("sweep") / "sweep.yaml"
COLUMNS = (
    "channel",
    "kind",
    "unit",
    "parameter",
    "factor",
    "parameter_base",
    "parameter_value",
    "base_value",
    "varied_value",
    "relative_change",
    "error",
)
UNITS = {  # of each column ("unit": the peak's unit, per row)
    "factor": "1",
    "parameter_base": "SI, the parameter's own",
    "parameter_value": "SI, the parameter's own",
    "base_value": "per row: unit",
    "varied_value": "per row: unit",
    "relative_change": "1",
}


def tornado_path(out_dir: Path, channel: str, kind: str) -> Path:
    return out_dir / "tornado" / f"{channel}.{kind}.png"


def write_sweep_file(out_dir: Path, document: dict) -> Path:
    """DIR/sweep/sweep.yaml of the cases (loadcalc sweep reads it; floats round-trip)."""
    path = out_dir / SWEEP
    atomic_text(path, yaml.safe_dump(document, sort_keys=False, allow_unicode=True))
    return path


def write_figure(path: Path, fig) -> None:
    """A matplotlib figure as PNG."""
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, format="png"))


def _records(columns: dict[str, object]) -> np.ndarray:
    """A compound array: tuples of text become variable-length UTF-8 strings, the rest
    float64."""
    data = {
        k: text_array(v) if isinstance(v, tuple) else np.asarray(v, dtype=float)
        for k, v in columns.items()
    }
    rec = np.zeros(len(next(iter(data.values()))), dtype=[(k, v.dtype) for k, v in data.items()])
    for name, values in data.items():
        rec[name] = values
    return rec


def write_tables(
    out_dir: Path,
    table: SensitivityTable,
    parameters: list[Parameter],
    verdicts: list[Verdict],
    about: dict[str, object],
) -> None:
    """sensitivity.h5 and sensitivity.csv (the CSV last: when it exists, both are complete)."""

    def h5(path: Path) -> None:
        with h5py.File(path, "w", libver=LIBVER) as f:
            write_root_attrs(f, **sweep_attrs(out_dir / SWEEP.parent), **about)
            rec = _records({c: getattr(table, c) for c in COLUMNS})
            d = f.create_dataset("sensitivity", data=rec)
            d.attrs["units"] = [UNITS.get(c, "") for c in COLUMNS]
            d.attrs["relative_change"] = "(|varied| - |base|) / max(|base|, floor) [-]"
            p = f.create_dataset(
                "parameters",
                data=_records(
                    {
                        "path": tuple(x.path for x in parameters),
                        "value": np.array([x.value for x in parameters], float),
                        "source": tuple(x.source for x in parameters),
                        "description": tuple(x.description for x in parameters),
                    }
                ),
            )
            p.attrs["units"] = ["", "SI, the parameter's own", "", ""]
            v = f.create_dataset(
                "verdicts",
                data=_records(
                    {
                        "channel": tuple(x.channel for x in verdicts),
                        "kind": tuple(x.kind for x in verdicts),
                        "unit": tuple(x.unit for x in verdicts),
                        "base_value": np.array([x.base_value for x in verdicts], float),
                        "largest_change": np.array([x.largest for x in verdicts], float),
                        "verdict": tuple(x.text for x in verdicts),
                    }
                ),
            )
            v.attrs["units"] = ["", "", "", "per row: unit", "1", ""]

    def text(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(COLUMNS)
            for r in range(len(table.channel)):
                w.writerow(
                    [
                        repr(float(v)) if isinstance(v, np.floating) else v
                        for v in (getattr(table, c)[r] for c in COLUMNS)
                    ]
                )

    atomic_write(out_dir / HDF5, h5)
    atomic_write(out_dir / CSV, text)
