"""Unilateral contact law of every stop (cylinder ends and bucket stop blocks): Hunt–Crossley.

    F = k·δⁿ·(1 + α·δ̇)   for δ > 0,   F = 0 otherwise,   never pulling (F ≥ 0)

δ [m] is the penetration, δ̇ [m/s] its rate (> 0 closing), k [N/mⁿ] the contact stiffness,
n the exponent (1 for flat faces), α [s/m] the hysteresis damping factor (Hunt & Crossley,
J. Appl. Mech. 42 (1975) 440–445). The force is continuous at first contact (F = 0 at δ = 0
whatever the speed), unlike a spring-damper that jumps by c·δ̇ there.

The damping is given as a coefficient of restitution e at a reference impact speed v_ref.
For this law the rebound speed of a body striking the contact at v₀ satisfies exactly
(energy integral of m·v·dv/dδ = −k·δⁿ·(1 + α·v), independent of m, k and n)

    a − ln(1 + a) = −a·e − ln(1 − a·e),      a = α·v₀,

so e depends on α·v₀ only: :func:`hunt_crossley_alpha` inverts this for α = a(e)/v_ref.
Scalar kernels (compiled by numba when present); the inversion is plain Python (config time).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from loadcalc.core.jit import kernel


@kernel
def hunt_crossley_force(
    penetration: float, rate: float, stiffness: float, exponent: float, alpha: float
) -> float:
    """Contact force [N] (≥ 0) for ``penetration`` δ [m] and its ``rate`` δ̇ [m/s]."""
    if penetration <= 0.0:
        return 0.0
    return max(stiffness * penetration**exponent * (1.0 + alpha * rate), 0.0)


@kernel
def cylinder_stop_force(
    length: float,
    velocity: float,
    length_min: float,
    length_max: float,
    stiffness: float,
    exponent: float,
    alpha: float,
) -> float:
    """Axial force [N] of the stroke-end stops of a cylinder (+ pushes the pins apart): the
    piston meets the head beyond ``length_max`` and the cap beyond ``length_min``."""
    if length > length_max:
        return -hunt_crossley_force(length - length_max, velocity, stiffness, exponent, alpha)
    if length < length_min:
        return hunt_crossley_force(length_min - length, -velocity, stiffness, exponent, alpha)
    return 0.0


@kernel
def pad_penetration(rotation: float, rate: float, contact: float, sign: float, radius: float):
    """(δ, δ̇) [m, m/s] of a stop block's pad (loadcalc/mechanics/stop_geometry.py): past contact by
    Δ = sign·(rotation − contact) > 0 the pad swinging on radius r about the shared hinge is
    r·sin Δ into the face, moving in at r·cos Δ·sign·rate; (0, 0) before contact. ``rotation``
    and ``rate`` are the relative rotation [rad] and its rate [rad/s]; Δ is held at most π/2
    (an absurd trial state of the integrator must not pull the pad back out)."""
    past = sign * (rotation - contact)
    if past <= 0.0:
        return 0.0, 0.0
    past = min(past, 0.5 * math.pi)
    return radius * math.sin(past), radius * math.cos(past) * sign * rate


@kernel
def pad_penetrations(rotations, contact: float, sign: float, radius: float):
    """δ [m] of :func:`pad_penetration` at every relative rotation of an array (at rest)."""
    out = np.empty(rotations.shape[0])
    for i in range(rotations.shape[0]):
        out[i] = pad_penetration(rotations[i], 0.0, contact, sign, radius)[0]
    return out


def restitution_of(a: float) -> float:
    """Coefficient of restitution e of the Hunt–Crossley law at α·v₀ = ``a`` (the exact
    relation above, solved for e by bisection)."""
    if a <= 0.0:
        return 1.0
    target = a - math.log1p(a)
    lo, hi = 0.0, min(1.0, (1.0 - 1e-15) / a)
    for _ in range(200):  # until the bracket is one float wide
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if -a * mid - math.log1p(-a * mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@functools.lru_cache(maxsize=256)
def hunt_crossley_alpha(restitution: float, reference_speed: float) -> float:
    """Damping factor α [s/m] that gives restitution e at impact speed v_ref [m/s].

    Solves a − ln(1 + a) = −a·e − ln(1 − a·e) for a = α·v_ref by bisection (a·e < 1)."""
    if not 0.0 < restitution <= 1.0:
        raise ValueError(f"restitution {restitution} must lie in (0, 1]")
    if restitution == 1.0:
        return 0.0
    lo, hi = 0.0, 1.0 / restitution  # restitution_of decreases from 1 to 0 on this interval
    for _ in range(200):  # until the bracket is one float wide
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        if restitution_of(mid) > restitution:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi) / reference_speed
