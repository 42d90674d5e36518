"""Run a load-case catalogue (loadcalc.config.catalogue) and write the same result store as a
sweep (loadcalc.store.sweep_store): one reduced file per case, the extreme, envelope and
case tables, plus ``loadcases.csv`` (every case's standard, design factor and headline result),
so that ``compare``, ``report`` and ``export`` read it as they read a sweep.

Every case's states are static (loadcalc.statics.catalogue_cases), written as the samples of a run
at rest: the ``time`` column holds the state's index in its case (0, 1, …), the phase column the
case's kind, the mechanism column what holds the state. Static cases have no cycles: the
fatigue table is empty.
"""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from loadcalc.config.catalogue import load_catalogue
from loadcalc.core.bounded import read_bounded
from loadcalc.core.errors import LoadcalcError
from loadcalc.loads.channels import channel_unit, channels
from loadcalc.loads.extremes import (
    SweepExtremes,
    case_extremes,
    pin_envelope,
    sweep_envelope,
    sweep_extremes,
)
from loadcalc.loads.mechanism import SampleLabels
from loadcalc.loads.outcome import Headline, Outcome, PosePeaks
from loadcalc.loads.stall_margin import force_hull
from loadcalc.store import sweep_store as store
from loadcalc.store.output_dir import claim, complete, release

KIND = "loadcases"
CASE_TABLE = "loadcases.csv"


@dataclass(frozen=True)
class CatalogueSummary:
    cases: int
    failed: tuple[tuple[str, str], ...]  # (case, error)
    extremes: SweepExtremes | None
    results: tuple[tuple[str, float, str, str], ...]  # (case, result, unit, note)


def catalogue_hash(files: list[Path]) -> str:
    """SHA-256 of the catalogue file and its machine file (path and bytes)."""
    digest = hashlib.sha256()
    for path in sorted(p.resolve() for p in files):
        digest.update(str(path).encode() + b"\0" + read_bounded(path))
    return digest.hexdigest()


def _run_case(model, cat, case, data, index: int, start: float, out_dir: Path):
    """One catalogue case's states as the samples of a run, reduced as a sweep case is and
    saved with its pins' force hulls (and, over several poses, each pin's largest force per
    pose): (the Outcome, its headline (result, unit, note))."""
    from loadcalc.statics.catalogue_cases import case_states
    from loadcalc.statics.equilibrium import static_histories

    cs = case_states(model, case)
    s = cs.states
    th = static_histories(model, s.poses, s.pose, s.lam, case.design_factor)
    ch = channels(model, th)
    labels = SampleLabels(
        np.array([case.kind] * len(s), dtype=object), np.array(s.mechanism, dtype=object)
    )
    joints, env = pin_envelope(ch)
    config = yaml.safe_dump(
        {"machine": data, "catalogue": cat.name, "loadcase": case.model_dump(mode="json")},
        sort_keys=False,
    )
    o = Outcome(
        case.name,
        index,
        True,
        "",
        time.perf_counter() - start,
        case_extremes(ch, labels),
        joints,
        env,
        (),
        np.zeros((0, 0)),
        config,
    )
    force = th.reactions.force_local
    names_j = th.reactions.joint_names
    hulls = {j: force_hull(force[:, k, :]) for k, j in enumerate(names_j)}
    peaks = None
    if len(s.poses) > 1:  # where in the workspace each pin is loaded most
        mag = np.hypot(force[..., 0], force[..., 1])
        per_pose = np.zeros((len(s.poses), len(names_j)))
        np.maximum.at(per_pose, s.pose, mag)
        peaks = PosePeaks(model.topology.cylinders, s.poses[:, : model.n_ind], names_j, per_pose)
    store.save_outcome(out_dir, o, hulls, peaks)
    result, unit, note = cs.result, cs.unit, cs.note
    if case.kind in ("relief_stall", "static"):  # headline: the largest pin force
        mag = np.hypot(force[..., 0], force[..., 1])
        i, j = np.unravel_index(int(np.argmax(mag)), mag.shape)
        result, unit = float(mag[i, j]) / case.design_factor, "N"
        note = f"{note}: the largest pin force, at {names_j[j]}"
        if len(s) > 1:
            note += f" ({s.mechanism[i]}; {len(s)} states)"
    return o, Headline(case.name, result, unit, note)


def run_catalogue(
    catalogue_file: str | Path,
    out_dir: Path,
    *,
    overwrite: bool = False,
    on_case: Callable[[str, bool, int, int], None] | None = None,
) -> CatalogueSummary:
    """Run every case of the catalogue and write the result store into ``out_dir`` (new,
    empty or loadcalc's; ``overwrite``: any directory, loadcalc replacing only its own files).
    A case that fails (a pose out of reach, say) is recorded with its error; the others go on."""
    from loadcalc.numeric.model import NumericModel

    catalogue_file = Path(catalogue_file)
    cat, machine, data = load_catalogue(catalogue_file)
    names = [c.name for c in cat.cases]
    files = [
        store.MANIFEST,
        "extremes.csv",
        "extremes.h5",
        "envelope.csv",
        "fatigue.csv",
        "cases.csv",
        CASE_TABLE,
    ] + [f"cases/{n}.h5" for n in names]
    owned = overwrite or store.read_manifest(out_dir) is not None
    work = claim(out_dir, KIND, files, overwrite=owned, fresh=True, field="--output")
    try:
        model = NumericModel(machine)
        manifest = {
            "sweep": cat.name,
            "kind": KIND,
            "sessions": 1,
            "cases": {},
            "inputs": catalogue_hash([catalogue_file, catalogue_file.parent / cat.machine]),
            "sweep_file": os.path.relpath(catalogue_file.resolve(), Path(out_dir).resolve()),
        }
        outcomes, failed, results = [], [], []
        for index, case in enumerate(cat.cases):
            start = time.perf_counter()
            what = f"{case.kind}; {case.standard}; design factor {case.design_factor:g}"
            entry = {"index": index, "weight": 1.0, "session": 1, "parameters": what}
            try:
                o, headline = _run_case(model, cat, case, data, index, start, work)
                outcomes.append(o)
                results.append(headline)
                entry |= {"status": "done", "error": ""}
            except LoadcalcError as exc:
                message = str(exc).replace("\n", "; ")
                failed.append((case.name, message))
                results.append(Headline(case.name, float("nan"), "", message))
                entry |= {"status": "failed", "error": message}
            entry["wall"] = time.perf_counter() - start
            manifest["cases"][case.name] = entry
            store.write_manifest(work, manifest)
            if on_case is not None:
                on_case(case.name, entry["status"] == "done", index + 1, len(cat.cases))
        rows = [{"name": n, **manifest["cases"][n]} for n in names]
        store.write_case_table(work, CASE_TABLE, cat, results)
        if not outcomes:  # nothing to tabulate: the marker stays incomplete for the readers
            return CatalogueSummary(len(names), tuple(failed), None, tuple(results))
        extremes = sweep_extremes([(o.name, o.extremes) for o in outcomes])
        envelope = sweep_envelope([o.envelope for o in outcomes])
        store.write_tables(
            work, extremes, channel_unit, outcomes[0].envelope_joints, envelope, [], rows
        )
    except BaseException:
        release(out_dir)
        raise
    complete(out_dir, KIND, files, work)
    return CatalogueSummary(len(names), tuple(failed), extremes, tuple(results))
