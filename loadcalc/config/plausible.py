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


_GEOMETRY = (
    "a coordinate of the design: any value may be right; the assembly and conditioning check "
    "over the strokes is its test"
)
_STROKE = "a cylinder length: checked against that cylinder's stroke"
_TIMES = "breakpoint times: checked increasing, and a history is held at its ends"
_THROW = "a lever throw: bounded to −1…1 (or 0…1) by the schema"
_LIMIT = "a resource bound the user raises on purpose (docs/errors.md, Resource bounds)"
_LOAD = "a prescribed load history is the user's statement of the load"

MACHINE = (
    Range("gravity", 9.7, 9.9, "m/s²", "Earth's gravity"),
    Range("bodies.*.mass", 5.0, 5.0e4, "kg", "a linkage body"),
    # up to a dredge's 12 m boom (≈ 30 t: m·L²/12 ≈ 3.6e5 kg·m²) and beyond, to 2e6
    Range("bodies.*.inertia", 0.05, 2.0e6, "kg·m²", "a linkage body about its mass centre"),
    Range("cylinders.*.count", 1, 4, "-", "identical cylinders side by side"),
    Range("cylinders.*.bore", 0.04, 0.40, "m", "a hydraulic cylinder's bore"),
    Range("cylinders.*.rod_diameter", 0.025, 0.30, "m", "a cylinder rod"),
    Range("cylinders.*.length_min", 0.2, 10.0, "m", "a cylinder's retracted length"),
    Range("cylinders.*.length_max", 0.3, 16.0, "m", "a cylinder's extended length"),
    Range("cylinders.*.barrel.mass", 2.0, 3000.0, "kg", "a cylinder barrel"),
    Range("cylinders.*.rod.mass", 1.0, 2000.0, "kg", "a cylinder rod"),
    Range("cylinders.*.barrel.inertia", 0.0, 1.0e5, "kg·m²", "a barrel about its mass centre"),
    Range("cylinders.*.rod.inertia", 0.0, 1.0e5, "kg·m²", "a rod about its mass centre"),
    Range("cylinders.*.barrel.cg_distance", 0.0, 10.0, "m", "a barrel's mass centre from its pin"),
    Range("cylinders.*.rod.cg_distance", 0.0, 10.0, "m", "a rod's mass centre from its pin"),
    Range("cylinders.*.end_stop.stiffness", 1.0e6, 1.0e11, "N/m", "a stroke-end contact"),
    Range("cylinders.*.end_stop.elastic_modulus", 5.0e10, 3.0e11, "Pa", "a steel rod"),
    Range("cylinders.*.end_stop.restitution", 0.05, 0.95, "-", "a steel contact"),
    Range("cylinders.*.end_stop.reference_speed", 0.01, 3.0, "m/s", "a stroke-end impact"),
    Range("cylinders.*.end_stop.cushion_length", 0.0, 0.15, "m", "an end cushion"),
    Range("cylinders.*.end_stop.cushion_entry", 0.0, 0.15, "m", "a cushion's throttling stroke"),
    Range("cylinders.*.end_stop.cushion_area_piston", 0.0, 5.0e-4, "m²", "a cushion groove"),
    Range("cylinders.*.end_stop.cushion_area_rod", 0.0, 5.0e-4, "m²", "a cushion groove"),
    Range("cylinders.*.friction.coulomb", 0.0, 5.0e4, "N", "seal friction"),
    Range("cylinders.*.friction.load_coefficient", 0.0, 0.2, "-", "seal friction per newton"),
    Range("cylinders.*.friction.viscous", 0.0, 1.0e6, "N·s/m", "seal friction"),
    Range("cylinders.*.friction.velocity_scale", 1.0e-5, 0.1, "m/s", "a friction build-up"),
    Range("tool.bucket.width", 0.3, 6.0, "m", "a bucket's cutting width"),
    Range("tool.bucket.edge_thickness", 0.005, 0.15, "m", "a bolt-on cutting edge"),
    Range("tool.bucket.penetration_width_factor", 0.1, 20.0, "-", "Bekker width per edge"),
    Range("tool.bucket.edge_angle_deg", -90.0, 90.0, "deg", "a bucket floor at the lip"),
    Range("tool.bucket.edge_length", 0.02, 1.5, "m", "a cutting-edge plate"),
    Range("tool.bucket.floor_length", 0.1, 6.0, "m", "a bucket floor"),
    Range("tool.bucket.heaped_capacity", 0.05, 30.0, "m³", "a bucket (SAE J742 heaped)"),
    Range("tool.bucket.rated_payload", 50.0, 6.0e4, "kg", "a bucket's payload"),
    Range("stops.*.contact_angle_deg", -180.0, 180.0, "deg", "a relative rotation"),
    Range("stops.*.pad_area", 1.0e-4, 0.2, "m²", "a stop block's face"),
    Range("stops.*.block_height", 0.003, 0.3, "m", "a stop block"),
    Range("stops.*.plate_thickness", 0.004, 0.15, "m", "a plate a block is welded to"),
    Range("stops.*.plate_radius", 0.01, 1.0, "m", "a plate's free radius"),
    Range("stops.*.elastic_modulus", 5.0e10, 3.0e11, "Pa", "a steel block"),
    Range("stops.*.poisson_ratio", 0.2, 0.35, "-", "a metal"),
    Range("stops.*.stiffness", 1.0e6, 1.0e11, "N/m", "a stop block"),
    Range("stops.*.restitution", 0.05, 0.95, "-", "a steel contact"),
    Range("stops.*.reference_speed", 0.01, 3.0, "m/s", "a pad impact"),
    Range("hydraulics.oil_density", 800.0, 1100.0, "kg/m³", "hydraulic oil"),
    Range("hydraulics.bulk_modulus", 3.0e8, 2.5e9, "Pa", "oil with hoses (effective)"),
    Range("hydraulics.tank_pressure", 0.0, 1.0e6, "Pa", "a tank line"),
    Range("hydraulics.laminar_band", 1.0e2, 2.0e6, "Pa", "an orifice's laminar band"),
    Range("hydraulics.pump.relief_pressure", 5.0e6, 5.0e7, "Pa", "a system relief"),
    Range("hydraulics.pump.margin", 5.0e5, 5.0e6, "Pa", "a load-sensing margin"),
    Range("hydraulics.pump.standby_pressure", 2.0e5, 1.0e7, "Pa", "a pump's stand-by"),
    Range("hydraulics.pump.max_flow", 1.0e-4, 0.02, "m³/s", "a pump (6–1200 L/min)"),
    Range("hydraulics.pump.displacement", 5.0e-6, 2.0e-3, "m³/rev", "a pump set (5–2000 cm³/rev)"),
    Range("hydraulics.pump.shaft_speed", 5.0, 60.0, "rev/s", "a pump shaft (300–3600 rpm)"),
    Range("hydraulics.pump.volumetric_efficiency", 0.7, 1.0, "-", "a pump"),
    Range("hydraulics.functions.*.port_relief_pressure", 5.0e6, 6.0e7, "Pa", "a port relief"),
    # a backhoe dredge's lines run tens of metres from the valve block in the hull to the
    # cylinders (two DN80 pipes of 40 m hold 0.4 m³), so up to 1 m³
    Range("hydraulics.functions.*.dead_volume_piston", 1.0e-5, 1.0, "m³", "dead and hose volume"),
    Range("hydraulics.functions.*.dead_volume_rod", 1.0e-5, 1.0, "m³", "dead and hose volume"),
    Range("hydraulics.functions.*.valve_area.*", 0.0, 1.0e-3, "m²", "a spool's metering area"),
    Range("hydraulics.functions.*.leakage_area", 0.0, 1.0e-5, "m²", "a spool's leakage"),
    Range("hydraulics.functions.*.c1_in", 0.4, 1.0, "-", "an orifice's discharge coefficient"),
    Range("hydraulics.functions.*.c1_out", 0.4, 1.0, "-", "an orifice's discharge coefficient"),
    Range("hydraulics.functions.*.c2_in", 0.4, 1.0, "-", "an orifice's discharge coefficient"),
    Range("hydraulics.functions.*.c2_out", 0.4, 1.0, "-", "an orifice's discharge coefficient"),
    Range(
        "hydraulics.functions.*.relief_conductance", 1.0e-12, 1.0e-7, "m³/(s·Pa)", "a port relief"
    ),
    Range(
        "hydraulics.functions.*.makeup_conductance", 1.0e-12, 1.0e-7, "m³/(s·Pa)", "a make-up valve"
    ),
    Range("bodies.*.flexible.sections.*.length", 0.05, 20.0, "m", "a member's section"),
    Range(
        "bodies.*.flexible.sections.*.bending_stiffness", 1.0e5, 1.0e12, "N·m²", "a steel member"
    ),
    Range("bodies.*.flexible.sections.*.axial_stiffness", 1.0e7, 1.0e12, "N", "a steel member"),
    Range("bodies.*.flexible.sections.*.mass_per_length", 5.0, 5000.0, "kg/m", "a steel member"),
    Range("bodies.*.flexible.modes", 0, 6, "-", "fixed-interface modes kept"),
    Range("bodies.*.flexible.damping_ratio", 0.0, 0.05, "-", "steel structural damping"),
    Range("vehicle.operating_mass", 2000.0, 7.0e4, "kg", "a 2–60 t loader"),
    # a 2–60 t loader less its linkage (the chassis: about 70 % of the operating mass)
    Range("vehicle.mass", 1000.0, 5.0e4, "kg", "a vehicle without its linkage"),
    Range("vehicle.tyre_friction", 0.2, 1.0, "-", "tyres on soil"),
    Range("vehicle.first_gear_speed", 0.5, 5.0, "m/s", "a loader's first gear"),
    Range("hydrodynamics.*.diameter", 0.02, 8.0, "m", "a member's width across the flow"),
    Range("hydrodynamics.*.drag_coefficient", 0.3, 2.5, "-", "a bluff section across a flow"),
    Range("hydrodynamics.*.added_mass_coefficient", 0.0, 2.5, "-", "a section moving across"),
    Range("hydrodynamics.*.added_mass_area", 1.0e-4, 50.0, "m²", "a member's section"),
    Range("hydrodynamics.*.displaced_volume", 0.0, 100.0, "m³", "a member's steel and spaces"),
    Range("hydrodynamics.*.strips", 4, 100, "-", "strips along a member"),
    Range("bodies.*.out_of_plane_inertia.xx", 0.0, 4.0e6, "kg·m²", "a linkage body's I_xx"),
    Range("bodies.*.out_of_plane_inertia.yy", 0.0, 4.0e6, "kg·m²", "a linkage body's I_yy"),
    Range("bodies.*.out_of_plane_inertia.xy", -2.0e6, 2.0e6, "kg·m²", "a linkage body's I_xy"),
    Range("swing.upper_inertia", 0.0, 50000000.0, "kg·m²", "the upper works of a 1–1000 t machine"),
    Range("swing.motor.displacement", 0.0001, 0.2, "m³/rad", "swing motors through their gear"),
    Range("swing.motor.dead_volume_a", 0.0001, 0.2, "m³", "a swing line"),
    Range("swing.motor.dead_volume_b", 0.0001, 0.2, "m³", "a swing line"),
    Range("swing.motor.valve_area.*", 0.0, 0.001, "m²", "a spool's metering area"),
    Range("swing.motor.c_in", 0.4, 1.0, "-", "an orifice's discharge coefficient"),
    Range("swing.motor.c_out", 0.4, 1.0, "-", "an orifice's discharge coefficient"),
    Range("swing.motor.port_relief_pressure", 5000000.0, 60000000.0, "Pa", "a port relief"),
    Range("swing.motor.relief_conductance", 1e-12, 1e-07, "m³/(s·Pa)", "a port relief"),
    Range("swing.motor.makeup_conductance", 1e-12, 1e-07, "m³/(s·Pa)", "a make-up valve"),
    Range("swing.motor.leakage_area", 0.0, 1e-05, "m²", "a spool's leakage"),
    Range("swing.motor.friction.coulomb", 0.0, 500000.0, "N·m", "slew ring and motor friction"),
    Range("swing.motor.friction.load_coefficient", 0.0, 0.2, "-", "friction per N·m of torque"),
    Range(
        "swing.motor.friction.viscous", 0.0, 10000000.0, "N·m·s/rad", "slew ring and motor friction"
    ),
    Range("swing.motor.friction.velocity_scale", 1e-05, 0.1, "rad/s", "a friction build-up"),
)
MACHINE_NO_RANGE = (
    ("ground.points.*.*", _GEOMETRY),
    ("bodies.*.mass_centre.*", _GEOMETRY),
    ("bodies.*.points.*.*", _GEOMETRY),
    ("bodies.*.angle_guess", "a starting guess of the position solve, not a property"),
    ("vehicle.front_axle.*", _GEOMETRY),
    ("vehicle.rear_axle.*", _GEOMETRY),
    ("vehicle.mass_centre.*", _GEOMETRY),
    ("hydraulics.functions.*.valve_throw.*", _THROW),
    ("poses.*.*", _STROKE),
    ("hydrodynamics.*.buoyancy_centre.*", _GEOMETRY),
    ("swing.axis_x", _GEOMETRY),
    ("swing.motor.valve_throw.*", _THROW),
)
OPERATOR = (
    Range("dig.speed_band.*", 0.0, 3.0, "m/s", "a loader's speed into the pile"),
    Range("dig.band_gain.*", 0.0, 20.0, "s/m", "lever throw per speed error"),
    Range("dig.release_time", 0.05, 5.0, "s", "a lever's return"),
    Range("servo.cylinders.*.stiffness", 1.0e4, 1.0e10, "N/m", "a position servo"),
    Range("servo.cylinders.*.damping", 0.0, 1.0e8, "N·s/m", "a position servo"),
    Range("servo.path.speed", 0.01, 3.0, "m/s", "a cutting edge along its path"),
    Range("servo.sample_interval", 1.0e-4, 0.1, "s", "a servo's reference table"),
)
OPERATOR_NO_RANGE = (
    ("levers.*.time.*", _TIMES),
    ("levers.*.throw.*", _THROW),
    ("dig.filling.*.time.*", _TIMES),
    ("dig.filling.*.throw.*", _THROW),
    ("dig.rollback.*", _THROW),
    ("servo.path.start", "a time within the run: checked against its duration"),
    ("servo.path.points.*.*", "way-points of the edge: checked reachable before the run"),
    ("servo.path.tool_angle_deg.*", "any orientation; the reach check over the path tests it"),
)
SOIL = (
    Range("moisture_pct", 0.0, 60.0, "%", "a soil's moisture"),
    Range("density", 1000.0, 2300.0, "kg/m³", "a soil in bulk"),
    Range("phi_deg", 5.0, 45.0, "deg", "a soil's internal friction angle"),
    Range("delta_deg", 0.0, 40.0, "deg", "soil–metal friction"),
    Range("repose_deg", 5.0, 50.0, "deg", "a pile's angle of repose"),
    Range("cohesion", 0.0, 1.0e5, "Pa", "a soil's cohesion"),
    Range("adhesion", 0.0, 1.0e5, "Pa", "soil–metal adhesion"),
    Range("surcharge", 0.0, 1.0e5, "Pa", "a surcharge on the soil"),
    Range("bekker_n", 0.1, 1.7, "-", "Bekker's sinkage exponent"),
    Range("bekker_kc", 0.0, 1.2e5, "N/m^(n+1)", "Bekker's cohesive modulus"),
    Range("bekker_kphi", 3.0e4, 7.0e6, "N/m^(n+2)", "Bekker's frictional modulus"),
)
RUN = (
    Range("initial_rod_pressure", 0.0, 1.0e7, "Pa", "a chamber at rest"),
    Range("solver.rtol", 1.0e-10, 1.0e-2, "-", "an integrator's relative tolerance"),
    Range("solver.atol_length", 1.0e-13, 1.0e-4, "m", "a length tolerance"),
    Range("solver.atol_velocity", 1.0e-11, 1.0e-2, "m/s", "a rate tolerance"),
    Range("solver.atol_pressure", 1.0e-3, 1.0e4, "Pa", "a pressure tolerance"),
    Range("solver.max_step", 1.0e-6, 0.1, "s", "an integrator's largest step"),
    Range("dig.pile_distance", 0.0, 5.0, "m", "a loader's approach to the pile"),
    Range("dig.critical_speed", 0.0, 2.0, "m/s", "the speed that ends crowding"),
    Range("dig.rake_limit_deg", -90.0, 90.0, "deg", "a rake angle"),
    Range("dig.mobilisation_speed", 1.0e-3, 1.0, "m/s", "an edge advance"),
    Range("dig.wedge_transfer_time", 0.0, 5.0, "s", "a wedge joining the payload"),
    Range("dig.settle_time", 0.0, 10.0, "s", "levers closed after full roll"),
    Range("water.density", 998.0, 1300.0, "kg/m³", "fresh or sea water, or a dredged mixture"),
    Range("water.current.depth.*", 0.0, 60.0, "m", "a dredging depth"),
    Range("water.current.speed.*", -3.0, 3.0, "m/s", "a tidal or river current"),
    Range("seabed.density", 1500.0, 2400.0, "kg/m³", "a saturated sand, clay or broken rock"),
    Range("seabed.friction_angle_deg", 25.0, 42.0, "deg", "a sand's internal friction"),
    Range("seabed.interface_friction_deg", 10.0, 32.0, "deg", "sand on steel"),
    Range("seabed.cohesion", 0.0, 2.0e5, "Pa", "a clay's undrained shear strength"),
    Range("seabed.adhesion", 0.0, 1.0e5, "Pa", "clay on steel"),
    Range("seabed.specific_energy", 0.0, 1.0e8, "Pa", "loose or blasted rock"),
    Range("seabed.cut_width", 0.3, 6.0, "m", "a bucket's cut"),
    Range("seabed.blade_height", 0.05, 2.0, "m", "teeth and lip"),
    Range("seabed.blade_angle_offset_deg", -30.0, 30.0, "deg", "teeth against the bucket line"),
    Range("seabed.mobilisation_speed", 1.0e-3, 0.2, "m/s", "a cut's onset"),
)
RUN_NO_RANGE = (
    ("duration", "bounded by limits.max_duration"),
    ("output_interval", "bounded by limits.max_samples and the machine's memory"),
    ("initial_pose.*", _STROKE),
    ("solver.max_order", "1–5, bounded by the schema"),
    ("loads.*.time.*", _TIMES),
    ("water.level", "any height of the ground frame: where the still water stands"),
    ("seabed.profile.x.*", _GEOMETRY),
    ("seabed.profile.y.*", _GEOMETRY),
    ("loads.*.fx.*", _LOAD),
    ("loads.*.fy.*", _LOAD),
    ("loads.*.mz.*", _LOAD),
    ("loads.*.lateral.*", _LOAD),
    ("limits.max_samples", _LIMIT),
    ("limits.max_duration", _LIMIT),
    ("limits.min_step", _LIMIT),
    ("limits.max_rhs_calls", _LIMIT),
    ("limits.max_wall_time", _LIMIT),
)
"""Every number field of the machine, operator, soil and run schemas is in a range table or
in a NO_RANGE table with the reason it has none (tested against the schemas)."""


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


def operator_warnings(data: Any, file: str) -> list[Issue]:
    return check(data, file, OPERATOR)


def run_warnings(data: Any, file: str) -> list[Issue]:
    """The run file's own fields (its machine, operator and soil are checked as theirs)."""
    own = {k: v for k, v in data.items() if k not in ("machine", "operator", "soil")}
    return check(own, file, RUN)
