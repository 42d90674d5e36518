"""Time histories of a run: every body's motion, every pin's reaction, the circuit's pressures
and flows — recomputed at the output samples from the solved states."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.reactions import Reactions, reactions, spin_rates
from loadcalc.analysis.turntable import (
    SlewingInertia,
    lateral_resultants,
    lateral_sections,
    slewing_inertia,
    yaw_properties,
)
from loadcalc.numeric.kernel_args import Case, no_dig
from loadcalc.numeric.state_layout import P_PISTON, P_ROD, columns, payload_index, travel_index
from loadcalc.numeric.swing_layout import SO_ACC, SO_RATE
from loadcalc.simulation.integrate import SimulationError, Solution
from loadcalc.simulation.prepare import PreparedCase


@dataclass(frozen=True)
class SoilHistories:
    """Dig-cycle quantities per sample (names and units:
    loadcalc.physics.soil.cutting.OUT_NAMES)."""

    values: dict[str, np.ndarray]
    payload_mass: np.ndarray  # (n,) [kg]
    travel: np.ndarray  # (n,) vehicle travel s [m]
    phase_names: tuple[str, ...]
    transitions: tuple  # loadcalc.simulation.dig.Transition
    end_reason: str
    rimpull_max: float  # [N]


@dataclass(frozen=True)
class TimeHistories:
    """Sampled results; arrays have the sample axis first. Units in docs/nomenclature.md."""

    t: np.ndarray  # [s]
    q: np.ndarray  # (n, n_q) coordinates
    u: np.ndarray  # (n, n_q) speeds
    du: np.ndarray  # (n, n_q) speed derivatives
    cm_pos: np.ndarray  # (n, n_body, 2) [m]
    cm_vel: np.ndarray  # (n, n_body, 2) [m/s]
    cm_acc: np.ndarray  # (n, n_body, 2) [m/s²] (a run that swings: the in-plane part of the
    # inertial acceleration, the turntable's centripetal term included, eq S7)
    angle: np.ndarray  # (n, n_body) [rad]
    omega: np.ndarray  # (n, n_body) [rad/s]
    alpha: np.ndarray  # (n, n_body) [rad/s²]
    tool_pos: np.ndarray  # (n, n_tool, 2) [m]
    tool_vel: np.ndarray  # (n, n_tool, 2) [m/s]
    throw: np.ndarray  # (n, n_cyl) lever throw [-]
    supply_pressure: np.ndarray  # (n,) [Pa]
    valve_flow_piston: np.ndarray  # (n, n_cyl) valve flow into the piston chamber [m³/s]
    valve_flow_rod: np.ndarray  # (n, n_cyl) valve flow out of the rod chamber [m³/s]
    pressure_piston: np.ndarray  # (n, n_cyl) [Pa]
    pressure_rod: np.ndarray  # (n, n_cyl) [Pa]
    force: np.ndarray  # (n, n_cyl) axial force, + pushes apart [N]
    loads: np.ndarray  # (n, n_load) load channels
    reactions: Reactions
    soil: SoilHistories | None = None  # dig cycles only
    water: np.ndarray | None = None  # (n, n_member, 3, 3): per hydrodynamic member its drag,
    # inertia (added mass) and buoyancy, each fx, fy [N] at its end A and mz [N·m] (in water)
    water_members: tuple[str, ...] = ()  # the members' names (machine file), in that order
    seabed: np.ndarray | None = None  # (n, N_SEABED_OUT): the cut (seabed_layout.SEABED_OUT)
    payload: np.ndarray | None = None  # (n,) a seabed cut's mass in the bucket [kg]
    swing: np.ndarray | None = None  # (n, N_SWING_OUT): the slew (swing_layout.SWING_OUT)
    slewing: SlewingInertia | None = None  # the bodies' inertia on the slewing turntable
    lateral: dict | None = None  # per chain joint the pins' load across the plane (n, 3):
    # F_s [N], M_x, M_y [N·m] (analysis.turntable.lateral_resultants)
    lateral_loads: dict | None = None  # per prescribed load across the plane its force (n,) [N]


def time_histories(prepared: PreparedCase, sol: Solution) -> TimeHistories:
    """Recompute the full state at every output sample of ``sol`` (one compiled loop).

    A dig cycle (``prepared.dig``, with ``sol`` a :class:`~loadcalc.simulation.dig.DigSolution`)
    adds the soil loads, the payload (merged into the bucket for the accelerations, applied as
    its weight and inertial force at the payload centre for the pin reactions) and the soil
    histories.
    """
    model, arrays, dig = prepared.model, prepared.arrays, prepared.dig
    n = model.n_cyl
    ns = sol.t.size
    n_ext = model.n_ext
    qd0 = prepared.q0[model.n_ind :].copy()
    k = model.k
    soil = None
    if dig is None:
        case = Case(
            model.linkage,
            arrays.circuit,
            arrays.levers,
            np.zeros(n_ext),
            no_dig(n),
            arrays.loads,
            arrays.servo_args,
            arrays.water,
            arrays.seabed,
            arrays.swing,
        )
        throws = k.lever_table(sol.t, arrays.levers)
        exts = np.zeros((ns, n_ext))
        payload = np.zeros(ns)
        if prepared.run.seabed is not None:  # the bank volume cut, at the bed's density
            payload = prepared.run.seabed.density * sol.y[:, payload_index(n)]
    else:
        case = Case(
            model.linkage,
            arrays.circuit,
            dig.levers(0),
            np.zeros(n_ext),
            dig.phase(0, 0.0),
            arrays.loads,
            arrays.servo_args,
            arrays.water,
            arrays.seabed,
            arrays.swing,
        )
        inputs = k.dig_sample_inputs(
            sol.t,
            sol.y,
            qd0,
            case,
            dig.levers_by_phase(),
            sol.phase,
            sol.phase_start,
            sol.wedge_end,
            sol.t_end,
        )
        throws, exts, payload = inputs.throws, inputs.external, inputs.payload
        if not inputs.assembled:
            raise SimulationError("the linkage left its assembly between output samples")
    s = k.sample_histories(sol.t, sol.y, qd0, case, throws, exts, payload)
    if not s.assembled:
        raise SimulationError("the linkage left its assembly between output samples")
    if dig is not None or prepared.run.seabed is not None:
        _apply_payload(model, s.loads, payload, s.cm_pos, s.cm_acc, s.omega, s.alpha, s.tool_pos)
    if dig is not None:
        from loadcalc.physics.soil.cutting import DP_RIMPULL, OUT_NAMES
        from loadcalc.simulation.dig import PHASE_NAMES

        soil = SoilHistories(
            values={name: inputs.soil[:, i] for i, name in enumerate(OUT_NAMES)},
            payload_mass=payload,
            travel=sol.y[:, travel_index(n)],
            phase_names=PHASE_NAMES,
            transitions=sol.transitions,
            end_reason=sol.end_reason,
            rimpull_max=float(dig.dp[DP_RIMPULL]),
        )
    spin = spin_rates(model, s.q, s.u, s.du, s.alpha, s.omega) if model.n_el else None
    eta = s.q[:, model.n_cyl : model.n_ind] if model.n_el else None
    acc, slewing, lateral, lateral_loads = s.cm_acc, None, {}, {}
    if prepared.run.swing:  # eqs S7–S8: the in-plane inertia on the slewing turntable
        slewing = slewing_inertia(
            yaw_properties(model),
            prepared.run.machine.swing.axis_x,
            s.cm_pos,
            s.cm_vel,
            s.cm_acc,
            s.angle,
            s.omega,
            s.alpha,
            s.swing[:, SO_RATE],
            s.swing[:, SO_ACC],
        )
        acc, spin = slewing.acc, slewing.spin
        lateral_loads = _lateral_loads(prepared, sol.t, s.tool_pos)
        lateral = lateral_resultants(
            lateral_sections(model),
            yaw_properties(model),
            slewing,
            s.cm_pos,
            s.joint_pos,
            tuple(j.name for j in model.topology.joints),
            tuple(lateral_loads.values()),
        )
    reac = reactions(
        model, s.cm_pos, acc, s.alpha, s.angle, s.joint_pos, s.tool_pos, s.loads, spin, eta
    )
    return TimeHistories(
        t=sol.t,
        q=s.q,
        u=s.u,
        du=s.du,
        cm_pos=s.cm_pos,
        cm_vel=s.cm_vel,
        cm_acc=acc,
        angle=s.angle,
        omega=s.omega,
        alpha=s.alpha,
        tool_pos=s.tool_pos,
        tool_vel=s.tool_vel,
        throw=s.throw,
        supply_pressure=s.supply_pressure,
        valve_flow_piston=s.valve_flow_piston,
        valve_flow_rod=s.valve_flow_rod,
        pressure_piston=sol.y[:, columns(P_PISTON, n)],
        pressure_rod=sol.y[:, columns(P_ROD, n)],
        force=s.force,
        loads=s.loads,
        reactions=reac,
        soil=soil,
        water=s.water if prepared.run.water is not None else None,
        water_members=tuple(prepared.run.machine.hydrodynamics) if prepared.run.water else (),
        seabed=s.seabed if prepared.run.seabed is not None else None,
        payload=payload if prepared.run.seabed is not None else None,
        swing=s.swing if prepared.run.swing else None,
        slewing=slewing,
        lateral=lateral,
        lateral_loads={name: v[2] for name, v in lateral_loads.items()},
    )


def _lateral_loads(prepared: PreparedCase, t: np.ndarray, tool_pos: np.ndarray) -> dict:
    """Per prescribed load across the plane: (its body's index, its point (n, 2) [m], its
    force (n,) [N], + to the left) at the samples."""
    model = prepared.model
    bodies = [b.name for b in model.topology.bodies]
    points = [e.name for e in model.topology.external_loads if e.kind == "fx"]
    return {
        name: (
            bodies.index(ld.body),
            tool_pos[:, points.index(f"Fx_{name}"), :],
            np.interp(t, ld.time, ld.lateral),
        )
        for name, ld in prepared.run.loads.items()
        if ld.lateral is not None
    }


def _apply_payload(model, lam, payload, cm_p, cm_a, om, al, tp) -> None:
    """Payload weight and inertial force −m·(a_p + g·ĵ) at the payload centre into the
    Fx/Fy_payload channels (in place): the pin reactions then see the bucket as a bare body
    loaded by its payload, equivalent to the merged body of the accelerations."""
    names = list(model.load_names)
    tool = model.machine.tool
    b = [body.name for body in model.topology.bodies].index(tool.body)
    r = tp[:, 1, :] - cm_p[:, b, :]
    a_x = cm_a[:, b, 0] - al[:, b] * r[:, 1] - om[:, b] ** 2 * r[:, 0]
    a_y = cm_a[:, b, 1] + al[:, b] * r[:, 0] - om[:, b] ** 2 * r[:, 1]
    lam[:, names.index("Fx_payload")] = -payload * a_x
    lam[:, names.index("Fy_payload")] = -payload * (a_y + lam[:, 0])
