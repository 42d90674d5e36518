"""Dig phases of [W] §2.3 (Fig. 7): each a small class with its own load rule, reducing the
soil loads to F_V, F_H (cutting-edge BOC frame: normal and parallel to the edge motion) and
the moment M about the cutting edge P3. Units: N, N·m, m, rad.

The rules are scalar kernels (the dig kernel, :mod:`loadcalc.physics.soil.cutting`, calls them by
phase); the classes name each phase and list the exits that end it (the integrator turns
those into solver events, :mod:`loadcalc.simulation.dig`). Rollback and settling carry no
cutting load.
"""

from __future__ import annotations

import math

import numpy as np

from loadcalc.core.jit import kernel

NO_SOIL, CROWDING, FILLING, ROLLBACK, SETTLE = 0, 1, 2, 3, 4
"""Phase codes: 0 a run without soil (a lever cycle), then the dig phases in their order;
settling (4) follows full roll with the levers closed and no cutting."""

# What each phase does, by code (row NO_SOIL first): the one table the dig kernels and the
# phase sequence ask, instead of comparing codes.
_F, _T = False, True
DIGGING = np.array([_F, _T, _T, _T, _T])
"""A dig phase: the soil states (travel, payload area) are integrated."""
CUTTING = np.array([_F, _T, _T, _F, _F])
"""The vehicle pushes the edge into the pile (V_FWD of [W] 33) and the edge cuts; from
rollback on the vehicle is held and no cutting force acts."""
SUPPORTED = np.array([_F, _T, _F, _F, _F])
"""The pile supports the edge from below (the load rule of [W] 30–32; else that of 36–38),
and the vehicle's speed is the exit that ends the phase."""
FILLING_PAYLOAD = np.array([_F, _F, _T, _F, _F])
"""The payload fills from the cut ([W] 42–43), the operator's speed band and cap act, and the
lever template's end is an exit."""
HOLDING_PAYLOAD = np.array([_F, _F, _F, _T, _T])
"""The payload is complete: the last wedge joins it (over the wedge transfer time)."""
SETTLING = np.array([_F, _F, _F, _F, _T])
"""The levers are closed and the phase ends after the run's settling time."""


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
    code = CROWDING
    exits = ("critical_speed", "critical_engagement")


class Filling:
    """Phase 2: lift and tilt move; support and the adhesion on L_BOC vanish ([W] 36–38)."""

    name = "filling"
    code = FILLING
    exits = (
        "rake_limit",
        "mass_limit",
        "volume_limit",
        "breakout",
        "full_roll",
        "template_end",
    )


class Rollback:
    """Phase 3: the bucket rolls back out of the pile; no cutting force ([W] §2.3)."""

    name = "rollback"
    code = ROLLBACK
    exits = ("full_roll",)
