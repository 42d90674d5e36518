"""Closed-valve hydraulic stiffness of each cylinder ([H] eq 13: β·A²/V of each chamber) and
the modes of the linkage clamped by its oil columns (the mass matrix reduced to the cylinder
lengths, the oil springs plus gravity's ∂²V/∂L²). SI units: N/m, kg, Hz."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.assembly import assemble_path
from loadcalc.numeric.model import NumericModel


@dataclass(frozen=True)
class CylinderStiffness:
    """Closed-valve oil-column stiffness of one cylinder (its ``count`` in parallel)."""

    cylinder: str
    function: str
    area_piston: float  # A_p [m²]
    area_rod: float  # A_r [m²]
    volume_piston: float  # V_p at the pose, dead and hose volume included [m³]
    volume_rod: float  # V_r [m³]
    k_piston: float  # β·A_p²/V_p [N/m]
    k_rod: float  # β·A_r²/V_r [N/m]

    @property
    def k(self) -> float:
        """K = β·(A_p²/V_p + A_r²/V_r) [N/m], the two chambers in parallel."""
        return self.k_piston + self.k_rod


def hydraulic_stiffness(model: NumericModel, lengths) -> list[CylinderStiffness]:
    """[H] eqs (11)–(13) per cylinder at cylinder ``lengths`` [m]: the chamber volumes are the
    solver's (loadcalc/hydraulics/chamber.py: stroke × area + dead volume, hoses included).
    Needs a hydraulics section with a function for every cylinder (ValueError)."""
    from loadcalc.physics.hydraulics.chamber import (
        chamber_stiffness,
        piston_area,
        piston_volume,
        rod_side_area,
        rod_volume,
    )

    hyd = model.machine.hydraulics
    if hyd is None:
        raise ValueError("the machine has no hydraulics section (chamber volumes, bulk modulus)")
    by_cylinder = {f.cylinder: (name, f) for name, f in hyd.functions.items()}
    out = []
    for (cname, cyl), length in zip(model.machine.cylinders.items(), lengths, strict=True):
        if cname not in by_cylinder:
            raise ValueError(f"cylinder '{cname}' has no hydraulic function (no chamber volumes)")
        fname, f = by_cylinder[cname]
        a_p = piston_area(cyl.bore) * cyl.count
        a_r = rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count
        stroke, full = float(length) - cyl.length_min, cyl.length_max - cyl.length_min
        v_p = piston_volume(stroke, a_p, f.dead_volume_piston)
        v_r = rod_volume(stroke, full, a_r, f.dead_volume_rod)
        k_p = chamber_stiffness(hyd.bulk_modulus, a_p, v_p)
        k_r = chamber_stiffness(hyd.bulk_modulus, a_r, v_r)
        out.append(CylinderStiffness(cname, fname, a_p, a_r, v_p, v_r, k_p, k_r))
    return out


def speed_basis(model: NumericModel, q) -> np.ndarray:
    """T = ∂u/∂u_ind (o×p): all generalised speeds per unit rate of each cylinder."""
    eye = np.eye(model.n_ind)
    return np.column_stack([model.speeds(q, e) for e in eye])


def reduced_mass_matrix(model: NumericModel, q) -> np.ndarray:
    """The mass matrix in the cylinder lengths (the engine's independent coordinates) [kg]:
    Kane's dynamical rows (p×o, the constrained partial velocities) times T = ∂u/∂u_ind,
    symmetrised (it is symmetric to round-off)."""
    q = np.asarray(q, float)
    mm, _, _ = model.mass_forcing(q, np.zeros(q.size))
    m = mm[: model.n_ind] @ speed_basis(model, q)
    return 0.5 * (m + m.T)


def tip_per_length(model: NumericModel, q) -> np.ndarray:
    """∂(x, y)_tip/∂L (2×p) [m/m]: the tool tip's velocity per unit rate of each cylinder."""
    t = speed_basis(model, q)
    zero = np.zeros(t.shape[0])
    return np.column_stack(
        [model.body_kinematics(q, t[:, k], zero).tool_vel[0] for k in range(t.shape[1])]
    )


@dataclass(frozen=True)
class ClampedModes:
    """Linearised free vibration of the linkage with every valve closed: M·δL'' + K·δL = 0."""

    frequency_hz: np.ndarray  # (p,) ascending [Hz]
    shapes: np.ndarray  # (p, p) column k: cylinder-length ratios of mode k, largest |·| = 1 [-]
    tip: np.ndarray  # (2, p) tip motion per unit of the normalised mode shape [m/m]
    mass: np.ndarray  # (p, p) reduced mass matrix [kg]
    stiffness: np.ndarray  # (p, p) K: the oil columns' (diagonal), plus gravity's if asked [N/m]
    vectors: np.ndarray  # (p, p) mass-normalised eigenvectors (φᵀ·M·φ = I) [1/√kg]


def gravity_stiffness(model: NumericModel, q, step: float = 1e-5) -> np.ndarray:
    """∂²V/∂L² (p×p) [N/m]: the change of gravity's generalised force on the cylinder lengths
    with the pose, −∂Q_g/∂L, by central differences (``step`` [m]) over assembled poses,
    symmetrised. Of order m·g·(lever ratio)²/L: ~1 % of the oil columns' K on a dredge."""
    q = np.asarray(q, float)
    lengths = q[: model.n_ind]
    g = model.machine.gravity
    out = np.empty((model.n_ind, model.n_ind))
    for j in range(model.n_ind):
        e = np.zeros(model.n_ind)
        e[j] = step
        qa = assemble_path(model, lengths + e, q_start=q)[0]
        qb = assemble_path(model, lengths - e, q_start=q)[0]
        qg_a = model.generalised_forces(qa)["gravity"] * g
        qg_b = model.generalised_forces(qb)["gravity"] * g
        out[:, j] = -(qg_a - qg_b) / (2.0 * step)
    return 0.5 * (out + out.T)


def clamped_modes(model: NumericModel, q, stiffness=None, gravity: bool = True) -> ClampedModes:
    """Natural frequencies and mode shapes of the hydraulically clamped linkage at pose q:
    the generalized eigenproblem K·φ = ω²·M·φ (scipy.linalg.eigh) with M the mass matrix
    reduced to the cylinder lengths and K = diag(β·(A_p²/V_p + A_r²/V_r)) ([H] eq 13), plus,
    with ``gravity``, gravity's stiffness ∂²V/∂L² (:func:`gravity_stiffness`; [H]'s springs
    alone with ``gravity=False``). Linear about a static equilibrium at q: the seal friction
    and the port reliefs are left out (closed valves, small motion)."""
    from scipy.linalg import eigh

    q = np.asarray(q, float)
    if stiffness is None:
        stiffness = [s.k for s in hydraulic_stiffness(model, q[: model.n_ind])]
    k = np.diag(np.asarray(stiffness, float))
    if gravity:
        k = k + gravity_stiffness(model, q)
    m = reduced_mass_matrix(model, q)
    w2, vec = eigh(k, m)
    shapes = vec / vec[np.argmax(np.abs(vec), axis=0), np.arange(vec.shape[1])]
    return ClampedModes(
        frequency_hz=np.sqrt(np.maximum(w2, 0.0)) / (2.0 * np.pi),
        shapes=shapes,
        tip=tip_per_length(model, q) @ shapes,
        mass=m,
        stiffness=k,
        vectors=vec,
    )
