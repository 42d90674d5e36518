"""Extreme-load tables across cases (cf. pCrunch extremes): for every structural channel its
max and min, the case and time, the dig phase and mechanism governing it, and every channel's
concurrent value — each row a balanced free-body load case — plus a polar envelope of every
pin's force in its body frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.loads.channels import Channels
from loadcalc.loads.mechanism import SampleLabels
from loadcalc.loads.peaks import (
    PeakTable,
    member_requests,
    peak_table,
    swing_requests,
    tool_requests,
    water_cut_requests,
)

N_SECTORS = 36  # envelope resolution: 10° sectors of the pin-force direction


def extreme_requests(names: tuple[str, ...]) -> list[tuple[str, str]]:
    """Max and min of every pin's resultant and body-frame components, every cylinder's
    chamber pressures and force, and every soil load; the max of every stop block's pad force
    (its min is 0 whenever the stop is clear); in water or a seabed the max of every
    hydrodynamic member's resultant and of the cut's forces (peaks.water_cut_requests); a
    flexible member's section forces and deflections (peaks.member_requests); of a run that
    swings the swing torque, its lines' pressures and the chain's loads across the plane
    (peaks.swing_requests); then the tool's rows (peaks.tool_requests)."""
    wanted = []
    for n in names:
        kind, _, field = n.partition(".")
        last = n.rsplit(".", 1)[-1]
        if (kind == "joint" and last in ("resultant", "fx_local", "fy_local")) or (
            kind == "cylinder" and last in ("pressure_piston", "pressure_rod", "force")
        ):
            wanted.append(n)
        elif kind == "soil" and field != "payload_mass":
            wanted.append(n)
    out = [(n, k) for n in wanted for k in ("max", "min")]
    out += [(n, "max") for n in names if n.startswith("stop.") and n.endswith(".force")]
    out += water_cut_requests(names) + swing_requests(names)
    return out + member_requests(names) + tool_requests(names)


def case_extremes(ch: Channels, labels: SampleLabels | None = None) -> PeakTable:
    """The extreme rows of one case, with the phase and mechanism of each from ``labels``."""
    return peak_table(ch, extreme_requests(ch.names), labels)


def pin_envelope(ch: Channels) -> tuple[tuple[str, ...], np.ndarray]:
    """(joints, (n_joint, N_SECTORS) array): the largest force magnitude [N] whose direction in
    the joint's `on` body frame falls in each 10° sector (sector k spans k·10°…(k+1)·10°)."""
    joints = tuple(
        n.split(".")[1] for n in ch.names if n.startswith("joint.") and n.endswith(".fx_local")
    )
    env = np.zeros((len(joints), N_SECTORS))
    for j, name in enumerate(joints):
        fx, fy = ch.column(f"joint.{name}.fx_local"), ch.column(f"joint.{name}.fy_local")
        mag = np.hypot(fx, fy)
        sector = (np.floor(np.mod(np.arctan2(fy, fx), 2 * np.pi) / (2 * np.pi) * N_SECTORS)).astype(
            int
        ) % N_SECTORS
        np.maximum.at(env[j], sector, mag)
    return joints, env


@dataclass(frozen=True)
class SweepExtremes:
    """One row per (channel, kind): the governing case across the sweep."""

    channel: tuple[str, ...]
    kind: tuple[str, ...]
    case: tuple[str, ...]
    time: np.ndarray
    value: np.ndarray
    names: tuple[str, ...]  # concurrent channels
    concurrent: np.ndarray  # (n_rows, n_channels)
    phase: tuple[str, ...]  # dig phase of the governing sample
    mechanism: tuple[str, ...]  # what governs it (docs/results.md)


def sweep_extremes(cases: list[tuple[str, PeakTable]]) -> SweepExtremes:
    """Across cases (same machine, same channels), the max of every max row and the min of
    every min row, keeping the case, time, phase, mechanism and concurrent values of the
    governing case."""
    if not cases:
        raise ValueError("no finished cases")
    names = cases[0][1].names
    first = cases[0][1]
    rows = []
    for r, (channel, kind) in enumerate(zip(first.channel, first.kind, strict=True)):
        values = np.array([table.value[r] for _, table in cases])
        k = int(np.argmax(values) if kind == "max" else np.argmin(values))
        case, table = cases[k]
        rows.append(
            (
                channel,
                kind,
                case,
                table.time[r],
                table.value[r],
                table.concurrent[r],
                table.phase[r],
                table.mechanism[r],
            )
        )
    return SweepExtremes(
        channel=tuple(r[0] for r in rows),
        kind=tuple(r[1] for r in rows),
        case=tuple(r[2] for r in rows),
        time=np.array([r[3] for r in rows]),
        value=np.array([r[4] for r in rows]),
        names=names,
        concurrent=np.array([r[5] for r in rows]),
        phase=tuple(r[6] for r in rows),
        mechanism=tuple(r[7] for r in rows),
    )


def sweep_envelope(envelopes: list[np.ndarray]) -> np.ndarray:
    """The envelope over cases: sector-wise maximum."""
    return np.max(np.stack(envelopes), axis=0)
