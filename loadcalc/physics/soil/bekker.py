"""Bekker pressure–sinkage penetration resistance of the cutting edge, [W] eq (29)."""

from __future__ import annotations

import numpy as np

from loadcalc.core.jit import kernel


@kernel
def bekker_pressure(k_c, k_phi, n, b, z):
    """p = (k_c/b + k_φ)·zⁿ [Pa]; k_c [N/m^(n+1)], k_φ [N/m^(n+2)], b and z [m].

    [W] found b ≈ half the cutting-edge thickness to match field data best.
    """
    return (k_c / b + k_phi) * np.power(z, n)


@kernel
def penetration_force(k_c, k_phi, n, b, z, width):
    """P = p × face area of the cutting edge (b × w) [N], [W] §2.3."""
    return bekker_pressure(k_c, k_phi, n, b, z) * b * width
