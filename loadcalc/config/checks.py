"""Cross-reference checks of a machine: names, connectivity and mobility (Gruebler).

They work on the plain data of the file (a dict), so they run even when the schema check failed
and every problem of the file is reported at once. Pure functions: problems are returned.
"""

from __future__ import annotations

import re
from difflib import get_close_matches
from typing import Any

from loadcalc.config.swing import SWING_FUNCTION
from loadcalc.core.errors import Issue

GROUND = "ground"
_REF = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*\.[A-Za-z_][A-Za-z0-9_]*$")


def _suggest(name: str, options: list[str]) -> str:
    close = get_close_matches(name, options, n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _dict(value: Any) -> dict:
    return value if isinstance(value, dict) else {}


def mobility_count(n_bodies: int, n_joints: int, n_cylinders: int) -> int:
    """Planar Gruebler count 3·bodies − 2·(revolute + prismatic), cylinder parts counted."""
    bodies = n_bodies + 2 * n_cylinders
    pairs = n_joints + 2 * n_cylinders + n_cylinders
    return 3 * bodies - 2 * pairs


def check_machine(data: dict, file: str) -> list[Issue]:
    """Every naming, connectivity and mobility problem in the machine file's data."""
    issues: list[Issue] = []
    bodies = _dict(data.get("bodies"))
    ground_points = _dict(_dict(data.get("ground")).get("points"))
    joints = _dict(data.get("joints"))
    cylinders = _dict(data.get("cylinders"))
    body_names = [GROUND, *bodies]

    def points_of(body: str) -> dict:
        return ground_points if body == GROUND else _dict(_dict(bodies.get(body)).get("points"))

    def check_ref(ref: Any, field: str) -> str | None:
        if not isinstance(ref, str) or not _REF.match(ref):
            return None  # the schema check reports the form
        body, point = ref.split(".")
        if body not in body_names:
            issues.append(Issue(file, field, f"unknown body '{body}'{_suggest(body, body_names)}"))
            return None
        if point not in points_of(body):
            options = list(points_of(body))
            issues.append(
                Issue(file, field, f"unknown point '{point}' of '{body}'{_suggest(point, options)}")
            )
        return body

    edges: list[tuple[str, str]] = []
    for jname, joint in joints.items():
        between = _dict(joint).get("between")
        if not isinstance(between, list | tuple) or len(between) != 2:
            continue
        ends = [check_ref(ref, f"joints.{jname}.between[{k}]") for k, ref in enumerate(between)]
        if ends[0] == GROUND:
            issues.append(
                Issue(file, f"joints.{jname}.between", "the first body must be a moving body")
            )
        if None not in ends:
            if ends[0] == ends[1]:
                issues.append(Issue(file, f"joints.{jname}", f"joins body '{ends[0]}' to itself"))
            edges.append((ends[0], ends[1]))

    joint_edges = list(edges)
    seen = {jname: f"joints.{jname}" for jname in joints}
    for cname, cyl in cylinders.items():
        cyl = _dict(cyl)
        ends = [check_ref(cyl.get(f), f"cylinders.{cname}.{f}") for f in ("barrel_end", "rod_end")]
        if None not in ends:
            if ends[0] == ends[1]:
                issues.append(Issue(file, f"cylinders.{cname}", f"both ends on body '{ends[0]}'"))
            edges.append((ends[0], ends[1]))
        for field, default in (("barrel_joint", "barrel_pin"), ("rod_joint", "rod_pin")):
            jname = cyl.get(field) or f"{cname}_{default}"
            if jname in seen:
                issues.append(
                    Issue(file, f"cylinders.{cname}.{field}", f"'{jname}' names {seen[jname]} too")
                )
            seen[jname] = f"cylinders.{cname}.{field}"
        for part in (cname, f"{cname}_barrel", f"{cname}_rod"):
            if part in bodies:
                issues.append(
                    Issue(file, f"cylinders.{cname}", f"its part '{part}' has the name of a body")
                )
    if GROUND in bodies:
        issues.append(Issue(file, "bodies.ground", "'ground' is reserved for the machine frame"))

    reached, grew = {GROUND}, True
    while grew:
        grew = False
        for a, b in edges:
            if (a in reached) != (b in reached):
                reached |= {a, b}
                grew = True
    for bname in bodies:
        if bname not in reached:
            issues.append(Issue(file, f"bodies.{bname}", "is not connected to ground"))

    dof = mobility_count(len(bodies), len(joints), len(cylinders))
    if dof != len(cylinders):
        issues.append(
            Issue(
                file,
                "joints",
                f"mobility (Gruebler) is {dof} but the machine has {len(cylinders)} cylinder(s): "
                "the cylinder lengths must be the only independent coordinates",
            )
        )
    issues += _check_tool(_dict(data.get("tool")), bodies, cylinders, seen, file)
    issues += _check_circuit(_dict(data.get("hydraulics")), cylinders, file)
    for sname, stop in _dict(data.get("stops")).items():
        issues += _check_stop(sname, _dict(stop), bodies, joints, joint_edges, points_of, file)
    issues += _check_stop_overlap(_dict(data.get("stops")), file)
    for mname, member in _dict(data.get("hydrodynamics")).items():
        issues += _check_hydro_member(mname, _dict(member), bodies, points_of, file)
    return issues


def _check_hydro_member(mname: str, member: dict, bodies: dict, points_of, file: str) -> list:
    """A hydrodynamic member's body must be a body of the machine and its ends two distinct
    points of that body (a run in water refuses a member on a flexible body: config.run)."""
    body = member.get("body")
    if not isinstance(body, str):
        return []
    field = f"hydrodynamics.{mname}"
    if body not in bodies:
        why = f"unknown body '{body}'{_suggest(body, list(bodies))}"
        return [Issue(file, f"{field}.body", why)]
    issues = []
    ends = [member.get("end_a"), member.get("end_b")]
    for key, point in zip(("end_a", "end_b"), ends, strict=True):
        if isinstance(point, str) and point not in points_of(body):
            options = list(points_of(body))
            issues.append(
                Issue(
                    file,
                    f"{field}.{key}",
                    f"unknown point '{point}' of '{body}'{_suggest(point, options)}",
                )
            )
    if not issues and ends[0] == ends[1]:
        issues.append(Issue(file, f"{field}.end_b", "the member's two ends are one point"))
    elif not issues and all(isinstance(e, str) for e in ends):
        a, b = (points_of(body)[e] for e in ends)
        if isinstance(a, list | tuple) and isinstance(b, list | tuple) and tuple(a) == tuple(b):
            issues.append(Issue(file, f"{field}.end_b", "the member's ends coincide: no line"))
    return issues


def _check_stop_overlap(stops: dict, file: str) -> list[Issue]:
    """Two blocks on the same hinge, one closing as the relative rotation increases (met at
    angle a), one as it decreases (met at b), leave the free range b < rotation < a; with
    b ≥ a the blocks overlap and the hinge has no position clear of both."""
    issues: list[Issue] = []
    by_hinge: dict[tuple, dict[str, list]] = {}
    for name, stop in stops.items():
        stop = _dict(stop)
        angle, closes = stop.get("contact_angle_deg"), stop.get("closes")
        if not isinstance(angle, int | float) or isinstance(angle, bool):
            continue
        hinge = (stop.get("body"), stop.get("relative_to"))
        if closes in ("increasing", "decreasing"):
            by_hinge.setdefault(hinge, {}).setdefault(closes, []).append((name, float(angle)))
    for (body, carrier), sides in by_hinge.items():
        for up_name, up in sides.get("increasing", []):
            for down_name, down in sides.get("decreasing", []):
                if down >= up:
                    issues.append(
                        Issue(
                            file,
                            f"stops.{down_name}.contact_angle_deg",
                            f"{down:g}° (closing as the rotation decreases) is at or above "
                            f"{up:g}° of stop '{up_name}' (closing as it increases) on the same "
                            f"hinge of '{body}' on '{carrier}': the blocks overlap, no free range "
                            "between them",
                        )
                    )
    return issues


def _check_stop(
    sname: str, stop: dict, bodies: dict, joints: dict, edges, points_of, file: str
) -> list[Issue]:
    """A stop block's bodies exist and share a revolute joint, and its pad is a point of its
    body away from that hinge."""
    issues: list[Issue] = []
    names = {}
    for field in ("body", "relative_to"):
        name = stop.get(field)
        options = list(bodies) + ([GROUND] if field == "relative_to" else [])
        if name is not None and name not in options:
            issues.append(
                Issue(
                    file,
                    f"stops.{sname}.{field}",
                    f"unknown body '{name}'{_suggest(str(name), options)}",
                )
            )
        else:
            names[field] = name
    body, carrier = names.get("body"), names.get("relative_to")
    if body is None or carrier is None:
        return issues
    if (body, carrier) not in edges and (carrier, body) not in edges:
        issues.append(
            Issue(
                file,
                f"stops.{sname}.relative_to",
                f"'{carrier}' and '{body}' share no revolute joint for the pad to swing about",
            )
        )
    pad = stop.get("pad")
    if isinstance(pad, str) and pad not in points_of(body):
        options = list(points_of(body))
        issues.append(
            Issue(
                file,
                f"stops.{sname}.pad",
                f"unknown point '{pad}' of '{body}'{_suggest(pad, options)}",
            )
        )
    elif isinstance(pad, str) and _pad_radius(joints, body, carrier, pad, points_of) < 1e-3:
        issues.append(
            Issue(
                file,
                f"stops.{sname}.pad",
                f"'{pad}' lies on the hinge of '{body}' and '{carrier}': the pad force would "
                "have no lever arm (put the pad where the block meets the body)",
            )
        )
    return issues


def _pad_radius(joints: dict, body: str, carrier: str, pad: str, points_of) -> float:
    """Distance [m] of the pad from the hinge joining ``body`` and ``carrier`` (inf when the
    data do not give it: other checks report that)."""
    for joint in joints.values():
        between = _dict(joint).get("between")
        if not isinstance(between, list | tuple) or len(between) != 2:
            continue
        refs = [r.split(".") for r in between if isinstance(r, str) and _REF.match(r)]
        if len(refs) == 2 and {refs[0][0], refs[1][0]} == {body, carrier}:
            hinge = next(point for b, point in refs if b == body)
            points = points_of(body)
            try:
                (x0, y0), (x1, y1) = points[hinge], points[pad]
                return ((float(x1) - float(x0)) ** 2 + (float(y1) - float(y0)) ** 2) ** 0.5
            except (KeyError, TypeError, ValueError):
                return float("inf")
    return float("inf")


def _check_circuit(circuit: dict, cylinders: dict, file: str) -> list[Issue]:
    issues: list[Issue] = []
    driven: dict[str, str] = {}
    for fname, function in _dict(circuit.get("functions")).items():
        cyl = _dict(function).get("cylinder")
        if cyl is None:
            continue
        field = f"hydraulics.functions.{fname}.cylinder"
        if cyl not in cylinders:
            issues.append(
                Issue(file, field, f"unknown cylinder '{cyl}'{_suggest(str(cyl), list(cylinders))}")
            )
        elif cyl in driven:
            issues.append(Issue(file, field, f"'{cyl}' is already driven by '{driven[cyl]}'"))
        else:
            driven[cyl] = fname
    return issues


def check_run(run, files: dict[str, str]) -> list[Issue]:
    """Cross-checks of a resolved run: levers name functions, the pose lies in the strokes, and
    a dig cycle has its soil, pile, operator commands, bucket and vehicle."""
    run_file, operator_file = files["run"], files["operator"]
    issues: list[Issue] = []
    machine = run.machine
    if machine.hydraulics is None:
        issues.append(Issue(run_file, "machine", "the machine has no hydraulics section"))
        functions: list[str] = []
    else:
        functions = list(machine.hydraulics.functions)
    if run.swing and machine.swing is not None and machine.swing.motor is not None:
        functions.append(SWING_FUNCTION)
    levers = [f"levers.{k}" for k in run.operator.levers]
    if run.operator.dig is not None:
        dig = run.operator.dig
        levers += [f"dig.filling.{k}" for k in dig.filling]
        levers += [f"dig.rollback.{k}" for k in dig.rollback]
        levers += [f"dig.band_gain.{k}" for k in dig.band_gain]
    for where in levers:
        lever = where.rsplit(".", 1)[1]
        if lever == SWING_FUNCTION and SWING_FUNCTION not in functions:
            issues.append(
                Issue(
                    operator_file,
                    where,
                    "the swing lever needs a run that swings (swing: true) on a machine with a "
                    "swing motor",
                )
            )
        elif functions and lever not in functions:
            issues.append(
                Issue(
                    operator_file,
                    where,
                    f"unknown hydraulic function '{lever}'{_suggest(lever, functions)}",
                )
            )
    for cname, cyl in machine.cylinders.items():
        length = run.initial_pose.get(cname)
        if length is None:
            issues.append(Issue(run_file, f"initial_pose.{cname}", "missing cylinder length"))
        elif not cyl.length_min <= length <= cyl.length_max:
            issues.append(
                Issue(
                    run_file,
                    f"initial_pose.{cname}",
                    f"{length} m is outside the stroke {cyl.length_min}…{cyl.length_max} m",
                )
            )
    for cname in run.initial_pose:
        if cname not in machine.cylinders:
            names = list(machine.cylinders)
            issues.append(
                Issue(
                    run_file, f"initial_pose.{cname}", f"unknown cylinder{_suggest(cname, names)}"
                )
            )
    issues += _check_servo(run, files)
    issues += _check_dig(run, files)
    return issues


def _check_servo(run, files: dict[str, str]) -> list[Issue]:
    """A servo operator names every cylinder, a servo path needs the machine's tool, and a
    servo run has no soil (the dig cycle drives valves)."""
    servo = run.operator.servo
    if servo is None:
        return []
    file, names = files["operator"], list(run.machine.cylinders)
    issues = [
        Issue(file, f"servo.cylinders.{c}", f"unknown cylinder{_suggest(c, names)}")
        for c in servo.cylinders
        if c not in run.machine.cylinders
    ]
    issues += [
        Issue(file, "servo.cylinders", f"cylinder '{c}' has no servo (every cylinder needs one)")
        for c in names
        if c not in servo.cylinders
    ]
    if servo.path is not None and run.machine.tool is None:
        issues.append(Issue(file, "servo.path", "a tool path needs the machine's tool section"))
    if run.soil is not None:
        issues.append(Issue(files["run"], "soil", "a servo operator does not run dig cycles"))
    return issues


def _check_dig(run, files: dict[str, str]) -> list[Issue]:
    """A run with a soil or a dig section needs both, plus the operator's dig commands and the
    machine's bucket geometry, vehicle and tilt cylinder."""
    if run.soil is None and run.dig is None:
        return []
    run_file = files["run"]
    machine_file = files.get("machine", run_file)
    issues = []
    if run.soil is None:
        issues.append(Issue(run_file, "soil", "a dig cycle needs a soil file"))
    if run.dig is None:
        issues.append(Issue(run_file, "dig", "a dig cycle needs a dig section (pile_distance)"))
    if run.operator.dig is None:
        issues.append(
            Issue(files["operator"], "dig", "a dig cycle needs the operator's dig commands")
        )
    tool = run.machine.tool
    if tool is None or tool.bucket is None:
        issues.append(Issue(machine_file, "tool.bucket", "a dig cycle needs the bucket geometry"))
    elif tool.tilt_cylinder is None or tool.lift_cylinder is None:
        issues.append(
            Issue(machine_file, "tool", "a dig cycle needs lift_cylinder and tilt_cylinder")
        )
    if run.machine.vehicle is None:
        issues.append(Issue(machine_file, "vehicle", "a dig cycle needs the vehicle (rimpull)"))
    return issues


def _check_tool(tool: dict, bodies: dict, cylinders: dict, joints: dict, file: str) -> list[Issue]:
    issues: list[Issue] = []
    if not tool:
        return issues
    body = tool.get("body")
    if body is not None and body not in bodies:
        issues.append(
            Issue(file, "tool.body", f"unknown body '{body}'{_suggest(str(body), list(bodies))}")
        )
    elif body is not None:
        pts = list(_dict(_dict(bodies[body]).get("points")))
        for field in ("cutting_edge", "payload_centre"):
            name = tool.get(field)
            if name is not None and name not in pts:
                issues.append(
                    Issue(
                        file,
                        f"tool.{field}",
                        f"unknown point '{name}' of '{body}'{_suggest(str(name), pts)}",
                    )
                )
    hinge = tool.get("hinge_joint")
    if hinge is not None and hinge not in joints:
        issues.append(
            Issue(
                file,
                "tool.hinge_joint",
                f"unknown joint '{hinge}'{_suggest(str(hinge), list(joints))}",
            )
        )
    for field in ("lift_cylinder", "tilt_cylinder"):
        name = tool.get(field)
        if name is not None and name not in cylinders:
            cyls = list(cylinders)
            issues.append(
                Issue(
                    file, f"tool.{field}", f"unknown cylinder '{name}'{_suggest(str(name), cyls)}"
                )
            )
    return issues
