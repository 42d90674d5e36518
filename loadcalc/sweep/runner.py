"""Run a sweep: expand it, run the pending cases in parallel (a local process pool, or a Dask
cluster), record each case as it finishes, and reduce the finished cases to the sweep tables.

Every finished case is recorded at once, as a line of the manifest's journal (the manifest
itself is rewritten atomically every :data:`MANIFEST_PERIOD` and at the end, so recording stays
as cheap for the ten-thousandth case as for the first), so an interrupted sweep resumes with
``resume=True`` without rerunning or losing finished cases (failed cases are finished too:
their error is recorded and they are not retried).
"""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from loadcalc.config.sweep import Fatigue, Sweep
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.loads.channels import channel_unit
from loadcalc.loads.extremes import SweepExtremes, sweep_envelope, sweep_extremes
from loadcalc.loads.fatigue import damage_equivalent_load, weighted_sums
from loadcalc.loads.outcome import DelRow, Outcome
from loadcalc.store import sweep_store as store
from loadcalc.store.output_dir import claim, complete, working_dir
from loadcalc.sweep.executor import Executor, open_executor
from loadcalc.sweep.expand import Case, describe, expand
from loadcalc.sweep.worker import Task

MANIFEST_PERIOD = 2.0  # [s] between rewrites of the whole manifest (a journal line per case)


@dataclass(frozen=True)
class SweepSummary:
    cases: int
    ran: int  # cases run by this call (the rest were already finished)
    failed: tuple[tuple[str, str], ...]  # (case, error)
    extremes: SweepExtremes | None
    suspect: tuple[tuple[str, str], ...] = ()  # (case, channel beyond every relief or stall)


def inputs_hash(sweep_file: Path, base: Path, cases: list[Case]) -> str:
    """Hash of every input file: the sweep, its base run, the files the base run names and the
    files the cases name (what --resume must find unchanged)."""
    from loadcalc.config.loader import read_yaml
    from loadcalc.core.bounded import read_bounded

    files = {sweep_file.resolve(), base}
    doc = read_yaml(base)
    for key in ("machine", "operator", "soil"):
        if isinstance(doc, dict) and isinstance(doc.get(key), str):
            files.add((base.parent / doc[key]).resolve())
    for case in cases:
        files.update(Path(p).resolve() for p in case.references.values())
    digest = hashlib.sha256()
    for path in sorted(files):
        digest.update(str(path).encode() + b"\0" + (read_bounded(path) if path.exists() else b""))
    return digest.hexdigest()


