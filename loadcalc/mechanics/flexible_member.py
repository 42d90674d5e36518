"""A flexible member reduced to a few elastic coordinates: an Euler–Bernoulli beam model
assembled in-house and reduced by Craig–Bampton, clamped at its root (docs/flexible.md).

The member lies along its chord from its root point A (x = 0) to its tip point B (x = L) in
the body frame; its sections follow one another from the root (bending stiffness EI [N·m²],
axial stiffness EA [N], mass per length μ [kg/m]). The beam model has Hermite cubic elements
in bending and linear ones in extension (3 dofs a node: u along the chord, w across it [m],
θ [rad]); the element matrices are the textbook ones (Przemieniecki, *Theory of Matrix
Structural Analysis*, 1968, §5 and §11):

    bending  k = EI/l³ [[12, 6l, −12, 6l], [6l, 4l², −6l, 2l²], …],
             m = μl/420 [[156, 22l, 54, −13l], [22l, 4l², 13l, −3l²], …]
    axial    k = EA/l [[1, −1], [−1, 1]],  m = μl/6 [[2, 1], [1, 2]].

The root node is clamped: the body's frame carries the member's rigid motion (a floating frame
of reference with clamped modes, as Adams' flexible bodies and Exudyn's
``ObjectFFRFreducedOrder`` do). The interface points (the pins on the member: the tip, a
cylinder's eye) keep their u and w as coordinates; Craig–Bampton's constraint modes are the
static shapes for a unit displacement of each (the others held), so a static pin load is
represented exactly, and a few fixed-interface normal modes carry the member's own vibration:

    x = [Ψ Φ] q,   Ψ = −K_ii⁻¹ K_ib,   K_ii Φ = M_ii Φ Ω².

The reduced mass and stiffness are M = Tᵀ M T and K = Tᵀ K T, T = [Ψ Φ] on every node's dofs.

Pure: sections and points in, the reduced model out (no I/O, no symbols).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

MERGE = 1e-3  # [m]: points and section boundaries closer than this share a node


@dataclass(frozen=True)
class Section:
    """A stretch of the member with one cross-section."""

    length: float  # [m]
    bending_stiffness: float  # EI [N·m²]
    axial_stiffness: float  # EA [N]
    mass_per_length: float  # μ [kg/m]


@dataclass(frozen=True)
class ReducedMember:
    """The member's beam model and its Craig–Bampton reduction (clamped at the root)."""

    nodes: np.ndarray  # (n_nodes,) positions along the chord [m], the root first
    interfaces: tuple[int, ...]  # node index of each interface point
    shapes: np.ndarray  # (3·n_nodes, n_q): [u, w, θ] of every node per elastic coordinate
    mass: np.ndarray  # (n_q, n_q) reduced mass [kg, kg·m, …]
    stiffness: np.ndarray  # (n_q, n_q) reduced stiffness [N/m, …]
    element_mass_per_length: np.ndarray  # (n_nodes − 1,) μ of every element [kg/m]

    @property
    def n_q(self) -> int:
        return self.shapes.shape[1]

    def displacement(self, node: int) -> np.ndarray:
        """(2, n_q): the (u, w) displacement of ``node`` per elastic coordinate [m per unit]."""
        return self.shapes[3 * node : 3 * node + 2]


