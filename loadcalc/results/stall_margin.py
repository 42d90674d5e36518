"""Dig cycles against the relief-stall envelope: per pin, whether a sweep's pin-force envelope
lies inside the envelope of a load-case catalogue's relief-stall cases, and by what margin.

Both envelopes are the polar ones of loadcalc.results.extremes.pin_envelope: per pin and 10°
sector of the force's direction in the joint's ``on`` body frame, the largest force [N]. Per
pin:

* resultant margin m = 1 − max(sweep) / max(stall): the share of the stall's largest force the
  dig cycles leave unused (negative: a dig cycle exceeds every stall state);
* sector margin m_s = min over the sectors the sweep loads of 1 − sweep_k / stall_k: the
  tightest direction (−inf where the sweep loads a sector no stall state does);
* inside: m_s ≥ 0, every sector's dig-cycle force within the stall's in that direction.

Pure: arrays in, rows out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.results.extremes import N_SECTORS


@dataclass(frozen=True)
class PinMargin:
    joint: str
    sweep_max: float  # [N]
    stall_max: float  # [N]
    margin: float  # resultant margin [-]
    sector_margin: float  # tightest sector's margin [-] (−inf: a sector no stall state loads)
    sector: int  # that sector k (k·10°…(k+1)·10°); −1 when the sweep loads no sector
    inside: bool


def stall_margins(
    joints: tuple[str, ...], sweep: np.ndarray, stall_joints: tuple[str, ...], stall: np.ndarray
) -> list[PinMargin]:
    """Per pin of the sweep, its margins against the stall envelope (module doc). Raises
    ValueError when the two name different pins (different machines)."""
    if set(joints) != set(stall_joints):
        raise ValueError(
            f"the sweep's pins ({', '.join(joints)}) are not the catalogue's "
            f"({', '.join(stall_joints)}): a different machine"
        )
    out = []
    for j, name in enumerate(joints):
        s = np.asarray(sweep[j], float)
        e = np.asarray(stall[stall_joints.index(name)], float)
        loaded = s > 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(e > 0.0, s / np.where(e > 0.0, e, 1.0), np.inf)
        if loaded.any():
            k = int(np.argmax(np.where(loaded, ratio, -np.inf)))
            sector_margin = float(1.0 - ratio[k])
        else:
            k, sector_margin = -1, 1.0
        margin = 1.0 - float(s.max()) / float(e.max()) if e.max() > 0.0 else -np.inf
        out.append(PinMargin(name, float(s.max()), float(e.max()), margin, sector_margin, k,
                             bool(sector_margin >= 0.0)))  # fmt: skip
    return out


def sector_label(k: int) -> str:
    """'k·10°–(k+1)·10°' for sector k, '–' for none."""
    if k < 0:
        return "–"
    width = 360 // N_SECTORS
    return f"{k * width}–{(k + 1) * width}°"
