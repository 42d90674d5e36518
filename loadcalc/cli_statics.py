"""Command-line interface, static load cases: ``loadcalc breakout`` (registered on the app of
:mod:`loadcalc.cli`). Bad input ends as one line on stderr and exit code 2."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli_common import app, fail, out, status
from loadcalc.errors import LoadcalcError


@app.command()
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
    from loadcalc.breakout import CIRCUITS
    from loadcalc.breakout import breakout as solve
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel

    try:
        machine = load_machine(machine_file)
        with status("loading equations of motion (derived once per topology, then cached)"):
            model = NumericModel(machine)
        results = [solve(model, lift, c, offset=offset) for c in CIRCUITS]
    except LoadcalcError as exc:
        fail(f"{machine_file}: {exc}" if str(machine_file) not in str(exc) else str(exc))
    table = Table(title=f"{machine.name}: breakout, the smaller of the relief and tipping limits")
    for col in ("circuit", "force [kN]", "set by", "at relief [kN]", "tipping [kN]",
                "relief [MPa]", "chamber", "held within relief",
                *(f"{c} [m]" for c in model.topology.cylinders)):  # fmt: skip
        table.add_column(escape(col), justify="left" if col == "circuit" else "right")
    for b in results:
        table.add_row(
            b.circuit, f"{b.force / 1e3:.1f}", b.limit, f"{b.hydraulic / 1e3:.1f}",
            "–" if b.tipping is None else f"{b.tipping / 1e3:.1f}",
            f"{b.pressure / 1e6:.2f}", b.chamber,
            "yes" if b.other_within_relief else f"no (at {b.held_limit / 1e3:.1f} kN)",
            *(f"{b.lengths[c]:.4f}" for c in model.topology.cylinders),
        )  # fmt: skip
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
