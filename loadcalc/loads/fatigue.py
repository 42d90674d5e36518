"""Fatigue: rainflow counting (ASTM E1049-85, the maintained ``rainflow`` package) and
damage-equivalent loads, per case and weighted over a sweep.

For a channel with rainflow ranges S_i counted n_i times (half cycles count ½), the damage sum
for S-N exponent m is D_m = Σ n_i·S_iᵐ, and the damage-equivalent load at N_ref cycles is

    DEL = (N_design·D_m / N_ref)^(1/m),

the constant range that, applied N_ref times, does the same Palmgren–Miner damage. Over a
sweep with probabilities w_c (Σ w_c = 1): DEL = (N_design·Σ_c w_c·D_m,c / N_ref)^(1/m), i.e.
N_design work cycles drawn from the case mix. A pure sine of amplitude A over N cycles gives
DEL = 2A at N_ref = N.
"""

from __future__ import annotations

import numpy as np
import rainflow


def reversals(series: np.ndarray) -> np.ndarray:
    """The turning points of a series (first and last point included): all rainflow needs,
    found with NumPy so the counter walks a much shorter list."""
    x = np.asarray(series, float)
    if x.size < 3:
        return x
    d = np.diff(x)
    keep = np.flatnonzero(d != 0.0)
    if keep.size == 0:
        return x[[0, -1]]
    x = np.concatenate([x[[0]], x[keep + 1]])  # drop repeated values
    d = np.diff(x)
    turn = np.flatnonzero(d[:-1] * d[1:] < 0.0) + 1
    return np.concatenate([x[[0]], x[turn], x[[-1]]])


def damage_sums(series: np.ndarray, exponents) -> np.ndarray:
    """D_m = Σ n_i·S_iᵐ for each exponent m (ranges in the series' unit)."""
    counted = rainflow.count_cycles(reversals(series))
    if not counted:
        return np.zeros(len(exponents))
    ranges, counts = np.array(counted).T
    return np.array([np.sum(counts * ranges**m) for m in exponents])


def damage_equivalent_load(sums, exponents, reference_cycles: float, design_cycles: float = 1.0):
    """DEL per exponent from damage sums (same unit as the counted ranges)."""
    sums = np.asarray(sums, float)
    m = np.asarray(exponents, float)
    return (design_cycles * sums / reference_cycles) ** (1.0 / m)


def fatigue_channels(names: tuple[str, ...]) -> tuple[str, ...]:
    """Channels counted: pin resultants and body-frame components, cylinder forces and
    pressures."""
    out = []
    for n in names:
        last = n.rsplit(".", 1)[-1]
        if (n.startswith("joint.") and last in ("resultant", "fx_local", "fy_local")) or (
            n.startswith("cylinder.") and last in ("force", "pressure_piston", "pressure_rod")
        ):
            out.append(n)
    return tuple(out)


def case_damage(channels, exponents) -> tuple[tuple[str, ...], np.ndarray]:
    """(channel names, (n_channel, n_exponent) damage sums) of one case."""
    names = fatigue_channels(channels.names)
    sums = np.array([damage_sums(channels.column(n), exponents) for n in names])
    return names, sums.reshape(len(names), len(exponents))


def weighted_sums(sums: list[np.ndarray], weights) -> np.ndarray:
    """Σ_c w_c·D_c over the cases (weights normalised to 1)."""
    w = np.asarray(weights, float)
    w = w / w.sum()
    return np.tensordot(w, np.stack(sums), axes=1)