def run_sweep(
    sweep: Sweep,
    sweep_file: str | Path,
    out_dir: Path,
    *,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    on_case: Callable[[Outcome, int, int], None] | None = None,
    pool: bool | None = None,
    overwrite: bool = False,
    check_first: bool = True,
    executor: Executor | None = None,
) -> SweepSummary:
    """Run every pending case of ``sweep`` and write the sweep tables into ``out_dir``.

    With ``check_first`` every pending case's inputs are validated before any runs
    (:func:`check_cases`); without (a sensitivity study, whose variations loadcalc made), a
    case the schema refuses is recorded as failed like any other.

    Local cases run in ``workers`` processes, or in this process when ``pool`` is False
    (default: a pool only for more than one worker), or on the Dask ``scheduler``; an open
    ``executor`` (sweep.executor.open_executor) serves instead, and stays open for the
    caller's next sweep. ``out_dir`` must be new, empty or
    loadcalc's (``overwrite``: any directory; loadcalc still replaces only its own files)."""
    sweep_file = Path(sweep_file)
    base = (sweep_file.resolve().parent / sweep.base).resolve()
    if not base.exists():
        raise ConfigError([Issue(str(sweep_file), "base", f"file not found: {sweep.base}")])
    cases = expand(sweep, sweep_file)
    key = inputs_hash(sweep_file, base, cases)
    manifest = store.read_manifest(working_dir(out_dir)) if resume else None
    if manifest is not None and manifest.get("inputs") != key:
        raise ConfigError(
            [
                Issue(
                    str(sweep_file),
                    "--resume",
                    f"{out_dir} holds a different sweep (inputs changed)",
                )
            ]
        )
    tables = [
        store.MANIFEST,
        store.JOURNAL,
        "extremes.csv",
        "extremes.h5",
        "envelope.csv",
        "fatigue.csv",
    ]
    files = tables + ["cases.csv"] + [f"cases/{c.name}.h5" for c in cases]
    if sweep.histories:
        files += [f"cases/{c.name}/{n}" for c in cases for n in ("results.h5", "peaks.csv")]
    if check_first:
        check_cases(sweep, sweep_file, base, [c for c in cases if c.name not in _done(manifest)])
    # a directory with a sweep manifest is loadcalc's (sweeps written before the marker too)
    owned = overwrite or store.read_manifest(out_dir) is not None
    work = claim(out_dir, "sweep", files, overwrite=owned, fresh=manifest is None, field="--output")
    if manifest is None:
        manifest = {"sweep": sweep.name, "inputs": key, "sessions": 0, "cases": {}}
    # relative to the results folder, so that a folder moved with its inputs still finds them
    manifest["sweep_file"] = os.path.relpath(sweep_file.resolve(), out_dir.resolve())
    manifest["sessions"] += 1
    session = manifest["sessions"]
    entries = manifest["cases"]
    finished = {
        name
        for name, e in entries.items()
        if e["status"] == "failed"
        or (e["status"] == "done" and (work / "cases" / f"{name}.h5").exists())
    }
    for c in cases:
        if c.name not in finished:
            entries[c.name] = _entry(c, "pending", session)
    store.write_manifest(work, manifest)
    hist = str(work / "cases") if sweep.histories else None
    tasks = [Task(str(base), c, sweep.fatigue, hist) for c in cases if c.name not in finished]
    if executor is None:
        with open_executor(workers, scheduler, pool) as own:
            _record(own, tasks, work, manifest, len(finished), len(cases), on_case)
    else:
        _record(executor, tasks, work, manifest, len(finished), len(cases), on_case)
    summary = _tables(work, cases, manifest, len(tasks), sweep.fatigue)
    complete(out_dir, "sweep", files, work)
    return summary


def _record(
    executor: Executor,
    tasks: list[Task],
    work: Path,
    manifest: dict,
    done: int,
    total: int,
    on_case: Callable[[Outcome, int, int], None] | None,
) -> None:
    """Run the tasks on ``executor``, saving each case's outcome and its manifest entry as it
    finishes."""
    entries = manifest["cases"]
    written = time.monotonic()
    for outcome in executor.outcomes(tasks):
        if outcome.ok:
            store.save_outcome(work, outcome)
        e = entries[outcome.name]
        e.update(
            status="done" if outcome.ok else "failed",
            error=outcome.error,
            wall=outcome.wall,
            peak_rss_mb=outcome.peak_rss_mb,
        )
        if outcome.suspect:
            e["suspect"] = list(outcome.suspect)
        else:
            e.pop("suspect", None)
        if time.monotonic() - written > MANIFEST_PERIOD:
            store.write_manifest(work, manifest)
            written = time.monotonic()
        else:
            store.journal_case(work, outcome.name, e)
        done += 1
        if on_case is not None:
            on_case(outcome, done, total)
    store.write_manifest(work, manifest)


def _done(manifest: dict | None) -> set[str]:
    entries = (manifest or {}).get("cases", {})
    return {n for n, e in entries.items() if e.get("status") in ("done", "failed")}


def _blocks(sweep: Sweep) -> dict[str, str]:
    """Each swept key's place in the sweep file: ``parameters[1].zip.soil``."""
    out: dict[str, str] = {}
    for k, block in enumerate(sweep.parameters):
        for kind in ("grid", "zip"):
            for key in getattr(block, kind) or {}:
                out.setdefault(key, f"parameters[{k}].{kind}")
        for key in block.latin_hypercube.ranges if block.latin_hypercube else {}:
            out.setdefault(key, f"parameters[{k}].latin_hypercube.ranges")
        for case in block.cases or []:
            for key in case:
                out.setdefault(key, f"parameters[{k}].cases")
    return out


