"""The ground's support of a straight wheel loader under a load on its tool: the axle
reactions of the whole machine, and the limits they set — tipping about either axle and
sliding on the tyres (docs/loadcases.md).

The whole machine (chassis ``vehicle.mass`` at ``vehicle.mass_centre``, every linkage body at
its mass centre in the pose) stands on its front and rear wheels' ground contacts x_f, x_r
(``vehicle.front_axle``, ``rear_axle``). A force (F_x, F_y) on the tool at point p (the
obstacle's reaction on the bucket) is balanced by the normal reactions N_f, N_r and a
traction T of the tyres, at rest:

    N_f + N_r = W − F_y,                      T = −F_x,
    N_r·(x_f − x_r) = Σ m_i·g·(x_f − x_i) + F_y·(p_x − x_f) − F_x·(p_y − y_f),

(moments about the front contact, counter-clockwise +) where W = Σ m_i·g. The machine stays
put while N_f ≥ 0, N_r ≥ 0 (neither axle lifts: no tipping) and |T| ≤ μ_d·(N_f + N_r)
(``vehicle.tyre_friction``; the wheels braked). The pin forces inside the machine do not enter.

Units: m, kg, N. Pure: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.numeric.model import NumericModel


@dataclass(frozen=True)
class Support:
    """Axle reactions of the machine at rest under tool loads (arrays over the states)."""

    front: np.ndarray  # N_f [N]
    rear: np.ndarray  # N_r [N]
    traction: np.ndarray  # T, tyres on the machine, +x [N]
    friction: float  # μ_d [-]

    def holds(self, tol: float = 0.0) -> np.ndarray:
        """Where the machine neither tips nor slides (``tol`` [N] of slack)."""
        normal = self.front + self.rear
        return (
            (self.front >= -tol)
            & (self.rear >= -tol)
            & (np.abs(self.traction) <= self.friction * normal + tol)
        )


def has_chassis(model: NumericModel) -> bool:
    """Whether the machine file gives the chassis and axles (``vehicle.front_axle`` …)."""
    v = model.machine.vehicle
    return v is not None and v.front_axle is not None


def axle_reactions(model: NumericModel, cm: np.ndarray, point, fx, fy) -> Support:
    """The support (module doc) with the linkage's mass centres ``cm`` (n_body, 2) [m] of the
    pose and the tool force(s) ``fx``, ``fy`` [N] at ``point`` (2,) or (n, 2) [m]."""
    v = model.machine.vehicle
    mass, _ = body_mass_properties(model)
    g = model.machine.gravity
    (x_f, y_f), x_r = v.front_axle, v.rear_axle[0]
    weight = g * (float(mass.sum()) + v.mass)
    restoring = g * (float(mass @ (x_f - cm[:, 0])) + v.mass * (x_f - v.mass_centre[0]))
    p = np.asarray(point, float)
    fx, fy = np.asarray(fx, float), np.asarray(fy, float)
    px, py = p[..., 0], p[..., 1]
    rear = (restoring + fy * (px - x_f) - fx * (py - y_f)) / (x_f - x_r)
    front = weight - fy - rear
    return Support(front, rear, -fx, v.tyre_friction)
