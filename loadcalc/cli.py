"""Command-line interface (typer): the only place that prints or writes user files.

Every user error (bad file, linkage that does not assemble) ends as one line per problem on
stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.console import Console
from rich.table import Table

from loadcalc.atomic import atomic_text, atomic_write
from loadcalc.errors import ConfigError, LoadcalcError

app = typer.Typer(add_completion=False, no_args_is_help=True, help=__doc__.splitlines()[0])
out = Console()
err = Console(stderr=True)


def _fail(message: str) -> None:
    for line in message.splitlines():
        err.print(line, markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(2)


def _model(path: Path):
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel

    machine = load_machine(path)
    with err.status("loading equations of motion (derived once per topology, then cached)"):
        return NumericModel(machine)


@app.command()
def validate(
    machine_file: Path,
    grid: Annotated[int, typer.Option(help="grid points per stroke")] = 9,
):
    """Check an input file. Machine: schema, names, mobility, assembly and conditioning over the
    strokes; soil, operator, run and sweep files: their schema and cross-references."""
    from loadcalc.config import loader
    from loadcalc.kinematics import check_workspace

    try:
        kind = loader.file_kind(loader.read_yaml(machine_file))
        if kind == "soil":
            loader.load_soil(machine_file)
        elif kind == "operator":
            loader.parse_model(loader.Operator, loader.read_yaml(machine_file), str(machine_file))
        elif kind == "run":
            loader.load_run(machine_file)
        elif kind == "sweep":
            from loadcalc.sweep.expand import expand

            expand(loader.load_sweep(machine_file), machine_file)
        if kind in ("soil", "operator", "run", "sweep"):
            out.print("ok")
            return
        model = _model(machine_file)
        problems = check_workspace(model, n=grid)
    except LoadcalcError as exc:
        _fail(str(exc))
    if problems:
        _fail("\n".join(f"{machine_file}: cylinders: {p}" for p in problems))
    out.print("ok")


@app.command()
def kinematics(
    machine_file: Path,
    grid: Annotated[int, typer.Option(help="grid points per stroke")] = 5,
    png: Annotated[
        Path | None, typer.Option(help="save a PNG of the linkage at a few poses")
    ] = None,
):
    """Workspace table: hinge height, bucket angle, mechanical advantages over the strokes."""
    from loadcalc.kinematics import assemble_path, workspace

    try:
        model = _model(machine_file)
        ws = workspace(model, n=grid)
    except (LoadcalcError, ValueError) as exc:
        _fail(f"{machine_file}: {exc}" if not isinstance(exc, ConfigError) else str(exc))
    table = Table(title=f"{model.machine.name}: workspace over the stroke grid")
    for col in (
        "lift L [m]",
        "tilt L [m]",
        "hinge height [m]",
        "bucket angle [deg]",
        "lift MA [-]",
        "tilt MA [-]",
        "cond [-]",
    ):
        table.add_column(col, justify="right")
    for i, ll in enumerate(ws.lift_length):
        for j, lt in enumerate(ws.tilt_length):
            table.add_row(
                f"{ll:.3f}",
                f"{lt:.3f}",
                f"{ws.hinge_height[i, j]:.3f}",
                f"{ws.bucket_angle_deg[i, j]:.1f}",
                f"{ws.lift_advantage[i, j]:.3f}",
                f"{ws.tilt_advantage[i, j]:.3f}",
                f"{ws.condition[i, j]:.1f}",
            )
    out.print(table)
    out.print(
        "MA: vertical force at the hinge pin (lift) or cutting edge (tilt) per unit cylinder "
        "force, the other cylinder held (virtual work)."
    )
    if png is not None:
        from loadcalc.plotting import draw_poses

        cyl = list(model.machine.cylinders.values())
        lo = np.array([c.length_min for c in cyl])
        hi = np.array([c.length_max for c in cyl])
        targets = [lo, 0.5 * (lo + hi), hi]
        poses = assemble_path(model, np.array(targets))
        labels = ["all retracted", "mid stroke", "all extended"]
        fig = draw_poses(model, list(poses), labels)
        _save_figure(fig, png)
        out.print(f"wrote {png}")


@app.command()
def run(
    run_file: Path,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="output directory")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override a field of the resolved run: dotted.path=value"),
    ] = None,
    top: Annotated[int, typer.Option(help="peaks shown on the console")] = 12,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="also draw the dig cycle (pressures, soil, pins) to a PNG"),
    ] = None,
):
    """Simulate a run file; write results.h5 and peaks.csv."""
    import yaml
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from loadcalc.config.loader import load_run
    from loadcalc.numeric.model import NumericModel
    from loadcalc.results.store import remove_previous, write_run
    from loadcalc.simulation.case import InitialStateError, run_case
    from loadcalc.simulation.integrate import SimulationError

    try:
        loaded = load_run(run_file, tuple(set_ or ()))
        out_dir = output if output is not None else loaded.output_dir
        with err.status("loading equations of motion (derived once per topology, then cached)"):
            model = NumericModel(loaded.run.machine)
        remove_previous(out_dir)
        duration = loaded.run.duration
        with Progress(
            TextColumn("simulating"),
            BarColumn(),
            TextColumn("{task.completed:.2f}/{task.total:.2f} s"),
            TimeElapsedColumn(),
            console=err,
            transient=True,
        ) as bar:
            task = bar.add_task("run", total=duration)
            result = run_case(loaded.run, model, progress=lambda t: bar.update(task, completed=t))
        config_yaml = yaml.safe_dump(loaded.resolved, sort_keys=False)
        write_run(
            out_dir,
            model,
            result.arrays,
            result.histories,
            result.channels,
            result.peaks,
            config_yaml,
        )
    except InitialStateError as exc:
        _fail(f"{run_file}: {exc}")
    except SimulationError as exc:
        _fail(f"{run_file}: solver: {exc}")
    except LoadcalcError as exc:
        _fail(str(exc))
    except OSError as exc:
        _fail(f"{exc.filename or out_dir}: cannot write results: {exc.strerror or exc}")
    _print_phases(result)
    _print_peaks(result, top)
    out.print(f"wrote {out_dir / 'results.h5'} and {out_dir / 'peaks.csv'}")
    if plot is not None:
        if result.histories.soil is None:
            _fail(f"{run_file}: --plot draws dig cycles; this run has no soil")
        from loadcalc.plotting import dig_cycle_figure

        _save_figure(dig_cycle_figure(model, result.histories), plot)
        out.print(f"wrote {plot}")


@app.command()
def sweep(
    sweep_file: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    workers: Annotated[int, typer.Option(help="local worker processes")] = 1,
    scheduler: Annotated[
        str | None, typer.Option(help="Dask scheduler address (instead of local workers)")
    ] = None,
    resume: Annotated[bool, typer.Option(help="continue an interrupted sweep in OUTPUT")] = False,
):
    """Run a sweep of load cases; write the extreme, envelope and fatigue tables."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    from loadcalc.config.loader import load_sweep
    from loadcalc.sweep.runner import run_sweep

    try:
        spec = load_sweep(sweep_file)
        with Progress(
            TextColumn("cases"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.fields[last]}"),
            TimeElapsedColumn(),
            console=err,
            transient=True,
        ) as bar:
            task = bar.add_task("sweep", total=None, last="")

            def on_case(outcome, done, total):
                mark = "" if outcome.ok else " FAILED"
                bar.update(task, completed=done, total=total, last=f"{outcome.name}{mark}")

            summary = run_sweep(
                spec, sweep_file, output, workers=workers, scheduler=scheduler, resume=resume,
                on_case=on_case,
            )  # fmt: skip
    except LoadcalcError as exc:
        _fail(str(exc))
    except OSError as exc:
        _fail(f"{exc.filename or output}: cannot write results: {exc.strerror or exc}")
    for name, error in summary.failed:
        err.print(f"case {name} failed: {error}")
    ok = summary.cases - len(summary.failed)
    out.print(
        f"{summary.cases} cases ({summary.ran} run now), {ok} finished, "
        f"{len(summary.failed)} failed; tables in {output}"
    )
    if summary.extremes is None:
        raise typer.Exit(2)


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
        _fail(str(exc))
    grew = [c for c in changes if c.status == "grew"]
    moved = [c for c in changes if c.status in ("grew", "shrank", "missing", "new")]
    moved.sort(key=lambda c: -abs(c.relative) if c.relative == c.relative else 0.0)
    if moved:
        table = Table(title=f"changes beyond {tol:.1%} ({len(moved)} of {len(changes)} rows)")
        for col in ("file", "row", "baseline", "current", "change", "status"):
            table.add_column(col, justify="right" if col in ("baseline", "current", "change")
                             else "left")  # fmt: skip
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
    output: Annotated[Path, typer.Option("-o", "--output", help="file to write")] = Path(
        "loads.txt"
    ),
):
    """Write the load cases governing one part (from a run's peaks or a sweep's extremes) for
    FEA: pin forces in the part frame and its accelerations for inertia relief."""
    from loadcalc.results.fea_export import WRITERS
    from loadcalc.results.loadcases import governs_part, part_load_case
    from loadcalc.results.store_read import read_table

    if format not in WRITERS:
        _fail(f"--format: '{format}' is not one of {', '.join(WRITERS)}")
    try:
        table = read_table(results)
    except LoadcalcError as exc:
        _fail(str(exc))
    cases = []
    for r in range(len(table.channel)):
        machine = table.machines[table.case[r]]
        if part not in machine.bodies:
            names = ", ".join(machine.bodies)
            _fail(f"--part: '{part}' is not a body of {machine.name} ({names})")
        if governs_part(machine, part, table.channel[r]):
            label = f"{table.channel[r]} {table.kind[r]}"
            try:
                lc = part_load_case(
                    machine, part, table.names, table.concurrent[r], label, table.case[r],
                    float(table.time[r]),
                )  # fmt: skip
            except KeyError as exc:
                _fail(f"{results}: the table has no channel {exc}: rerun with this loadcalc")
            cases.append(lc)
    if not cases:
        _fail(f"{results}: no load case in the table loads part '{part}'")
    text = WRITERS[format](part, cases)
    atomic_text(output, text)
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
        _fail(str(exc))
    except OSError as exc:
        _fail(f"{exc.filename or output}: {exc.strerror or exc}")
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
            _fail(f"{results}: the sweep file {sweep_file} is gone: cannot re-run {todo[0]}")
        spec = load_sweep(sweep_file)
        base = str((sweep_file.parent / spec.base).resolve())
        by_name = {c.name: c for c in expand(spec, sweep_file)}
        with err.status(f"re-running {len(todo)} governing case(s) for their time histories"):
            for case in todo:
                o = run_task(Task(base, by_name[case], spec.fatigue, str(results / "governing")))
                if not o.ok:
                    _fail(f"{results}: governing case {case} failed again: {o.error}")
    return out


