"""Pin reactions recovered after the solve, by per-body Newton–Euler ([W] §2.1: Kane's method
eliminates the non-working pin forces; a design-load tool must recover them).

For every moving body i (mass m, central inertia I, mass centre c, acceleration a, angular
acceleration α, all known from the solved motion)

    Σ R_i = m·a − F_applied,      Σ (r − c) × R_i + M_reactions = I·α − M_applied,

with unknown reactions: the force at every revolute joint (on its ``on`` body, minus that on its
``by`` body) and, for every cylinder, the barrel–rod guide reaction (side force perpendicular to
the axis and a couple, on the rod by the barrel, acting at the mid-point of the two pins). The
axial barrel–rod force is the cylinder force itself, an applied load. Each sample gives
3·n_body equations for 2·(n_joint + n_cylinder) unknowns; the system is solved by least squares
and its residual — zero when the accelerations satisfy the equations of motion — is reported as
an independent check of the Kane equations.

Forces in N, moments in N·m, ground frame unless named ``local`` (the ``on`` body's frame).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.config.machine import GROUND
from loadcalc.mechanics.stop_geometry import pad_force, pad_on_flexible
from loadcalc.numeric.model import BodyKinematics, NumericModel
from loadcalc.numeric.newton_euler import newton_euler_solve


@dataclass(frozen=True)
class Reactions:
    """Pin reactions over n samples."""

    joint_names: tuple[str, ...]
    cylinder_names: tuple[str, ...]
    force: np.ndarray  # (n, n_joint, 2) on 'on' by 'by', ground frame [N]
    force_local: np.ndarray  # (n, n_joint, 2) same force in the 'on' body frame [N]
    guide_side: np.ndarray  # (n, n_cyl) side force on rod by barrel, along +90° of axis [N]
    guide_moment: np.ndarray  # (n, n_cyl) couple on rod by barrel [N·m]
    residual: np.ndarray  # (n,) Newton–Euler residual norm [N]
    scale: np.ndarray  # (n,) largest applied or inertial force, for a relative residual [N]


def body_mass_properties(model: NumericModel) -> tuple[np.ndarray, np.ndarray]:
    """Masses [kg] and central inertias [kg·m²] of all bodies in topology order."""
    m = model.machine
    masses, inertias = [], []
    for b in model.topology.bodies:
        if b.kind == "rigid":
            masses.append(m.bodies[b.name].mass)
            inertias.append(m.bodies[b.name].inertia)
        else:
            cyl = m.cylinders[b.cylinder]
            part = cyl.barrel if b.kind == "barrel" else cyl.rod
            masses.append(part.mass * cyl.count)
            inertias.append(part.inertia * cyl.count)
    return np.array(masses), np.array(inertias)


def spin_rates(model: NumericModel, q, u, du, alpha, omega) -> np.ndarray:
    """Every body's rate of angular momentum about its mass centre [N·m] at n samples (q, u,
    du: (n, n_q); alpha, omega: (n, n_body)): I·α of a rigid body, and of a flexible body its
    members' elastic motion included (mechanics.flexible_member.spin_rate)."""
    from loadcalc.mechanics.flexible_member import spin_rate

    _, inertia = body_mass_properties(model)
    out = inertia[None, :] * alpha
    names = [b.name for b in model.topology.bodies]
    start = model.n_cyl
    for info in model.topology.flexible:
        el = slice(start, start + info.n_q)
        i = names.index(info.body)
        out[:, i] = spin_rate(
            model.member_inertia[info.body], alpha[:, i], omega[:, i], q[:, el], u[:, el], du[:, el]
        )
        start += info.n_q
    return out


def _cross(r: np.ndarray, f: np.ndarray) -> np.ndarray:
    return r[..., 0] * f[..., 1] - r[..., 1] * f[..., 0]


def solve_reactions(model: NumericModel, kin: list[BodyKinematics], lam: np.ndarray) -> Reactions:
    """Reactions at every sample; ``kin[k]`` the body kinematics and ``lam[k]`` the loads."""
    return reactions(
        model,
        np.stack([k.cm_pos for k in kin]),
        np.stack([k.cm_acc for k in kin]),
        np.stack([k.alpha for k in kin]),
        np.stack([k.angle for k in kin]),
        np.stack([k.joint_pos for k in kin]),
        np.stack([k.tool_pos for k in kin]),
        lam,
    )


