"""FEA hand-off text: a part's load cases as Ansys APDL, Abaqus keywords, Nastran bulk data or
CSV. Pure (load cases in, text out); conventions in docs/fea_export.md.

Every pin (and applied-load point) is one reference node at its location in the part frame: a
pilot node in APDL, a one-node set in Abaqus, a GRID in Nastran. The loads go on that node
only; the user ties it to the pin's bore (RBE3/RBE2, a distributing or kinematic coupling, a
rigid region), which also gives it the rotational degree of freedom a moment needs. Inertia
relief: APDL ACEL/OMEGA/DOMEGA, Abaqus GRAV/ROTA/CENTRIF, Nastran GRAV/RFORCE — all about the
part frame's origin, so that a point p sees g − (a_O + α×p − ω²p). Each case names what
governs it (the extremes it holds, phase and mechanism, docs/results.md).
"""

from __future__ import annotations

import csv
import io
import math
import textwrap

from loadcalc.export.free_bodies import PartLoadCase
from loadcalc.export.nastran_cards import card16, comment

REFERENCE_NODE0 = 9001  # Abaqus and Nastran reference nodes: 9001, 9002, … in pin order
MASS_CENTRE_GRID = 9000  # the skeleton's mass-centre grid (CONM2)

CSV_COLUMNS = (
    "load_case",
    "title",
    "case",
    "time [s]",
    "phase",
    "mechanism",
    "point",
    "x [m]",
    "y [m]",
    "fx [N]",
    "fy [N]",
    "mz [N*m]",
    "gx [m/s^2]",
    "gy [m/s^2]",
    "ax_origin [m/s^2]",
    "ay_origin [m/s^2]",
    "omega [rad/s]",
    "alpha [rad/s^2]",
    "mass [kg]",
    "inertia [kg*m^2]",
    "xc [m]",
    "yc [m]",
)
"""One schema: a row per point load of a case; the case's inertia-relief data and the part's
mass properties repeated on each of its rows, each in its own column with its unit."""
CSV_LATERAL_COLUMNS = (
    "fs [N]",
    "mx [N*m]",
    "my [N*m]",
    "as_cm [m/s^2]",
    "hx [N*m]",
    "hy [N*m]",
)
"""Appended when a case carries loads across the working plane (a run that swings,
docs/swing.md): each point's lateral force (+ to the left, −z) and couple about the part
frame's x and y; the mass centre's lateral acceleration and the x, y rate of angular
momentum."""


def _across(cases: list[PartLoadCase]) -> bool:
    """Whether any case carries loads across the working plane."""
    return any(p.lateral or p.moment_xy != (0.0, 0.0) for lc in cases for p in lc.loads)


def _points(cases: list[PartLoadCase]) -> list[tuple[str, tuple[float, float]]]:
    seen: dict[str, tuple[float, float]] = {}
    for lc in cases:
        for p in lc.loads:
            seen.setdefault(p.name, p.point)
    return list(seen.items())


def _node_ids(cases: list[PartLoadCase]) -> dict[str, int]:
    return {name: REFERENCE_NODE0 + i for i, (name, _) in enumerate(_points(cases))}


def _body_accel(lc: PartLoadCase) -> tuple[float, float]:
    """Linear part of the body-force field per unit mass: g − a_O (part frame) [m/s²]."""
    return lc.gravity[0] - lc.accel_origin[0], lc.gravity[1] - lc.accel_origin[1]


def _describe(lc: PartLoadCase) -> str:
    return f"{lc.title}; case {lc.case}, t = {lc.time:.6g} s"


