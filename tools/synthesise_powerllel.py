"""Synthesis of the shipped Powerllel loader's tilt linkage (configs/machines/powerllel_loader.yaml)
so that tilt-cylinder EXTENSION rolls the bucket back, as in Worley & La Saponara 2008 ([W]:
breakout on the piston side, rollback ends "when the tilt cylinder reaches full extension").

Kept: the topology and every name; the boom with its pivot J1, the lift cylinder J3–J5 and the
hinge J12 (hinge 0.55 → 4.09 m); the bucket's shape (J12, lip P3, payload centre, the floor
29.8° above the hinge→lip line, so `edge_angle_deg` stays −23°). Searched: the tilt side J2,
J4, J7, J8, J6 and the guide four-bar J9, J10, J11 (design-pose ground coordinates).

With the boom angle θ (from the lift length) and the bucket's rotation relative to the boom φ
as coordinates the linkage is a chain of circle intersections: bucket → J10 → J9 (guide link
about J11) → bucket link → J6 → J7 (Y-link about J4) → bellcrank → J8; the tilt length is
|J8 − J2|. Over every lift and the bucket rotations between the stops (8° beyond each) a
candidate must have tilt length rising with φ (extension rolls back) and is scored on
  - the dig pose (lift 1.75 m: hinge 0.71 m, floor level, lip 5 cm above grade): the tilt's
    breakout advantage (vertical force at the lip per unit tilt force) ≈ 0.30, ≈ 150 kN at
    24.8 MPa on the 160 mm piston, and at least 0.11 m of tilt stroke for the first 18° of
    roll back (the bucket must not curl faster than the dig operator's template, written for
    the earlier machine, can fill it: the Table 1 cycle then fills to its volume limit);
  - a parallel-lift tendency: at a fixed tilt length the bucket counter-rotates relative to
    the boom by 0.4 × the boom's rotation (the earlier layout: ≈ 0.1); this keeps the rake
    during filling, where the boom rises;
  - the strokes: the roll-back stop 40° beyond the dig pose and the dump stop at 48° below
    horizontal (hinge→lip) at full lift; the roll-back stop reached at least 6 mm before full
    extension from the ground up to the bucket-cycle lift (1.95 m), the dump stop at least
    6 mm before full retraction from there to full lift (both at that lift), about 1.5 cm
    left at the dig pose and at full lift if the parallel tendency allows; L_max/L_min
    1.5–1.75 (stroke 50–75 % of the closed length) and a closed length of 0.9–1.8 m;
  - transmission: the guide link–bucket link angle at J9 and the Y-link–bellcrank angle at J7
    at least 30° from a toggle, dL/dφ ≥ 0.12 m/rad; in the last stage also loadcalc's
    cond(∂Φ/∂q_dep) on the 9 × 9 stroke grid above 30;
  - pins in plausible regions (front frame outside the boom's swept sector, linkage, bucket,
    boom, nothing swinging behind x = −0.9 m) and plausible link lengths.
The search is staged (bucket four-bar, then Y-link, then the tilt cylinder's two pins by
vectorised sampling) and ends with a (1+1) evolution strategy over all 16 coordinates. The
result is then checked with loadcalc's own kinematics on the machine file's data with the new
pins: assembly over the 9 × 9 stroke grid, cond(∂Φ/∂q_dep) and toggles (`check_workspace`),
hinge heights, bucket angles and mechanical advantage (`workspace`, virtual work).

    .venv/bin/python tools/synthesise_powerllel.py [--seed 4] [--steps 6000] [--out FILE.yaml]
    .venv/bin/python tools/synthesise_powerllel.py --check-only

prints the pins, the moved bodies' masses, inertias and mass centres (centroids of their pins;
masses scaled with the links' lengths), the strokes, stop angles and pads, and the criteria
(about 75 s; the shipped file holds the result of the defaults, its comments written by hand).
--ma, --fill and --parallel change those three targets; --check-only prints the criteria of
the machine file as it is.
"""

from __future__ import annotations

import argparse
import copy
import functools
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MACHINE = ROOT / "configs" / "machines" / "powerllel_loader.yaml"