def reactions(
    model: NumericModel, cm, acc, alpha, angle, jpos, tool, lam, spin=None, eta=None
) -> Reactions:
    """Reactions at n samples from the sampled body kinematics (arrays with the sample axis
    first: mass centres and their accelerations (n, n_body, 2), angular accelerations and
    angles (n, n_body), joint positions (n, n_joint, 2), tool points (n, n_tool, 2)) and the
    load channels lam (n, n_load). ``spin`` (n, n_body): every body's rate of angular momentum
    about its mass centre [N·m], I·α unless given (a flexible body's: :func:`spin_rates`);
    ``eta`` (n, n_el): a flexible machine's elastic coordinates (its stop blocks turn with
    the members' hinge sections, mechanics.stop_geometry)."""
    topo = model.topology
    lam = np.atleast_2d(lam)
    n = lam.shape[0]
    nb, nj, nc = len(topo.bodies), len(topo.joints), len(topo.cylinders)
    index = {b.name: i for i, b in enumerate(topo.bodies)}
    mass, inertia = body_mass_properties(model)
    tool = tool if tool.size else None

    # right-hand side: inertial minus applied loads
    force = mass[None, :, None] * acc
    force[:, :, 1] += mass[None, :] * lam[:, 0:1]  # gravity: applied −m·g·ŷ
    moment = inertia[None, :] * alpha if spin is None else np.array(spin, float)
    scale = np.max(np.abs(force), axis=(1, 2))
    for cname in topo.cylinders:
        f = lam[:, topo.load_names.index(f"F_{cname}")]
        ib, ir = index[f"{cname}_barrel"], index[f"{cname}_rod"]
        e = np.stack([np.cos(angle[:, ib]), np.sin(angle[:, ib])], axis=-1)
        a = jpos[:, topo.joints.index(topo.joint(_pin(topo, cname, "barrel"))), :]
        b = jpos[:, topo.joints.index(topo.joint(_pin(topo, cname, "rod"))), :]
        for i, point, sign in ((ir, b, 1.0), (ib, a, -1.0)):
            fv = sign * f[:, None] * e
            force[:, i, :] -= fv
            moment[:, i] -= _cross(point - cm[:, i, :], fv)
        scale = np.maximum(scale, np.abs(f))
    k_tool = 0
    for ext in topo.external_loads:
        value = lam[:, topo.load_names.index(ext.name)]
        i = index[ext.body]
        scale = np.maximum(scale, np.abs(value))
        if ext.kind == "mz":
            moment[:, i] -= value
            continue
        if ext.kind == "pad":  # stop block: F·n at the pad, + on the body, − on the carrier
            geo = model.stops[ext.name.removeprefix("Fn_")]
            th_c = angle[:, index[ext.other]] if ext.other is not None else np.zeros(n)
            fv = pad_force(geo, value, th_c, eta)
            if ext.body in model.members:
                hinge = jpos[:, topo.joints.index(topo.joint(geo.hinge)), :]
                point = pad_on_flexible(geo, hinge, angle[:, i], eta)
            else:
                point = _body_point(model, ext.body, ext.point, cm[:, i, :], angle[:, i])
            for body, sign in ((ext.body, 1.0), (ext.other, -1.0)):
                if body is not None:
                    force[:, index[body], :] -= sign * fv
                    moment[:, index[body]] -= _cross(point - cm[:, index[body], :], sign * fv)
            continue
        point = tool[:, k_tool // 2, :]
        k_tool += 1
        fv = np.zeros((n, 2))
        fv[:, 0 if ext.kind == "fx" else 1] = value
        force[:, i, :] -= fv
        moment[:, i] -= _cross(point - cm[:, i, :], fv)

    rhs = np.concatenate([force.reshape(n, 2 * nb), moment], axis=1)  # rows: fx,fy per body; mz
    joint_on = np.array([-1 if j.on == GROUND else index[j.on] for j in topo.joints])
    joint_by = np.array([-1 if j.by == GROUND else index[j.by] for j in topo.joints])
    pins = np.array(
        [
            [
                index[f"{c}_barrel"],
                index[f"{c}_rod"],
                topo.joints.index(topo.joint(_pin(topo, c, "barrel"))),
                topo.joints.index(topo.joint(_pin(topo, c, "rod"))),
            ]
            for c in topo.cylinders
        ],
        dtype=np.int64,
    ).reshape(nc, 4)
    sol, residual = newton_euler_solve(
        np.ascontiguousarray(rhs),
        np.ascontiguousarray(jpos),
        np.ascontiguousarray(cm),
        np.ascontiguousarray(angle),
        joint_on.astype(np.int64),
        joint_by.astype(np.int64),
        pins,
    )

    jf = sol[:, : 2 * nj].reshape(n, nj, 2)
    on_angle = np.stack([angle[:, index[j.on]] for j in topo.joints], axis=1)
    c, s = np.cos(on_angle), np.sin(on_angle)
    local = np.stack([c * jf[..., 0] + s * jf[..., 1], -s * jf[..., 0] + c * jf[..., 1]], axis=-1)
    guide = sol[:, 2 * nj :].reshape(n, nc, 2)
    return Reactions(
        joint_names=tuple(j.name for j in topo.joints),
        cylinder_names=topo.cylinders,
        force=jf,
        force_local=local,
        guide_side=guide[..., 0],
        guide_moment=guide[..., 1],
        residual=residual,
        scale=scale,
    )


def _body_point(model: NumericModel, body: str, point: str, cm, angle) -> np.ndarray:
    """Ground-frame position (n, 2) of a rigid body's point from its mass centre and angle."""
    b = model.machine.bodies[body]
    d = np.asarray(b.points[point], float) - np.asarray(b.mass_centre, float)
    c, s = np.cos(angle), np.sin(angle)
    return cm + np.stack([c * d[0] - s * d[1], s * d[0] + c * d[1]], axis=-1)


def _pin(topo, cname: str, end: str) -> str:
    body = f"{cname}_{end}"
    return next(j.name for j in topo.joints if j.on == body)