def to_csv(part: str, cases: list[PartLoadCase]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    across = _across(cases)
    w.writerow(CSV_COLUMNS + (CSV_LATERAL_COLUMNS if across else ()))
    for k, lc in enumerate(cases, 1):
        head = [k, lc.title, lc.case, repr(float(lc.time)), lc.phase, lc.mechanism]
        tail = [
            *lc.gravity,
            *lc.accel_origin,
            lc.omega,
            lc.alpha,
            lc.mass,
            lc.inertia,
            *lc.mass_centre,
        ]
        for p in lc.loads:  # every number as the shortest text that reads back exactly
            nums = [*p.point, *p.force, p.moment, *tail]
            if across:
                nums += [p.lateral, *p.moment_xy, lc.lateral_accel, *lc.spin_xy]
            w.writerow(head + [p.name] + [repr(float(v)) for v in nums])
    return buf.getvalue()


def to_apdl(part: str, cases: list[PartLoadCase]) -> str:
    out = [
        f"! loadcalc load cases of part '{part}' (N, m, s; part frame)",
        "! one pilot node per pin, numbered after the model's highest node: tie each to its",
        "! bore (CERIG, RBE3 or a contact pilot) so it has the ROTZ a moment needs; the loads",
        "! act on the pilot node only",
        "*GET,LC_NMAX,NODE,0,NUM,MAXD",
    ]
    for i, (name, (x, y)) in enumerate(_points(cases), 1):
        out += [f"PIN_{name} = LC_NMAX+{i}", f"N,PIN_{name},{x:.12g},{y:.12g},0"]
    for k, lc in enumerate(cases, 1):
        out += [f"! load case {k}: {_describe(lc)}", "FDELE,ALL,ALL"]
        for p in lc.loads:
            if p.force != (0.0, 0.0):
                out.append(f"F,PIN_{p.name},FX,{p.force[0]:.12e}")
                out.append(f"F,PIN_{p.name},FY,{p.force[1]:.12e}")
            if p.moment:
                out.append(f"F,PIN_{p.name},MZ,{p.moment:.12e}")
        bx, by = _body_accel(lc)
        out.append(f"ACEL,{-bx:.12e},{-by:.12e},0")  # ACEL is the frame's acceleration: −(g − a)
        out.append(f"OMEGA,0,0,{lc.omega:.12e}")
        out.append(f"DOMEGA,0,0,{lc.alpha:.12e}")
        out.append(f"LSWRITE,{k}")
    return "\n".join(out) + "\n"


def to_abaqus(part: str, cases: list[PartLoadCase]) -> str:
    nodes = _node_ids(cases)
    out = [
        f"** loadcalc load cases of part '{part}' (N, m, s; part frame)",
        "** model data: one reference node per pin, each the only node of its set PIN_<name>",
        "** (a *CLOAD on a set loads every node of it). Tie each to its bore, e.g.",
        "**   *COUPLING, REF NODE=PIN_<name>, SURFACE=<bore>  /  *DISTRIBUTING",
        "** which gives it the rotation (DOF 6) a moment needs. Element set PART: the part.",
    ]
    for name, (x, y) in _points(cases):
        out += [f"*NODE, NSET=PIN_{name}", f"{nodes[name]}, {x:.12g}, {y:.12g}, 0."]
    for k, lc in enumerate(cases, 1):
        out += [f"*STEP, NAME=LC{k}", f"** {_describe(lc)}", "*STATIC", "*CLOAD, OP=NEW"]
        for p in lc.loads:
            if p.force != (0.0, 0.0):
                out.append(f"PIN_{p.name}, 1, {p.force[0]:.12e}")
                out.append(f"PIN_{p.name}, 2, {p.force[1]:.12e}")
            if p.moment:
                out.append(f"PIN_{p.name}, 6, {p.moment:.12e}")
        bx, by = _body_accel(lc)
        mag = math.hypot(bx, by)
        out.append("*DLOAD, OP=NEW")
        out.append(f"PART, GRAV, {mag:.12e}, {bx / mag:.12e}, {by / mag:.12e}, 0.")
        out.append(f"PART, ROTA, {lc.alpha:.12e}, 0., 0., 0., 0., 0., 1.")
        out.append(f"PART, CENTRIF, {lc.omega**2:.12e}, 0., 0., 0., 0., 0., 1.")
        out.append("*END STEP")
    return "\n".join(out) + "\n"


def nastran_bulk(part: str, cases: list[PartLoadCase], *, grids: bool) -> list[str]:
    """The load cards of every case (LOAD 100·k combining FORCE/MOMENT 100·k+1, GRAV 100·k+2
    and RFORCE 100·k+3), and the reference GRIDs when ``grids``."""
    nodes = _node_ids(cases)
    out = comment(f"reference grids (pins and load points of part '{part}'), part frame [m]:")
    for name, (x, y) in _points(cases):
        out += comment(f"{nodes[name]} = {name} at {x:.12g}, {y:.12g}")
        if grids:
            out.append(card16("GRID", nodes[name], None, x, y, 0.0, None, "345"))
    two_pi = 2.0 * math.pi
    for k, lc in enumerate(cases, 1):
        sid = 100 * k
        out += comment(f"load case {k} (SUBCASE {k}, LOAD = {sid}): {_describe(lc)}")
        out.append(card16("LOAD", sid, 1.0, 1.0, sid + 1, 1.0, sid + 2, 1.0, sid + 3))
        for p in lc.loads:  # across the plane (a run that swings): z = −(+ to the left)
            if p.force != (0.0, 0.0) or p.lateral:
                force = (*p.force, -p.lateral if p.lateral else 0.0)
                out.append(card16("FORCE", sid + 1, nodes[p.name], 0, 1.0, *force))
            if p.moment or p.moment_xy != (0.0, 0.0):
                moment = (*p.moment_xy, p.moment)
                out.append(card16("MOMENT", sid + 1, nodes[p.name], 0, 1.0, *moment))
        bx, by = _body_accel(lc)
        mag = math.hypot(bx, by)
        out.append(card16("GRAV", sid + 2, 0, mag, bx / mag, by / mag, 0.0))
        # A = ω/2π [rev/s] and RACC = α/2π [rev/s²] about z through the origin (G = 0)
        out.append(
            card16("RFORCE", sid + 3, 0, 0, lc.omega / two_pi, 0.0, 0.0, 1.0, 1, lc.alpha / two_pi)
        )
    return out


def to_nastran(part: str, cases: list[PartLoadCase]) -> str:
    """Bulk data to INCLUDE in the part's deck: the load cards, reference grids named in
    comments (map them to the pins' RBE2/RBE3 grids); large-field fixed format."""
    head = comment(
        f"loadcalc load cases of part '{part}' (N, m, s; part frame); bulk data to "
        "include; case control: SUBCASE k with LOAD = 100*k for load case k"
    )
    return "\n".join(head + nastran_bulk(part, cases, grids=False)) + "\n"


def to_nastran_deck(part: str, cases: list[PartLoadCase]) -> str:
    """A complete SOL 101 deck: executive and case control (one SUBCASE per load case; inertia
    relief PARAM,INREL,-1 with SUPORT of the in-plane rigid-body freedoms 1, 2, 6 at the mass
    centre: the loads balance, so its accelerations come out ≈ 0), the reference GRIDs (planar:
    3, 4, 5 held by PS), a stick model standing in for the part (CONM2 with its mass and
    inertia at the mass centre, stiff massless CBARs from there to each reference grid), and the
    load cards. Replace the stick model by the part's mesh, tying the reference grids to the
    bores."""
    lc0 = cases[0]
    out = comment(
        f"loadcalc: SOL 101 deck of part '{part}' (N, m, s; part frame), {len(cases)} load cases"
    )
    out += [
        "SOL 101",
        "CEND",
        f"TITLE = loadcalc load cases of part {part}",
        "ECHO = NONE",
        "DISPLACEMENT = ALL",
        "SPCFORCES = ALL",
        "FORCE = ALL",
    ]
    for k, lc in enumerate(cases, 1):
        governs = ", ".join(g.removeprefix("joint.") for g in lc.governs) or lc.label
        why = ": ".join(x for x in (lc.phase, lc.mechanism) if x)
        out += comment(f"load case {k}: {_describe(lc)}")
        out += [f"SUBCASE {k}", "  LABEL = " + textwrap.shorten(governs, 62, placeholder=" ...")]
        out += ["  SUBTITLE = " + textwrap.shorten(why, 59, placeholder=" ...")] if why else []
        out += [f"  LOAD = {100 * k}"]
    if _across(cases):
        out += comment(
            "WARNING: these cases carry loads across the working plane (FORCE z, MOMENT x, y); "
            "the stick model below is planar (PS 345) and its constraints take them: run them "
            "on the part's 3D mesh with inertia relief of all six freedoms (docs/swing.md)"
        )
    out += ["BEGIN BULK", card16("PARAM", "INREL", -1)]
    props = {(lc.mass, lc.inertia, lc.mass_centre) for lc in cases}
    if len(props) > 1:
        out += comment(
            f"WARNING: the cases hold {len(props)} mass properties; the stick model "
            "has the first case's"
        )
    out += nastran_bulk(part, cases, grids=True)
    out += [
        *comment(
            "stick model standing in for the part: replace by the mesh (INCLUDE) and tie "
            "the reference grids to the bores with RBE3/RBE2"
        ),
        card16("GRID", MASS_CENTRE_GRID, None, *lc0.mass_centre, 0.0, None, "345"),
        card16(
            "CONM2",
            1,
            MASS_CENTRE_GRID,
            0,
            lc0.mass,
            0.0,
            0.0,
            0.0,
            None,
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            lc0.inertia,
        ),
        card16("SUPORT", MASS_CENTRE_GRID, "126"),
        card16("MAT1", 1, 2.1e11, None, 0.3),  # massless: the part's mass is the CONM2
        card16("PBAR", 1, 1, 0.01, 1e-4, 1e-4, 1e-4, 0.0),
    ]
    for i, (_, node) in enumerate(sorted(_node_ids(cases).items(), key=lambda t: t[1]), 1):
        out.append(card16("CBAR", i, 1, MASS_CENTRE_GRID, node, 0.0, 0.0, 1.0))
    out.append("ENDDATA")
    return "\n".join(out) + "\n"


WRITERS = {
    "csv": to_csv,
    "ansys": to_apdl,
    "abaqus": to_abaqus,
    "nastran": to_nastran,
    "nastran-deck": to_nastran_deck,
}
SUFFIXES = {
    "csv": ".csv",
    "ansys": ".mac",
    "abaqus": ".inp",
    "nastran": ".bdf",
    "nastran-deck": ".dat",
}  # default -o
