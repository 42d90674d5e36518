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
    b_cyl = np.column_stack([gen[c] for c in cyl])
    rhs = -gen["gravity"] * model.machine.gravity
    if external is not None:
        ext_names = names[1 + len(cyl) :]
        for name, value in zip(ext_names, external, strict=True):
            rhs = rhs - gen[name] * value
    return np.linalg.solve(b_cyl, rhs)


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
