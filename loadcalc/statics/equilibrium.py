"""Static analysis through the same model as the runs: a pose held at rest.

At rest (u = 0, u' = 0) Kane's equations reduce to the balance of the generalised active
forces on the independent coordinates (the cylinder lengths), Σ_k B_k·λ_k = 0: by virtual work
the cylinder forces that hold a pose against gravity and the external loads
(:func:`~loadcalc.simulation.initial.holding_forces`). With them the chamber pressures follow
(:func:`~loadcalc.simulation.initial.static_pressures`, the unloaded chamber at a given
pressure) and every pin force from the per-body Newton–Euler balance with zero accelerations
(:func:`~loadcalc.analysis.reactions.reactions`). This is exactly the state a run starts from
(``simulation.prepare.initial_state``), so a static solve and the first sample of a run at rest
agree.

Stops: a stop block in contact adds its pad force as one more unknown to the n balance
equations of the n cylinder forces, so the pose is statically indeterminate (the split between
the block and the cylinder depends on their stiffnesses). :func:`static_state` assumes every
stop clear and raises :class:`StaticsError` at a pose that presses a stop block (the pad
channels ``Fn_<stop>`` are zero); :func:`stop_state` takes the block as a rigid support and one
cylinder's force less as unknown: the force of every cylinder but one given (a circuit at a
pressure), the other and the pad force solved.

Units: m, rad, N, N·m, Pa. Pure: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.reactions import Reactions, reactions
from loadcalc.core.errors import LoadcalcError
from loadcalc.mechanics.stop_geometry import relative_rotation
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.hydraulics.chamber import cylinder_force, piston_area, rod_side_area
from loadcalc.simulation.histories import TimeHistories
from loadcalc.simulation.initial import holding_forces, static_pressures


class StaticsError(LoadcalcError):
    """A static solve that cannot be made (a stop pressed, an unknown load channel)."""


@dataclass(frozen=True)
class StaticState:
    """A pose held at rest: cylinder forces, chamber pressures, pin forces."""

    q: np.ndarray  # the pose [m, rad]
    lam: np.ndarray  # load-channel vector (model.load_names): gravity, F_<cyl>, external
    cylinders: tuple[str, ...]
    force: np.ndarray  # (n_cyl,) cylinder forces, + pushes (extends) [N]
    pressure_piston: np.ndarray | None  # (n_cyl,) [Pa]; None without hydraulics
    pressure_rod: np.ndarray | None  # (n_cyl,) [Pa]
    reactions: Reactions  # one sample: pin forces (on 'on' by 'by'), cylinder guides

    def pin_forces(self) -> dict[str, np.ndarray]:
        """Every joint's force on its ``on`` body by its ``by`` body, ground frame [N]."""
        r = self.reactions
        return {name: r.force[0, k].copy() for k, name in enumerate(r.joint_names)}


def chamber_force(model: NumericModel, cylinder: str, chamber: str, pressure: float) -> float:
    """The axial force [N] of ``cylinder`` (all of its ``count``) with its ``chamber``
    ("piston" or "rod") at ``pressure`` [Pa] and the other at tank pressure ([W] eq (19),
    hydraulics.chamber.cylinder_force)."""
    cyl = model.machine.cylinders[cylinder]
    a_p = piston_area(cyl.bore) * cyl.count
    a_r = rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count
    hyd = model.machine.hydraulics
    p_tank = hyd.tank_pressure if hyd is not None else 0.0
    if chamber == "piston":
        return float(cylinder_force(pressure, p_tank, a_p, a_r))
    return float(cylinder_force(p_tank, pressure, a_p, a_r))


def external_vector(model: NumericModel, loads=None) -> np.ndarray:
    """The external part of the load-channel vector (channels after gravity and the cylinder
    forces, in model.load_names order) from a {channel: value} mapping [N, N·m] or a vector.

    Raises StaticsError on an unknown channel, a cylinder or gravity channel, or a stop pad
    channel (statics assume the stops clear)."""
    names = model.load_names[1 + model.n_ind :]
    if loads is None:
        return np.zeros(len(names))
    if not isinstance(loads, dict):
        ext = np.asarray(loads, float)
        if ext.shape != (len(names),):
            raise StaticsError(f"external loads: {len(names)} values expected, not {ext.size}")
        return ext
    ext = np.zeros(len(names))
    for name, value in loads.items():
        if name not in names:
            raise StaticsError(
                f"load channel '{name}' is not an external load of the model ({', '.join(names)})"
            )
        ext[names.index(name)] = value
    for k, name in enumerate(names):
        if name.startswith("Fn_") and ext[k] != 0.0:
            raise StaticsError(f"load channel '{name}': statics assume the stops clear")
    return ext


