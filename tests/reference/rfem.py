"""A second formulation of a flexible member, for the checks: rigid finite elements, the rigid
finite element method (RFEM) of Kruszewski et al., which docs/flexible.md weighs against the
modal members loadcalc uses.

The member is an Euler–Bernoulli beam along its chord from the root point A (x = 0) to the tip
point B (x = L), made of sections one after another (bending stiffness EI [N·m²], mass per
length μ [kg/m]). Its primary division cuts it into ``n`` divisions; at the middle of division
i, x_i, sits a rotational spring (a spring-damping element) whose stiffness is the division's
bending stiffness over its length,

    k_i = 1 / ∫_division dx / EI(x)          [N·m/rad]   (= EI/Δ for a prismatic division),

so a moment M bends the division by the angle the beam would (M·Δ/EI). The rigid elements lie
between consecutive springs: the first from the root to x_1, the last from x_n to the tip, so
n springs join n + 1 rigid elements, each with the mass, mass centre and moment of inertia of
its span of the beam (``∫μ``, ``∫μx/m``, ``∫μ(x − x_c)²``: exact for the sections given).

Pure: sections in, elements and springs out; the small-deflection statics and modes of the
clamped or pinned chain (:func:`tip_flexibility`, :func:`modes`), checked against beam theory
in tests/unit/test_flexible_member.py, where its convergence is the table of docs/flexible.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Section:
    """A stretch of the member with one cross-section."""

    length: float  # [m]
    bending_stiffness: float  # EI [N·m²]
    mass_per_length: float  # μ [kg/m]


@dataclass(frozen=True)
class RigidElement:
    """One rigid element of the chain: its span along the chord and its inertia."""

    start: float  # [m] from the root
    end: float  # [m]
    mass: float  # [kg]
    centre: float  # mass centre along the chord [m] from the root
    inertia: float  # about its mass centre, out of plane [kg·m²]


@dataclass(frozen=True)
class Chain:
    """The rigid finite elements of a member and the springs between them."""

    length: float  # L [m]
    elements: tuple[RigidElement, ...]  # n + 1, root first
    spring_at: np.ndarray  # (n,) x_i [m]
    stiffness: np.ndarray  # (n,) k_i [N·m/rad]


def _stations(sections: tuple[Section, ...]) -> np.ndarray:
    """Where each section starts, and the member's end [m]."""
    return np.concatenate([[0.0], np.cumsum([s.length for s in sections])])


def _integrate(sections: tuple[Section, ...], a: float, b: float, f) -> float:
    """∫_a^b f(x, section) dx, exactly for f polynomial of degree ≤ 3 in x on each section
    (two-point Gauss on every piece between section boundaries)."""
    edges = _stations(sections)
    total = 0.0
    g = np.array([-1.0, 1.0]) / np.sqrt(3.0)
    for s, lo, hi in zip(sections, edges[:-1], edges[1:], strict=True):
        lo, hi = max(lo, a), min(hi, b)
        if hi <= lo:
            continue
        mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
        total += half * sum(f(mid + half * gi, s) for gi in g)
    return total


def divisions(sections: tuple[Section, ...], n: int) -> np.ndarray:
    """The primary division's boundaries (n + 1,) [m]: n equal divisions of the member."""
    if n < 1:
        raise ValueError("a flexible member needs at least one division")
    return np.linspace(0.0, float(_stations(sections)[-1]), n + 1)


def chain(sections: tuple[Section, ...], n: int) -> Chain:
    """The member of ``sections`` (root first) cut into ``n`` divisions: its springs at the
    divisions' middles, of stiffness 1/∫dx/EI over each division, and its n + 1 rigid
    elements between them."""
    cuts = divisions(sections, n)
    length = float(cuts[-1])
    at = 0.5 * (cuts[:-1] + cuts[1:])
    k = np.array(
        [
            1.0 / _integrate(sections, a, b, lambda x, s: 1.0 / s.bending_stiffness)
            for a, b in zip(cuts[:-1], cuts[1:], strict=True)
        ]
    )
    bounds = np.concatenate([[0.0], at, [length]])
    elements = []
    for a, b in zip(bounds[:-1], bounds[1:], strict=True):
        m = _integrate(sections, a, b, lambda x, s: s.mass_per_length)
        xc = _integrate(sections, a, b, lambda x, s: s.mass_per_length * x) / m
        j = _integrate(sections, a, b, lambda x, s, xc=xc: s.mass_per_length * (x - xc) ** 2)
        elements.append(RigidElement(float(a), float(b), m, xc, j))
    return Chain(length, tuple(elements), at, k)


def tip_flexibility(c: Chain) -> float:
    """Tip deflection per transverse tip force of the chain clamped at its root, small
    deflections [m/N]: Σ (L − x_i)² / k_i (beam theory: ∫ (L − x)² / EI dx, L³/3EI)."""
    return float(np.sum((c.length - c.spring_at) ** 2 / c.stiffness))


def _mass_matrix(c: Chain, pinned: bool) -> np.ndarray:
    """Small-motion mass matrix in the spring rotations φ_i (and, ``pinned``, the root
    element's rotation about the root first): the transverse displacement of a point x of
    element j is Σ_{i ≤ j} φ_i·(x − x_i), its rotation Σ_{i ≤ j} φ_i."""
    hinges = ([0.0] if pinned else []) + list(c.spring_at)
    first = 0 if pinned else 1  # the root element moves only when pinned
    n = len(hinges)
    m = np.zeros((n, n))
    for j, e in enumerate(c.elements[first:], start=first):
        active = j + 1 if pinned else j  # hinges upstream of element j
        arm = np.array([e.centre - hinges[i] for i in range(active)])
        m[:active, :active] += e.mass * np.outer(arm, arm) + e.inertia
    return m


def modes(c: Chain, support: str = "clamped-free") -> np.ndarray:
    """Angular frequencies of small bending vibration [rad/s], ascending, of the chain
    ``clamped-free`` (root clamped) or ``pinned-pinned`` (root pinned, tip on a roller)."""
    from scipy.linalg import eigh, null_space

    pinned = support == "pinned-pinned"
    if support not in ("clamped-free", "pinned-pinned"):
        raise ValueError(f"unknown support {support!r}")
    m = _mass_matrix(c, pinned)
    k = np.diag(np.concatenate([[0.0], c.stiffness]) if pinned else c.stiffness)
    if pinned:  # the tip stays on the chord: θ_0·L + Σ φ_i (L − x_i) = 0
        g = np.concatenate([[c.length], c.length - c.spring_at])[None, :]
        z = null_space(g)
        m, k = z.T @ m @ z, z.T @ k @ z
    return np.sqrt(np.abs(eigh(k, m, eigvals_only=True)))
