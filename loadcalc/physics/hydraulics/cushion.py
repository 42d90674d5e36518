"""End-of-stroke cushion of a hydraulic cylinder as a throttle in the exhaust path.

Over the last ``cushion_length`` of stroke towards an end, a spear (piston side) or collar
(rod side) enters the end bore and closes the main exhaust port; the chamber's oil then leaves
only through the cushion groove (or needle valve) of area A_g, an orifice in series with the
control valve: together one orifice of area A_v / sqrt(1 + (A_v·g)²)
(:func:`loadcalc.physics.hydraulics.orifice.series_area`), g = s / A_g, where s ∈ [0, 1] is how far
the throttle has closed: a smoothstep over the first ``cushion_entry`` of the cushion (the
spear's chamfer), so the law is continuous in the stroke. Flow into the chamber bypasses the
groove through the cushion's check valve. The port relief sits downstream of the groove: it
sees the line pressure between groove and valve, and what a cushioned chamber can relieve is
limited by the groove. Scalar kernels (compiled by numba when present); areas in m², lengths
in m, pressures in Pa, flows in m³/s.
"""

from __future__ import annotations

from loadcalc.core.jit import kernel
from loadcalc.core.smooth import smoothstep
from loadcalc.physics.hydraulics.orifice import orifice_flow
from loadcalc.physics.hydraulics.valves import relief_flow


@kernel
def cushion_throttle(
    distance_to_end: float, cushion_length: float, entry: float, inverse_area: float
) -> float:
    """g = s/A_g [1/m²] at ``distance_to_end`` [m] from the end of stroke (0: no throttle)."""
    into = cushion_length - distance_to_end
    if inverse_area <= 0.0 or into <= 0.0:
        return 0.0
    return smoothstep(min(into / entry, 1.0)) * inverse_area


@kernel
def throttled_relief_flow(
    p_chamber: float,
    p_downstream: float,
    area: float,
    throttle: float,
    cracking: float,
    conductance: float,
    cd: float,
    density: float,
    p_laminar: float,
) -> float:
    """Port-relief flow [m³/s] out of a chamber whose exhaust passes the cushion throttle g.

    The relief sits at the valve port, downstream of the groove, where the line pressure is
    the series-orifice split p_d + (p − p_d)/(1 + (A_v·g)²) while the chamber exhausts through
    the valve (area A_v, to p_d); the relief flow is linear above ``cracking`` at that line
    pressure and at most what the groove passes under p − cracking."""
    q = relief_flow(p_chamber, cracking, conductance)
    if throttle <= 0.0 or q <= 0.0:
        return q
    p_line = p_chamber
    if p_chamber > p_downstream:
        p_line = p_downstream + (p_chamber - p_downstream) / (1.0 + (area * throttle) ** 2)
    q = relief_flow(p_line, cracking, conductance)
    return min(q, orifice_flow(1.0 / throttle, cd, p_chamber - cracking, density, p_laminar))
