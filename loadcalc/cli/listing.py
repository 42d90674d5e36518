"""``loadcalc list soils|channels``: what a soil library holds, and which load channels a
run's or a sweep's results carry (registered on the app by :mod:`loadcalc.cli`). Bad input
ends as one line per problem on stderr and exit code 2."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import detail, fail, out
from loadcalc.core.errors import ConfigError, LoadcalcError

LIBRARY = Path(__file__).resolve().parents[2] / "configs" / "soils"
"""The shipped soil library (in a checkout of loadcalc)."""

SOIL_COLUMNS = (  # (header, field of the soil file)
    ("name", "name"),
    ("moisture [%]", "moisture_pct"),
    ("γ density [kg/m³]", "density"),
    ("φ [deg]", "phi_deg"),
    ("δ soil–tool [deg]", "delta_deg"),
    ("θ repose [deg]", "repose_deg"),
    ("c cohesion [Pa]", "cohesion"),
    ("c_a adhesion [Pa]", "adhesion"),
    ("q surcharge [Pa]", "surcharge"),
    ("n [-]", "bekker_n"),
    ("k_c [N/m^(n+1)]", "bekker_kc"),
    ("k_φ [N/m^(n+2)]", "bekker_kphi"),
)


class ListKind(StrEnum):
    soils = "soils"
    channels = "channels"


def list_command(
    kind: Annotated[ListKind, typer.Argument(help="what to list", metavar="KIND")],
    path: Annotated[
        Path | None,
        typer.Argument(
            help="soils: a soil file or a directory of them (default: the shipped "
            "configs/soils); channels: a run's or a sweep's output directory, or its "
            "results.h5 / extremes.h5",
            metavar="PATH",
            show_default=False,
        ),
    ] = None,
):
    """List the soils of a library (their values, with units) or the load channels of a run's
    or a sweep's results (name, unit, what each is)."""
    if kind is ListKind.soils:
        _soils(path or LIBRARY)
    else:
        if path is None:
            hint = "give a run's or a sweep's output directory"
            raise typer.BadParameter(hint, param_hint="PATH")
        _channels(path)


def _soils(path: Path) -> None:
    from loadcalc.config.loader import load_soil

    if not path.exists():
        fail(f"{path}: no such soil file or directory")
    files = sorted(path.glob("*.yaml")) if path.is_dir() else [path]
    if not files:
        fail(f"{path}: no soil files (*.yaml)")
    detail(f"soil library: {path.resolve()} ({len(files)} files)")
    soils, issues = [], []
    for f in files:
        try:
            soils.append(load_soil(f))
        except ConfigError as exc:
            issues += exc.issues
    if issues:
        fail("\n".join(map(str, issues)))
    table = Table(title=f"{len(soils)} soils in {path}")
    for header, _ in SOIL_COLUMNS:
        table.add_column(escape(header), justify="left" if header == "name" else "right")
    for soil in soils:
        cells = []
        for _, field in SOIL_COLUMNS:
            value = getattr(soil, field)
            cells.append("–" if value is None else value if isinstance(value, str) else _num(value))
        table.add_row(*map(escape, cells))
    out.print(table, level="result")


def _num(value: float) -> str:
    """A number to six significant digits, without a positive exponent below 1e15."""
    text = f"{value:.6g}"
    return f"{float(text):.0f}" if "e+" in text and abs(value) < 1e15 else text


def _channels(path: Path) -> None:
    from loadcalc.loads.channels import channel_unit
    from loadcalc.store.read import read_table

    results = path.parent if path.name in ("results.h5", "extremes.h5") else path
    if not results.is_dir():
        fail(f"{path}: not a run's or a sweep's output directory")
    try:
        rows = read_table(results)
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or results}: cannot read: {exc.strerror or exc}")
    what = "extremes.h5" if (results / "extremes.h5").exists() else "results.h5"
    detail(f"read {results / what}")
    machine = next(iter(rows.machines.values()))
    table = Table(title=f"{len(rows.names)} channels of {results / what}")
    table.add_column(escape("channel"), no_wrap=True)
    table.add_column(escape("unit"))
    table.add_column(escape("what it is"))
    for name in rows.names:
        unit = channel_unit(name) or "-"
        table.add_row(escape(name), escape(unit), escape(describe(name, machine)))
    out.print(table, level="result")


