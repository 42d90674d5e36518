"""Cylinder seal friction ([H] eq 16), one of what [W] §4 named as missing (the end-of-stroke
cushion is in :mod:`loadcalc.hydraulics.cushion`, the stroke-end contact in :mod:`loadcalc.stops`).

Scalar functions (compiled by numba when present). Forces in N, positive pushes the pins apart.
"""

from __future__ import annotations

import math

from loadcalc.jit import kernel


@kernel
def friction_force(velocity: float, coulomb: float, viscous: float, v_scale: float) -> float:
    """Seal friction opposing the rod velocity [N]: F_c·tanh(v/v_s) + c_v·v ([H] eq 16 with the
    Coulomb term's sign function smoothed over ``v_scale`` [m/s]); returned as the force that
    resists extension (subtract it from the hydraulic force)."""
    return coulomb * math.tanh(velocity / v_scale) + viscous * velocity
