"""Dig phases of [W] §2.3 (Fig. 7): each a small class with its own load rule, reducing the
soil loads to F_V, F_H (cutting-edge BOC frame: normal and parallel to the edge motion) and
the moment M about the cutting edge P3. Units: N, N·m, m, rad.

Phase transitions (solver events) belong to the integrator and come with the dig cycle; the
rules here are pure functions of the wedge state.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class WedgeState:
    """What the load rules need: wedge force F ([W] 23), penetration force P ([W] 29),
    δ, adhesion C_a, contact length L_T, cutting-edge length L_BOC and width w."""

    force: float  # F [N]
    penetration: float  # P [N]
    delta: float  # δ [rad]
    adhesion: float  # C_a [Pa]
    contact_length: float  # L_T = d/sin ρ [m]
    edge_length: float  # L_BOC [m]
    width: float  # w [m]


@dataclass(frozen=True)
class EdgeLoads:
    """Soil loads at the cutting edge P3 in the BOC frame."""

    f_v: float  # normal to the edge motion [N]
    f_h: float  # along the edge motion (resisting) [N]
    moment: float  # about P3 [N·m]


class Crowding:
    """Phase 1: the vehicle drives the edge into the pile; the pile supports the edge from
    below, so the vertical components cancel ([W] eqs 30–32)."""

    name = "crowding"

    @staticmethod
    def loads(s: WedgeState) -> EdgeLoads:
        f_support = s.force  # (30): F·cos δ − F_support·cos δ = 0
        f_v = s.force * np.cos(s.delta) - f_support * np.cos(s.delta)
        f_h = (
            s.penetration
            + 2.0 * s.force * np.sin(s.delta)
            + s.adhesion * (s.edge_length + s.contact_length) * s.width
        )  # (31)
        return EdgeLoads(f_v, f_h, s.force * np.cos(s.delta) * s.contact_length / 2.0)  # (32)


class Filling:
    """Phase 2: lift and tilt move; support and the adhesion on L_BOC vanish ([W] 36–38)."""

    name = "filling"

    @staticmethod
    def loads(s: WedgeState) -> EdgeLoads:
        f_v = s.force * np.cos(s.delta)  # (36)
        f_h = s.penetration + s.force * np.sin(s.delta) + s.adhesion * s.contact_length * s.width
        return EdgeLoads(f_v, f_h, s.force * np.cos(s.delta) * s.contact_length / 2.0)  # (37), (38)


class Rollback:
    """Phase 3: the bucket rolls back out of the pile; no cutting force ([W] §2.3)."""

    name = "rollback"

    @staticmethod
    def loads(s: WedgeState) -> EdgeLoads:
        del s
        return EdgeLoads(0.0, 0.0, 0.0)


PHASES = (Crowding, Filling, Rollback)
