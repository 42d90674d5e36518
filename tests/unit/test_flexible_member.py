"""The reduced flexible member (loadcalc.mechanics.flexible_member) against Euler–Bernoulli
beam theory and a second formulation (rigid finite elements, tests/reference/rfem.py).

Tolerances: the static deflection under a pin load is exact for the Craig–Bampton model (its
constraint modes are the static shapes, and Hermite cubics are exact for point loads at
nodes), so 1e-9; the frequencies converge from above with the fixed-interface modes kept
(Rayleigh–Ritz), 1 % is the issue's bound for the first two; the equivalent point masses match
the moments they are built from to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.mechanics.flexible_member import (
    Section,
    body_member,
    equivalent_particles,
    fields,
    local_moments,
    reduce,
)
from tests.reference import rfem

E_STEEL = 2.1e11
L = 12.0  # a dredge boom's length [m]
EI = 4.486e9  # [N·m²]: 25.2 mm under 20 t at the tip of 12 m (test_hydraulic_handbook_beam)
EA = E_STEEL * 0.1  # a 0.1 m² box section [N]
MU = 800.0  # [kg/m]
BEAM = (Section(L, EI, EA, MU),)
CLAMPED_FREE = np.array([1.875104069, 4.694091133])  # β_n·L of a clamped–free beam
W0 = np.sqrt(EI / (MU * L**4))  # ω_n = (β_n L)²·W0


def _tip_deflection(member, force=1.0):
    """The tip's transverse deflection under a transverse tip force (the tip is interface 0)."""
    shape = member.displacement(member.interfaces[0])
    q = np.linalg.solve(member.stiffness, shape[1] * force)
    return float((shape @ q)[1])


def _bending_frequencies(member):
    """The member's frequencies [rad/s] whose mode shapes are mostly transverse."""
    from scipy.linalg import eigh

    w2, vec = eigh(member.stiffness, member.mass)
    out = []
    for k in range(len(w2)):
        x = member.shapes @ vec[:, k]
        if np.linalg.norm(x[1::3]) > np.linalg.norm(x[0::3]):
            out.append(np.sqrt(w2[k]))
    return np.array(out)


def test_the_static_tip_deflection_is_beam_theory():
    """F·L³/(3·E·I) for the prismatic cantilever; ∫(L − x)²/EI dx for one of two sections."""
    member = reduce(BEAM, (L,), n_modes=2)
    assert _tip_deflection(member) == pytest.approx(L**3 / (3 * EI), rel=1e-9)
    two = (Section(5.0, 2 * EI, EA, MU), Section(7.0, EI, EA, MU))
    exact = (L**3 - 7.0**3) / (3 * 2 * EI) + 7.0**3 / (3 * EI)  # ∫_0^5 (L−x)²/2EI + ∫_5^12 …
    assert _tip_deflection(reduce(two, (L,), n_modes=1)) == pytest.approx(exact, rel=1e-9)


def test_a_moment_at_a_turning_interface_bends_the_beam_exactly():
    """With the tip's rotation an interface coordinate too (a stop block's hinge), a tip
    moment M gives w = M·L²/(2·EI) and θ = M·L/EI exactly (Hermite cubics hold a linear moment
    exactly); without it, two fixed-interface modes alone give a tip rotation off by more than
    5 % (the moment has no static shape to go to)."""
    turning = reduce(BEAM, (L,), n_modes=2, turning_points=(L,))
    tip = 3 * turning.interfaces[0]
    assert turning.n_q == 3 + 2
    x = turning.shapes @ np.linalg.solve(turning.stiffness, turning.shapes[tip + 2])
    assert x[tip + 1] == pytest.approx(L**2 / (2 * EI), rel=1e-9)
    assert x[tip + 2] == pytest.approx(L / EI, rel=1e-9)
    plain = reduce(BEAM, (L,), n_modes=2)
    x = plain.shapes @ np.linalg.solve(plain.stiffness, plain.shapes[tip + 2])
    assert abs(x[tip + 2] / (L / EI) - 1.0) > 0.05
    with pytest.raises(ValueError, match="turning point must be an interface"):
        reduce(BEAM, (L,), n_modes=2, turning_points=(6.0,))