# fixed: boom pivot, lift cylinder pins, hinge, lip (design-pose ground coordinates [m])
J1 = np.array([0.0000, 2.4800])
J3 = np.array([0.2560, 0.1760])
J5 = np.array([1.2800, 1.5840])
J12 = np.array([3.4560, 0.6880])
P3 = np.array([4.2522, -0.3589])
LIFT = (1.6768, 3.0208)  # lift stroke [m]
LIFT_DIG = 1.75  # dig pose: hinge 0.71 m; floor level → lip ≈ 5 cm above grade
LIFT_BUCKET_CYCLE = 1.95  # configs/runs/bucket_cycle.yaml
EDGE_ANGLE = -23.0  # floor inclination at the lip in the bucket frame [deg] (bucket kept)
ROLLBACK_FROM_DIG = 40.0  # roll back from the dig pose to the roll-back stop [deg]
DUMP_AT_TOP = -48.0  # hinge→lip angle at the dump stop at full lift [deg]
PISTON_FORCE = 24.8e6 * math.pi * 0.160**2 / 4  # tilt piston side at relief [N]
MA_TARGET = 0.30  # breakout advantage at the dig pose [-]: 150 kN
FILL_ROLL = 18.0  # the bucket rolls back about this much while filling (Table 1 cycle) [deg]
FILL_STROKE = 0.11  # tilt stroke over FILL_ROLL from the dig pose at least [m]
PARALLEL = 0.4  # parallel-lift tendency −dφ/dθ at a fixed tilt length [-]
MU_MIN = 30.0  # transmission angles at J9 and J7 at least this far from a toggle [deg]
COND_TARGET = 30.0  # cond(∂Φ/∂q_dep) above this is penalised (validate's limit: 200)
MARGIN = 0.006  # the stops are reached at least this much before the cylinder's end [m]
BOOM_SECTOR = (-60.0, 40.0)  # directions from J1 the boom sweeps (with its depth) [deg]
SWEPT_X_MIN = -0.9  # the moving pins stay in front of this (front frame, cab behind) [m]
PAD_RADIUS = 0.45  # stop pads from J12 [m]
PAD_OFFSET = 26.0  # pads meet the boom's upper/lower face, this far off its centre line [deg]

FREE = ("J2", "J4", "J7", "J8", "J6", "J9", "J10", "J11")
BOX = {  # plausible regions (x_lo, x_hi, y_lo, y_hi) at the design pose [m]
    "J2": (-1.0, 0.6, 0.9, 3.2),  # front frame
    "J4": (-1.0, 0.6, 0.9, 3.2),  # front frame
    "J7": (-1.0, 1.8, 1.4, 3.8),
    "J8": (-1.0, 1.8, 1.4, 3.8),
    "J6": (-0.5, 2.0, 1.4, 3.6),
    "J9": (2.4, 3.8, 0.9, 2.0),
    "J10": (3.3, 4.2, 0.9, 1.8),  # on the bucket's back, above the hinge
    "J11": (2.2, 3.3, 0.8, 1.6),  # on the boom
}
LINKS = (  # (pin, pin, shortest, longest) [m]
    ("J7", "J4", 0.5, 1.6),  # Y-link
    ("J7", "J6", 0.3, 1.4),  # bellcrank sides
    ("J7", "J8", 0.3, 1.4),
    ("J6", "J8", 0.3, 1.4),
    ("J9", "J11", 0.4, 1.0),  # guide link
    ("J10", "J12", 0.45, 0.9),  # bucket crank
    ("J2", "J4", 0.3, 3.0),  # ground pins apart
    ("J2", "J1", 0.3, 3.0),
    ("J4", "J1", 0.3, 3.0),
)


def rot(a):
    """Rotation matrices for angles a (any shape) → (..., 2, 2)."""
    c, s = np.cos(a), np.sin(a)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def apply(r, v):
    return np.einsum("...ij,...j->...i", r, v)


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def angle(v):
    return np.arctan2(v[..., 1], v[..., 0])