def _element(ln: float, s: Section) -> tuple[np.ndarray, np.ndarray]:
    """The 6×6 stiffness and consistent mass of one element, dofs (u1, w1, θ1, u2, w2, θ2)."""
    k, m = np.zeros((6, 6)), np.zeros((6, 6))
    ax = [0, 3]
    k[np.ix_(ax, ax)] = s.axial_stiffness / ln * np.array([[1.0, -1.0], [-1.0, 1.0]])
    m[np.ix_(ax, ax)] = s.mass_per_length * ln / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])
    bend = [1, 2, 4, 5]
    k[np.ix_(bend, bend)] = (
        s.bending_stiffness
        / ln**3
        * np.array(
            [
                [12.0, 6 * ln, -12.0, 6 * ln],
                [6 * ln, 4 * ln * ln, -6 * ln, 2 * ln * ln],
                [-12.0, -6 * ln, 12.0, -6 * ln],
                [6 * ln, 2 * ln * ln, -6 * ln, 4 * ln * ln],
            ]
        )
    )
    m[np.ix_(bend, bend)] = (
        s.mass_per_length
        * ln
        / 420.0
        * np.array(
            [
                [156.0, 22 * ln, 54.0, -13 * ln],
                [22 * ln, 4 * ln * ln, 13 * ln, -3 * ln * ln],
                [54.0, 13 * ln, 156.0, -22 * ln],
                [-13 * ln, -3 * ln * ln, -22 * ln, 4 * ln * ln],
            ]
        )
    )
    return k, m


def mesh(sections: tuple[Section, ...], points: tuple[float, ...], per_metre: float = 2.0):
    """Node positions [m] and the section of every element: a node at each section boundary
    and each of ``points`` (positions along the chord), elements no longer than 1/per_metre
    between them."""
    edges = np.concatenate([[0.0], np.cumsum([s.length for s in sections])])
    length = float(edges[-1])
    for x in points:
        if not 0.0 <= x <= length * (1.0 + 1e-12):
            raise ValueError(f"point at {x:g} m is not on the member (0 ≤ x ≤ {length:g} m)")
    fixed = []
    for x in np.unique(np.concatenate([edges, np.clip(points, 0.0, length)])):
        if not fixed or x - fixed[-1] > MERGE:  # points closer than MERGE share a node
            fixed.append(float(x))
    fixed[-1] = length
    fixed = np.array(fixed)
    nodes = [0.0]
    for a, b in zip(fixed[:-1], fixed[1:], strict=True):
        n = max(1, int(np.ceil((b - a) * per_metre)))
        nodes += list(np.linspace(a, b, n + 1)[1:])
    nodes = np.array(nodes)
    mids = 0.5 * (nodes[:-1] + nodes[1:])
    which = np.searchsorted(edges[1:], mids)
    return nodes, [sections[min(i, len(sections) - 1)] for i in which]


def assemble(nodes: np.ndarray, element_sections) -> tuple[np.ndarray, np.ndarray]:
    """The beam model's stiffness and mass over every node's (u, w, θ)."""
    n = 3 * len(nodes)
    k, m = np.zeros((n, n)), np.zeros((n, n))
    for e, s in enumerate(element_sections):
        ke, me = _element(float(nodes[e + 1] - nodes[e]), s)
        dofs = slice(3 * e, 3 * e + 6)
        k[dofs, dofs] += ke
        m[dofs, dofs] += me
    return k, m


def reduce(
    sections: tuple[Section, ...],
    interface_points: tuple[float, ...],
    n_modes: int = 2,
    per_metre: float = 2.0,
    other_points: tuple[float, ...] = (),
    turning_points: tuple[float, ...] = (),
) -> ReducedMember:
    """The Craig–Bampton model of the member clamped at its root: the (u, w) of each interface
    point (positions along the chord [m], 0 < x ≤ L; the tip among them, as a rule), and θ too
    at those of them in ``turning_points`` (where a moment enters: a stop block's hinge), and
    ``n_modes`` fixed-interface normal modes as its elastic coordinates; ``other_points`` get
    nodes too (points that follow the member without being interfaces)."""
    from scipy.linalg import eigh

    if any(x <= 0.0 for x in interface_points):
        raise ValueError("an interface point must lie beyond the clamped root (x > 0)")
    nodes, secs = mesh(sections, tuple(interface_points) + tuple(other_points), per_metre)
    k, m = assemble(nodes, secs)
    at = [int(np.argmin(np.abs(nodes - x))) for x in interface_points]
    turning = {int(np.argmin(np.abs(nodes - x))) for x in turning_points}
    if not turning <= set(at):
        raise ValueError("a turning point must be an interface point")
    boundary = [d for i in at for d in (3 * i, 3 * i + 1, 3 * i + 2)[: 3 if i in turning else 2]]
    inner = [d for d in range(3, 3 * len(nodes)) if d not in boundary]
    kii, kib = k[np.ix_(inner, inner)], k[np.ix_(inner, boundary)]
    psi = -np.linalg.solve(kii, kib)
    _, phi = eigh(kii, m[np.ix_(inner, inner)], subset_by_index=[0, max(0, n_modes - 1)])
    phi = phi[:, :n_modes]
    t = np.zeros((3 * len(nodes), len(boundary) + n_modes))
    t[boundary, : len(boundary)] = np.eye(len(boundary))
    t[np.ix_(inner, range(len(boundary)))] = psi
    t[np.ix_(inner, range(len(boundary), len(boundary) + n_modes))] = phi
    mu = np.array([sec.mass_per_length for sec in secs])
    return ReducedMember(nodes, tuple(at), t, t.T @ m @ t, t.T @ k @ t, mu)