def pressed_stops(model: NumericModel, q: np.ndarray) -> list[str]:
    """The stop blocks pose q presses (relative rotation beyond the contact angle)."""
    angle = dict(zip(model.topology.q_dep, np.asarray(q, float)[model.n_ind :], strict=True))
    out = []
    for name in model.machine.stops:
        geo = model.stops[name]
        rel = relative_rotation(geo, angle[f"th_{geo.body}"], angle.get(f"th_{geo.carrier}", 0.0))
        if geo.sign * (rel - geo.contact) > 0.0:
            out.append(name)
    return out


def point_load(model: NumericModel, q: np.ndarray, point, fx: float, fy: float) -> dict:
    """A force (fx, fy) [N] on the tool body at ``point`` (ground frame [m]) as the model's
    tool channels: the same force at the cutting edge plus the couple of its offset,
    Mz = (p − p_edge) × F. Statically exact (the bucket is rigid)."""
    kin = model.body_kinematics(q, np.zeros(q.size), np.zeros(q.size))
    d = np.asarray(point, float) - kin.tool_pos[0]
    return {"Fx_edge": fx, "Fy_edge": fy, "Mz_tool": d[0] * fy - d[1] * fx}


def static_state(
    model: NumericModel, q, loads=None, *, p_other: float | None = None
) -> StaticState:
    """The pose q held at rest under gravity and ``loads`` (a {channel: value} mapping of the
    model's external channels, e.g. ``Fy_edge`` [N], ``Mz_tool`` [N·m], or the external
    vector): cylinder forces (virtual work), pressures with the unloaded chamber at ``p_other``
    [Pa] (default the tank pressure), and every pin force (Newton–Euler, zero accelerations).

    Raises StaticsError when q presses a stop block (statically indeterminate)."""
    q = np.asarray(q, float)
    pressed = pressed_stops(model, q)
    if pressed:
        raise StaticsError(
            f"the pose presses stop block(s) {', '.join(pressed)}: with a stop in contact the "
            "pose is statically indeterminate; give a cylinder's force (stop_state)"
        )
    ext = external_vector(model, loads)
    force = holding_forces(model, q, ext)
    lam = model.loads()
    lam[1 : 1 + model.n_ind] = force
    lam[1 + model.n_ind :] = ext
    return _state(model, q, lam, p_other)


def stop_state(
    model: NumericModel,
    q,
    stop: str,
    given: dict[str, float],
    loads=None,
    *,
    p_other: float | None = None,
) -> StaticState:
    """The pose q held at rest with the stop block ``stop`` in contact (a rigid support at the
    pose: its pad force F_n is a reaction ≥ 0) and the forces [N] of all cylinders but one
    ``given`` ({cylinder: force}): the remaining cylinder's force and F_n solve the n
    independent rows of Kane's equations at rest (n unknowns), Σ_k B_k·λ_k = 0; pressures and
    pin forces as :func:`static_state` (the pad force in channel ``Fn_<stop>``).

    Raises StaticsError for an unknown stop, a wrong set of given cylinders, a pose where the
    stop's pad cannot hold (singular), or a pad that would have to pull (F_n < 0)."""
    q = np.asarray(q, float)
    lam = stop_loads(model, q, stop, given, loads)
    f_n = lam[list(model.load_names).index(f"Fn_{stop}")]
    if f_n < 0.0:
        raise StaticsError(
            f"stop {stop}: the pad would have to pull ({f_n:.4g} N): not in contact under these "
            "loads"
        )
    return _state(model, q, lam, p_other)


def stop_loads(
    model: NumericModel, q: np.ndarray, stop: str, given: dict[str, float], loads=None
) -> np.ndarray:
    """The load-channel vector of :func:`stop_state` (gravity, the given and the solved
    cylinder forces, the external loads, the pad force F_n of either sign: it is affine in the
    given forces and loads, and loadcalc.statics.stall takes its slope)."""
    if stop not in model.machine.stops:
        raise StaticsError(f"stop '{stop}': the machine has {', '.join(model.machine.stops)}")
    cyl = list(model.topology.cylinders)
    free = [c for c in cyl if c not in given]
    if len(free) != 1 or any(c not in cyl for c in given):
        raise StaticsError(
            f"stop {stop}: give the force of every cylinder but one ({', '.join(cyl)}), not "
            f"{', '.join(given) or 'none'}"
        )
    ext = external_vector(model, loads)
    names = list(model.load_names)
    gen = model.generalised_forces(q)
    rhs = -gen["gravity"] * model.machine.gravity
    for name, value in zip(names[1 + model.n_ind :], ext, strict=True):
        rhs = rhs - gen[name] * value
    for c, f in given.items():
        rhs = rhs - gen[f"F_{c}"] * f
    m = np.column_stack([gen[f"F_{free[0]}"], gen[f"Fn_{stop}"]])
    if np.linalg.cond(m) > 1e10:
        raise StaticsError(f"stop {stop}: at this pose the pad cannot hold the {free[0]} cylinder")
    f_free, f_n = np.linalg.solve(m, rhs)
    lam = model.loads()
    lam[1 + model.n_ind :] = ext
    for c, f in given.items():
        lam[names.index(f"F_{c}")] = f
    lam[names.index(f"F_{free[0]}")] = f_free
    lam[names.index(f"Fn_{stop}")] = f_n
    return lam


