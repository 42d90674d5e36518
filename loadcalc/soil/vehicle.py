"""Vehicle forward speed during penetration from the rimpull relation, [W] eqs (33)–(35)."""

from __future__ import annotations

import numpy as np


def rimpull_max(mass: float, mu_d: float, g: float = 9.81):
    """Largest tractive force g·μ_d·M [N], [W] eq (34); mass [kg], μ_d tyre–ground [-]."""
    return g * mu_d * mass


def horizontal_load(f_v, f_h, alpha):
    """Total horizontal terrain load H = F_V·sin α + F_H·cos α [N], [W] eq (35); α [rad] is the
    cutting-edge inclination to the horizontal."""
    return f_v * np.sin(alpha) + f_h * np.cos(alpha)


def forward_speed(v_gear1: float, h, rimpull: float):
    """V_FWD = V_gear1·(1 − H/Rimpull_max) [m/s], [W] eq (33), not below zero (the wheels
    slip rather than drive the machine backwards)."""
    return np.maximum(v_gear1 * (1.0 - np.asarray(h) / rimpull), 0.0)