def fields(member: ReducedMember, x: np.ndarray) -> np.ndarray:
    """The local position z = (x + u) + i·w of the material points at ``x`` [m] per column of
    [1; q] (the chord, then each elastic coordinate): (len(x), 1 + n_q) complex, from the
    element interpolation (linear in u, Hermite cubic in w)."""
    nodes = member.nodes
    full = np.hstack([np.zeros((member.shapes.shape[0], 1)), member.shapes])
    full[0::3, 0] = nodes  # the chord: u = x, exactly linear
    e = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, len(nodes) - 2)
    ln = nodes[e + 1] - nodes[e]
    xi = (x - nodes[e]) / ln
    h = np.stack(
        [1 - 3 * xi**2 + 2 * xi**3, xi - 2 * xi**2 + xi**3, 3 * xi**2 - 2 * xi**3, xi**3 - xi**2]
    )
    u = (1 - xi)[:, None] * full[3 * e] + xi[:, None] * full[3 * e + 3]
    w = (
        h[0][:, None] * full[3 * e + 1]
        + (h[1] * ln)[:, None] * full[3 * e + 2]
        + h[2][:, None] * full[3 * e + 4]
        + (h[3] * ln)[:, None] * full[3 * e + 5]
    )
    return u + 1j * w


def local_moments(member: ReducedMember) -> tuple[float, np.ndarray, np.ndarray]:
    """The inertia of the member in its frame as functions of the elastic coordinates q: a
    material point's local position is z(x) = Z(x)·[1; q] (:func:`fields`), and the member's
    kinetic energy and gravity in any motion depend only on

        m = ∫μ dx,   F = ∫μ Z dx  (1 + n_q,),   C = ∫μ Z̄ᵀ Z dx  (Hermitian),

    C's real part being ∫μ PᵀP and its imaginary part the gyroscopic ∫μ PᵀJP of the real
    2 × (1 + n_q) form P. Four-point Gauss
    on every element: exact for the interpolation (degree ≤ 6)."""
    g, wg = np.polynomial.legendre.leggauss(4)
    nodes = member.nodes
    total, first = 0.0, 0.0
    second = 0.0
    for e in range(len(nodes) - 1):
        a, b = nodes[e], nodes[e + 1]
        x = 0.5 * (a + b) + 0.5 * (b - a) * g
        wts = 0.5 * (b - a) * wg * member.element_mass_per_length[e]
        z = fields(member, x)
        total += float(wts.sum())
        first = first + wts @ z
        second = second + (z.conj().T * wts) @ z
    return total, np.asarray(first), np.asarray(second)


