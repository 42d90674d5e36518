"""Dig phases of [W] §2.3 (Fig. 7): each a small class with its own load rule, reducing the
soil loads to F_V, F_H (cutting-edge BOC frame: normal and parallel to the edge motion) and
the moment M about the cutting edge P3. Units: N, N·m, m, rad.

The rules are scalar kernels (compiled with the system right-hand side); the classes name them
and list the events that end each phase (the integrator turns those into solver events,
:mod:`loadcalc.simulation.dig`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from loadcalc.numeric.jit import kernel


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


@kernel
def crowding_loads(force, penetration, delta, adhesion, contact_length, edge_length, width):
    """(F_V, F_H, M) of Phase 1 [N, N, N·m], [W] eqs (30)–(32)."""
    f_support = force  # (30): F·cos δ − F_support·cos δ = 0
    f_v = force * math.cos(delta) - f_support * math.cos(delta)
    f_h = (
        penetration
        + 2.0 * force * math.sin(delta)
        + adhesion * (edge_length + contact_length) * width
    )  # (31)
    return f_v, f_h, force * math.cos(delta) * contact_length / 2.0  # (32)


@kernel
def filling_loads(force, penetration, delta, adhesion, contact_length, edge_length, width):
    """(F_V, F_H, M) of Phase 2 [N, N, N·m], [W] eqs (36)–(38); L_BOC no longer touches."""
    f_v = force * math.cos(delta)  # (36)
    f_h = penetration + force * math.sin(delta) + adhesion * contact_length * width  # (37)
    return f_v, f_h, force * math.cos(delta) * contact_length / 2.0  # (38)


class Crowding:
    """Phase 1: the vehicle drives the edge into the pile; the pile supports the edge from
    below, so the vertical components cancel ([W] eqs 30–32)."""

    name = "crowding"
    code = 1
    exits = ("critical_speed", "critical_engagement")

    @staticmethod
    def loads(s: WedgeState) -> EdgeLoads:
        return EdgeLoads(*crowding_loads(*_args(s)))


class Filling:
    """Phase 2: lift and tilt move; support and the adhesion on L_BOC vanish ([W] 36–38)."""

    name = "filling"
    code = 2
    exits = (
        "rake_limit",
        "mass_limit",
        "volume_limit",
        "breakout",
        "full_roll",
        "template_end",
    )

    @staticmethod
    def loads(s: WedgeState) -> EdgeLoads:
        return EdgeLoads(*filling_loads(*_args(s)))


class Rollback:
    """Phase 3: the bucket rolls back out of the pile; no cutting force ([W] §2.3)."""

    name = "rollback"
    code = 3
    exits = ("full_roll",)

    @staticmethod
    def loads(s: WedgeState) -> EdgeLoads:
        del s
        return EdgeLoads(0.0, 0.0, 0.0)


def _args(s: WedgeState) -> tuple[float, ...]:
    return (
        s.force,
        s.penetration,
        s.delta,
        s.adhesion,
        s.contact_length,
        s.edge_length,
        s.width,
    )


PHASES = (Crowding, Filling, Rollback)
