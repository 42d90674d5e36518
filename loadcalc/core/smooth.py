"""Smooth switching between two regimes, for the physics laws that must not jump (a jump in a
right-hand side stalls an implicit integrator)."""

from loadcalc.core.jit import kernel


@kernel
def smoothstep(x):
    """0 for x ≤ 0, 1 for x ≥ 1 and 3x² − 2x³ between: continuous with its slope, which is 0
    at both ends (the cubic Hermite ramp)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)
