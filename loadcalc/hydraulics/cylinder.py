"""Cylinder seal friction ([H] eq 16) and end-of-stroke stops (what [W] §4 named as missing).

Scalar functions (compiled by numba when present). Forces in N, positive pushes the pins apart.
"""

from __future__ import annotations

import math

from loadcalc.numeric.jit import kernel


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
) -> float:
    """Contact force of the internal stops [N]: a spring-damper beyond either end of stroke.

    The damping acts only while penetrating and the force never pulls (no sticking), so a
    cylinder driven into its stop comes to rest there.
    """
    if length > length_max:
        return min(-stiffness * (length - length_max) - damping * velocity, 0.0)
    if length < length_min:
        return max(stiffness * (length_min - length) - damping * velocity, 0.0)
    return 0.0
