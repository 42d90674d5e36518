"""Command-line interface, static load cases: ``loadcalc breakout`` (registered on the app of
:mod:`loadcalc.cli`). Bad input ends as one line on stderr and exit code 2."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import fail, model_status, out
from loadcalc.core.errors import ConfigError, LoadcalcError
from loadcalc.mechanics.topology import build_topology


def breakout(
    machine_file: Path,
    lift: Annotated[
        float | None,
        typer.Option(help="lift-cylinder length of the pose [m] (default: edge at ground level)"),
    ] = None,
    offset: Annotated[float, typer.Option(help="load point behind the cutting-edge tip [m]")] = 0.1,
):
    """Breakout force of a loader by its tilt and by its lift circuit (ISO 14397-2 / SAE J732
    as read in docs/loadcases.md): the largest upward force 100 mm behind the cutting-edge tip,
    bucket floor level, each circuit at its relief pressure; and every pin force at it."""
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel
    from loadcalc.statics.breakout import CIRCUITS
    from loadcalc.statics.breakout import breakout as solve

    try:
        machine = load_machine(machine_file)
        rigid_machine(machine, machine_file)
        with model_status(build_topology(machine)):
            model = NumericModel(machine)
        results = [solve(model, lift, c, offset=offset) for c in CIRCUITS]
    except LoadcalcError as exc:
        fail(f"{machine_file}: {exc}" if str(machine_file) not in str(exc) else str(exc))
    table = Table(title=f"{machine.name}: breakout, the smaller of the relief and tipping limits")
    for col in (
        "circuit",
        "force [kN]",
        "set by",
        "at relief [kN]",
        "tipping [kN]",
        "relief [MPa]",
        "chamber",
        "held within relief",
        *(f"{c} [m]" for c in model.topology.cylinders),
    ):
        table.add_column(escape(col), justify="left" if col == "circuit" else "right")
    for b in results:
        table.add_row(
            b.circuit,
            f"{b.force / 1e3:.1f}",
            b.limit,
            f"{b.hydraulic / 1e3:.1f}",
            "–" if b.tipping is None else f"{b.tipping / 1e3:.1f}",
            f"{b.pressure / 1e6:.2f}",
            b.chamber,
            "yes" if b.other_within_relief else f"no (at {b.held_limit / 1e3:.1f} kN)",
            *(f"{b.lengths[c]:.4f}" for c in model.topology.cylinders),
        )
    out.print(table)
    pins = Table(title=escape("pin forces at the breakout force [kN] (on the joint's first body)"))
    pins.add_column("joint")
    for b in results:
        for col in (f"{b.circuit} Fx", f"{b.circuit} Fy", f"{b.circuit} |F|"):
            pins.add_column(escape(col), justify="right")
    forces = [b.state.pin_forces() for b in results]
    for joint in forces[0]:
        cells = []
        for f in forces:
            fx, fy = f[joint]
            cells += [f"{fx / 1e3:.1f}", f"{fy / 1e3:.1f}", f"{(fx**2 + fy**2) ** 0.5 / 1e3:.1f}"]
        pins.add_row(joint, *cells)
    out.print(pins)
    for b in results:
        out.print(f"breakout by the {b.circuit} circuit: {b.force / 1e3:.1f} kN", level="result")


def rigid_machine(machine, machine_file: Path) -> None:
    """Raises ConfigError naming every flexible body: the static solves take members rigid."""
    from loadcalc.config.loader import rigid_only

    if issues := rigid_only(machine, str(machine_file)):
        raise ConfigError(issues)


def tipping(machine_file: Path):
    """Static tipping load, rated operating capacity and hydraulic lift capacity of a straight
    loader (ISO 14397-1 / ISO 8313 as read in docs/loadcases.md), from the machine's chassis,
    axles and linkage."""
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel
    from loadcalc.statics.tipping import lift_capacity, tipping_load, tipping_pose

    try:
        machine = load_machine(machine_file)
        rigid_machine(machine, machine_file)
        with model_status(build_topology(machine)):
            model = NumericModel(machine)
        tip = tipping_load(model, tipping_pose(model))
        cap = lift_capacity(model)
    except LoadcalcError as exc:
        fail(f"{machine_file}: {exc}" if str(machine_file) not in str(exc) else str(exc))
    table = Table(title=f"{machine.name}: tipping and lift capacity (straight machine)")
    for col in ("quantity", "value", "unit", "at"):
        table.add_column(col, justify="left" if col in ("quantity", "at") else "right")
    pose = ", ".join(f"{c} {v:.4f} m" for c, v in tip.lengths.items())
    table.add_row("static tipping load", f"{tip.load:.0f}", "kg", f"tipping pose: {pose}")
    table.add_row(
        "rated operating capacity (50 %)",
        f"{tip.rated_operating_capacity:.0f}",
        "kg",
        "upper bound of the full-turn value",
    )
    table.add_row(
        "hydraulic lift capacity",
        f"{cap.load:.0f}",
        "kg",
        f"lift {cap.at.lift_length:.4f} m, set by the {cap.at.limit} relief",
    )
    out.print(table)
    over = Table(title=escape("hydraulic lift capacity over the lift stroke, bucket rolled back"))
    for col in (
        "lift [m]",
        "tilt [m]",
        "capacity [kg]",
        "set by",
        "lift relief load [kN]",
        "tilt port-relief load [kN]",
    ):
        over.add_column(escape(col), justify="right")
    for p in cap.points[::5] + ((cap.points[-1],) if (len(cap.points) - 1) % 5 else ()):
        tilt_limit = "–" if p.tilt_limit is None else f"{p.tilt_limit / 1e3:.1f}"
        over.add_row(
            f"{p.lift_length:.4f}",
            f"{p.tilt_length:.4f}",
            f"{p.load:.0f}",
            p.limit,
            f"{p.lift_limit / 1e3:.1f}",
            tilt_limit,
        )
    out.print(over)
    out.print(f"static tipping load: {tip.load:.0f} kg", level="result")


def loadcases(
    catalogue_file: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
):
    """Run a load-case catalogue (configs/loadcases/*.yaml: breakout, tipping, rated load,
    lift capacity, relief stall, static poses, each with its standard and design factor) and
    write the tables, HDF5, case files and loadcases.csv a sweep writes: compare, report and
    export read them as a sweep's."""
    from loadcalc import api
    from loadcalc.cli.common import case_progress, err, interrupts

    try:
        with interrupts() as guard, case_progress("load cases") as bar:
            task = bar.add_task("loadcases", total=None, last="")

            def on_case(name, ok, done, total):
                guard.check()  # before the catalogue's tables are committed
                bar.update(task, completed=done, total=total, last=name + ("" if ok else " FAILED"))

            summary = api.catalogue(catalogue_file, output, overwrite=overwrite, on_case=on_case)
            summary = summary.summary
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write results: {exc.strerror or exc}")
    except KeyboardInterrupt:
        message = (
            f"{catalogue_file}: interrupted; the previous finished results in {output}, if "
            "any, are kept: run it again"
        )
        err.print(message, markup=False, highlight=False, soft_wrap=True)
        raise typer.Exit(130) from None
    table = Table(title=escape(f"{catalogue_file.name}: load cases (results before the factor)"))
    for col in ("case", "result", "unit", "what sets it"):
        table.add_column(col, justify="right" if col == "result" else "left")
    for r in summary.results:
        table.add_row(
            r.case, "–" if r.result != r.result else f"{r.result:.6g}", r.unit, escape(r.note)
        )
    out.print(table)
    for name, error in summary.failed:
        err.print(f"{catalogue_file}: case {name} failed: {error}", markup=False, highlight=False)
    out.print(f"{summary.cases} load cases, {len(summary.failed)} failed; tables in {output}")
    if summary.extremes is None:
        raise typer.Exit(2)
    if summary.failed:
        raise typer.Exit(3)