def meet(p, rp, q, rq, side):
    """Intersection of the circles (p, rp) and (q, rq) on ``side`` (+1: left of p→q), how far
    it is from not existing (h²/(rp·rq), > 0 if it exists) and the angle between the two radii
    there [rad] (0 or π: a toggle)."""
    d = q - p
    dd = np.linalg.norm(d, axis=-1)
    a = (rp**2 - rq**2 + dd**2) / (2 * dd)
    h2 = rp**2 - a**2
    h = np.sqrt(np.maximum(h2, 0.0))
    e = d / dd[..., None]
    x = p + a[..., None] * e + (side * h)[..., None] * np.stack([-e[..., 1], e[..., 0]], -1)
    u, w = p - x, q - x
    ang = np.arccos(np.clip((u * w).sum(-1) / (rp * rq), -1, 1))
    return x, h2 / (rp * rq), ang


def boom_angle(lift):
    """Boom rotation from the design pose at lift length(s) ``lift`` [rad] (law of cosines in
    the triangle J1–J3–J5; extension turns J5 away from J3, counter-clockwise)."""
    r1, r3 = np.linalg.norm(J5 - J1), np.linalg.norm(J3 - J1)
    gamma = np.arccos((r1**2 + r3**2 - np.asarray(lift, float) ** 2) / (2 * r1 * r3))
    return gamma - math.acos((r1**2 + r3**2 - np.sum((J5 - J3) ** 2)) / (2 * r1 * r3))


LIFTS = np.concatenate([[LIFT_DIG, LIFT_BUCKET_CYCLE], np.linspace(*LIFT, 9)])  # dig first,
THETA = boom_angle(LIFTS)  # full lift last
HINGE_LIP0 = math.atan2(*(P3 - J12)[::-1])  # hinge→lip angle at the design pose [rad]
PHI_DIG = math.radians(-EDGE_ANGLE) - THETA[0]  # floor level at the dig lift
PHI_STOP = PHI_DIG + math.radians(ROLLBACK_FROM_DIG)
PHI_FILL = PHI_DIG + math.radians(FILL_ROLL)
PHI_DUMP = math.radians(DUMP_AT_TOP) - HINGE_LIP0 - THETA[-1]
PHI = np.linspace(PHI_DUMP - math.radians(8), PHI_STOP + math.radians(8), 128)
EDGE_X = apply(rot(THETA[0] + PHI_DIG), P3 - J12)[0]  # lip ahead of the hinge, dig pose [m]


def bucket_side(p):
    """J6 (lift × φ × 2) and the guide four-bar's existence margin and angle at J9."""
    th = THETA[:, None] + 0 * PHI
    rb = rot(th)
    j12 = J1 + apply(rb, J12 - J1)
    j11 = J1 + apply(rb, p["J11"] - J1)
    j10 = j12 + apply(rot(th + PHI), p["J10"] - J12)
    side = np.sign(cross(p["J10"] - p["J11"], p["J9"] - p["J11"]))
    r9, r10 = np.linalg.norm(p["J9"] - p["J11"]), np.linalg.norm(p["J9"] - p["J10"])
    j9, m9, a9 = meet(j11, r9, j10, r10, side)
    turn = angle(j10 - j9) - angle(p["J10"] - p["J9"])
    return j9 + apply(rot(turn), p["J6"] - p["J9"]), m9, a9


def bellcrank(p, j6):
    """Bellcrank rotation from the design pose (lift × φ), the Y-link dyad's existence margin
    and angle at J7, and J7 (lift × φ × 2)."""
    side = np.sign(cross(p["J6"] - p["J4"], p["J7"] - p["J4"]))
    r4, r6 = np.linalg.norm(p["J7"] - p["J4"]), np.linalg.norm(p["J7"] - p["J6"])
    j7, m7, a7 = meet(p["J4"] + 0 * j6, r4, j6, r6, side)
    return angle(j7 - j6) - angle(p["J7"] - p["J6"]), m7, a7, j7


def tilt_lengths(p, j6, turn, j8, j2):
    """Tilt lengths (n × lift × φ) for n candidate pairs of J8 (n × 2) and J2 (n × 2), and how
    far J8 goes behind SWEPT_X_MIN (n)."""
    arm = j8 - p["J6"]  # J8 from J6 in the bellcrank at the design pose
    ends = j6[None] + np.einsum("lfij,nj->nlfi", rot(turn), arm)
    behind = np.maximum(SWEPT_X_MIN - ends[..., 0], 0).max(axis=(1, 2))
    return np.linalg.norm(ends - j2[:, None, None, :], axis=-1), behind