def _print_phases(result) -> None:
    soil = result.histories.soil
    if soil is None:
        return
    table = Table(title="dig phases")
    for col in ("phase", "from [s]", "to [s]", "ended by", "payload [kg]"):
        table.add_column(col, justify="left" if col in ("phase", "ended by") else "right")
    t = result.histories.t
    starts = [0.0] + [tr.time for tr in soil.transitions]
    ends = [tr.time for tr in soil.transitions] + [float(t[-1])]
    reasons = [tr.reason for tr in soil.transitions] + [soil.end_reason]
    codes = [1] + [tr.to_phase for tr in soil.transitions]
    for code, a, b, why in zip(codes, starts, ends, reasons, strict=True):
        mass = soil.payload_mass[min(np.searchsorted(t, b), t.size - 1)]
        table.add_row(soil.phase_names[code], f"{a:.3f}", f"{b:.3f}", why, f"{mass:.0f}")
    out.print(table)


def _print_peaks(result, top: int) -> None:
    peaks, ch = result.peaks, result.channels
    table = Table(title="peak loads (concurrent values in results.h5 /peaks and peaks.csv)")
    for col in ("channel", "kind", "time [s]", "value", "unit"):
        table.add_column(col, justify="right" if col in ("time [s]", "value") else "left")
    order = np.argsort(
        [
            -abs(v) if ch.unit(c) == "N" else 0
            for c, v in zip(peaks.channel, peaks.value, strict=True)
        ],
        kind="stable",
    )
    shown = [i for i in order if ch.unit(peaks.channel[i]) == "N"][:top]
    shown += [i for i in range(len(peaks.channel)) if ch.unit(peaks.channel[i]) == "Pa"]
    for i in shown:
        unit = ch.unit(peaks.channel[i])
        scale, label = (1e3, "kN") if unit == "N" else (1e6, "MPa") if unit == "Pa" else (1, unit)
        table.add_row(
            peaks.channel[i],
            peaks.kind[i],
            f"{peaks.time[i]:.3f}",
            f"{peaks.value[i] / scale:.2f}",
            label,
        )
    out.print(table)


def _save_figure(fig, path: Path) -> None:
    """Write a figure atomically."""
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, format=path.suffix[1:] or "png"))


def main() -> None:  # pragma: no cover
    app()
