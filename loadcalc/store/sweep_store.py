"""The result store of a sweep: a manifest, one reduced file per case, and the sweep tables.

    DIR/manifest.json        sweep name, hash of the inputs, every case's status (atomic)
    DIR/cases/<case>.h5      a finished case: extreme rows, pin envelope, damage sums, its
                             resolved run (attr config; root attrs as a run's results.h5);
                             a catalogue case also its pin forces' convex hulls and, over
                             many poses, every pin's largest force per pose
    DIR/cases/<case>/        its full results.h5 and peaks.csv (only with histories)
    DIR/extremes.csv, .h5    governing case per channel and kind, its phase and mechanism, all
                             concurrent channels
    DIR/envelope.csv         per pin and 10° sector, the largest force over all cases [N]
    DIR/fatigue.csv          damage-equivalent loads per channel and S-N exponent
    DIR/cases.csv            every case: name, weight, parameters, status, error, wall time
    DIR/loadcases.csv        a load-case catalogue's cases (loadcalc.sweep.catalogue): kind,
                             standard, design factor, headline result and what sets it

Every file is written under a temporary name and renamed when complete. The HDF5 files carry
the root attributes of loadcalc.store.run_store.write_root_attrs (a case file those of its run;
extremes.h5 those of the sweep, :func:`sweep_attrs`) and hold every string as variable-length
UTF-8.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Callable
from pathlib import Path

import h5py
import numpy as np
import yaml

from loadcalc.core.atomic import atomic_write
from loadcalc.loads.extremes import N_SECTORS, SweepExtremes
from loadcalc.loads.outcome import Outcome
from loadcalc.loads.peaks import PeakTable
from loadcalc.store.run_store import (
    LIBVER,
    PER_ROW,
    TEXT,
    run_inputs_sha256,
    text_array,
    write_root_attrs,
)

MANIFEST = "manifest.json"


JOURNAL = "manifest.journal"
"""One JSON line per case finished since the manifest was last rewritten ({"name", "entry"}):
appending a line costs the same for the ten-thousandth case as for the first, where rewriting
the manifest costs in proportion to the cases it holds. :func:`read_manifest` replays it."""


def read_manifest(out_dir: Path) -> dict | None:
    """The sweep's manifest, with the entries of its journal (the cases finished after its
    last rewrite) replayed; a torn last line (a kill mid-write) is ignored."""
    path = out_dir / MANIFEST
    if not path.exists():
        return None
    manifest = json.loads(path.read_text(encoding="utf-8"))
    journal = out_dir / JOURNAL
    if journal.exists():
        for line in journal.read_text(encoding="utf-8").splitlines():
            try:
                item = json.loads(line)
            except ValueError:
                continue
            manifest.setdefault("cases", {})[item["name"]] = item["entry"]
    return manifest


def write_manifest(out_dir: Path, manifest: dict) -> None:
    """Rewrite the manifest whole (atomically); the journal it now holds is removed."""
    text = json.dumps(manifest, indent=1, sort_keys=True)
    atomic_write(out_dir / MANIFEST, lambda p: p.write_text(text, encoding="utf-8"))
    (out_dir / JOURNAL).unlink(missing_ok=True)


def journal_case(out_dir: Path, name: str, entry: dict) -> None:
    """Append a finished case's manifest entry to the journal (one line, flushed)."""
    line = json.dumps({"name": name, "entry": entry}, sort_keys=True) + "\n"
    with open(out_dir / JOURNAL, "a", encoding="utf-8") as f:
        f.write(line)
        f.flush()


def _machine_of(config: str) -> str:
    """The machine name of a resolved run (YAML)."""
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return str(yaml.load(config, Loader=loader)["machine"]["name"])


def _envelope(f: h5py.File, envelope: np.ndarray, joints) -> None:
    d = f.create_dataset("envelope", data=envelope)
    d.attrs["joints"] = list(joints)
    d.attrs["units"] = "N"
    d.attrs["meaning"] = (
        "row: joint (attr joints); column k: the largest force whose direction in the joint's "
        f"on-body frame lies in k·{360 // N_SECTORS}°…(k+1)·{360 // N_SECTORS}°"
    )


