"""What one sweep case reduces to: its extreme rows, pin envelope and damage sums (written by
the sweep store, produced by the sweep worker)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from loadcalc.loads.peaks import PeakTable


class DelRow(NamedTuple):
    """One row of a sweep's fatigue table: a channel's damage-equivalent load at one Wöhler
    exponent, over the weighted case mix and in its worst case."""

    channel: str
    m: float  # Wöhler exponent [-]
    weighted: float  # DEL over the weighted sweep [the channel's unit]
    worst: float  # DEL of the worst single case
    case: str  # that case


class Headline(NamedTuple):
    """A load-case catalogue case's headline result (before its design factor)."""

    case: str
    result: float  # nan: the case failed
    unit: str
    note: str  # what sets it (or the error)


class PosePeaks(NamedTuple):
    """Where in the workspace each pin is loaded most: per pose of a catalogue case, every
    cylinder's length and every joint's largest force magnitude over the case's states."""

    cylinders: tuple[str, ...]
    lengths: np.ndarray  # (n_pose, n_cylinder) [m]
    joints: tuple[str, ...]
    peaks: np.ndarray  # (n_pose, n_joint) [N]


@dataclass(frozen=True)
class Outcome:
    """What a case reduces to (picklable)."""

    name: str
    index: int
    ok: bool
    error: str
    wall: float  # [s]
    extremes: PeakTable | None
    envelope_joints: tuple[str, ...]
    envelope: np.ndarray | None  # (n_joint, N_SECTORS) [N]
    fatigue_channels: tuple[str, ...]
    damage: np.ndarray | None  # (n_channel, n_exponent) damage sums
    config: str = ""  # the resolved run (YAML): machine geometry for the FEA export
    peak_rss_mb: float = 0.0  # the worker process's peak resident memory so far [MB]
    suspect: tuple[str, ...] = ()  # channels no relief or stall force allows (loads.suspect)
    inputs_sha256: str = ""  # of the resolved run (store.run_store.run_inputs_sha256)
    machine: str = ""  # the machine's name
