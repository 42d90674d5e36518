"""The soil wedge in front of the cutting edge and the payload it feeds, [W] eqs (39)–(44) in
continuous form, capped by the bucket floor. Scalar kernels (compiled by numba when present);
units m, m/s, rad, rad/s, m², m²/s.

[W] steps (42)–(44) with a fixed Δt; loadcalc integrates their continuous forms with the
mechanics (the cutting edge's travel χ along the pile surface and depth d normal to it follow
from the edge motion, see :mod:`loadcalc.physics.soil.cutting`). Two readings where [W] is silent:

- **The wedge is capped by the floor.** The tool–soil contact length L_T = d/sin ρ cannot
  exceed the bucket floor: soil above the floor's end is inside the bucket. The wedge that the
  floor shears has depth d_w = min(d, L_floor·sin ρ) and area W = ½·d_w²·cot ρ; what the edge
  cuts beyond it is payload.
- **Payload only grows.** The payload area P (the soil inside the bucket, the current wedge
  excluded) changes at dP/dt = max(d·dχ/dt − dW/dt, 0): the continuous form of [W] (42), area
  swept by the edge minus the growth of the wedge; a wedge growing faster than the edge sweeps
  (the edge plunging) takes its soil from the pile, not out of the bucket.
"""

from __future__ import annotations

import math

from loadcalc.core.jit import kernel


@kernel
def wedge_depth(depth: float, rake: float, floor_length: float) -> float:
    """d_w = min(d, L_floor·sin ρ) [m]: the depth of the wedge the floor can hold."""
    return min(depth, floor_length * math.sin(rake))


@kernel
def wedge_area(depth: float, rake: float, floor_length: float) -> float:
    """W = ½·d_w²·cot ρ [m²], the wedge section (0 for d ≤ 0)."""
    if depth <= 0.0:
        return 0.0
    d_w = wedge_depth(depth, rake, floor_length)
    return 0.5 * d_w * d_w / math.tan(rake)


@kernel
def wedge_area_rate(
    depth: float, depth_rate: float, rake: float, rake_rate: float, floor_length: float
) -> float:
    """dW/dt [m²/s] for d' = ``depth_rate`` ([W] 44) and ρ' = ``rake_rate``."""
    if depth <= 0.0:
        return 0.0
    if depth < floor_length * math.sin(rake):  # W = ½·d²·cot ρ
        return (
            depth * depth_rate / math.tan(rake) - 0.5 * depth**2 * rake_rate / math.sin(rake) ** 2
        )
    return 0.5 * floor_length**2 * math.cos(2.0 * rake) * rake_rate  # W = ¼·L²·sin 2ρ


@kernel
def payload_rate(chi_rate: float, depth: float, wedge_rate: float) -> float:
    """dP/dt = max(d·dχ/dt − dW/dt, 0) [m²/s]: [W] (42)–(43) per unit time, never negative."""
    if depth <= 0.0:
        return 0.0
    return max(depth * chi_rate - wedge_rate, 0.0)
