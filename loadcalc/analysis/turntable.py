"""The bodies' inertial loads when the working plane slews on its turntable (docs/swing.md,
eqs S1, S7–S8): arrays over samples, from the sampled planar motion and the slew.

In the turntable's frame T (x forward, y up, z = x × y) turning at Ω = ω·ŷ about the slew axis
x = x_s, a body's mass centre at r = (x − x_s, y, 0) and its angular velocity ω·ŷ + θ'·ẑ give

    a = a_rel − ω²·(x − x_s)·x̂ − (2ω·ẋ + ω'·(x − x_s))·ẑ                     (S7)
    dH/dt = (d(I_xy·ω)/dt + I_zz·θ'·ω,  d(I_yy·ω)/dt,  I_zz·θ'' − I_xy·ω²)      (S8)

with I_xx, I_yy, I_xy the body's in-plane inertia tensor on T's axes (it turns with θ). The
in-plane parts (x, y of a; z of dH/dt) enter the planar pin reactions; the rest is across the
plane: the lateral direction s = −ẑ is the way a positive slew moves a point ahead of the
axis."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.numeric.model import NumericModel


class YawProperties(NamedTuple):
    """Per body of the topology (its order)."""

    mass: np.ndarray  # (n_body,) [kg] (a cylinder's part × count)
    inertia: np.ndarray  # (n_body,) I_zz about the mass centre [kg·m²]
    tensor: np.ndarray  # (n_body, 3) I_xx, I_yy, I_xy on the body frame's axes [kg·m²]
    angle_index: np.ndarray  # (n_body,) int: the q index of the body frame's angle


def yaw_properties(model: NumericModel) -> YawProperties:
    """Masses, inertias and in-plane inertia tensors of the bodies of a machine that swings
    (every rigid body's ``out_of_plane_inertia``; a cylinder's barrel and rod slender along
    their axis, the frame's x: (0, I_zz, 0))."""
    machine, topo = model.machine, model.topology
    mass, inertia = body_mass_properties(model)
    q_names = (*topo.q_ind, *topo.q_dep)
    tensor, angle = [], []
    for b, i_zz in zip(topo.bodies, inertia, strict=True):
        if b.kind == "rigid":
            tensor.append(machine.bodies[b.name].out_of_plane_inertia.tensor())
            angle.append(q_names.index(f"th_{b.name}"))
        else:
            tensor.append((0.0, i_zz, 0.0))
            angle.append(q_names.index(f"psi_{b.cylinder}"))
    return YawProperties(mass, inertia, np.array(tensor, float), np.array(angle, dtype=np.int64))


def turned_tensor(tensor: np.ndarray, angle: np.ndarray) -> tuple[np.ndarray, ...]:
    """(I_xx, I_yy, I_xy) on T's axes of bodies at ``angle`` (n, n_body) [rad]: R·I·Rᵀ."""
    c, s = np.cos(angle), np.sin(angle)
    ixx, iyy, ixy = tensor[:, 0], tensor[:, 1], tensor[:, 2]
    t_xx = c * c * ixx - 2.0 * s * c * ixy + s * s * iyy
    t_yy = s * s * ixx + 2.0 * s * c * ixy + c * c * iyy
    t_xy = s * c * (ixx - iyy) + (c * c - s * s) * ixy
    return t_xx, t_yy, t_xy


class SlewingInertia(NamedTuple):
    """The bodies' inertial loads on a slewing turntable, per sample and body."""

    acc: np.ndarray  # (n, n_body, 2) in-plane acceleration of the mass centre, eq S7 [m/s²]
    spin: np.ndarray  # (n, n_body) z rate of angular momentum about it, eq S8 [N·m]
    lateral_acc: np.ndarray  # (n, n_body) its acceleration along s = −ẑ [m/s²]
    spin_x: np.ndarray  # (n, n_body) x rate of angular momentum, eq S8 [N·m]
    spin_y: np.ndarray  # (n, n_body) y rate of angular momentum [N·m]


def slewing_inertia(
    props: YawProperties,
    axis_x: float,
    cm_pos: np.ndarray,
    cm_vel: np.ndarray,
    cm_acc: np.ndarray,
    angle: np.ndarray,
    omega: np.ndarray,
    alpha: np.ndarray,
    rate: np.ndarray,
    rate_dot: np.ndarray,
) -> SlewingInertia:
    """Eqs S7–S8 from the planar motion in T (mass centres (n, n_body, 2), their velocity and
    acceleration; angles, rates, angular accelerations (n, n_body)) and the slew rate ω and
    its derivative (n,)."""
    w, wd = rate[:, None], rate_dot[:, None]
    arm = cm_pos[:, :, 0] - axis_x
    acc = cm_acc.copy()
    acc[:, :, 0] -= w * w * arm
    t_xx, t_yy, t_xy = turned_tensor(props.tensor, angle)
    i_zz = props.inertia[None, :]
    spin = i_zz * alpha - t_xy * w * w
    lateral = 2.0 * w * cm_vel[:, :, 0] + wd * arm
    # d(I_xy)/dt = (I_xx − I_yy)·θ', d(I_yy)/dt = 2·I_xy·θ' (R·I·Rᵀ turning at θ')
    spin_x = t_xy * wd + (t_xx - t_yy) * omega * w + i_zz * omega * w
    spin_y = t_yy * wd + 2.0 * t_xy * omega * w
    return SlewingInertia(acc, spin, lateral, spin_x, spin_y)


class LateralSection(NamedTuple):
    """The bodies outboard of a joint of the boom–stick–bucket chain, and the pins of the
    inboard body that pass their loads across the working plane (the joint's among them)."""

    joint: str  # the chain joint the resultant is taken about
    bodies: tuple[int, ...]  # the outboard bodies (topology order)
    pins: tuple[str, ...]  # the joints between them and the inboard side


def lateral_sections(model: NumericModel) -> tuple[LateralSection, ...]:
    """Per joint of the chain from ground to the tool (analysis.chain): the bodies connected to
    the joint's child link once its parent link (and ground) are taken away, a cylinder's barrel
    and rod together. Empty for a machine without such a chain."""
    from loadcalc.analysis.chain import ChainError, build_chain
    from loadcalc.config.machine import GROUND

    try:
        chain = build_chain(model.machine)
    except ChainError:
        return ()
    topo = model.topology
    names = [b.name for b in topo.bodies]
    links: dict[str, set[str]] = {n: set() for n in [*names, GROUND]}
    for j in topo.joints:
        links[j.on].add(j.by)
        links[j.by].add(j.on)
    for b in topo.bodies:
        if b.kind == "barrel":
            links[b.name].add(f"{b.cylinder}_rod")
            links[f"{b.cylinder}_rod"].add(b.name)
    out = []
    for i, (body, joint) in enumerate(zip(chain.bodies, chain.joints, strict=True)):
        cut = {GROUND, chain.bodies[i - 1] if i else GROUND}
        seen, todo = {body}, [body]
        while todo:
            for other in links[todo.pop()] - cut - seen:
                seen.add(other)
                todo.append(other)
        pins = tuple(
            j.name
            for j in topo.joints
            if (j.on in seen) != (j.by in seen) and not {j.on, j.by} - (seen | cut)
        )
        out.append(LateralSection(joint, tuple(k for k, n in enumerate(names) if n in seen), pins))
    return tuple(out)


def lateral_resultants(
    sections: tuple[LateralSection, ...],
    props: YawProperties,
    slewing: SlewingInertia,
    cm_pos: np.ndarray,
    joint_pos: np.ndarray,
    joint_names: tuple[str, ...],
    loads: tuple[tuple[int, np.ndarray, np.ndarray], ...],
) -> dict[str, np.ndarray]:
    """Eq S9: per section, what its inboard pins pass to the outboard bodies across the
    working plane, the force F_s along s (+ to the left) [N] and its moments about the chain
    joint on T's x and y axes [N·m], (n, 3): the bodies' d'Alembert loads −m·a_s and
    −dH_x,y/dt (eqs S7–S8) less the lateral loads on them (``loads``: per lateral load its
    body, its point (n, 2) and its force (n,)), with the sign of a reaction (the force the
    pins apply). A force F_s at r − P = (dx, dy) has the moments (−dy·F_s, dx·F_s)."""
    out = {}
    for sec in sections:
        p = joint_pos[:, joint_names.index(sec.joint), :]
        total = np.zeros((cm_pos.shape[0], 3))
        for b in sec.bodies:
            f = props.mass[b] * slewing.lateral_acc[:, b]  # the pins' share of m·a_s
            d = cm_pos[:, b, :] - p
            total[:, 0] += f
            total[:, 1] += -d[:, 1] * f + slewing.spin_x[:, b]
            total[:, 2] += d[:, 0] * f + slewing.spin_y[:, b]
        for body, point, force in loads:
            if body in sec.bodies:
                d = point - p
                total[:, 0] -= force
                total[:, 1] -= -d[:, 1] * force
                total[:, 2] -= d[:, 0] * force
        out[sec.joint] = total
    return out