_JOINT = {
    "fx": "pin force on {on} by {by}, ground-frame x",
    "fy": "pin force on {on} by {by}, ground-frame y",
    "fx_local": "pin force on {on} by {by}, x of the {on} frame",
    "fy_local": "pin force on {on} by {by}, y of the {on} frame",
    "resultant": "magnitude of the pin force on {on} by {by}",
}
_CYLINDER = {
    "length": "pin-to-pin length",
    "velocity": "extension rate (+ extends)",
    "pressure_piston": "piston-chamber pressure (gauge)",
    "pressure_rod": "rod-chamber pressure (gauge)",
    "force": "axial force at the pins (+ pushes them apart)",
}
_BODY = {
    "ax": "mass-centre acceleration, ground-frame x",
    "ay": "mass-centre acceleration, ground-frame y",
    "angle": "angle of the body frame",
    "omega": "angular velocity",
    "alpha": "angular acceleration",
}
_STOP = {
    "force": "normal pad force (≥ 0)",
    "fx": "pad force on {body}, ground-frame x",
    "fy": "pad force on {body}, ground-frame y",
    "fx_local": "pad force on {body}, x of its frame",
    "fy_local": "pad force on {body}, y of its frame",
    "fx_carrier": "pad force on {carrier}, x of its frame",
    "fy_carrier": "pad force on {carrier}, y of its frame",
    "deflection": "penetration of the pad into the block face",
}
_SOIL = {
    "f_v": "soil force F_V at the cutting edge, cutting-edge frame",
    "f_h": "soil force F_H at the cutting edge, cutting-edge frame",
    "moment": "soil moment M at the cutting edge",
    "wedge_force": "wedge force F ([W] 23), as mobilised",
    "penetration": "Bekker penetration force P ([W] 29), as mobilised",
    "horizontal_load": "horizontal load H ([W] 35)",
    "payload_mass": "payload carried by the bucket",
}
_LOAD = {
    "Fx_edge": "external force on the tool at the cutting edge, ground-frame x",
    "Fy_edge": "external force on the tool at the cutting edge, ground-frame y",
    "Fx_payload": "payload weight and inertial force at the payload centre, ground-frame x",
    "Fy_payload": "payload weight and inertial force at the payload centre, ground-frame y",
    "Mz_tool": "external moment on the tool (counter-clockwise +)",
}
_OTHER = {
    "hydraulics.supply_pressure": "pump supply pressure",
    "vehicle.speed": "forward speed of the vehicle V_FWD",
}


def _pins(machine) -> dict[str, tuple[str, str]]:
    """Joint name → (on, by) bodies of its reaction (docs/nomenclature.md)."""
    pins = {
        j: tuple(p.split(".", 1)[0] for p in joint.between) for j, joint in machine.joints.items()
    }
    for c, cyl in machine.cylinders.items():
        pins[cyl.barrel_joint or f"{c}_barrel_pin"] = (f"{c}_barrel", cyl.barrel_end.split(".")[0])
        pins[cyl.rod_joint or f"{c}_rod_pin"] = (f"{c}_rod", cyl.rod_end.split(".")[0])
    return pins


def describe(name: str, machine) -> str:
    """What a load channel is, from its name (loadcalc.loads.channels) and the machine."""
    if name in _OTHER:
        return _OTHER[name]
    group, _, rest = name.partition(".")
    owner, _, suffix = rest.rpartition(".")
    if group == "joint" and suffix in _JOINT:
        on, by = _pins(machine).get(owner, ("its first body", "its second"))
        return f"joint {owner}: " + _JOINT[suffix].format(on=on, by=by)
    if group == "cylinder" and suffix in _CYLINDER:
        return f"cylinder {owner}: {_CYLINDER[suffix]}"
    if group == "body" and suffix in _BODY:
        return f"body {owner}: {_BODY[suffix]}"
    if group == "stop" and suffix in _STOP:
        stop = machine.stops.get(owner)
        body, carrier = (stop.body, stop.relative_to) if stop else ("the body", "the carrier")
        return f"stop block {owner}: " + _STOP[suffix].format(body=body, carrier=carrier)
    if group == "soil" and rest in _SOIL:
        return _SOIL[rest]
    if group == "load":
        if rest in _LOAD:
            return _LOAD[rest]
        if rest.startswith("Fn_"):
            return f"normal pad force of stop block {rest[3:]}"
        if rest.startswith("Mz_"):
            return f"couple of stop {rest[3:]} (older stop model)"
        return f"external load {rest}"
    return ""