def save_outcome(
    out_dir: Path, o: Outcome, hulls: dict[str, np.ndarray] | None = None, pose_peaks=None
) -> None:
    """cases/<name>.h5 of a finished case; ``hulls``: per joint the convex hull of its force
    vectors over the case's states (loadcalc.loads.stall_margin.force_hull), for a static
    catalogue case, in /force_hull/<joint>; ``pose_peaks``: (cylinders, lengths (n_pose,
    n_cyl) [m], joints, peaks (n_pose, n_joint) [N]), every pin's largest force at each pose of
    a case over many poses, in /pose_peaks."""

    def write(path: Path) -> None:
        with h5py.File(path, "w", libver=LIBVER) as f:
            write_root_attrs(
                f,
                o.inputs_sha256 or run_inputs_sha256(o.config),
                o.machine or _machine_of(o.config),
                config=o.config,
            )
            f.attrs["case"] = o.name
            f.attrs["index"] = o.index
            f.attrs["wall_time"] = o.wall
            e = o.extremes
            g = f.create_group("extremes")
            g["channel"], g["kind"] = text_array(e.channel), text_array(e.kind)
            g["time"], g["value"], g["sample"] = e.time, e.value, e.sample
            g["names"], g["concurrent"] = text_array(e.names), e.concurrent
            g["phase"], g["mechanism"] = text_array(e.phase), text_array(e.mechanism)
            _envelope(f, o.envelope, o.envelope_joints)
            f["damage"] = o.damage
            f["damage"].attrs["channels"] = list(o.fatigue_channels)
            if hulls is not None:
                h = f.create_group("force_hull")
                h.attrs["meaning"] = (
                    "per joint: the vertices (counter-clockwise) of the convex hull of the "
                    "joint's force on its 'on' body, in that body's frame, over every state of "
                    "the case, with the zero force"
                )
                h.attrs["units"] = "N"
                for joint, vertices in hulls.items():
                    h[joint] = vertices
            if pose_peaks is not None:
                cylinders, lengths = pose_peaks.cylinders, pose_peaks.lengths
                joints, peaks = pose_peaks.joints, pose_peaks.peaks
                p = f.create_group("pose_peaks")
                p.attrs["meaning"] = (
                    "per pose of the case: every cylinder's length and every joint's largest "
                    "force magnitude over the case's states at that pose"
                )
                p["lengths"] = lengths
                p["lengths"].attrs["cylinders"] = list(cylinders)
                p["lengths"].attrs["units"] = "m"
                p["peaks"] = peaks
                p["peaks"].attrs["joints"] = list(joints)
                p["peaks"].attrs["units"] = "N"

    atomic_write(out_dir / "cases" / f"{o.name}.h5", write)


def load_outcome(out_dir: Path, name: str) -> Outcome:
    with h5py.File(out_dir / "cases" / f"{name}.h5", "r") as f:
        g = f["extremes"]

        def dec(key):  # variable-length UTF-8 (fixed-length bytes in older case files)
            return tuple(str(x) for x in g[key].asstr("utf-8")[()])

        def text(key):  # absent in case files of an older loadcalc: not classified
            return dec(key) if key in g else ("",) * len(g["channel"])

        table = PeakTable(
            channel=dec("channel"),
            kind=dec("kind"),
            time=g["time"][()],
            value=g["value"][()],
            sample=g["sample"][()],
            names=dec("names"),
            concurrent=g["concurrent"][()],
            phase=text("phase"),
            mechanism=text("mechanism"),
        )
        return Outcome(
            name,
            int(f.attrs["index"]),
            True,
            "",
            float(f.attrs["wall_time"]),
            table,
            tuple(f["envelope"].attrs["joints"]),
            f["envelope"][()],
            tuple(f["damage"].attrs["channels"]),
            f["damage"][()],
            str(f.attrs["config"]),
        )


