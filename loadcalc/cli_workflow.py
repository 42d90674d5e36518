"""Command-line interface, workflow commands: sweep, compare, export, report (registered on
the app of :mod:`loadcalc.cli`). Bad input ends as one line on stderr and exit code 2."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.atomic import atomic_text
from loadcalc.cli_common import app, err, fail, out, status
from loadcalc.errors import LoadcalcError


@app.command()
def sweep(
    sweep_file: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    workers: Annotated[int, typer.Option(help="local worker processes")] = 1,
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
    import signal

    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from loadcalc.config.loader import load_sweep
    from loadcalc.sweep.runner import run_sweep

    def stop(signum, frame):  # SIGTERM as Ctrl-C: stop between cases, the manifest intact
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)
    try:
        spec = load_sweep(sweep_file)
        if histories:
            spec = spec.model_copy(update={"histories": True})
        with Progress(
            TextColumn("cases"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[last]}"),
            TimeElapsedColumn(),
            console=err,
            transient=True,
            disable=not err.is_terminal,
        ) as bar:
            task = bar.add_task("sweep", total=None, last="")

            def on_case(outcome, done, total):
                mark = "" if outcome.ok else " FAILED"
                bar.update(task, completed=done, total=total, last=f"{outcome.name}{mark}")

            summary = run_sweep(
                spec, sweep_file, output, workers=workers, scheduler=scheduler, resume=resume,
                on_case=on_case, overwrite=overwrite,
            )  # fmt: skip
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
    ok = summary.cases - len(summary.failed)
    out.print(
        f"{summary.cases} cases ({summary.ran} run now), {ok} finished, "
        f"{len(summary.failed)} failed; tables in {output}"
    )
    if summary.extremes is None:
        raise typer.Exit(2)
    if summary.failed:  # the tables are written, but a governing case may be among the failed
        err.print(f"{len(summary.failed)} of {summary.cases} cases failed: the tables omit them")
        raise typer.Exit(3)


@app.command()
def compare(
    baseline: Path,
    current: Path,
    tolerance: Annotated[str, typer.Option(help="allowed growth, e.g. 5% or 0.05")] = "5%",
    show: Annotated[int, typer.Option(help="largest changes listed")] = 20,
):
    """Compare peak/extreme/fatigue tables of two results; exit 1 if a load grew beyond the
    tolerance (the CI gate), 0 otherwise."""
    from loadcalc.results.compare import compare as compare_tables
    from loadcalc.results.compare import parse_tolerance

    try:
        tol = parse_tolerance(tolerance)
        changes = compare_tables(baseline, current, tol)
    except LoadcalcError as exc:
        fail(str(exc))
    grew = [c for c in changes if c.status == "grew"]
    moved = [c for c in changes if c.status in ("grew", "shrank", "missing", "new")]
    moved.sort(key=lambda c: -abs(c.relative) if c.relative == c.relative else 0.0)
    if moved:
        table = Table(title=f"changes beyond {tol:.1%} ({len(moved)} of {len(changes)} rows)")
        for col in ("file", "row", "baseline", "current", "change", "status"):
            right = col in ("baseline", "current", "change")
            table.add_column(escape(col), justify="right" if right else "left")
        for c in moved[:show]:
            change = f"{c.relative:+.1%}" if c.relative == c.relative else "–"
            table.add_row(c.file, c.key, f"{c.baseline:.6g}", f"{c.current:.6g}", change, c.status)
        out.print(table)
    n_same = len(changes) - len(moved)
    out.print(f"{len(changes)} rows: {n_same} within {tol:.1%}, {len(grew)} grew")
    if grew:
        raise typer.Exit(1)


@app.command()
def export(
    results: Path,
    part: Annotated[str, typer.Option(help="the structural part (a body of the machine)")],
    format: Annotated[str, typer.Option("--format", help="ansys, abaqus, nastran or csv")] = "csv",
    output: Annotated[
        Path | None,
        typer.Option("-o", "--output", help="file to write (default: <part>.<format's suffix>)"),
    ] = None,
):
    """Write the load cases governing one part (from a run's peaks or a sweep's extremes) for
    FEA: pin forces in the part frame and its accelerations for inertia relief."""
    from loadcalc.results.fea_export import SUFFIXES, WRITERS
    from loadcalc.results.loadcases import governs_part, part_load_case
    from loadcalc.results.store_read import read_table

    if format not in WRITERS:
        fail(f"--format: '{format}' is not one of {', '.join(WRITERS)}")
    if output is None:
        output = Path(f"{part}{SUFFIXES[format]}")
    try:
        table = read_table(results)
    except LoadcalcError as exc:
        fail(str(exc))
    cases = []
    for r in range(len(table.channel)):
        machine = table.machines[table.case[r]]
        if part not in machine.bodies:
            names = ", ".join(machine.bodies)
            fail(f"--part: '{part}' is not a body of {machine.name} ({names})")
        if governs_part(machine, part, table.channel[r]):
            label = f"{table.channel[r]} {table.kind[r]}"
            try:
                lc = part_load_case(
                    machine, part, table.names, table.concurrent[r], label, table.case[r],
                    float(table.time[r]), phase=table.phase[r], mechanism=table.mechanism[r],
                )  # fmt: skip
            except KeyError as exc:
                fail(f"{results}: the table has no channel {exc}: rerun with this loadcalc")
            cases.append(lc)
    if not cases:
        fail(f"{results}: no load case in the table loads part '{part}'")
    text = WRITERS[format](part, cases)
    try:
        atomic_text(output, text)
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write: {exc.strerror or exc}")
    out.print(f"wrote {len(cases)} load cases of {part} to {output}")


@app.command()
def report(
    results: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="report.md or report.html")] = Path(
        "report.md"
    ),
    governing: Annotated[int, typer.Option(help="governing cases plotted over time")] = 3,
):
    """Write a report of a run's or a sweep's results: tables and plots (Markdown or HTML).

    For a sweep, the governing cases are re-run (deterministic) into RESULTS/governing/ when
    their full results were not kept."""
    from loadcalc.results.report import governing_cases, write_report

    try:
        histories: dict[str, Path] = {}
        if (results / "extremes.h5").exists():
            histories = _governing_histories(results, governing_cases(results, governing))
        output.parent.mkdir(parents=True, exist_ok=True)
        write_report(results, output, histories)
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: {exc.strerror or exc}")
    out.print(f"wrote {output}")


def _governing_histories(results: Path, cases: list[str]) -> dict[str, Path]:
    """results.h5 of each governing case: kept by the sweep, or re-run now."""
    import json

    from loadcalc.config.loader import load_sweep
    from loadcalc.sweep.expand import expand
    from loadcalc.sweep.worker import Task, run_task

    manifest = json.loads((results / "manifest.json").read_text(encoding="utf-8"))
    out = {}
    todo = []
    for case in cases:
        kept = results / "cases" / case / "results.h5"
        again = results / "governing" / case / "results.h5"
        out[case] = kept if kept.exists() else again
        if not out[case].exists():
            todo.append(case)
    if todo:
        sweep_file = Path(manifest.get("sweep_file", ""))
        if not sweep_file.is_file():
            fail(f"{results}: the sweep file {sweep_file} is gone: cannot re-run {todo[0]}")
        spec = load_sweep(sweep_file)
        base = str((sweep_file.parent / spec.base).resolve())
        by_name = {c.name: c for c in expand(spec, sweep_file)}
        with status(f"re-running {len(todo)} governing case(s) for their time histories"):
            for case in todo:
                o = run_task(Task(base, by_name[case], spec.fatigue, str(results / "governing")))
                if not o.ok:
                    fail(f"{results}: governing case {case} failed again: {o.error}")
    return out


from loadcalc import cli_sensitivity  # noqa: E402, F401  (registers sensitivity)