def equivalent_particles(
    total: float, first: np.ndarray, second: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Point masses with the member's mass, first and second moments (:func:`local_moments`)
    exactly, so its kinetic energy and gravity in every motion are the member's: the mean
    position μ = F/m and the covariance Σ = C/m − μ̄μᵀ (Hermitian, positive semi-definite)
    give 2r points μ ± √r·√λ_j·v_j (r = 1 + n_q, its size: the count is structure, the same
    for any numbers), each of mass m/(2r) (a sigma-point set).
    Returns (masses (2r,), local position rows (2r, 2, 1 + n_q)): point k's local position is
    rows[k] @ [1; q]."""
    mu = first / total
    cov = second / total - np.outer(mu.conj(), mu)
    cov = 0.5 * (cov + cov.conj().T)
    lam, vec = np.linalg.eigh(cov)
    lam = np.maximum(lam, 0.0)  # round-off below zero; a null direction puts two at the mean
    r = len(lam)
    points = []
    for j in range(r):
        d = np.sqrt(r * lam[j]) * vec[:, j].conj()
        points += [mu + d, mu - d]
    z = np.array(points)
    rows = np.stack([z.real, z.imag], axis=1)
    return np.full(2 * r, total / (2 * r)), rows


@dataclass(frozen=True)
class BodyMember:
    """A flexible body's member in the body's frame: its reduced model, where its points are
    on it and how they move with its elastic coordinates."""

    reduced: ReducedMember
    root: np.ndarray  # (2,) the root point, body frame [m]
    axis: np.ndarray  # (2,) unit vector along the chord, body frame
    point_shapes: dict[str, np.ndarray]  # point → (2, n_q) displacement per coordinate, body frame
    damping: float  # β of D = β·K [s]
    stations: dict[str, float] | None = None  # point → its station along the chord [m]
    sections: tuple[Section, ...] = ()  # the member's sections, from the root
    point_turns: dict[str, np.ndarray] | None = None  # point → (n_q,) its section's rotation
    # per elastic coordinate [rad per unit] (a stop block at a hinge turns with it)

    def deflection(self, point: str, eta: np.ndarray) -> np.ndarray:
        """(n, 2): a point's displacement along and across the chord [m] at n samples of the
        elastic coordinates ``eta`` (n, n_q), relative to the body's frame (the root section
        clamped: the chord's rigid position)."""
        d = np.asarray(eta, float) @ self.point_shapes[point].T
        normal = np.array([-self.axis[1], self.axis[0]])
        return np.column_stack([d @ self.axis, d @ normal])

    def section_forces(self, station: float, eta: np.ndarray) -> np.ndarray:
        """(n, 3): the internal axial force N [N], shear force V [N] and bending moment M [N·m]
        at ``station`` [m] along the chord, at n samples of ``eta`` (n, n_q), from the beam
        model's element there (mode-displacement recovery, docs/flexible.md eq F9):

            N = EA·du/dx,  M = EI·d²w/dx²,  V = dM/dx = EI·d³w/dx³,

        on the element's Hermite cubic (exact for loads at nodes: the static part of the pin
        loads). Signs: N positive in tension, w positive to the left of the chord (towards
        +90° from root to tip), M positive when the member curves towards +w."""
        nodes = self.reduced.nodes
        e = int(np.clip(np.searchsorted(nodes, station, side="right") - 1, 0, len(nodes) - 2))
        ln = nodes[e + 1] - nodes[e]
        xi = (station - nodes[e]) / ln
        x = np.asarray(eta, float) @ self.reduced.shapes.T  # (n, 3·n_nodes)
        u1, w1, t1, u2, w2, t2 = (x[:, 3 * e + k] for k in range(6))
        sec = _section_at(self.sections, 0.5 * (nodes[e] + nodes[e + 1]))
        curvature = (
            (-6 + 12 * xi) * w1
            + ln * (-4 + 6 * xi) * t1
            + (6 - 12 * xi) * w2
            + ln * (-2 + 6 * xi) * t2
        ) / ln**2
        third = (12 * w1 + 6 * ln * t1 - 12 * w2 + 6 * ln * t2) / ln**3
        axial = sec.axial_stiffness * (u2 - u1) / ln
        return np.column_stack(
            [axial, sec.bending_stiffness * third, sec.bending_stiffness * curvature]
        )

    def bending_frequencies(self) -> np.ndarray:
        """Clamped-root frequencies [Hz] of the modes that are mostly transverse, ascending."""
        return self._frequencies(transverse=True)

    def axial_frequencies(self) -> np.ndarray:
        """Clamped-root frequencies [Hz] of the modes that are mostly axial, ascending."""
        return self._frequencies(transverse=False)

    def _frequencies(self, transverse: bool) -> np.ndarray:
        from scipy.linalg import eigh

        w2, vec = eigh(self.reduced.stiffness, self.reduced.mass)
        out = []
        for k in range(len(w2)):
            x = self.reduced.shapes @ vec[:, k]
            bending = np.linalg.norm(x[1::3]) > np.linalg.norm(x[0::3])
            if bending == transverse:
                out.append(np.sqrt(max(w2[k], 0.0)) / (2.0 * np.pi))
        return np.array(out)


def body_member(
    points: dict[str, tuple[float, float]],
    root: str,
    tip: str,
    sections: tuple[Section, ...],
    interfaces: tuple[str, ...],
    n_modes: int,
    damping_ratio: float,
    turning: tuple[str, ...] = (),
) -> BodyMember:
    """The member of a flexible body from its points (body frame [m]): the chord from ``root``
    to ``tip``; every point projected on it (station s along, offset d across) moves with the
    cross-section at s, by (u − θ·d, w) in the chord's axes; the ``interfaces`` (pins and
    cylinder eyes beyond the root, at distinct stations:
    :func:`member_interfaces`) keep their (u, w) as coordinates, and those in ``turning``
    their section's rotation too (:func:`turning_interfaces`). A
    point behind the root moves with the frame; one beyond the tip with the tip's section.
    β = 2ζ/ω₁ of the first bending mode."""
    a, b = np.asarray(points[root], float), np.asarray(points[tip], float)
    length = float(np.linalg.norm(b - a))
    e = (b - a) / length
    n = np.array([-e[1], e[0]])
    station = {p: float(np.clip((np.asarray(xy) - a) @ e, 0.0, length)) for p, xy in points.items()}
    offset = {p: float((np.asarray(xy) - a) @ n) for p, xy in points.items()}
    at = tuple(station[p] for p in interfaces)
    others = tuple(sorted({station[p] for p in points} - set(at) - {0.0}))
    turns = tuple(station[p] for p in turning)
    reduced = reduce(sections, at, n_modes, other_points=others, turning_points=turns)
    shapes, turns = {}, {}
    for p in points:
        node = int(np.argmin(np.abs(reduced.nodes - station[p])))
        u, w, th = reduced.shapes[3 * node : 3 * node + 3]
        along, across = u - th * offset[p], w
        shapes[p] = np.outer(e, along) + np.outer(n, across)
        turns[p] = th.copy()
    member = BodyMember(reduced, a, e, shapes, 0.0)
    first = member.bending_frequencies()
    beta = 2.0 * damping_ratio / (2.0 * np.pi * first[0]) if len(first) else 0.0
    return BodyMember(reduced, a, e, shapes, float(beta), station, tuple(sections), turns)


@dataclass(frozen=True)
class NodalLoads:
    """Loads at the beam model's nodes, in the body frame."""

    points: np.ndarray  # (n_nodes, 2) where each node is now [m]
    forces: np.ndarray  # (n_nodes, 2) [N]
    moments: np.ndarray  # (n_nodes,) [N·m]


class _Element(NamedTuple):
    """One element's 4-point Gauss rule."""

    index: int
    length: float  # [m]
    xi: np.ndarray  # (4,) the points, 0 at the element's first node, 1 at its second
    weights: np.ndarray  # (4,) μ·dx of each point [kg]


def _gauss(member: ReducedMember):
    """Every element's 4-point Gauss rule (exact for the degree-6 products of the Hermite
    fields and shape functions)."""
    g, wg = np.polynomial.legendre.leggauss(4)
    xi = 0.5 * (1.0 + g)
    for e in range(len(member.nodes) - 1):
        ln = float(member.nodes[e + 1] - member.nodes[e])
        yield _Element(e, ln, xi, 0.5 * ln * wg * member.element_mass_per_length[e])


def elastic_inertia_loads(
    member: BodyMember, eta, rate, acceleration, omega: float, alpha: float
) -> NodalLoads:
    """The member's inertia beyond its frame's rigid field as consistent nodal loads (eq F11):
    a material point's displacement r(x) from its rest place (the beam model's field, body
    frame) accelerates relative to the frame's rigid field at a_rel = r̈ + 2ω·J·ṙ + (α·J −
    ω²)·r (J the quarter turn); its load density −μ·a_rel is projected on the element shape
    functions (linear along the chord, Hermite across it, so each node also gets a moment) by
    Gauss quadrature, exactly. The resultant is the member's −∫μ·a_rel exactly, and the moment
    about a point on the chord too; the loads act at the nodes' places now."""
    red = member.reduced
    n_nodes = len(red.nodes)
    f = np.zeros((n_nodes, 3))  # (u, w, θ) of each node, the chord's axes
    for el in _gauss(red):
        e, ln, xi, w = el.index, el.length, el.xi, el.weights
        z = fields(red, red.nodes[e] + ln * xi)[:, 1:]
        r, rd, rdd = (z @ np.asarray(q, float) for q in (eta, rate, acceleration))
        a_rel = rdd + 2j * omega * rd + (1j * alpha - omega**2) * r
        along, across = -w * a_rel.real, -w * a_rel.imag
        f[e, 0] += along @ (1 - xi)
        f[e + 1, 0] += along @ xi
        hermite = (1 - 3 * xi**2 + 2 * xi**3, ln * (xi - 2 * xi**2 + xi**3))
        f[e, 1] += across @ hermite[0]
        f[e, 2] += across @ hermite[1]
        f[e + 1, 1] += across @ (3 * xi**2 - 2 * xi**3)
        f[e + 1, 2] += across @ (ln * (xi**3 - xi**2))
    e_, n_ = member.axis, np.array([-member.axis[1], member.axis[0]])
    x = red.shapes @ np.asarray(eta, float)
    displaced = np.outer(x[0::3], e_) + np.outer(x[1::3], n_)
    rest = member.root + np.outer(red.nodes, e_)
    forces = np.outer(f[:, 0], e_) + np.outer(f[:, 1], n_)
    return NodalLoads(rest + displaced, forces, f[:, 2])


def moved_load_couples(member: BodyMember, eta, field) -> np.ndarray:
    """(n_nodes,) couples [N·m]: the member's weight and rigid-field inertia, μ·field(p) per
    length (``field``: body-frame p (k, 2) → (k, 2) [m/s²], g − a of the rigid field), acting
    at each material point's place now rather than at rest, ∫ r × μ·field dx, per element
    split between its two nodes as ∫ (1 − ξ)·… and ∫ ξ·… (their sum exact)."""
    red = member.reduced
    e_, n_ = member.axis, np.array([-member.axis[1], member.axis[0]])
    out = np.zeros(len(red.nodes))
    for el in _gauss(red):
        e, xi, w = el.index, el.xi, el.weights
        x = red.nodes[e] + el.length * xi
        z = fields(red, x)[:, 1:] @ np.asarray(eta, float)
        r = np.outer(z.real, e_) + np.outer(z.imag, n_)
        load = w[:, None] * field(member.root + np.outer(x, e_))
        density = r[:, 0] * load[:, 1] - r[:, 1] * load[:, 0]
        out[e] += density @ (1 - xi)
        out[e + 1] += density @ xi
    return out


def _section_at(sections: tuple[Section, ...], x: float) -> Section:
    """The section at ``x`` [m] from the root."""
    edge = 0.0
    for s in sections:
        edge += s.length
        if x <= edge:
            return s
    return sections[-1]


def machine_member(machine, name: str, loads=()) -> BodyMember:
    """The member of the flexible body ``name`` of a machine (config.machine.Machine): its
    interfaces are the body's points that joints, cylinder ends and a run's
    prescribed ``loads`` ((name, body, point)) load."""
    f = machine.bodies[name].flexible
    sections = tuple(
        Section(s.length, s.bending_stiffness, s.axial_stiffness, s.mass_per_length)
        for s in f.sections
    )
    points = {p: tuple(xy) for p, xy in machine.bodies[name].points.items()}
    interfaces = member_interfaces(machine, name, loads)
    turning = turning_interfaces(machine, name, interfaces)
    return body_member(
        points, f.root, f.tip, sections, interfaces, f.modes, f.damping_ratio, turning
    )


@dataclass(frozen=True)
class MemberInertia:
    """A flexible body's inertia split between its member's particles and the rest of the
    body (fittings, pins, the part ``mass`` has beyond ∫μ), body frame."""

    particle_mass: float  # [kg] each
    particles: np.ndarray  # (n, 2, 1 + n_q): particle k at particles[k] @ [1; η] [m]
    rest_mass: float  # [kg]
    rest_centre: np.ndarray  # (2,) [m]
    rest_inertia: float  # about the rest's own centre [kg·m²]


def member_inertia(
    member: BodyMember, mass: float, centre: tuple[float, float], inertia: float
) -> MemberInertia:
    """The member's equivalent particles in the body frame and the rest of a body of ``mass``
    [kg], mass centre ``centre`` [m] and central ``inertia`` [kg·m²] (the whole body, as the
    machine file states it): the rest has the body's mass, first and second moments minus the
    member's. Raises ValueError when the member alone has more rotational inertia about the
    body's origin than the body."""
    masses, rows = equivalent_particles(*local_moments(member.reduced))
    e, n = member.axis, np.array([-member.axis[1], member.axis[0]])
    body_rows = e[None, :, None] * rows[:, 0:1, :] + n[None, :, None] * rows[:, 1:2, :]
    body_rows[:, :, 0] += member.root
    at_rest = body_rows[:, :, 0]
    m_mem = float(masses.sum())
    rest = mass - m_mem
    c = np.asarray(centre, float)
    first = mass * c - masses @ at_rest
    polar = inertia + mass * float(c @ c) - float(masses @ np.sum(at_rest**2, axis=1))
    rest_c = first / rest if rest > 1e-9 * mass else np.zeros(2)
    rest_i = polar - rest * float(rest_c @ rest_c)
    if rest_i < -1e-9 * max(inertia, 1.0):
        raise ValueError(
            f"the member's inertia about the body's origin exceeds the body's by "
            f"{-rest_i:.4g} kg·m²: inertia is too small for the sections' mass_per_length"
        )
    return MemberInertia(float(masses[0]), body_rows, max(rest, 0.0), rest_c, max(rest_i, 0.0))


def spin_rate(
    inertia: MemberInertia,
    alpha: np.ndarray,
    omega: np.ndarray,
    eta: np.ndarray,
    deta: np.ndarray,
    ddeta: np.ndarray,
) -> np.ndarray:
    """The rate of angular momentum [N·m] of a flexible body about its (moving) mass centre at
    n samples: the I·α of a rigid body's moment balance, with the elastic motion (docs/flexible.md
    eq F8). With every mass point's position p in the body frame (the particles' P_k·[1; η], the
    rest's centre) and c their mass centre,

        Ḣ_c = Σ m (p − c) × (p'' + 2ω·J·p' + α·J·p − ω²·p) + I_rest·α,

    J the quarter turn (cross products are the same in the body frame as in the ground frame,
    and the origin's acceleration drops out since Σ m (p − c) = 0). ``alpha``, ``omega``: (n,)
    the frame's [rad/s², rad/s]; ``eta``, ``deta``, ``ddeta``: (n, n_q)."""
    ns = alpha.shape[0]

    def with_one(x, lead):
        return np.hstack([np.full((ns, 1), lead), x])

    pk = np.einsum("kaj,sj->ska", inertia.particles, with_one(eta, 1.0))
    vk = np.einsum("kaj,sj->ska", inertia.particles, with_one(deta, 0.0))
    ak = np.einsum("kaj,sj->ska", inertia.particles, with_one(ddeta, 0.0))
    m_p, m_r = inertia.particle_mass, inertia.rest_mass
    rest = np.broadcast_to(inertia.rest_centre, (ns, 1, 2))
    p = np.concatenate([pk, rest], axis=1)
    v = np.concatenate([vk, np.zeros((ns, 1, 2))], axis=1)
    a = np.concatenate([ak, np.zeros((ns, 1, 2))], axis=1)
    m = np.concatenate([np.full(pk.shape[1], m_p), [m_r]])
    c = np.einsum("k,ska->sa", m, p) / m.sum()

    def quarter(x):
        return np.stack([-x[..., 1], x[..., 0]], axis=-1)

    w, al = omega[:, None, None], alpha[:, None, None]
    rel = a + 2.0 * w * quarter(v) + al * quarter(p) - w * w * p
    d = p - c[:, None, :]
    cross = d[..., 0] * rel[..., 1] - d[..., 1] * rel[..., 0]
    return cross @ m + inertia.rest_inertia * alpha


def _chord_place(body):
    """p → (station along the flexible body's chord clipped to [0, L], distance off it) [m]
    of a point of the body (config.machine.Body)."""
    import math

    f = body.flexible
    (ax, ay), (bx, by) = body.points[f.root], body.points[f.tip]
    length = math.hypot(bx - ax, by - ay)
    ex, ey = (bx - ax) / length, (by - ay) / length

    def place(p: str) -> tuple[float, float]:
        px, py = body.points[p]
        station = min(max((px - ax) * ex + (py - ay) * ey, 0.0), length)
        return station, abs(-(px - ax) * ey + (py - ay) * ex)

    return place


def member_interfaces(machine, name: str, loads=()) -> tuple[str, ...]:
    """The points of flexible body ``name`` that are loaded, through joints, cylinder ends
    and a run's prescribed loads (``loads``: (name, body, point)), and lie beyond its root along
    the chord (the root itself is clamped), in the order of their station; of points closer
    than MERGE along the chord the first by name (they share a node of the beam model). A stop
    block's pad load reaches the member through the section at its hinge, a joint already
    (mechanics.stop_geometry)."""
    body = machine.bodies[name]
    refs = [r for j in machine.joints.values() for r in j.between]
    refs += [r for c in machine.cylinders.values() for r in (c.barrel_end, c.rod_end)]
    jointed = {r.split(".")[1] for r in refs if r.split(".")[0] == name}
    jointed |= {point for _, body_name, point in loads if body_name == name}
    place = _chord_place(body)
    out: dict[float, str] = {}
    for p in sorted(jointed):
        s = place(p)[0]
        if p != body.flexible.root and s > MERGE and all(abs(s - t) > MERGE for t in out):
            out[s] = p
    return tuple(out[s] for s in sorted(out))


def turning_interfaces(machine, name: str, interfaces: tuple[str, ...]) -> tuple[str, ...]:
    """The interfaces of flexible body ``name`` whose section's rotation is a coordinate too:
    those where a moment enters the member, so that a static load there is represented
    exactly: a pin off the chord (by more than MERGE: its force has a moment d × F about the
    chord's node) and the hinge of a stop block the body carries or bears the pad of (the pad
    force's moment about the hinge enters there, mechanics.stop_geometry). The clamped root
    needs none."""
    from loadcalc.mechanics.stop_geometry import hinge_joint

    place = _chord_place(machine.bodies[name])
    hinges = set()
    for stop in machine.stops.values():
        if name in (stop.body, stop.relative_to):
            _, on_body, on_carrier = hinge_joint(machine, stop.body, stop.relative_to)
            hinges.add(place(on_body if name == stop.body else on_carrier)[0])
    return tuple(
        p
        for p in interfaces
        if place(p)[1] > MERGE or any(abs(place(p)[0] - h) <= MERGE for h in hinges)
    )
