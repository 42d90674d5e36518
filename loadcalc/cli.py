"""Command-line interface (typer): the only place that prints or writes user files. This
module holds validate, kinematics and run; :mod:`loadcalc.cli_workflow` the workflow commands,
:mod:`loadcalc.cli_schema` and :mod:`loadcalc.cli_list` schema and list (docs/cli.md).

Every user error (bad file, linkage that does not assemble) ends as one line per problem on
stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.atomic import atomic_write
from loadcalc.cli_common import app, detail, err, fail, out, plausibility, status
from loadcalc.errors import AssemblyError, ConfigError, Issue, LoadcalcError


def _model(path: Path):
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel

    machine = load_machine(path)
    with status("loading equations of motion (derived once per topology, then cached)"):
        return NumericModel(machine)


@app.command()
def validate(
    machine_file: Path,
    grid: Annotated[int, typer.Option(help="grid points per stroke")] = 9,
    strict: Annotated[
        bool, typer.Option("--strict", help="values outside their plausible ranges are errors")
    ] = False,
):
    """Check an input file. Machine: schema, names, mobility, assembly and conditioning over the
    strokes; soil, operator, run and sweep files: their schema and cross-references."""
    from loadcalc.config import loader, plausible
    from loadcalc.kinematics import check_workspace

    try:
        data = loader.read_yaml(machine_file)
        kind = loader.file_kind(data)
        detail(f"{machine_file}: a {kind} file")
        if kind == "soil":
            loader.load_soil(machine_file)
            plausibility(plausible.soil_warnings(data, str(machine_file)), strict)
        elif kind == "operator":
            loader.parse_model(loader.Operator, loader.read_yaml(machine_file), str(machine_file))
        elif kind == "run":  # what `run` checks before it integrates: also the assembly
            plausibility(_check_run_file(machine_file, grid), strict)
        elif kind == "sweep":
            plausibility(_check_sweep_file(machine_file, grid), strict)
        if kind in ("soil", "operator", "run", "sweep"):
            out.print("ok")
            return
        model = _model(machine_file)
        problems = check_workspace(model, n=grid)
        plausibility(plausible.machine_warnings(data, str(machine_file)), strict)
    except AssemblyError as exc:
        fail(f"{machine_file}: {exc}")
    except LoadcalcError as exc:
        fail(str(exc))
    if problems:
        fail("\n".join(f"{machine_file}: cylinders: {p}" for p in problems))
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
        fail(f"{machine_file}: {exc}" if not isinstance(exc, ConfigError) else str(exc))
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
        table.add_column(escape(col), justify="right")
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
    out.print(table, level="result")
    out.print(
        "MA: vertical force at the hinge pin (lift) or cutting edge (tilt) per unit cylinder "
        "force, the other cylinder held (virtual work).",
        level="info",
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
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
    strict: Annotated[
        bool, typer.Option("--strict", help="values outside their plausible ranges are errors")
    ] = False,
):
    """Simulate a run file; write results.h5 and peaks.csv."""
    import yaml
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from loadcalc.config.loader import load_run
    from loadcalc.numeric.tool_motion import UnreachableError
    from loadcalc.pipeline import InitialStateError, run_case, run_model
    from loadcalc.results.output_dir import claim, complete
    from loadcalc.results.store import PEAKS, RESULTS, write_run
    from loadcalc.simulation.integrate import SimulationError

    out_dir, loaded = None, None
    try:
        loaded = load_run(run_file, tuple(set_ or ()))
        if plot is not None and loaded.run.soil is None:  # before anything runs
            fail(f"{run_file}: --plot draws dig cycles; this run has no soil")
        plausibility(loaded.plausibility(), strict)
        out_dir = output if output is not None else loaded.output_dir
        for key, file in loaded.files.items():
            detail(f"{key} file: {file}")
        detail(f"output directory: {Path(out_dir).resolve()}")
        with status("loading equations of motion (derived once per topology, then cached)"):
            model = run_model(loaded.run)
        check_assembly(run_file, model)
        claim(out_dir, "run", [RESULTS, PEAKS], overwrite=overwrite, field="output_dir")
        duration = loaded.run.duration
        with Progress(
            TextColumn("simulating"),
            BarColumn(),
            TextColumn("{task.completed:.2f}/{task.total:.2f} s"),
            TimeElapsedColumn(),
            console=err,
            transient=True,
            disable=not err.is_terminal,
        ) as bar:
            task = bar.add_task("run", total=duration)
            start = time.perf_counter()
            result = run_case(loaded.run, model, progress=lambda t: bar.update(task, completed=t))
        detail(f"simulated {duration:g} s in {time.perf_counter() - start:.2f} s")
        start = time.perf_counter()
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
        complete(out_dir, "run", [RESULTS, PEAKS])
        detail(f"wrote the results in {time.perf_counter() - start:.2f} s")
    except InitialStateError as exc:
        _failed_run(out_dir, f"{run_file}: {exc}")
    except UnreachableError as exc:  # the servo's tool path, before anything is integrated
        _failed_run(out_dir, f"{loaded.files.get('operator', run_file)}: {exc}")
    except SimulationError as exc:
        _failed_run(out_dir, f"{run_file}: solver: {exc}")
    except AssemblyError as exc:
        _failed_run(out_dir, f"{run_file}: initial_pose: {exc}")
    except LoadcalcError as exc:
        _failed_run(out_dir, str(exc))
    except OSError as exc:
        _failed_run(
            out_dir, f"{exc.filename or out_dir}: cannot write results: {exc.strerror or exc}"
        )
    _print_phases(result)
    _print_peaks(result, top)
    out.print(f"wrote {out_dir / 'results.h5'} and {out_dir / 'peaks.csv'}")
    if plot is not None:
        from loadcalc.plotting import dig_cycle_figure

        _save_figure(dig_cycle_figure(model, result.histories), plot)
        out.print(f"wrote {plot}")


def _check_run_file(run_file: Path, grid: int) -> list[Issue]:
    """A run file's schema and cross-references, its machine's assembly over the strokes and
    its initial state (raises LoadcalcError naming the run file); returns the plausibility
    warnings of its machine and soil."""
    from loadcalc.config.loader import load_run
    from loadcalc.pipeline import InitialStateError, initial_state, run_model

    loaded = load_run(run_file)
    run = loaded.run
    model = run_model(run)
    try:
        initial_state(model, run)
    except AssemblyError as exc:
        raise ConfigError([Issue(str(run_file), "initial_pose", str(exc))]) from None
    except InitialStateError as exc:
        raise ConfigError([Issue(str(run_file), "", str(exc))]) from None
    check_assembly(run_file, model, grid)
    return loaded.plausibility()


def _check_sweep_file(sweep_file: Path, grid: int = 9) -> list[Issue]:
    """Every case of a sweep as its worker would load it: the base file, the case's files and
    values (types, ranges, cross-references), its machine's assembly over the strokes and its
    initial state; each problem names the sweep file and the case. Raises ConfigError with all
    of them; returns the plausibility warnings (each once)."""
    from loadcalc.config.loader import load_run, load_sweep
    from loadcalc.numeric.model import NumericModel
    from loadcalc.pipeline import InitialStateError, initial_state, run_model
    from loadcalc.sweep.expand import expand

    spec = load_sweep(sweep_file)
    base = (sweep_file.resolve().parent / spec.base).resolve()
    if not base.exists():
        raise ConfigError([Issue(str(sweep_file), "base", f"file not found: {spec.base}")])
    issues: list[Issue] = []
    warnings: dict[str, Issue] = {}
    models: dict[str, NumericModel] = {}
    for case in expand(spec, sweep_file):
        where = f"{sweep_file}: case {case.name}"
        try:
            loaded = load_run(
                base, references=case.references, assignments=case.assignments, source=where
            )
            for w in loaded.plausibility():
                warnings.setdefault(f"{w.file}{w.field}{w.reason}", w)
            run = loaded.run
            digest = run.machine.model_dump_json() + repr(run.load_points())
            model = models.get(digest) or models.setdefault(digest, run_model(run))
            initial_state(model, run)
            check_assembly(Path(where), model, grid)
        except ConfigError as exc:
            issues += [Issue(f"{where} ({i.file})", i.field, i.reason) for i in exc.issues]
        except (AssemblyError, InitialStateError) as exc:
            issues.append(Issue(where, "initial_pose", str(exc)))
        if len(issues) >= 20:
            break
    if issues:
        raise ConfigError(issues)
    return list(warnings.values())


def check_assembly(run_file: Path, model, grid: int = 9) -> None:
    """The machine of a run assembles, well conditioned, over its stroke grid (as `validate`
    checks a machine file); raises ConfigError naming the run file."""
    from loadcalc.kinematics import check_workspace

    problems = check_workspace(model, n=grid)
    if problems:
        raise ConfigError([Issue(str(run_file), "machine.cylinders", p) for p in problems])


def _failed_run(out_dir: Path | None, message: str) -> None:
    """One-line error, exit 2; a directory the run had claimed is left as it was found."""
    if out_dir is not None:
        from loadcalc.results.output_dir import release

        release(out_dir)
    fail(message)


def _print_phases(result) -> None:
    soil = result.histories.soil
    if soil is None:
        return
    table = Table(title="dig phases")
    for col in ("phase", "from [s]", "to [s]", "ended by", "payload [kg]"):
        table.add_column(escape(col), justify="left" if col in ("phase", "ended by") else "right")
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
    for col in ("channel", "kind", "time [s]", "value", "unit", "phase", "mechanism"):
        table.add_column(
            escape(col),
            justify="right" if col in ("time [s]", "value") else "left",
            no_wrap=col not in ("channel", "mechanism"),
            overflow="fold",  # a narrow console folds the names, never cuts them
        )
    order = np.argsort(
        [
            -abs(v) if ch.unit(c) == "N" else 0
            for c, v in zip(peaks.channel, peaks.value, strict=True)
        ],
        kind="stable",
    )
    soil = [i for i in range(len(peaks.channel)) if peaks.channel[i].startswith("soil.")]
    shown = [i for i in order if ch.unit(peaks.channel[i]) == "N" and i not in soil][:top]
    shown += [i for i in range(len(peaks.channel)) if ch.unit(peaks.channel[i]) == "Pa"]
    shown += soil  # the dig loads at the cutting edge
    units = {"N": (1e3, "kN"), "N*m": (1e3, "kN·m"), "Pa": (1e6, "MPa")}
    for i in shown:
        unit = ch.unit(peaks.channel[i])
        scale, label = units.get(unit, (1.0, unit))
        table.add_row(
            peaks.channel[i],
            peaks.kind[i],
            f"{peaks.time[i]:.3f}",
            f"{peaks.value[i] / scale:.2f}",
            label,
            peaks.phase[i],
            peaks.mechanism[i],
        )
    out.print(table)


def _save_figure(fig, path: Path) -> None:
    """Write a figure atomically; a place that cannot be written is a one-line error."""
    try:
        atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, format=path.suffix[1:] or "png"))
    except OSError as exc:
        fail(f"{exc.filename or path}: cannot write: {exc.strerror or exc}")


from loadcalc import (  # noqa: E402  (the modules register their commands on the app)
    cli_list,  # noqa: F401  list
    cli_schema,  # noqa: F401  schema
    cli_workflow,  # noqa: F401  sweep, compare, export, report
)


def main() -> None:  # pragma: no cover
    app()
