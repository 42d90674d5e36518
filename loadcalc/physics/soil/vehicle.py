"""Vehicle forward speed during penetration from the rimpull relation, [W] eqs (33)–(35).
Scalar kernels (compiled by numba when present): the dig kernel's speed root calls them."""

from __future__ import annotations

import math

from loadcalc.core.jit import kernel


def rimpull_max(mass: float, mu_d: float, g: float = 9.81) -> float:
    """Largest tractive force g·μ_d·M [N], [W] eq (34); mass [kg], μ_d tyre–ground [-]."""
    return g * mu_d * mass


@kernel
def horizontal_load(f_v: float, f_h: float, alpha: float) -> float:
    """Horizontal terrain load H [N] that the rimpull must carry, from the force the soil puts
    on the bucket: F_H against the edge direction (cos α, sin α), F_V into the floor along
    (sin α, −cos α), so H = F_H·cos α − F_V·sin α; α [rad] is the cutting-edge inclination.
    [W] (35) prints + F_V·sin α, which needs F_V to push the floor up; [W]'s own Fig. 12b (the
    lift pressure rises when F_V appears) has it pushing down (docs/dig_cycle.md, reading 2).
    The two agree for a level floor."""
    return f_h * math.cos(alpha) - f_v * math.sin(alpha)


@kernel
def forward_speed(v_gear1: float, h: float, rimpull: float) -> float:
    """V_FWD = V_gear1·(1 − H/Rimpull_max) [m/s], [W] eq (33), not below zero (the wheels
    slip rather than drive the machine backwards)."""
    return max(v_gear1 * (1.0 - h / rimpull), 0.0)
