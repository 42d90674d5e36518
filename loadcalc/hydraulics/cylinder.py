"""Cylinder seal friction ([H] eq 16) and end-of-stroke stops (what [W] §4 named as missing).

Scalar functions (compiled by numba when present). Forces in N, positive pushes the pins apart.
"""

from __future__ import annotations

import math

from loadcalc.numeric.jit import kernel
from loadcalc.stops import stop_force


@kernel
def friction_force(velocity: float, coulomb: float, viscous: float, v_scale: float) -> float:
    """Seal friction opposing the rod velocity [N]: F_c·tanh(v/v_s) + c_v·v ([H] eq 16 with the
    Coulomb term's sign function smoothed over ``v_scale`` [m/s]); returned as the force that
    resists extension (subtract it from the hydraulic force)."""
    return coulomb * math.tanh(velocity / v_scale) + viscous * velocity


@kernel
def end_stop_force(
    length: float,
    velocity: float,
    length_min: float,
    length_max: float,
    stiffness: float,
    damping: float,
    cushion_length: float,
    cushion_damping: float,
) -> float:
    """End-of-stroke force [N]: hydraulic cushion, then the mechanical stop.

    Within ``cushion_length`` [m] of either end a cushion damper (coefficient ramping smoothly
    from 0 to ``cushion_damping`` [N·s/m]) resists motion towards that end, as the cushion
    spear throttles the exhaust oil; beyond the end a stiff spring-damper acts. The stop's
    damping acts only while penetrating and it never pulls, so a cylinder driven into its stop
    comes to rest there.
    """
    force = 0.0
    to_max = length_max - length
    to_min = length - length_min
    if to_max < cushion_length and velocity > 0.0:
        x = min(1.0, 1.0 - to_max / cushion_length)
        force -= cushion_damping * x * x * (3.0 - 2.0 * x) * velocity
    elif to_min < cushion_length and velocity < 0.0:
        x = min(1.0, 1.0 - to_min / cushion_length)
        force -= cushion_damping * x * x * (3.0 - 2.0 * x) * velocity
    return force + stop_force(length, velocity, length_min, length_max, stiffness, damping)