def _state(model: NumericModel, q: np.ndarray, lam: np.ndarray, p_other) -> StaticState:
    """The StaticState of pose q under the load vector lam: pressures and pin forces."""
    force = lam[1 : 1 + model.n_ind].copy()
    hyd = model.machine.hydraulics
    p_pis = p_rod = None
    if hyd is not None:
        p_other = hyd.tank_pressure if p_other is None else p_other
        p_pis, p_rod = static_pressures(model.machine, force, p_other, hyd.tank_pressure)
    zero = np.zeros(q.size)
    kin = model.body_kinematics(q, zero, zero)
    reac = reactions(
        model,
        kin.cm_pos[None],
        np.zeros_like(kin.cm_pos)[None],
        np.zeros_like(kin.angle)[None],
        kin.angle[None],
        kin.joint_pos[None],
        kin.tool_pos[None],
        lam[None],
    )
    return StaticState(q, lam, model.topology.cylinders, force, p_pis, p_rod, reac)


def static_histories(
    model: NumericModel,
    poses: np.ndarray,
    pose: np.ndarray,
    lam: np.ndarray,
    factor: float = 1.0,
) -> TimeHistories:
    """Static states as the samples of a run (``t`` = the state's index, 0, 1, …), for the
    same channels, tables and exports: the distinct ``poses`` (m, n_q), the pose index of every
    state ``pose`` (n,) and its load-channel vector ``lam`` (n, n_load) with gravity first.

    ``factor`` is the case's design factor f: every load is multiplied by f, the self-weight
    as a vertical load factor (every body accelerates at (f − 1)·g upwards, so that gravity and
    inertia together load it with f·m·g and every free body closes); the cylinder forces, the
    pressures and the pin forces are f times those of the state. Pressures: each cylinder's
    force carried by the chamber it loads, the other at tank pressure; the supply at tank (the
    spools closed). Without hydraulics the pressures are zero."""
    poses, pose, lam = np.asarray(poses, float), np.asarray(pose, int), np.array(lam, float)
    n, nq, n_cyl = pose.size, poses.shape[1], model.n_ind
    zero = np.zeros(nq)
    kins = [model.body_kinematics(q, zero, zero) for q in poses]
    cm = np.array([k.cm_pos for k in kins])[pose]
    angle = np.array([k.angle for k in kins])[pose]
    jpos = np.array([k.joint_pos for k in kins])[pose]
    tool = np.array([k.tool_pos for k in kins])[pose]
    g = model.machine.gravity
    lam[:, 1:] *= factor
    acc = np.zeros_like(cm)
    acc[:, :, 1] = (factor - 1.0) * g
    force = lam[:, 1 : 1 + n_cyl]
    hyd = model.machine.hydraulics
    p_tank = hyd.tank_pressure if hyd is not None else 0.0
    if hyd is not None:
        pp = [static_pressures(model.machine, f, p_tank, p_tank) for f in force]
        p_pis, p_rod = np.array([p[0] for p in pp]), np.array([p[1] for p in pp])
    else:
        p_pis = p_rod = np.zeros((n, n_cyl))
    alpha = np.zeros_like(angle)
    reac = reactions(model, cm, acc, alpha, angle, jpos, tool, lam)
    zeros_q, zeros_c = np.zeros((n, nq)), np.zeros((n, n_cyl))
    return TimeHistories(
        t=np.arange(n, dtype=float),
        q=poses[pose],
        u=zeros_q,
        du=zeros_q,
        cm_pos=cm,
        cm_vel=np.zeros_like(cm),
        cm_acc=acc,
        angle=angle,
        omega=alpha,
        alpha=alpha,
        tool_pos=tool,
        tool_vel=np.zeros_like(tool),
        throw=zeros_c,
        supply_pressure=np.full(n, p_tank),
        valve_flow_piston=zeros_c,
        valve_flow_rod=zeros_c,
        pressure_piston=p_pis,
        pressure_rod=p_rod,
        force=force,
        loads=lam,
        reactions=reac,
    )
