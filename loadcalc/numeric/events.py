"""The one rule of a terminal event: when an event function g crossed zero between two
accepted states, for the compiled integrator and the scipy reference methods alike."""

from loadcalc.core.jit import inline_kernel


@inline_kernel
def crossed(g_old, g_new, direction):
    """True when g went from g_old to g_new across zero in ``direction`` (+1 rising: from < 0
    to ≥ 0; −1 falling: from > 0 to ≤ 0; 0 either)."""
    if direction > 0:
        return g_old < 0.0 <= g_new
    if direction < 0:
        return g_old > 0.0 >= g_new
    return (g_old < 0.0 <= g_new) or (g_old > 0.0 >= g_new)
