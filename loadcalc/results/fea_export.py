"""FEA hand-off text: a part's load cases as Ansys APDL, Abaqus keywords, Nastran bulk data or
CSV. Pure (load cases in, text out); conventions in docs/fea_export.md.

Pins are named nodes: ``PIN_<name>`` (APDL parameters set from NODE(x, y, 0), Abaqus node sets
the user defines), Nastran grid points 9001, 9002, … in the order of the pin map printed at the
top. Inertia relief: APDL ACEL/OMEGA/DOMEGA, Abaqus GRAV/ROTA/CENTRIF, Nastran GRAV/RFORCE —
all about the part frame's origin, so that a point p sees g − (a_O + α×p − ω²p). Each case's
comment names what governs it (phase and mechanism, docs/results.md); the CSV has them as
its last two columns.
"""

from __future__ import annotations

import math

from loadcalc.results.loadcases import PartLoadCase

NASTRAN_GRID0 = 9001


def _pins(cases: list[PartLoadCase]) -> list[tuple[str, tuple[float, float]]]:
    seen: dict[str, tuple[float, float]] = {}
    for lc in cases:
        for p in lc.loads:
            seen.setdefault(p.name, p.point)
    return list(seen.items())


def _governed(lc: PartLoadCase) -> str:
    """'governed by <mechanism> (<phase>)', or '' for a row without a mechanism."""
    if not lc.mechanism:
        return ""
    return f"governed by {lc.mechanism}" + (f" ({lc.phase})" if lc.phase else "")


def _body_accel(lc: PartLoadCase) -> tuple[float, float]:
    """Linear part of the body-force field per unit mass: g − a_O (part frame) [m/s²]."""
    return lc.gravity[0] - lc.accel_origin[0], lc.gravity[1] - lc.accel_origin[1]


def to_csv(part: str, cases: list[PartLoadCase]) -> str:
    lines = ["load_case,label,case,time [s],point,x [m],y [m],fx [N],fy [N],mz [N*m],phase,"
             "mechanism"]  # fmt: skip
    for k, lc in enumerate(cases, 1):
        head, tail = f"{k},{lc.label},{lc.case},{lc.time:.6g}", f",{lc.phase},{lc.mechanism}"
        for p in lc.loads:
            lines.append(
                f"{head},{p.name},{p.point[0]:.9g},{p.point[1]:.9g},{p.force[0]:.9e},"
                f"{p.force[1]:.9e},{p.moment:.9e}{tail}"
            )
        ax, ay = lc.accel_origin
        lines.append(f"{head},ACCEL_ORIGIN,0,0,{ax:.9e},{ay:.9e},0{tail}")
        lines.append(f"{head},GRAVITY,0,0,{lc.gravity[0]:.9e},{lc.gravity[1]:.9e},0{tail}")
        lines.append(f"{head},OMEGA_ALPHA,0,0,{lc.omega:.9e},{lc.alpha:.9e},0{tail}")
    return "\n".join(lines) + "\n"


def to_apdl(part: str, cases: list[PartLoadCase]) -> str:
    out = [
        f"! loadcalc load cases of part '{part}' (N, m, s; part frame)",
        "! pin nodes: nearest node to each pin location (edit if the pin is a pilot node)",
    ]
    for name, (x, y) in _pins(cases):
        out.append(f"PIN_{name} = NODE({x:.9g},{y:.9g},0)")
    for k, lc in enumerate(cases, 1):
        out.append(f"! load case {k}: {lc.label}, case {lc.case}, t = {lc.time:.6g} s")
        out += [f"! {_governed(lc)}"] if lc.mechanism else []
        out.append("FDELE,ALL,ALL")
        for p in lc.loads:
            if p.force != (0.0, 0.0):
                out.append(f"F,PIN_{p.name},FX,{p.force[0]:.9e}")
                out.append(f"F,PIN_{p.name},FY,{p.force[1]:.9e}")
            if p.moment:
                out.append(f"F,PIN_{p.name},MZ,{p.moment:.9e}")
        bx, by = _body_accel(lc)
        out.append(f"ACEL,{-bx:.9e},{-by:.9e},0")  # ACEL is the frame's acceleration: −(g − a)
        out.append(f"OMEGA,0,0,{lc.omega:.9e}")
        out.append(f"DOMEGA,0,0,{lc.alpha:.9e}")
        out.append(f"LSWRITE,{k}")
    return "\n".join(out) + "\n"