def at(values, phi):
    """values(..., φ) interpolated at one φ on the PHI grid."""
    s = (phi - PHI[0]) / (PHI[1] - PHI[0])
    i = int(s)
    return values[..., i] * (i + 1 - s) + values[..., i + 1] * (s - i)


def tilt_figures(length):
    """Strokes, stop margins and figures of merit of tilt lengths (n × lift × φ)."""
    slope = np.gradient(length, PHI, axis=-1)  # dL/dφ [m/rad]
    at_stop, at_dump = at(length, PHI_STOP), at(length, PHI_DUMP)
    low, high = LIFTS <= LIFT_BUCKET_CYCLE, LIFTS >= LIFT_BUCKET_CYCLE
    l_max = at_stop[:, low].max(-1) + MARGIN  # roll-back stop first from the ground to 1.95 m
    l_min = at_dump[:, high].min(-1) - MARGIN  # dump stop first from 1.95 m to full lift
    # parallel-lift tendency: the bucket's counter-rotation relative to the boom per boom
    # rotation at a fixed tilt length, -dφ/dθ = (dL/dθ)/(dL/dφ), mean over φ
    d_theta = (length[:, -1] - length[:, 2]) / (THETA[-1] - THETA[2])
    parallel = np.mean(d_theta / slope.mean(axis=1), axis=-1)
    outside = np.maximum(l_max[:, None] - length[..., -1], 0).sum(-1) + np.maximum(
        length[..., 0] - l_min[:, None], 0
    ).sum(-1)
    return {
        "slope_min": slope.min(axis=(1, 2)),
        "length_min": l_min,
        "length_max": l_max,
        "margin_rollback_dig": l_max - at_stop[:, 0],
        "margin_dump_top": at_dump[:, -1] - l_min,
        "ma": at(slope[:, 0], PHI_DIG) / EDGE_X,
        "fill_stroke": at(length[:, 0], PHI_FILL) - at(length[:, 0], PHI_DIG),
        "parallel": parallel,
        "outside": outside,  # stroke beyond the φ window at some lift [m]
    }


def tilt_penalty(f):
    """Penalty (n) of tilt figures: 0 when every target is met."""
    sq = np.square
    bad = f["slope_min"] <= 0.02  # tilt length not rising with roll back everywhere
    return np.where(
        bad,
        1e3 + 1e3 * np.maximum(0.02 - f["slope_min"], 0),
        sum(
            (
                sq((f["ma"] - MA_TARGET) / 0.02),
                sq(np.maximum(FILL_STROKE - f["fill_stroke"], 0) / 0.005),
                sq((f["parallel"] - PARALLEL) / 0.03),
                sq((f["margin_rollback_dig"] - 0.015) / 0.01),
                sq((f["margin_dump_top"] - 0.015) / 0.01),
                sq(np.maximum(f["length_max"] / f["length_min"] - 1.75, 0) / 0.02),
                sq(np.maximum(1.5 - f["length_max"] / f["length_min"], 0) / 0.02),
                sq(np.maximum(0.9 - f["length_min"], 0) / 0.05),
                sq(np.maximum(f["length_min"] - 1.8, 0) / 0.05),
                sq(np.maximum(0.12 - f["slope_min"], 0) / 0.02),
                sq(f["outside"] / 0.005),
            )
        ),
    )


def toggle_penalty(m, a):
    """Penalty of a dyad: missing somewhere (large) or its angle closer than MU_MIN to 0 or π."""
    if np.any(m <= 0):
        return 1e4 * (1 + np.mean(np.maximum(-m, 0)))
    mu = min(a.min(), (np.pi - a).min())
    return (max(0.0, math.radians(MU_MIN) - mu) / math.radians(5)) ** 2