def sweep_attrs(sweep_dir: Path) -> dict[str, object]:
    """The root attributes of a sweep's tables (extremes.h5; sensitivity.h5 of its sweep):
    ``inputs_sha256``, the manifest's hash of the inputs (the sweep file, its base run and every
    machine, operator and soil file they name: what ``--resume`` checks); ``sweep``, the sweep
    file's text; ``cases``, every case in order; ``failed_cases``; ``machine``, the machines of
    the finished cases (distinct names, in case order)."""
    manifest = read_manifest(sweep_dir) or {}
    entries = sorted(manifest.get("cases", {}).items(), key=lambda kv: kv[1]["index"])
    machines: list[str] = []
    for name, entry in entries:
        if entry["status"] != "done":
            continue
        with h5py.File(sweep_dir / "cases" / f"{name}.h5", "r") as f:
            machine = f.attrs.get("machine")  # absent in case files of an older loadcalc
            machine = str(machine) if machine is not None else _machine_of(str(f.attrs["config"]))
        if machine not in machines:
            machines.append(machine)
    sweep_file = sweep_dir / manifest["sweep_file"] if manifest.get("sweep_file") else sweep_dir
    return {
        "inputs_sha256": str(manifest.get("inputs", "")),
        "machine": machines,
        "sweep": sweep_file.read_text(encoding="utf-8") if sweep_file.is_file() else "",
        "cases": [name for name, _ in entries],
        "failed_cases": [name for name, e in entries if e["status"] == "failed"],
    }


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
                    [
                        extremes.channel[r],
                        extremes.kind[r],
                        extremes.case[r],
                        f"{extremes.time[r]:.6g}",
                        f"{extremes.value[r]:.9g}",
                        units(extremes.channel[r]),
                        extremes.phase[r],
                        extremes.mechanism[r],
                    ]
                    + [f"{v:.9g}" for v in extremes.concurrent[r]]
                )

    def extremes_h5(path: Path) -> None:
        fields = [("channel", TEXT), ("kind", TEXT), ("case", TEXT), ("time", "f8")]
        fields += [("value", "f8"), ("unit", TEXT), ("phase", TEXT), ("mechanism", TEXT)]
        fields += [(n, "f8") for n in extremes.names]
        rec = np.zeros(len(extremes.channel), dtype=fields)
        rec["channel"] = text_array(extremes.channel)
        rec["kind"] = text_array(extremes.kind)
        rec["case"] = text_array(extremes.case)
        rec["time"], rec["value"] = extremes.time, extremes.value
        rec["unit"] = text_array(units(c) for c in extremes.channel)
        rec["phase"] = text_array(extremes.phase)
        rec["mechanism"] = text_array(extremes.mechanism)
        for j, n in enumerate(extremes.names):
            rec[n] = extremes.concurrent[:, j]
        attrs = sweep_attrs(out_dir)
        with h5py.File(path, "w", libver=LIBVER) as f:
            write_root_attrs(f, **attrs)
            d = f.create_dataset("extremes", data=rec)
            channel_units = [units(n) for n in extremes.names]
            d.attrs["units"] = ["", "", "", "s", PER_ROW, "", "", ""] + channel_units
            d.attrs["channel_units"] = channel_units
            _envelope(f, envelope, joints)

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
            for r in fatigue:
                w.writerow(
                    [
                        r.channel,
                        units(r.channel),
                        f"{r.m:g}",
                        f"{r.weighted:.6g}",
                        f"{r.worst:.6g}",
                        r.case,
                    ]
                )

    def cases_csv(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["case", "weight", "parameters", "status", "error", "wall [s]"])
            for c in cases:
                w.writerow(
                    [
                        c["name"],
                        f"{c['weight']:.6g}",
                        c["parameters"],
                        c["status"],
                        c.get("error", ""),
                        f"{c.get('wall', 0.0):.3f}",
                    ]
                )

    atomic_write(out_dir / "extremes.h5", extremes_h5)
    atomic_write(out_dir / "envelope.csv", envelope_csv)
    atomic_write(out_dir / "fatigue.csv", fatigue_csv)
    atomic_write(out_dir / "cases.csv", cases_csv)
    atomic_write(out_dir / "extremes.csv", extremes_csv)  # last: the sweep's tables are complete


def write_case_table(out_dir: Path, name: str, catalogue, results) -> None:
    """``loadcases.csv`` of a load-case catalogue: per case its kind, standard, design factor
    and headline result (before the design factor) with its unit and what sets it."""
    by_name = {r.case: r for r in results}

    def write(path: Path) -> None:
        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(["case", "kind", "standard", "design factor", "result", "unit", "note"])
            for c in catalogue.cases:
                r = by_name[c.name]
                w.writerow(
                    [
                        c.name,
                        c.kind,
                        c.standard,
                        f"{c.design_factor:g}",
                        f"{r.result:.9g}",
                        r.unit,
                        r.note,
                    ]
                )

    atomic_write(out_dir / name, write)
