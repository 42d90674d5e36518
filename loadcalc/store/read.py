"""Read back what the result stores wrote: a run's peak table or a sweep's extreme table, with
the phase and mechanism of each row and the machine of each row's case (for the FEA export and
reports)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np
import yaml

from loadcalc.config.loader import machine_from_data
from loadcalc.config.machine import Machine
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.loads.outcome import PosePeaks
from loadcalc.store.output_dir import check_complete

_HEAD = ("channel", "kind", "case", "time", "value", "unit", "phase", "mechanism")


@dataclass(frozen=True)
class TableRows:
    channel: tuple[str, ...]
    kind: tuple[str, ...]
    case: tuple[str, ...]
    time: np.ndarray
    value: np.ndarray
    names: tuple[str, ...]
    concurrent: np.ndarray
    phase: tuple[str, ...]  # dig phase of each row ("" in files without one)
    mechanism: tuple[str, ...]  # what governs each row ("" in files without one)
    machines: dict[str, Machine]  # case → machine
    configs: dict[str, str]  # case → resolved run (YAML)


def _machine(config: str, where: str) -> Machine:
    return machine_from_data(yaml.safe_load(config)["machine"], where)


def text_column(rec: np.ndarray, field: str) -> tuple[str, ...]:
    """A string field of a compound table as str: h5py hands the strings inside a compound type
    over as bytes (UTF-8; fixed-length ASCII fields in files of an older loadcalc); a table
    without the field gives empty strings."""
    if field not in (rec.dtype.names or ()):
        return ("",) * len(rec)
    return tuple(v.decode("utf-8") if isinstance(v, bytes) else str(v) for v in rec[field])


def read_table(results: Path) -> TableRows:
    """The sweep's extremes (``extremes.h5``) or the run's peaks (``results.h5``); a directory
    whose writer did not finish is refused (loadcalc.store.output_dir)."""
    check_complete(results)
    sweep, run = results / "extremes.h5", results / "results.h5"
    if sweep.exists():
        with h5py.File(sweep, "r") as f:
            rec = f["extremes"][()]
        cases = text_column(rec, "case")
        configs = {}
        for case in sorted(set(cases)):
            with h5py.File(results / "cases" / f"{case}.h5", "r") as f:
                if "config" not in f.attrs:
                    raise ConfigError(
                        [Issue(str(results), f"cases/{case}.h5", "no config: rerun the sweep")]
                    )
                configs[case] = str(f.attrs["config"])
    elif run.exists():
        with h5py.File(run, "r") as f:
            rec = f["peaks"][()]
            configs = {"run": str(f.attrs["config"])}
        cases = ("run",) * len(rec)
    else:
        raise ConfigError([Issue(str(results), "", "no extremes.h5 (sweep) or results.h5 (run)")])
    names = tuple(n for n in rec.dtype.names if n not in _HEAD)
    machines = {c: _machine(cfg, f"{results} ({c})") for c, cfg in configs.items()}
    return TableRows(
        channel=text_column(rec, "channel"),
        kind=text_column(rec, "kind"),
        case=cases,
        time=np.asarray(rec["time"], float),
        value=np.asarray(rec["value"], float),
        names=names,
        concurrent=np.column_stack([rec[n] for n in names]).astype(float),
        phase=text_column(rec, "phase"),
        mechanism=text_column(rec, "mechanism"),
        machines=machines,
        configs=configs,
    )


def read_histories(results_h5: Path):
    """The time-history figure's data from a run's results.h5."""
    from loadcalc.loads.history_data import HistoryData

    with h5py.File(results_h5, "r") as f:
        t = f["time"][()]
        pressures = {
            c: (g["pressure_piston"][()], g["pressure_rod"][()]) for c, g in f["cylinders"].items()
        }
        pins = {
            j: np.hypot(*g["force"][()].T)
            for j, g in f["joints"].items()
            if isinstance(g, h5py.Group)  # files of an older loadcalc: the residual was here
        }
        if "soil" not in f:
            return HistoryData(t, pressures, pins)
        s = f["soil"]
        soil = {k: s[k][()] for k in ("f_h", "f_v", "moment", "horizontal_load", "vehicle_speed")}
        names = tuple(str(n) for n in s["phase"].attrs["names"])
        return HistoryData(
            t, pressures, pins, soil, s["phase"][()].astype(int), names, s["payload_mass"][()]
        )


def stall_hulls(catalogue_dir: Path) -> tuple[tuple[str, ...], list[np.ndarray], list[str]]:
    """(joints, hulls, cases): per joint the convex hull of its force vectors (body frame [N])
    over every relief-stall case of a load-case catalogue's results (``loadcases.csv`` names
    each case's kind, ``cases/<case>.h5`` holds its hulls). ConfigError when the directory is
    not a finished catalogue's or holds no relief-stall case."""
    import csv

    from loadcalc.loads.stall_margin import force_hull

    catalogue_dir = Path(catalogue_dir)
    check_complete(catalogue_dir, "--stall")
    table = catalogue_dir / "loadcases.csv"
    if not table.is_file():
        why = "no loadcases.csv: not the results of `loadcalc loadcases`"
        raise ConfigError([Issue(str(catalogue_dir), "--stall", why)])
    with open(table, newline="", encoding="utf-8") as fh:
        cases = [r["case"] for r in csv.DictReader(fh) if r["kind"] == "relief_stall"]
    cases = [c for c in cases if (catalogue_dir / "cases" / f"{c}.h5").is_file()]
    if not cases:
        raise ConfigError([Issue(str(catalogue_dir), "--stall", "holds no relief_stall case")])
    points: dict[str, list[np.ndarray]] = {}
    for case in cases:
        with h5py.File(catalogue_dir / "cases" / f"{case}.h5", "r") as f:
            if "force_hull" not in f:
                why = f"cases/{case}.h5 has no force_hull: run the catalogue again"
                raise ConfigError([Issue(str(catalogue_dir), "--stall", why)])
            for joint, d in f["force_hull"].items():
                points.setdefault(joint, []).append(d[()])
    joints = tuple(points)
    return joints, [force_hull(np.vstack(points[j])) for j in joints], cases


def pose_peaks(results: Path, case: str):
    """(cylinders, lengths (n_pose, n_cyl) [m], joints, peaks (n_pose, n_joint) [N]) of a
    catalogue case over many poses (``cases/<case>.h5`` /pose_peaks), or None."""
    with h5py.File(Path(results) / "cases" / f"{case}.h5", "r") as f:
        if "pose_peaks" not in f:
            return None
        g = f["pose_peaks"]
        cylinders = tuple(str(c) for c in g["lengths"].attrs["cylinders"])
        joints = tuple(str(j) for j in g["peaks"].attrs["joints"])
        return PosePeaks(cylinders, g["lengths"][()], joints, g["peaks"][()])
