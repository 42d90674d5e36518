"""Plausible ranges of the physical fields, by class: a value outside is not an error (a
valid model may be unusual) but is said, naming the file, the field, the value and the range;
``--strict`` makes it an error. The ranges are those of wheel-loader and backhoe linkages of
2–60 t operating mass and their hydraulics, widened where a backhoe dredge
(a 12 m boom, long hoses) legitimately exceeds them, and of the terrain values Wong tabulates
(J.Y. Wong, Theory of Ground Vehicles, table of Bekker values: n 0.11–1.6, k_c 0.06–102
kN/m^(n+1), k_φ 43–5880 kN/m^(n+2), c 0.6–69 kPa, φ 6–38°); docs/errors.md lists them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from loadcalc.core.errors import Issue


@dataclass(frozen=True)
class Range:
    pattern: str  # dotted path, "*" matches one segment (a name or a list index)
    low: float
    high: float
    unit: str
    what: str  # the class the range is for


MACHINE = (
    Range("gravity", 9.7, 9.9, "m/s²", "Earth's gravity"),
    Range("bodies.*.mass", 5.0, 5.0e4, "kg", "a linkage body"),
    # up to a dredge's 12 m boom (≈ 30 t: m·L²/12 ≈ 3.6e5 kg·m²) and beyond, to 2e6
    Range("bodies.*.inertia", 0.05, 2.0e6, "kg·m²", "a linkage body about its mass centre"),
    Range("cylinders.*.bore", 0.04, 0.40, "m", "a hydraulic cylinder's bore"),
    Range("cylinders.*.rod_diameter", 0.025, 0.30, "m", "a cylinder rod"),
    Range("cylinders.*.barrel.mass", 2.0, 3000.0, "kg", "a cylinder barrel"),
    Range("cylinders.*.rod.mass", 1.0, 2000.0, "kg", "a cylinder rod"),
    Range("cylinders.*.end_stop.stiffness", 1.0e6, 1.0e11, "N/m", "a stroke-end contact"),
    Range("cylinders.*.friction.coulomb", 0.0, 5.0e4, "N", "seal friction"),
    Range("cylinders.*.friction.viscous", 0.0, 1.0e6, "N·s/m", "seal friction"),
    Range("stops.*.stiffness", 1.0e6, 1.0e11, "N/m", "a stop block"),
    Range("hydraulics.oil_density", 800.0, 1100.0, "kg/m³", "hydraulic oil"),
    Range("hydraulics.bulk_modulus", 3.0e8, 2.5e9, "Pa", "oil with hoses (effective)"),
    Range("hydraulics.tank_pressure", 0.0, 1.0e6, "Pa", "a tank line"),
    Range("hydraulics.pump.relief_pressure", 5.0e6, 5.0e7, "Pa", "a system relief"),
    Range("hydraulics.pump.margin", 5.0e5, 5.0e6, "Pa", "a load-sensing margin"),
    Range("hydraulics.pump.max_flow", 1.0e-4, 0.02, "m³/s", "a pump (6–1200 L/min)"),
    Range("hydraulics.functions.*.port_relief_pressure", 5.0e6, 6.0e7, "Pa", "a port relief"),
    # a backhoe dredge's lines run tens of metres from the valve block in the hull to the
    # cylinders (two DN80 pipes of 40 m hold 0.4 m³), so up to 1 m³
    Range("hydraulics.functions.*.dead_volume_piston", 1.0e-5, 1.0, "m³", "dead and hose volume"),
    Range("hydraulics.functions.*.dead_volume_rod", 1.0e-5, 1.0, "m³", "dead and hose volume"),
    Range("hydraulics.functions.*.valve_area.*", 0.0, 1.0e-3, "m²", "a spool's metering area"),
    # a 2–60 t loader less its linkage (the chassis: about 70 % of the operating mass)
    Range("vehicle.mass", 1000.0, 5.0e4, "kg", "a vehicle without its linkage"),
)
SOIL = (
    Range("density", 1000.0, 2300.0, "kg/m³", "a soil in bulk"),
    Range("phi_deg", 5.0, 45.0, "deg", "a soil's internal friction angle"),
    Range("delta_deg", 0.0, 40.0, "deg", "soil–metal friction"),
    Range("repose_deg", 5.0, 50.0, "deg", "a pile's angle of repose"),
    Range("cohesion", 0.0, 1.0e5, "Pa", "a soil's cohesion"),
    Range("bekker_n", 0.1, 1.7, "-", "Bekker's sinkage exponent"),
    Range("bekker_kc", 0.0, 1.2e5, "N/m^(n+1)", "Bekker's cohesive modulus"),
    Range("bekker_kphi", 3.0e4, 7.0e6, "N/m^(n+2)", "Bekker's frictional modulus"),
)


def _walk(node: Any, path: tuple[str, ...] = ()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _walk(v, (*path, str(k)))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _walk(v, (*path, str(i)))
    else:
        yield path, node


def _matches(pattern: tuple[str, ...], path: tuple[str, ...]) -> bool:
    if len(pattern) != len(path):
        return False
    return all(p in ("*", s) for p, s in zip(pattern, path, strict=True))


def _dotted(path: tuple[str, ...]) -> str:
    return "".join(f"[{s}]" if s.isdigit() else ("." if i else "") + s for i, s in enumerate(path))


def check(data: Any, file: str, ranges: tuple[Range, ...], prefix: str = "") -> list[Issue]:
    """An Issue (a warning) for every numeric value of ``data`` outside its range."""
    out = []
    compiled = [(tuple(r.pattern.split(".")), r) for r in ranges]
    for path, value in _walk(data):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        if not math.isfinite(value):
            continue
        for pattern, r in compiled:
            if _matches(pattern, path) and not r.low <= value <= r.high:
                out.append(
                    Issue(
                        file,
                        prefix + _dotted(path),
                        f"{value:g} {r.unit} is outside the plausible range {r.low:g}–"
                        f"{r.high:g} {r.unit} for {r.what}",
                    )
                )
                break
    return out


def machine_warnings(data: Any, file: str) -> list[Issue]:
    return check(data, file, MACHINE)


def soil_warnings(data: Any, file: str) -> list[Issue]:
    return check(data, file, SOIL)
