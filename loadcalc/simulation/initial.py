"""Initial state of a run: the pose at the given lengths, at rest, with chamber pressures in
static equilibrium (no start-up transient)."""

from __future__ import annotations

import numpy as np

from loadcalc.config.machine import Machine
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.hydraulics.chamber import piston_area, rod_side_area


def holding_forces(model: NumericModel, q: np.ndarray, external: np.ndarray | None = None):
    """Cylinder forces [N] that hold pose q at rest against gravity (and external loads).

    Solves Σ_k B_k·λ_k = 0 on the independent rows of Kane's equations (u = 0, u' = 0): the
    static balance by virtual work.
    """
    gen = model.generalised_forces(q)
    names = model.topology.load_names
    cyl = [f"F_{c}" for c in model.topology.cylinders]
    n = len(cyl)  # the cylinders' rows (of a flexible machine, q is its elastic equilibrium)
    gen = {name: g[:n] for name, g in gen.items()}
    b_cyl = np.column_stack([gen[c] for c in cyl])
    rhs = -gen["gravity"] * model.machine.gravity
    if external is not None:
        ext_names = names[1 + len(cyl) :]
        for name, value in zip(ext_names, external, strict=True):
            rhs = rhs - gen[name] * value
    return np.linalg.solve(b_cyl, rhs)


def elastic_equilibrium(
    model: NumericModel, lengths, external: np.ndarray | None = None, tol: float = 1e-12
) -> np.ndarray:
    """The pose q at cylinder ``lengths`` [m] in which the flexible members rest deflected
    under gravity and the external loads, held by the cylinders: Newton on every independent
    row of Kane's equations at u = u' = 0 (docs/flexible.md eq F7),

        F0(q(η)) + B(q(η))·λ(F) = 0,  unknowns the cylinder forces F and the elastic η,

    its Jacobian exact in F (B's cylinder columns) and by central differences in η. A rigid
    machine's pose is model.assemble(lengths)."""
    q = model.assemble(lengths)
    n, n_el = model.n_cyl, model.n_el
    if n_el == 0:
        return q
    lengths = np.asarray(lengths, float)

    def rows(eta, guess):
        qe = model.assemble(np.concatenate([lengths, eta]), guess=guess)
        _, f0, b = model.mass_forcing(qe, np.zeros(qe.size))
        lam = model.loads()
        if external is not None:
            lam[1 + n :] = external
        return f0[: n + n_el] + b[: n + n_el] @ lam, b[: n + n_el, 1 : 1 + n], qe

    eta = np.zeros(n_el)
    force = np.zeros(n)
    scale = max(1e-6, float(np.max(np.abs(lengths))) * 1e-7)
    for _ in range(30):
        r, b_cyl, q = rows(eta, q[model.n_ind :])
        residual = r + b_cyl @ force
        jac = np.empty((n + n_el, n + n_el))
        jac[:, :n] = b_cyl
        for j in range(n_el):
            d = np.zeros(n_el)
            d[j] = scale
            rp, bp, _ = rows(eta + d, q[model.n_ind :])
            rm, bm, _ = rows(eta - d, q[model.n_ind :])
            jac[:, n + j] = ((rp + bp @ force) - (rm + bm @ force)) / (2 * scale)
        step = np.linalg.solve(jac, -residual)
        force += step[:n]
        eta += step[n:]
        if np.max(np.abs(step[n:])) < tol:
            break
    return model.assemble(np.concatenate([lengths, eta]), guess=q[model.n_ind :])


def static_pressures(machine: Machine, forces: np.ndarray, p_other: float, p_tank: float):
    """(P_pis, P_rod) [Pa] giving each cylinder's holding force, the unloaded chamber at
    ``p_other``: a pushing force is carried by the piston side, a pulling one by the rod side."""
    p_pis, p_rod = [], []
    for force, cyl in zip(forces, machine.cylinders.values(), strict=True):
        a_p = piston_area(cyl.bore) * cyl.count
        a_r = rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count
        if force >= a_p * p_other - a_r * p_other:
            p_pis.append((force + a_r * p_other) / a_p)
            p_rod.append(p_other)
        else:
            p_pis.append(p_other)
            p_rod.append((a_p * p_other - force) / a_r)
    return np.maximum(np.array(p_pis), p_tank), np.maximum(np.array(p_rod), p_tank)