def to_abaqus(part: str, cases: list[PartLoadCase]) -> str:
    out = [
        f"** loadcalc load cases of part '{part}' (N, m, s; part frame)",
        "** define node sets PIN_<name> at these pin locations and the element set PART:",
    ]
    for name, (x, y) in _pins(cases):
        out.append(f"** PIN_{name}: {x:.9g}, {y:.9g}")
    for k, lc in enumerate(cases, 1):
        out += [f"*STEP, NAME=LC{k}", f"** {lc.label}, case {lc.case}, t = {lc.time:.6g} s"]
        out += [f"** {_governed(lc)}"] if lc.mechanism else []
        out += ["*STATIC", "*CLOAD, OP=NEW"]
        for p in lc.loads:
            if p.force != (0.0, 0.0):
                out.append(f"PIN_{p.name}, 1, {p.force[0]:.9e}")
                out.append(f"PIN_{p.name}, 2, {p.force[1]:.9e}")
            if p.moment:
                out.append(f"PIN_{p.name}, 6, {p.moment:.9e}")
        bx, by = _body_accel(lc)
        mag = math.hypot(bx, by)
        out.append("*DLOAD, OP=NEW")
        out.append(f"PART, GRAV, {mag:.9e}, {bx / mag:.9e}, {by / mag:.9e}, 0.")
        out.append(f"PART, ROTA, {lc.alpha:.9e}, 0., 0., 0., 0., 0., 1.")
        out.append(f"PART, CENTRIF, {lc.omega**2:.9e}, 0., 0., 0., 0., 0., 1.")
        out.append("*END STEP")
    return "\n".join(out) + "\n"


def to_nastran(part: str, cases: list[PartLoadCase]) -> str:
    pins = _pins(cases)
    grid = {name: NASTRAN_GRID0 + i for i, (name, _) in enumerate(pins)}
    out = [f"$ loadcalc load cases of part '{part}' (N, m, s; part frame); free-field bulk data",
           "$ pin grid points (replace by the model's pin or RBE2 master grids):"]  # fmt: skip
    for name, (x, y) in pins:
        out.append(f"$ {grid[name]} = PIN_{name} at {x:.9g}, {y:.9g}")
    out.append("$ case control: one SUBCASE per load case, LOAD = 100·k")
    for k, lc in enumerate(cases, 1):
        sid = 100 * k
        out.append(
            f"$ SUBCASE {k}: LOAD = {sid}  ({lc.label}, case {lc.case}, t = {lc.time:.6g} s)"
        )
        out += [f"$   {_governed(lc)}"] if lc.mechanism else []
        out.append(f"LOAD,{sid},1.0,1.0,{sid + 1},1.0,{sid + 2},1.0,{sid + 3}")
        for p in lc.loads:
            if p.force != (0.0, 0.0):
                out.append(
                    f"FORCE,{sid + 1},{grid[p.name]},0,1.0,{p.force[0]:.9e},{p.force[1]:.9e},0.0"
                )
            if p.moment:
                out.append(f"MOMENT,{sid + 1},{grid[p.name]},0,1.0,0.0,0.0,{p.moment:.9e}")
        bx, by = _body_accel(lc)
        mag = math.hypot(bx, by)
        out.append(f"GRAV,{sid + 2},0,{mag:.9e},{bx / mag:.9e},{by / mag:.9e},0.0")
        two_pi = 2.0 * math.pi
        out.append(
            f"RFORCE,{sid + 3},0,0,{lc.omega / two_pi:.9e},0.0,0.0,1.0,1,{lc.alpha / two_pi:.9e}"
        )
    return "\n".join(out) + "\n"


WRITERS = {"csv": to_csv, "ansys": to_apdl, "abaqus": to_abaqus, "nastran": to_nastran}
SUFFIXES = {"csv": ".csv", "ansys": ".mac", "abaqus": ".inp", "nastran": ".bdf"}  # default -o
