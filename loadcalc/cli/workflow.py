"""Command-line interface, workflow commands: sweep, compare, export, report (registered on
the app of :mod:`loadcalc.cli`). Bad input ends as one line on stderr and exit code 2."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import case_progress, err, fail, interrupts, out, status
from loadcalc.core.atomic import atomic_text
from loadcalc.core.errors import LoadcalcError


def sweep(
    sweep_file: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    workers: Annotated[int, typer.Option(min=1, max=256, help="local worker processes")] = 1,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address (instead of local workers)")
    ] = None,
    resume: Annotated[bool, typer.Option(help="continue an interrupted sweep in OUTPUT")] = False,
    histories: Annotated[
        bool, typer.Option(help="keep every case's full results.h5 (the file's histories: true)")
    ] = False,
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
):
    """Run a sweep of load cases; write the extreme, envelope and fatigue tables."""
    from loadcalc import api

    try:  # SIGINT or SIGTERM: stop between cases, the manifest intact
        with interrupts() as guard, case_progress("cases") as bar:
            task = bar.add_task("sweep", total=None, last="")

            def on_case(outcome, done, total):
                guard.check()
                mark = "" if outcome.ok else " FAILED"
                bar.update(task, completed=done, total=total, last=f"{outcome.name}{mark}")

            summary = api.sweep(
                sweep_file,
                output,
                workers=workers,
                scheduler=scheduler,
                resume=resume,
                histories=histories,
                on_case=on_case,
                overwrite=overwrite,
            ).summary
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write results: {exc.strerror or exc}")
    except KeyboardInterrupt:
        message = f"{sweep_file}: interrupted; finished cases kept in {output}: use --resume"
        err.print(message, markup=False, highlight=False, soft_wrap=True)
        raise typer.Exit(130) from None
    for name, error in summary.failed:
        err.print(f"case {name} failed: {error}")
    for name, line in summary.suspect:
        err.print(f"case {name} suspect: {line}", markup=False, highlight=False, soft_wrap=True)
    ok = summary.cases - len(summary.failed)
    flagged = len({name for name, _ in summary.suspect})
    note = f", {flagged} with suspect peaks (not design loads)" if flagged else ""
    out.print(
        f"{summary.cases} cases ({summary.ran} run now), {ok} finished, "
        f"{len(summary.failed)} failed{note}; tables in {output}"
    )
    if summary.extremes is None:
        raise typer.Exit(2)
    if summary.failed:  # the tables are written, but a governing case may be among the failed
        err.print(f"{len(summary.failed)} of {summary.cases} cases failed: the tables omit them")
        raise typer.Exit(3)


def compare(
    baseline: Path,
    current: Path,
    tolerance: Annotated[
        str, typer.Option(help="allowed growth of rows no --tolerances pattern matches: 5% or 0.05")
    ] = "5%",
    tolerances: Annotated[
        Path | None,
        typer.Option(help="YAML file of row patterns and their tolerances (the first match wins)"),
    ] = None,
    junit: Annotated[
        Path | None, typer.Option(help="write the result as JUnit XML (a CI test report)")
    ] = None,
    json_file: Annotated[
        Path | None, typer.Option("--json", help="write every row and its verdict as JSON")
    ] = None,
    show: Annotated[int, typer.Option(min=0, help="largest changes listed")] = 20,
):
    """Compare peak/extreme/fatigue tables of two results (the CI gate): exit 1 if a load grew
    beyond its tolerance or a baseline row is missing, 0 if not, 2 on bad input."""
    import math

    from loadcalc.gate.compare import FAILING
    from loadcalc.gate.compare import compare as compare_tables
    from loadcalc.gate.tolerances import Tolerances, load_tolerances, parse_tolerance
    from loadcalc.gate.verdict_files import write_json, write_junit
    from loadcalc.store.envelope_store import read_verdict

    try:
        tol = parse_tolerance(tolerance)
        rules = load_tolerances(tolerances, tol) if tolerances is not None else Tolerances(tol)
        changes = compare_tables(baseline, current, rules)
    except LoadcalcError as exc:
        fail(str(exc))
    for pattern in rules.unused(c.key for c in changes):
        message = f"warning: {tolerances}: {pattern}: sets the tolerance of no row"
        err.print(message, markup=False, highlight=False, soft_wrap=True)
    source = "" if tolerances is None else str(tolerances)
    for path, write, args in (
        (junit, write_junit, (changes, baseline, current, source)),
        (json_file, write_json, (changes, baseline, current, tol, source, read_verdict(current))),
    ):
        if path is not None:
            try:
                write(path, *args)
            except OSError as exc:
                fail(f"{path}: cannot write: {exc.strerror or exc}")
    count = {s: sum(c.status == s for c in changes) for s in FAILING + ("shrank", "new", "moved")}
    moved = [c for c in changes if c.status in count]
    moved.sort(
        key=lambda c: (
            c.status not in FAILING,
            -abs(c.relative) if math.isfinite(c.relative) else -math.inf,
        )
    )
    if moved:
        files = ", ".join(dict.fromkeys(c.file for c in moved))  # the keys tell the files apart
        table = Table(title=f"changes beyond tolerance in {files} ({len(moved)} of {len(changes)})")
        for col in ("row", "baseline", "current", "change", "tol.", "status"):
            right, wrap = col not in ("row", "status"), col in ("baseline", "current")
            table.add_column(escape(col), justify="right" if right else "left", no_wrap=not wrap)
        for c in moved[:show]:
            change = f"{c.relative:+.1%}" if math.isfinite(c.relative) else "–"
            pair = (c.baseline, c.current)
            values = [f"{v:.6g} {c.unit}" if math.isfinite(v) else "–" for v in pair]
            gate = f"{c.tolerance:.1%}" if c.tolerance is not None else "skip"
            table.add_row(c.key, *values, change, gate, c.status)
        out.print(table)
    n_same = sum(c.status == "same" for c in changes)
    n_skipped = sum(c.status == "skipped" for c in changes)
    bad = count["grew"] + count["missing"]
    out.print(
        f"{len(changes)} rows: {n_same} within tolerance, {count['grew']} grew, "
        f"{count['missing']} missing, {count['shrank']} shrank, {count['new']} new"
        + (f", {count['moved']} moved (tool motion, not gated)" if count["moved"] else "")
        + (f", {n_skipped} skipped" if n_skipped else "")
        + f"; gate {'failed' if bad else 'passed'}",
        soft_wrap=True,
    )
    if bad:
        raise typer.Exit(1)


class ExportFormat(StrEnum):
    csv = "csv"
    ansys = "ansys"
    abaqus = "abaqus"
    nastran = "nastran"
    nastran_deck = "nastran-deck"


def export(
    results: Path,
    part: Annotated[str, typer.Option(help="the structural part (a body of the machine)")],
    format: Annotated[
        ExportFormat,
        typer.Option(
            "--format",
            help="csv; ansys (APDL); abaqus; nastran (bulk data to include); nastran-deck "
            "(a complete SOL 101 deck)",
        ),
    ] = ExportFormat.csv,
    output: Annotated[
        Path | None,
        typer.Option("-o", "--output", help="file to write (default: <part>.<format's suffix>)"),
    ] = None,
    all_cases: Annotated[
        bool,
        typer.Option(
            "--all-cases", help="also the least loads (minima of magnitudes, maxima below zero)"
        ),
    ] = False,
):
    """Write the load cases governing one part (from a run's peaks or a sweep's extremes) for
    FEA: pin forces in the part frame and its accelerations for inertia relief (a flexible
    part's: with its member's elastic inertia as nodal loads); rows at the same instant are one
    case."""
    from loadcalc.export.formats import SUFFIXES, WRITERS
    from loadcalc.export.free_bodies import part_cases
    from loadcalc.store.read import read_table

    fmt = format.value
    if output is None:
        output = Path(f"{part}{SUFFIXES[fmt]}")
    try:
        table = read_table(results)
    except LoadcalcError as exc:
        fail(str(exc))
    for machine in table.machines.values():
        if part not in machine.bodies:
            names = ", ".join(machine.bodies)
            fail(f"--part: '{part}' is not a body of {machine.name} ({names})")
    try:
        cases = part_cases(table, part, every=all_cases)
    except KeyError as exc:
        fail(f"{results}: the table has no channel {exc}: rerun with this loadcalc")
    if not cases:
        fail(f"{results}: no load case in the table loads part '{part}'")
    text = WRITERS[fmt](part, cases)
    try:
        atomic_text(output, text)
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write: {exc.strerror or exc}")
    rows = sum(len(lc.governs) for lc in cases)
    out.print(f"wrote {len(cases)} load cases of {part} ({rows} extremes) to {output}")


def report(
    results: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="report.md or report.html")] = Path(
        "report.md"
    ),
    governing: Annotated[
        int, typer.Option(min=0, max=50, help="governing cases plotted over time")
    ] = 3,
    stall: Annotated[
        Path | None,
        typer.Option(
            help="results of `loadcalc loadcases`: the sweep's pins against its "
            "relief-stall envelope"
        ),
    ] = None,
):
    """Write a report of a run's, a sweep's or a load-case catalogue's results: tables and
    plots (Markdown or HTML).

    For a sweep, the governing cases are re-run (deterministic) into RESULTS/governing/ from
    each case's own resolved run, unless a history of the same inputs (hash) is there or was
    kept by the sweep. With --stall, the report states per pin whether the sweep's envelope
    lies inside the catalogue's relief-stall envelope, and by what margin."""
    from loadcalc.report.writer import governing_cases, write_report
    from loadcalc.store.sweep_store import read_manifest

    try:
        histories: dict[str, Path] = {}
        sweep = (results / "extremes.h5").exists()
        if stall is not None and not sweep:
            fail(f"{results}: --stall: needs a sweep's results (extremes.h5), not a run's")
        static = sweep and (read_manifest(results) or {}).get("kind") == "loadcases"
        if sweep and not static:  # static load cases have no histories
            from loadcalc import api

            cases = governing_cases(results, governing)
            with status(f"time histories of the governing cases {', '.join(cases)}"):
                histories = api.governing_histories(results, cases)
        output.parent.mkdir(parents=True, exist_ok=True)
        write_report(results, output, histories, stall=stall)
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: {exc.strerror or exc}")
    out.print(f"wrote {output}")
