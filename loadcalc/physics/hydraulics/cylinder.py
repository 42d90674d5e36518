"""Cylinder seal friction ([H] eq 16), one of what [W] §4 named as missing (the end-of-stroke
cushion is in :mod:`loadcalc.physics.hydraulics.cushion`, the stroke-end contact in
:mod:`loadcalc.physics.contact`).

Scalar functions (compiled by numba when present). Forces in N, positive pushes the pins apart.
"""

from __future__ import annotations

import math

from loadcalc.core.jit import kernel


@kernel
def friction_force(
    velocity: float,
    hydraulic_force: float,
    coulomb: float,
    load_coefficient: float,
    viscous: float,
    v_scale: float,
) -> float:
    """Seal friction opposing the rod velocity [N], [H] eq (16) F_f = μ_s·F_N·sgn(ẏ) + w·ẏ with
    a constant Coulomb part beside the load-dependent one:

        F_f = (F_c + μ_s·|F_hyd|)·tanh(v/v_s) + c_v·v

    F_N is read as the magnitude of the hydraulic force F_hyd = A_pis·P_pis − A_rod·P_rod
    ([W] 19), the force the piston balances (docs/machine_file.md); the sign function is
    smoothed over ``v_scale`` [m/s]. Returned as the force that resists extension (subtract it
    from the hydraulic force). With μ_s = 0 it is F_c·tanh(v/v_s) + c_v·v to the last bit."""
    dry = coulomb + load_coefficient * abs(hydraulic_force)  # the Coulomb amplitude [N]
    return dry * math.tanh(velocity / v_scale) + viscous * velocity