def test_hydraulic_handbook_beam():
    """[H]'s prismatic beam: 25.2 mm under 20 t. Its figure's dimensions are not given; at the
    12 m of the boom it compares with, steel, the section is I = F·L³/(3·E·δ) = 0.02136 m⁴ (a
    box 1.12 m deep, 0.60 m wide, with 40 mm walls has 0.0214 m⁴), and 45 t gives the 6 cm it
    quotes for the machine (56.7 mm, rounded)."""
    force = 20_000 * 9.81
    inertia = force * L**3 / (3 * E_STEEL * 0.0252)
    assert inertia == pytest.approx(0.02136, rel=1e-3)
    b, h, t = 0.60, 1.12, 0.040
    box = (b * h**3 - (b - 2 * t) * (h - 2 * t) ** 3) / 12.0
    assert box == pytest.approx(inertia, rel=0.01)
    member = reduce((Section(L, E_STEEL * box, EA, MU),), (L,), n_modes=2)
    assert _tip_deflection(member, force) == pytest.approx(0.0252, rel=0.01)
    at_45 = _tip_deflection(member, 45_000 * 9.81)  # [H]: "approximately 45 tons (…@6cm)"
    assert at_45 == pytest.approx(45 / 20 * 0.0252, rel=0.01) and round(at_45, 2) == 0.06


def test_clamped_free_frequencies_converge_to_euler_bernoulli():
    """The first two bending frequencies within 1 % with two fixed-interface modes, and from
    above as modes are added (the reduced model is a Rayleigh–Ritz subspace of the beam
    model's)."""
    exact = CLAMPED_FREE**2 * W0
    table = {}
    for n_modes in (0, 1, 2, 3, 4):
        w = _bending_frequencies(reduce(BEAM, (L,), n_modes=n_modes))
        table[n_modes] = w[:2] / exact[: len(w[:2])] - 1.0
    assert abs(table[2][0]) < 1e-3 and abs(table[2][1]) < 0.01
    for n in (2, 3):
        assert np.all(table[n + 1] <= table[n] + 1e-12) and np.all(table[n] > -1e-3)


def _rigid_and_elastic_mass(member):
    """Small motion about the straight member: [θ, q], θ the rotation of the member's frame
    about its root. A point moves by i·θ·x + Z_q·q in the complex form, so the mass matrix is
    [[Re C00, Im C0q], [Im C0q ᵀ, Re Cqq]] from the member's moments."""
    _, _, c = local_moments(member)
    n = member.n_q
    m = np.zeros((n + 1, n + 1))
    m[0, 0] = c[0, 0].real
    m[0, 1:] = m[1:, 0] = np.imag(c[0, 1:])  # Re(conj(i·x)·Z_q) = Im(x·Z_q)
    m[1:, 1:] = c[1:, 1:].real
    return m


def test_pinned_pinned_frequencies_through_the_frame_coupling():
    """The member in its floating frame, root pinned and tip on a roller: the frame's rotation
    and the elastic coordinates coupled through the member's moments give (nπ)²·W0 within
    1 % for the first two: a check of the coupling terms the equations of motion use."""
    from scipy.linalg import eigh, null_space

    member = reduce(BEAM, (L,), n_modes=4)
    m = _rigid_and_elastic_mass(member)
    k = np.zeros_like(m)
    k[1:, 1:] = member.stiffness
    tip = member.displacement(member.interfaces[0])
    z = null_space(np.concatenate([[L], tip[1]])[None, :])  # w(L) = θ·L + w_q(L)·q = 0
    w = np.sqrt(np.abs(eigh(z.T @ k @ z, z.T @ m @ z, eigvals_only=True)))
    bending = [x for x in w if x < 200 * W0][:2]  # below the axial modes
    exact = (np.pi * np.array([1.0, 2.0])) ** 2 * W0
    assert np.allclose(bending, exact, rtol=0.01), (bending, exact)


def test_the_rigid_element_chain_agrees():
    """A second formulation: 32 rigid elements joined by springs of the divisions' bending
    stiffness (Kruszewski's RFEM) give the modal member's first two frequencies within 0.5 %
    and its static tip deflection within 1/(4n²) (the midpoint rule's error)."""
    chain = rfem.chain((rfem.Section(L, EI, MU),), 32)
    modal = _bending_frequencies(reduce(BEAM, (L,), n_modes=3))[:2]
    assert np.allclose(rfem.modes(chain)[:2], modal, rtol=0.005)
    ratio = rfem.tip_flexibility(chain) / (L**3 / (3 * EI))
    assert ratio == pytest.approx(1.0 - 1.0 / (4 * 32**2), rel=1e-9)
    pp = rfem.modes(chain, "pinned-pinned")[:2]
    assert np.allclose(pp, (np.pi * np.array([1.0, 2.0])) ** 2 * W0, rtol=0.005)


