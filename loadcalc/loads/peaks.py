"""Peak loads with concurrent values (the balanced load cases FEA needs; cf. pCrunch
``extremes``): for each selected channel its extreme, the time, every channel's value at
that same sample, and the dig phase and mechanism governing it (:mod:`.mechanism`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.loads.channels import MEMBER_LOADS, MEMBER_MOTION, TOOL, Channels
from loadcalc.loads.mechanism import SampleLabels


@dataclass(frozen=True)
class PeakTable:
    """One row per peak: which channel, max or min, when, its value, all concurrent values."""

    channel: tuple[str, ...]
    kind: tuple[str, ...]  # "max" or "min"
    time: np.ndarray  # (n_rows,) [s]
    value: np.ndarray  # (n_rows,)
    sample: np.ndarray  # (n_rows,) int, index into the time histories
    names: tuple[str, ...]  # concurrent channel names
    concurrent: np.ndarray  # (n_rows, n_channels)
    phase: tuple[str, ...]  # dig phase at the sample ("lever cycle" without soil)
    mechanism: tuple[str, ...]  # what governs it, e.g. "pump relief tilt + stop rollback"


def peak_requests(names: tuple[str, ...]) -> list[tuple[str, str]]:
    """Default peaks: max resultant of every joint; max and min of every cylinder's chamber
    pressures and force; the max pad force of every stop block; in a dig cycle the max of every
    soil load (F_V, F_H, M, F, P, H); in water the max resultant of every hydrodynamic member."""
    out = [(n, "max") for n in names if n.startswith("joint.") and n.endswith(".resultant")]
    for n in names:
        if n.startswith("cylinder.") and n.rsplit(".", 1)[-1] in (
            "pressure_piston",
            "pressure_rod",
            "force",
        ):
            out += [(n, "max"), (n, "min")]
    out += [(n, "max") for n in names if n.startswith("stop.") and n.endswith(".force")]
    out += [(n, "max") for n in names if n.startswith("soil.") and n != "soil.payload_mass"]
    return out + water_cut_requests(names) + member_requests(names) + swing_requests(names)


def swing_requests(names: tuple[str, ...]) -> list[tuple[str, str]]:
    """Of a run that swings (loads.channels.swing_channels): max and min of the swing torque
    and of every chain joint's load across the plane, the max of the motor's line pressures;
    none for a run whose swing is braked."""
    out = [(n, k) for n in ("swing.torque",) if n in names for k in ("max", "min")]
    out += [(n, "max") for n in ("swing.pressure_a", "swing.pressure_b") if n in names]
    return out + [
        (n, k)
        for n in names
        if n.startswith("lateral.") and n.rsplit(".", 1)[-1] in ("fs", "mx", "my")
        for k in ("max", "min")
    ]


def water_cut_requests(names: tuple[str, ...]) -> list[tuple[str, str]]:
    """The max of every hydrodynamic member's resultant (loads.channels.water_channels) and
    of the seabed cut's forces (seabed_channels); none for a dry run without a seabed."""
    out = [(n, "max") for n in names if n.startswith("water.") and n.endswith(".resultant")]
    return out + [(n, "max") for n in ("seabed.f_h", "seabed.f_v") if n in names]


def member_requests(names: tuple[str, ...]) -> list[tuple[str, str]]:
    """Max and min of every flexible member's section forces and deflections at its points
    (loads.channels.member_channels); none for a rigid machine."""
    wanted = MEMBER_LOADS + MEMBER_MOTION
    return [
        (n, k)
        for n in names
        if n.startswith("member.") and n.rsplit(".", 1)[-1] in wanted
        for k in ("max", "min")
    ]


TOOL_EXTREMES = ("x", "y", "vx", "vy", "dx", "dy")  # max and min rows; the magnitude: max only


def tool_requests(names: tuple[str, ...]) -> list[tuple[str, str]]:
    """The rows of the tool's reference point (a motion, not a load: the run's peak table and
    a sweep's extremes carry them, the load studies built on :func:`peak_requests` do not):
    max and min of its position, velocity and displacement components, the max of its
    displacement magnitude; none without a tool."""
    if f"{TOOL}x" not in names:
        return []
    out = [(f"{TOOL}{c}", k) for c in TOOL_EXTREMES for k in ("max", "min")]
    out += [(f"{TOOL}displacement", "max")]
    if f"{TOOL}lateral" in names:  # a run that swings: the edge across the plane
        out += [(f"{TOOL}lateral", k) for k in ("max", "min")]
    if f"{TOOL}tracking_error" in names:  # a servo operator's path
        out += [(f"{TOOL}{c}", k) for c in ("ex", "ey") for k in ("max", "min")]
        out += [(f"{TOOL}tracking_error", "max")]
    return out


def peak_table(
    ch: Channels, requests: list[tuple[str, str]] | None = None, labels: SampleLabels | None = None
) -> PeakTable:
    """Extremes of the requested channels (default: the loads of :func:`peak_requests`, then
    the tool rows of :func:`tool_requests`) with all channels at the same instant, and the
    phase and mechanism of that sample from ``labels`` (empty strings without)."""
    if requests is None:
        requests = peak_requests(ch.names) + tool_requests(ch.names)
    rows = []
    for name, kind in requests:
        col = ch.column(name)
        k = int(np.argmax(col) if kind == "max" else np.argmin(col))
        rows.append((name, kind, k))
    samples = np.array([r[2] for r in rows], dtype=int)
    return PeakTable(
        channel=tuple(r[0] for r in rows),
        kind=tuple(r[1] for r in rows),
        time=ch.t[samples],
        value=np.array([ch.values[k, ch.names.index(n)] for n, _, k in rows]),
        sample=samples,
        names=ch.names,
        concurrent=ch.values[samples],
        phase=_pick(labels.phase if labels else None, samples),
        mechanism=_pick(labels.mechanism if labels else None, samples),
    )


def _pick(per_sample: np.ndarray | None, samples: np.ndarray) -> tuple[str, ...]:
    if per_sample is None:
        return ("",) * samples.size
    return tuple(str(x) for x in per_sample[samples])
