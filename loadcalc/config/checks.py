"""Cross-reference checks of a machine: names, connectivity and mobility (Gruebler).

Pure functions on a parsed :class:`~loadcalc.config.machine.Machine`; every problem is returned,
none raised, so the loader can report all of them at once.
"""

from __future__ import annotations

from difflib import get_close_matches

from loadcalc.config.machine import GROUND, Machine
from loadcalc.errors import Issue


def _suggest(name: str, options: list[str]) -> str:
    close = get_close_matches(name, options, n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _point_issue(machine: Machine, ref: str, file: str, field: str) -> Issue | None:
    body, point = ref.split(".")
    bodies = [GROUND, *machine.bodies]
    if body not in bodies:
        return Issue(file, field, f"unknown body '{body}'{_suggest(body, bodies)}")
    points = machine.ground.points if body == GROUND else machine.bodies[body].points
    if point not in points:
        return Issue(
            file, field, f"unknown point '{point}' of '{body}'{_suggest(point, list(points))}"
        )
    return None


def cylinder_joint_names(machine: Machine) -> dict[str, tuple[str, str]]:
    """Names of each cylinder's two pin joints: {cylinder: (barrel-end name, rod-end name)}."""
    return {
        name: (cyl.barrel_joint or f"{name}_barrel_pin", cyl.rod_joint or f"{name}_rod_pin")
        for name, cyl in machine.cylinders.items()
    }


def mobility(machine: Machine) -> int:
    """Planar Gruebler count 3·bodies − 2·(revolute + prismatic), cylinder parts counted."""
    n_cyl = len(machine.cylinders)
    n_bodies = len(machine.bodies) + 2 * n_cyl
    n_pairs = len(machine.joints) + 2 * n_cyl + n_cyl
    return 3 * n_bodies - 2 * n_pairs


def check_machine(machine: Machine, file: str) -> list[Issue]:
    """Every naming, connectivity and mobility problem of ``machine``."""
    issues: list[Issue] = []

    def add(issue: Issue | None) -> None:
        if issue is not None:
            issues.append(issue)

    edges: list[tuple[str, str]] = []
    for jname, joint in machine.joints.items():
        for k, ref in enumerate(joint.between):
            add(_point_issue(machine, ref, file, f"joints.{jname}.between[{k}]"))
        a, b = (ref.split(".")[0] for ref in joint.between)
        if a == b:
            issues.append(Issue(file, f"joints.{jname}", f"joins body '{a}' to itself"))
        if a == GROUND:
            issues.append(
                Issue(file, f"joints.{jname}.between", "the first body must be a moving body")
            )
        edges.append((a, b))
    for cname, cyl in machine.cylinders.items():
        for field in ("barrel_end", "rod_end"):
            add(_point_issue(machine, getattr(cyl, field), file, f"cylinders.{cname}.{field}"))
        a, b = cyl.barrel_end.split(".")[0], cyl.rod_end.split(".")[0]
        if a == b:
            issues.append(Issue(file, f"cylinders.{cname}", f"both ends on body '{a}'"))
        edges.append((a, b))

    seen: dict[str, str] = {}
    for jname in machine.joints:
        seen[jname] = f"joints.{jname}"
    for cname, names in cylinder_joint_names(machine).items():
        for field, jname in zip(("barrel_joint", "rod_joint"), names, strict=True):
            if jname in seen:
                issues.append(
                    Issue(file, f"cylinders.{cname}.{field}", f"'{jname}' names {seen[jname]} too")
                )
            seen[jname] = f"cylinders.{cname}.{field}"
    for cname in machine.cylinders:
        for part in (cname, f"{cname}_barrel", f"{cname}_rod"):
            if part in machine.bodies:
                issues.append(
                    Issue(file, f"cylinders.{cname}", f"its part '{part}' has the name of a body")
                )

    # connectivity: every moving body must reach ground through joints and cylinders
    reached = {GROUND}
    grew = True
    while grew:
        grew = False
        for a, b in edges:
            if (a in reached) != (b in reached):
                reached |= {a, b}
                grew = True
    for bname in machine.bodies:
        if bname not in reached:
            issues.append(Issue(file, f"bodies.{bname}", "is not connected to ground"))

    dof = mobility(machine)
    if dof != len(machine.cylinders):
        issues.append(
            Issue(
                file,
                "joints",
                f"mobility (Gruebler) is {dof} but there are {len(machine.cylinders)} cylinders; "
                "the cylinder lengths must be the only independent coordinates",
            )
        )

    tool = machine.tool
    if tool is not None:
        if tool.body not in machine.bodies:
            issues.append(
                Issue(
                    file,
                    "tool.body",
                    f"unknown body '{tool.body}'{_suggest(tool.body, list(machine.bodies))}",
                )
            )
        else:
            pts = list(machine.bodies[tool.body].points)
            for field in ("cutting_edge", "payload_centre"):
                name = getattr(tool, field)
                if name not in pts:
                    issues.append(
                        Issue(
                            file,
                            f"tool.{field}",
                            f"unknown point '{name}' of '{tool.body}'{_suggest(name, pts)}",
                        )
                    )
        if tool.hinge_joint not in seen:
            issues.append(
                Issue(
                    file,
                    "tool.hinge_joint",
                    f"unknown joint '{tool.hinge_joint}'{_suggest(tool.hinge_joint, list(seen))}",
                )
            )
        for field in ("lift_cylinder", "tilt_cylinder"):
            name = getattr(tool, field)
            if name is not None and name not in machine.cylinders:
                cyls = list(machine.cylinders)
                issues.append(
                    Issue(file, f"tool.{field}", f"unknown cylinder '{name}'{_suggest(name, cyls)}")
                )
    return issues
