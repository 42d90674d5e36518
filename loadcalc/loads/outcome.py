"""What one sweep case reduces to: its extreme rows, pin envelope and damage sums (written by
the sweep store, produced by the sweep worker)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.loads.peaks import PeakTable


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
