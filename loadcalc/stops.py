"""One-sided contact stops (spring-damper beyond a limit), for cylinder ends and for the
bucket's roll-back and dump stops. Scalar kernels (compiled by numba when present)."""

from __future__ import annotations

from loadcalc.numeric.jit import kernel


@kernel
def stop_force(x: float, rate: float, lower: float, upper: float, stiffness: float, damping: float):
    """Contact force (or moment) beyond ``lower``/``upper`` pushing ``x`` back into the range:
    −k·(x − upper) − c·rate above, k·(lower − x) − c·rate below, zero inside. The damping acts
    only while penetrating and the contact never pulls (no sticking)."""
    if x > upper:
        return min(-stiffness * (x - upper) - damping * rate, 0.0)
    if x < lower:
        return max(stiffness * (lower - x) - damping * rate, 0.0)
    return 0.0
