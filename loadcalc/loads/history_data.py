"""What the time-history figure shows, in SI: from a run in memory (TimeHistories) or read
back from results.h5 (:func:`loadcalc.store.read.read_histories`). Data only; the
figure is :func:`loadcalc.report.plotting.history_figure`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.numeric.model import NumericModel


@dataclass(frozen=True)
class HistoryData:
    """What the time-history figure shows (SI): from a run in memory or from results.h5."""

    t: np.ndarray
    pressures: dict[str, tuple[np.ndarray, np.ndarray]]  # cylinder → (piston, rod) [Pa]
    pins: dict[str, np.ndarray]  # joint → force resultant [N]
    soil: dict[str, np.ndarray] | None = None  # f_h, f_v, moment, horizontal_load, speed
    phase: np.ndarray | None = None
    phase_names: tuple[str, ...] = ()
    payload: np.ndarray | None = None  # [kg]


def history_data(model: NumericModel, th) -> HistoryData:
    """HistoryData of a run in memory (TimeHistories)."""
    cyl = model.topology.cylinders
    pressures = {c: (th.pressure_piston[:, i], th.pressure_rod[:, i]) for i, c in enumerate(cyl)}
    pins = {
        j: np.hypot(*th.reactions.force[:, k, :].T) for k, j in enumerate(th.reactions.joint_names)
    }
    if th.soil is None:
        return HistoryData(th.t, pressures, pins)
    v = th.soil.values
    soil = {k: v[k] for k in ("f_h", "f_v", "moment", "horizontal_load", "vehicle_speed")}
    return HistoryData(
        th.t,
        pressures,
        pins,
        soil,
        v["phase"].astype(int),
        th.soil.phase_names,
        th.soil.payload_mass,
    )