def test_equivalent_point_masses_carry_the_members_inertia():
    """The sigma-point masses have the member's mass, first and second moments to round-off,
    and so its kinetic energy in a random motion (frame translation, rotation, elastic
    coordinates and rates), computed here by quadrature over the beam."""
    member = reduce((Section(5.0, 2 * EI, EA, 1.5 * MU), Section(7.0, EI, EA, MU)), (6.0, L), 2)
    total, first, second = local_moments(member)
    masses, rows = equivalent_particles(total, first, second)
    z = rows[:, 0, :] + 1j * rows[:, 1, :]
    assert masses.sum() == pytest.approx(total, rel=1e-12)
    assert np.allclose(masses @ z, first, rtol=1e-10, atol=1e-9 * abs(first).max())
    c = (z.conj().T * masses) @ z
    assert np.allclose(c, second, rtol=1e-9, atol=1e-9 * abs(second).max())
    rng = np.random.default_rng(7)
    q, qd = rng.normal(size=member.n_q) * 1e-2, rng.normal(size=member.n_q)
    vel, omega, theta = rng.normal(size=2), rng.normal(), rng.normal()
    one_q, zero_qd = np.concatenate([[1.0], q]), np.concatenate([[0.0], qd])
    rot = np.exp(1j * theta)

    def energy(local):  # local: (k, 1 + n_q) complex positions per point, weights w
        pos, rate = local @ one_q, local @ zero_qd
        v = (vel[0] + 1j * vel[1]) + rot * (1j * omega * pos + rate)
        return v

    g, wg = np.polynomial.legendre.leggauss(6)
    exact = 0.0
    for e in range(len(member.nodes) - 1):
        a, b = member.nodes[e], member.nodes[e + 1]
        x = 0.5 * (a + b) + 0.5 * (b - a) * g
        w = 0.5 * (b - a) * wg * member.element_mass_per_length[e]
        exact += 0.5 * float(w @ np.abs(energy(fields(member, x))) ** 2)
    lumped = 0.5 * float(masses @ np.abs(energy(z)) ** 2)
    assert lumped == pytest.approx(exact, rel=1e-10)


def test_section_forces_of_a_cantilever_under_a_tip_load():
    """A tip load P across the chord of the clamped member: the bending moment is P·(L − x)
    and the shear P at every station, the axial force zero; an axial tip load N gives N
    (exact: the constraint modes are the static shapes, Hermite cubics exact for point loads).
    Signs as documented: P towards +w bends the member towards +w, M = EI·w'' = P·(L − x)."""
    points = {"A": (0.0, 0.0), "B": (L, 0.0), "K": (5.0, 0.0)}
    member = body_member(points, "A", "B", BEAM, ("K", "B"), 2, 0.0)
    p, n = 2.0e5, 1.0e6
    for load, want in (((0.0, p), "bend"), ((n, 0.0), "pull")):
        f = member.point_shapes["B"].T @ np.array(load)  # generalised force of the tip load
        eta = np.linalg.solve(member.reduced.stiffness, f)[None, :]
        for x in (0.0, 5.0, 9.3):
            axial, shear, moment = member.section_forces(x, eta)[0]
            if want == "bend":
                assert moment == pytest.approx(p * (L - x), rel=1e-9)
                assert shear == pytest.approx(-p, rel=1e-9)
                assert abs(axial) < 1e-6 * p
            else:
                assert axial == pytest.approx(n, rel=1e-9)
                assert abs(moment) < 1e-6 * n
    tip = member.deflection("B", np.linalg.solve(member.reduced.stiffness, f)[None, :])
    assert tip[0, 0] == pytest.approx(n * L / EA, rel=1e-9) and abs(tip[0, 1]) < 1e-12