def place_penalty(p, names):
    """Pins outside their boxes, links outside their lengths."""
    out = 0.0
    for k in names:
        x0, x1, y0, y1 = BOX[k]
        out += sum(
            (max(0.0, e) / 0.05) ** 2
            for e in (x0 - p[k][0], p[k][0] - x1, y0 - p[k][1], p[k][1] - y1)
        )
    fixed = {"J1": J1, "J12": J12}
    for a, b, lo, hi in LINKS:
        if a in names and (b in names or b in fixed):
            r = np.linalg.norm(p[a] - (p[b] if b in p else fixed[b]))
            out += (max(0.0, lo - r, r - hi) / 0.05) ** 2
    return out


def ground_penalty(p, names):
    """Ground pins must stay out of the boom's swept sector about J1."""
    out = 0.0
    for k in names:
        d = p[k] - J1
        a = math.degrees(math.atan2(d[1], d[0]))
        if np.hypot(*d) > 0.2 and BOOM_SECTOR[0] < a < BOOM_SECTOR[1]:
            out += (min(a - BOOM_SECTOR[0], BOOM_SECTOR[1] - a) / 5.0) ** 2
    return out


def swept_penalty(*points):
    """Moving pins (… × 2 over every pose) must stay in front of x = SWEPT_X_MIN."""
    return sum(
        float(np.sum(np.square(np.maximum(SWEPT_X_MIN - q[..., 0], 0) / 0.05))) for q in points
    )


def penalty(p):
    """Total penalty of pins ``p`` (0: every target met)."""
    j6, m9, a9 = bucket_side(p)
    turn, m7, a7, j7 = bellcrank(p, j6)
    j8 = j6 + apply(rot(turn), p["J8"] - p["J6"])
    f = tilt_figures(tilt_lengths(p, j6, turn, p["J8"][None], p["J2"][None])[0])
    return float(
        toggle_penalty(m9, a9)
        + toggle_penalty(m7, a7)
        + place_penalty(p, FREE)
        + ground_penalty(p, ("J2", "J4"))
        + swept_penalty(j6, j7, j8)
        + tilt_penalty(f)[0]
    )


def sample(rng, names, n):
    """n random points of each named pin inside its box: {name: (n × 2)}."""
    out = {}
    for k in names:
        x0, x1, y0, y1 = BOX[k]
        out[k] = np.column_stack([rng.uniform(x0, x1, n), rng.uniform(y0, y1, n)])
    return out