def case_sources(sweep: Sweep, sweep_file: Path, case: Case) -> dict[str, str]:
    """What a problem with each value a case sets is blamed on: the sweep file, the case and
    the parameter block (``sweep.yaml: case c0001-…: parameters[1].zip``)."""
    places = _blocks(sweep)
    at = f"{sweep_file}: case {case.name}"
    return {k: f"{at}: {places.get(k, 'parameters')}" for k in case.assignments}


def check_cases(sweep: Sweep, sweep_file: Path, base: Path, cases: list[Case]) -> None:
    """Every case's resolved run validated (schema, ranges, cross-references; about 3 ms a
    case) before any case runs: a value a case sets that the run refuses is one ConfigError
    naming the sweep file, the case and the parameter block; a problem of the base file
    itself is named once. At most 20 are listed."""
    from loadcalc.config.loader import load_run

    issues: dict[str, Issue] = {}
    for case in cases:
        where = case_sources(sweep, sweep_file, case)
        try:
            load_run(base, references=case.references, assignments=case.assignments, source=where)
        except ConfigError as exc:
            for i in exc.issues:
                issues.setdefault(str(i), i)
        if len(issues) >= 20:
            break
    if issues:
        raise ConfigError(list(issues.values()))


def _entry(case: Case, status: str, session: int) -> dict:
    return {
        "index": case.index,
        "weight": case.weight,
        "parameters": describe(case),
        "status": status,
        "session": session,
        "error": "",
        "wall": 0.0,
    }


def _tables(
    out_dir: Path, cases: list[Case], manifest: dict, ran: int, fat: Fatigue
) -> SweepSummary:
    entries = manifest["cases"]
    ok = [c for c in cases if entries[c.name]["status"] == "done"]
    failed = tuple(
        (c.name, entries[c.name]["error"]) for c in cases if entries[c.name]["status"] == "failed"
    )
    rows = [{"name": c.name, **entries[c.name]} for c in cases]
    suspect = tuple((c.name, s) for c in ok for s in entries[c.name].get("suspect", []))
    if not ok:
        return SweepSummary(len(cases), ran, failed, None)
    outcomes = [store.load_outcome(out_dir, c.name) for c in ok]
    extremes = sweep_extremes([(o.name, o.extremes) for o in outcomes])
    joints = outcomes[0].envelope_joints
    envelope = sweep_envelope([o.envelope for o in outcomes])
    fatigue = _del_rows(fat, ok, outcomes)
    store.write_tables(out_dir, extremes, channel_unit, joints, envelope, fatigue, rows)
    return SweepSummary(len(cases), ran, failed, extremes, suspect)


def _del_rows(fat: Fatigue, ok: list[Case], outcomes: list[Outcome]):
    """Per channel and exponent: the weighted DEL over the sweep and the worst single case."""
    m = np.array(fat.wohler_exponents)
    weights = [c.weight for c in ok]
    total = weighted_sums([o.damage for o in outcomes], weights)
    rows = []
    names = outcomes[0].fatigue_channels
    for i, channel in enumerate(names):
        weighted = damage_equivalent_load(total[i], m, fat.reference_cycles, fat.design_cycles)
        per_case = np.array(
            [
                damage_equivalent_load(o.damage[i], m, fat.reference_cycles, fat.design_cycles)
                for o in outcomes
            ]
        )
        for k, mk in enumerate(m):
            worst = int(np.argmax(per_case[:, k]))
            rows.append(
                DelRow(
                    channel,
                    float(mk),
                    float(weighted[k]),
                    float(per_case[worst, k]),
                    outcomes[worst].name,
                )
            )
    return rows