def test_a_pin_off_the_chord_loads_the_member_with_its_moment_exactly():
    """A pull N along the chord at a pin K mid-span, d = 0.5 m off the chord (a boom's
    cylinder lug): by beam theory the member carries the moment M = N·d from its root to K and
    none beyond, and its tip deflects by 3·M·L²/(8·EI) (θ = M·L/2EI at K, then straight).
    Exact when K's rotation is a coordinate too (as ``turning_interfaces`` makes it for a pin
    off the chord). With the (u, w) of K alone the pin displacements are still exact, but the
    moment has no static shape to go to: with two modes the root's is 14 % short and 44 % of M
    appears beyond K."""
    d, pull = 0.5, 1.0e6
    points = {"A": (0.0, 0.0), "B": (L, 0.0), "K": (L / 2, d)}
    moment = -pull * d  # the pull at +d across the chord turns the node clockwise
    stations = np.array([0.0, 3.0, 5.9, 6.1, 9.0])
    inboard = np.where(stations < L / 2, moment, 0.0)
    for turning in (("K",), ()):
        member = body_member(points, "A", "B", BEAM, ("K", "B"), 2, 0.0, turning)
        force = np.array([pull, 0.0])
        eta = np.linalg.solve(member.reduced.stiffness, member.point_shapes["K"].T @ force)
        tip = float(member.deflection("B", eta[None, :])[0, 1])
        assert tip == pytest.approx(3.0 * moment * L**2 / (8.0 * EI), rel=1e-9)
        m = np.array([member.section_forces(x, eta[None, :])[0, 2] for x in stations])
        error = np.max(np.abs(m - inboard)) / abs(moment)
        assert error < 1e-9 if turning else error > 0.1


def test_the_elastic_inertia_loads_are_the_members_momentum_rate():
    """The member's nodal inertia loads beyond its frame's rigid field (eq F11) against its
    equivalent particles (built from the member's mass moments, not from the mass matrix):
    with the frame still (ω = α = 0) and the member at rest position, their resultant is
    −Σ m·P_k·[0; η''] and their moment about the frame's origin −Σ m·p_k × P_k·[0; η''], to
    1e-9; with ω, α and η ~ 1e-4, η' too, the resultant is still the particles' −Σ m·a_rel,k
    (exact: linear), and the moment differs by the second order in η only (1e-6)."""
    from loadcalc.mechanics.flexible_member import elastic_inertia_loads, member_inertia

    points = {"A": (1.0, 2.0), "B": (1.0 + 0.8 * L, 2.0 + 0.6 * L), "K": (1.0 + 4.0, 2.0 + 3.3)}
    member = body_member(points, "A", "B", BEAM, ("K", "B"), 2, 0.0, ("K",))
    mi = member_inertia(member, 12_000.0, (5.0, 6.0), 2.0e5)
    rng = np.random.default_rng(3)
    n_q = member.reduced.n_q
    acc = rng.normal(size=n_q) * 1e-2
    quarter = np.array([[0.0, -1.0], [1.0, 0.0]])

    def particles(eta, rate, acc, omega, alpha):
        p = np.einsum("kaj,j->ka", mi.particles, np.concatenate([[1.0], eta]))
        v = np.einsum("kaj,j->ka", mi.particles, np.concatenate([[0.0], rate]))
        a = np.einsum("kaj,j->ka", mi.particles, np.concatenate([[0.0], acc]))
        rel = a + 2 * omega * v @ quarter.T + alpha * (p - mi.particles[:, :, 0]) @ quarter.T
        rel -= omega**2 * (p - mi.particles[:, :, 0])
        f = -mi.particle_mass * rel
        return f.sum(axis=0), float(np.sum(p[:, 0] * f[:, 1] - p[:, 1] * f[:, 0]))

    def nodal(loads):
        moment = loads.points[:, 0] * loads.forces[:, 1] - loads.points[:, 1] * loads.forces[:, 0]
        return loads.forces.sum(axis=0), float(moment.sum() + loads.moments.sum())

    zero = np.zeros(n_q)
    force, moment = nodal(elastic_inertia_loads(member, zero, zero, acc, 0.0, 0.0))
    want_force, want_moment = particles(zero, zero, acc, 0.0, 0.0)
    assert force == pytest.approx(want_force, rel=1e-9)
    assert moment == pytest.approx(want_moment, rel=1e-9)
    eta, rate = rng.normal(size=n_q) * 1e-4, rng.normal(size=n_q) * 1e-2
    force, moment = nodal(elastic_inertia_loads(member, eta, rate, acc, 0.7, -1.3))
    want_force, want_moment = particles(eta, rate, acc, 0.7, -1.3)
    assert force == pytest.approx(want_force, rel=1e-9)
    assert moment == pytest.approx(want_moment, rel=1e-6)  # 6e-8 measured