def search(rng, n_bucket=3000, n_ylink=300, n_tilt=3000, keep=12, steps=6000):
    """Best pins found (score, pins)."""
    # 1. guide four-bar and J6: exists and transmits over every lift and bucket rotation
    cands = sample(rng, ("J9", "J10", "J11", "J6"), n_bucket)
    scored = []
    for i in range(n_bucket):
        p = {k: v[i] for k, v in cands.items()}
        _, m9, a9 = bucket_side(p)
        score = toggle_penalty(m9, a9) + place_penalty(p, ("J9", "J10", "J11"))
        scored.append((score, -min(a9.min(), np.pi - a9.max()), i, p))
    bucket = [s[-1] for s in sorted(scored, key=lambda s: s[:3])[:keep]]
    # 2. the Y-link J4–J7 for each
    pairs = []
    for pb in bucket:
        j6, _, _ = bucket_side(pb)
        cands = sample(rng, ("J4", "J7"), n_ylink)
        scored = []
        for i in range(n_ylink):
            p = pb | {k: v[i] for k, v in cands.items()}
            _, m7, a7, j7 = bellcrank(p, j6)
            score = toggle_penalty(m7, a7) + place_penalty(p, ("J4", "J7", "J6"))
            score += ground_penalty(p, ("J4",)) + swept_penalty(j6, j7)
            scored.append((score, -min(a7.min(), np.pi - a7.max()), i, p))
        pairs += [s[-1] for s in sorted(scored, key=lambda s: s[:3])[:3]]
    # 3. the tilt cylinder's pins J8, J2, many at once
    best = []
    for pp in pairs:
        j6, _, _ = bucket_side(pp)
        turn, *_ = bellcrank(pp, j6)
        c = sample(rng, ("J8", "J2"), n_tilt)
        length, behind = tilt_lengths(pp, j6, turn, c["J8"], c["J2"])
        d = c["J2"] - J1
        sector = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
        clash = (sector > BOOM_SECTOR[0]) & (sector < BOOM_SECTOR[1])
        pen = tilt_penalty(tilt_figures(length)) + np.square(behind / 0.05) + 1e3 * clash
        i = int(np.argmin(pen))
        p = pp | {"J8": c["J8"][i], "J2": c["J2"][i]}
        best.append((penalty(p), p))
    best.sort(key=lambda s: s[0])
    # 4. (1+1) evolution strategy over all pins from the three best, then with loadcalc's
    #    conditioning of ∂Φ/∂q_dep over the stroke grid in the score
    results = [evolve(rng, p, f, penalty, steps, 0.02) for f, p in best[:3]]
    results = [evolve(rng, p, cost(p), cost, steps // 5, 0.005) for _, p in results]
    return min(results, key=lambda s: s[0])


def evolve(rng, p, f, score, steps, step):
    """(1+1) evolution strategy with the 1/5 success rule from pins ``p`` of score ``f``."""
    x = np.concatenate([p[k] for k in FREE])
    for _ in range(steps):
        y = x + step * rng.standard_normal(x.size)
        g = score(pins(y))
        if g < f:
            x, f, step = y, g, step * 1.5
        else:
            step = max(step * 0.9, 1e-4)
    return f, pins(x)


_compiled = []


def cost(p):
    """penalty + cond(∂Φ/∂q_dep) above COND_TARGET anywhere on loadcalc's 9 × 9 stroke grid."""
    from loadcalc.analysis.workspace import workspace
    from loadcalc.config.loader import machine_from_data
    from loadcalc.core.errors import LoadcalcError
    from loadcalc.numeric.model import NumericModel

    f = penalty(p)
    if f > 10:
        return f + 1e3
    try:
        machine = machine_from_data(machine_data(p), str(MACHINE))
        if not _compiled:
            _compiled.append(NumericModel(machine).compiled)
        cond = workspace(NumericModel(machine, compiled=_compiled[0]), n=9).condition.max()
    except LoadcalcError:
        return f + 1e3
    return f + (max(0.0, cond - COND_TARGET) / 2.0) ** 2


def pins(x):
    return {k: np.asarray(x[2 * i : 2 * i + 2], float) for i, k in enumerate(FREE)}


# ---- the result as machine data, checked with loadcalc's kinematics -------------------------
@functools.cache
def _base_data():
    from loadcalc.config.loader import read_yaml

    return read_yaml(MACHINE)


def machine_data(p):
    """The machine file's data with pins ``p``: the tilt strokes, the stop angles and pads, and
    the moved links' mass centres (centroids of their pins), masses and inertias (scaled from
    the file's: mass with length, inertia with mass × length²; the bellcrank's inertia with the
    sum of its sides squared; the tilt cylinder's parts with its closed length)."""
    base = _base_data()
    data = copy.deepcopy(base)
    for where in [data["ground"], *data["bodies"].values()]:
        for k in where["points"]:
            if k in p:
                where["points"][k] = [round(float(c), 4) for c in p[k]]
    for name, ends in (
        ("y_link", ("J4", "J7")),
        ("bucket_link", ("J6", "J10")),
        ("guide_link", ("J9", "J11")),
        ("bellcrank", None),
    ):
        body, old = data["bodies"][name], base["bodies"][name]
        pts = body["points"]
        body["mass_centre"] = [round(float(c), 4) for c in np.mean(list(pts.values()), axis=0)]
        if ends is None:  # the bellcrank: same plate, its sides changed
            sides = [
                np.subtract(pts[a], pts[b]) for a, b in (("J6", "J7"), ("J7", "J8"), ("J8", "J6"))
            ]
            sides0 = [
                np.subtract(old["points"][a], old["points"][b])
                for a, b in (("J6", "J7"), ("J7", "J8"), ("J8", "J6"))
            ]
            f_mass, f_inertia = (
                1.0,
                sum(np.sum(np.square(sides), 1)) / sum(np.sum(np.square(sides0), 1)),
            )
        else:
            f = math.dist(*(pts[k] for k in ends)) / math.dist(*(old["points"][k] for k in ends))
            f_mass, f_inertia = f, f**3
        body["mass"] = round(old["mass"] * f_mass / 5) * 5.0
        body["inertia"] = float(round(old["inertia"] * f_inertia))
    j6, _, _ = bucket_side(p)
    turn, *_ = bellcrank(p, j6)
    fig = tilt_figures(tilt_lengths(p, j6, turn, p["J8"][None], p["J2"][None])[0])
    tilt, old = data["cylinders"]["tilt"], base["cylinders"]["tilt"]
    tilt["length_min"] = round(float(fig["length_min"][0]), 4)
    tilt["length_max"] = round(float(fig["length_max"][0]), 4)
    f = tilt["length_min"] / old["length_min"]
    for part, share in (("barrel", 0.45), ("rod", 0.40)):  # mass centres from their pins
        tilt[part]["mass"] = round(old[part]["mass"] * f / 5) * 5.0
        tilt[part]["inertia"] = float(round(old[part]["inertia"] * f**3))
        tilt[part]["cg_distance"] = round(share * tilt["length_min"], 3)
    data["tool"]["tilt_rollback"] = "extend"
    boom_line = math.degrees(angle(J1 - J12))  # the boom's centre line seen from the hinge
    for name, contact, face in (
        ("rollback", PHI_STOP, -PAD_OFFSET),
        ("dump", PHI_DUMP, PAD_OFFSET),
    ):
        stop = data["stops"][name]
        stop["contact_angle_deg"] = round(math.degrees(contact), 1)
        a = math.radians(boom_line + face - stop["contact_angle_deg"])
        pad = J12 + PAD_RADIUS * np.array([math.cos(a), math.sin(a)])
        data["bodies"]["bucket"]["points"][stop["pad"]] = [round(float(c), 4) for c in pad]
    return data


def check(data):
    """Print the criteria, each from loadcalc's own kinematics; return the workspace problems."""
    from scipy.optimize import brentq

    from loadcalc.analysis.assembly import assemble_path
    from loadcalc.analysis.workspace import check_workspace, workspace
    from loadcalc.config.loader import machine_from_data
    from loadcalc.numeric.model import NumericModel

    model = NumericModel(machine_from_data(data, str(MACHINE)))
    m, topo, n = model.machine, model.topology, model.n_ind
    ib, im = n + topo.q_dep.index("th_bucket"), n + topo.q_dep.index("th_boom")
    il, it = list(m.cylinders).index("lift"), list(m.cylinders).index("tilt")
    lift, tilt = m.cylinders["lift"], m.cylinders["tilt"]
    hinge = topo.joints.index(topo.joint("J12"))

    def pose(l_lift, l_tilt):
        lengths = np.zeros(n)
        lengths[il], lengths[it] = l_lift, l_tilt
        return assemble_path(model, lengths[None])[0]

    def tilt_where(l_lift, value, target):
        lo, hi = tilt.length_min, tilt.length_max
        return brentq(lambda lt: value(pose(l_lift, lt)) - target, lo, hi, xtol=1e-6)

    def relative(q):  # bucket rotation relative to the boom from the design pose [deg]
        return math.degrees(q[ib] - q[im])

    def positions(q):
        kin = model.body_kinematics(q, 0 * q, 0 * q)
        return kin.joint_pos[hinge], kin.tool_pos[0]

    def hinge_lip(q):
        h, lip = positions(q)
        return math.degrees(math.atan2(lip[1] - h[1], lip[0] - h[0]))

    problems = check_workspace(model, n=9)
    ws = workspace(model, n=9)
    edge = m.tool.bucket.edge_angle_deg
    l_dig = tilt_where(LIFT_DIG, lambda q: math.degrees(q[ib]) + edge, 0.0)  # floor level
    q_dig = pose(LIFT_DIG, l_dig)
    e_tilt = np.zeros(n)
    e_tilt[it] = 1.0
    u = model.speeds(q_dig, e_tilt)
    v_lip = model.body_kinematics(q_dig, u, 0 * u).tool_vel[0]
    ma = 1.0 / abs(v_lip[1])  # as loadcalc.analysis.kinematics.workspace: virtual work
    stop_r = m.stops["rollback"].contact_angle_deg
    stop_d = m.stops["dump"].contact_angle_deg
    l_stop = tilt_where(LIFT_DIG, relative, stop_r)
    l_dump = tilt_where(lift.length_max, relative, stop_d)
    h_dig, lip_dig = positions(q_dig)
    roll_end = relative(pose(LIFT_DIG, tilt.length_max)) - relative(q_dig)
    print("loadcalc validate:", "ok" if not problems else "; ".join(problems))
    print(
        f"hinge J12 {ws.hinge_height.min():.3f} → {ws.hinge_height.max():.3f} m; "
        f"cond(∂Φ/∂q_dep) {ws.condition.min():.1f}–{ws.condition.max():.1f} on the 9 × 9 grid"
    )
    for name, c in (("lift", lift), ("tilt", tilt)):
        print(
            f"{name}: {c.length_min}–{c.length_max} m, stroke {c.length_max - c.length_min:.3f}"
            f" m, L_max/L_min {c.length_max / c.length_min:.2f}"
        )
    print(
        f"dig pose (lift {LIFT_DIG}, tilt {l_dig:.4f} m): hinge {h_dig[1]:.3f} m, lip "
        f"{lip_dig[1]:.3f} m, floor level, hinge→lip {hinge_lip(q_dig):.1f}°, bucket at "
        f"{relative(q_dig):.1f}° to the boom"
    )
    print(
        f"  roll back to the roll-back stop {stop_r - relative(q_dig):.1f}° at tilt "
        f"{l_stop:.4f} m, {1e3 * (tilt.length_max - l_stop):.1f} mm before full extension "
        f"({roll_end:.1f}° there)"
    )
    print(
        f"  breakout: tilt MA {ma:.3f} × {PISTON_FORCE / 1e3:.0f} kN (24.8 MPa on the piston) "
        f"= {ma * PISTON_FORCE / 1e3:.0f} kN vertical at the lip"
    )
    print(
        f"full lift: dump stop at hinge→lip {hinge_lip(pose(lift.length_max, l_dump)):.1f}° "
        f"(tilt {l_dump:.4f} m, {1e3 * (l_dump - tilt.length_min):.1f} mm before full "
        f"retraction; {hinge_lip(pose(lift.length_max, tilt.length_min)):.1f}° there)"
    )
    for name, s in m.stops.items():
        pad = np.asarray(m.bodies["bucket"].points[s.pad])
        print(
            f"stop {name}: contact {s.contact_angle_deg}°, pad {pad.round(4).tolist()}, "
            f"{np.linalg.norm(pad - J12):.3f} m from J12"
        )
    return problems


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--steps", type=int, default=6000, help="evolution steps per start")
    parser.add_argument("--out", type=Path, help="write the machine data (plain YAML) here")
    parser.add_argument("--check-only", action="store_true", help="check the machine file")
    parser.add_argument("--ma", type=float, default=MA_TARGET, help="breakout advantage target")
    parser.add_argument("--fill", type=float, default=FILL_STROKE, help="filling stroke [m]")
    parser.add_argument("--parallel", type=float, default=PARALLEL)
    args = parser.parse_args()
    MA_TARGET, FILL_STROKE, PARALLEL = args.ma, args.fill, args.parallel
    if args.check_only:
        raise SystemExit(1 if check(_base_data()) else 0)
    f, p = search(np.random.default_rng(args.seed), steps=args.steps)
    j6, m9, a9 = bucket_side(p)
    turn, m7, a7, _ = bellcrank(p, j6)
    mu = [math.degrees(min(a.min(), np.pi - a.max())) for a in (a9, a7)]
    print(f"penalty {f:.3f}; transmission at J9 ≥ {mu[0]:.0f}°, at J7 ≥ {mu[1]:.0f}° from a toggle")
    data = machine_data(p)
    for k in FREE:
        print(f"  {k}: [{p[k][0]:.4f}, {p[k][1]:.4f}]")
    for name, body in data["bodies"].items():
        print(
            f"  {name}: mass {body['mass']} kg, inertia {body['inertia']} kg·m², "
            f"mass centre {body['mass_centre']}"
        )
    tilt = data["cylinders"]["tilt"]
    print(f"  tilt barrel {tilt['barrel']}, rod {tilt['rod']}")
    check(data)
    if args.out:
        import yaml

        args.out.write_text(yaml.safe_dump(data, sort_keys=False))
