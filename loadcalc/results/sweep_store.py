"""The result store of a sweep: a manifest, one reduced file per case, and the sweep tables.

    DIR/manifest.json        sweep name, hash of the inputs, every case's status (atomic)
    DIR/cases/<case>.h5      a finished case: extreme rows, pin envelope, damage sums, its
                             resolved run (attr config)
    DIR/cases/<case>/        its full results.h5 and peaks.csv (only with histories)
    DIR/extremes.csv, .h5    governing case per channel and kind, its phase and mechanism, all
                             concurrent channels
    DIR/envelope.csv         per pin and 10° sector, the largest force over all cases [N]
    DIR/fatigue.csv          damage-equivalent loads per channel and S-N exponent
    DIR/cases.csv            every case: name, weight, parameters, status, error, wall time

Every file is written under a temporary name and renamed when complete.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path

import h5py
import numpy as np

from loadcalc.atomic import atomic_write
from loadcalc.results.extremes import N_SECTORS, SweepExtremes
from loadcalc.results.outcome import Outcome
from loadcalc.results.peaks import PeakTable

MANIFEST = "manifest.json"


def read_manifest(out_dir: Path) -> dict | None:
    path = out_dir / MANIFEST
    if not path.exists():
        return None
    return json.loads(path.read_text(encoding="utf-8"))


def write_manifest(out_dir: Path, manifest: dict) -> None:
    text = json.dumps(manifest, indent=1, sort_keys=True)
    atomic_write(out_dir / MANIFEST, lambda p: p.write_text(text, encoding="utf-8"))


def _strings(values) -> np.ndarray:
    return np.array([v.encode() for v in values], dtype="S96")


TEXT = h5py.string_dtype("utf-8")  # phase and mechanism: variable-length UTF-8


def save_outcome(out_dir: Path, o: Outcome) -> None:
    """cases/<name>.h5 of a finished case."""

    def write(path: Path) -> None:
        with h5py.File(path, "w") as f:
            f.attrs["case"] = o.name
            f.attrs["index"] = o.index
            f.attrs["wall_time"] = o.wall
            f.attrs["config"] = o.config
            e = o.extremes
            g = f.create_group("extremes")
            g["channel"], g["kind"] = _strings(e.channel), _strings(e.kind)
            g["time"], g["value"], g["sample"] = e.time, e.value, e.sample
            g["names"], g["concurrent"] = _strings(e.names), e.concurrent
            g.create_dataset("phase", data=list(e.phase), dtype=TEXT)
            g.create_dataset("mechanism", data=list(e.mechanism), dtype=TEXT)
            f["envelope"] = o.envelope
            f["envelope"].attrs["joints"] = list(o.envelope_joints)
            f["envelope"].attrs["units"] = "N"
            f["damage"] = o.damage
            f["damage"].attrs["channels"] = list(o.fatigue_channels)

    atomic_write(out_dir / "cases" / f"{o.name}.h5", write)


def load_outcome(out_dir: Path, name: str) -> Outcome:
    with h5py.File(out_dir / "cases" / f"{name}.h5", "r") as f:
        g = f["extremes"]

        def dec(key):
            return tuple(x.decode() for x in g[key][()])

        def text(key):  # absent in case files of an older loadcalc: not classified
            n = len(g["channel"])
            return tuple(g[key].asstr()[()]) if key in g else ("",) * n

        table = PeakTable(
            channel=dec("channel"), kind=dec("kind"), time=g["time"][()], value=g["value"][()],
            sample=g["sample"][()], names=dec("names"), concurrent=g["concurrent"][()],
            phase=text("phase"), mechanism=text("mechanism"),
        )  # fmt: skip
        return Outcome(
            name, int(f.attrs["index"]), True, "", float(f.attrs["wall_time"]), table,
            tuple(f["envelope"].attrs["joints"]), f["envelope"][()],
            tuple(f["damage"].attrs["channels"]), f["damage"][()], str(f.attrs["config"]),
        )  # fmt: skip


def write_tables(
    out_dir: Path,
    extremes: SweepExtremes,
    units: Callable[[str], str],
    joints: tuple[str, ...],
    envelope: np.ndarray,
    fatigue: list[tuple[str, float, float, float, str]],
    cases: list[dict],
) -> None:
    """The sweep tables (see the module docstring)."""

    def extremes_csv(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(
                ["channel", "kind", "case", "time [s]", "value", "unit", "phase", "mechanism"]
                + [f"{n} [{units(n)}]" for n in extremes.names]
            )
            for r in range(len(extremes.channel)):
                w.writerow(
                    [extremes.channel[r], extremes.kind[r], extremes.case[r],
                     f"{extremes.time[r]:.6g}", f"{extremes.value[r]:.9g}",
                     units(extremes.channel[r]), extremes.phase[r], extremes.mechanism[r]]
                    + [f"{v:.9g}" for v in extremes.concurrent[r]]
                )  # fmt: skip

    def extremes_h5(path: Path) -> None:
        fields = [("channel", "S64"), ("kind", "S3"), ("case", "S32"), ("time", "f8")]
        fields += [("value", "f8"), ("phase", TEXT), ("mechanism", TEXT)]
        fields += [(n, "f8") for n in extremes.names]
        rec = np.zeros(len(extremes.channel), dtype=fields)
        rec["channel"] = _strings(extremes.channel)
        rec["kind"] = _strings(extremes.kind)
        rec["case"] = _strings(extremes.case)
        rec["time"], rec["value"] = extremes.time, extremes.value
        rec["phase"], rec["mechanism"] = extremes.phase, extremes.mechanism
        for j, n in enumerate(extremes.names):
            rec[n] = extremes.concurrent[:, j]
        with h5py.File(path, "w") as f:
            d = f.create_dataset("extremes", data=rec)
            d.attrs["channel_units"] = [units(n) for n in extremes.names]
            f.create_dataset("envelope", data=envelope).attrs["joints"] = list(joints)
            f["envelope"].attrs["units"] = "N"

    def envelope_csv(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["joint"] + [f"{10 * k}-{10 * (k + 1)} deg [N]" for k in range(N_SECTORS)])
            for j, name in enumerate(joints):
                w.writerow([name] + [f"{v:.6g}" for v in envelope[j]])

    def fatigue_csv(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["channel", "unit", "m", "DEL (weighted)", "DEL (worst case)", "case"])
            for channel, m, weighted, worst, case in fatigue:
                w.writerow([channel, units(channel), f"{m:g}", f"{weighted:.6g}", f"{worst:.6g}",
                            case])  # fmt: skip

    def cases_csv(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["case", "weight", "parameters", "status", "error", "wall [s]"])
            for c in cases:
                w.writerow([c["name"], f"{c['weight']:.6g}", c["parameters"], c["status"],
                            c.get("error", ""), f"{c.get('wall', 0.0):.3f}"])  # fmt: skip

    atomic_write(out_dir / "extremes.h5", extremes_h5)
    atomic_write(out_dir / "envelope.csv", envelope_csv)
    atomic_write(out_dir / "fatigue.csv", fatigue_csv)
    atomic_write(out_dir / "cases.csv", cases_csv)
    atomic_write(out_dir / "extremes.csv", extremes_csv)  # last: the sweep's tables are complete
