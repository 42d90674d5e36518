"""Time histories of a run: every body's motion, every pin's reaction, the circuit's pressures
and flows — recomputed at the output samples from the solved states."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.numeric.model import NumericModel
from loadcalc.reactions import Reactions, solve_reactions
from loadcalc.simulation.arrays import CircuitArrays
from loadcalc.simulation.integrate import Solution


@dataclass(frozen=True)
class TimeHistories:
    """Sampled results; arrays have the sample axis first. Units in docs/nomenclature.md."""

    t: np.ndarray  # [s]
    q: np.ndarray  # (n, n_q) coordinates
    u: np.ndarray  # (n, n_q) speeds
    du: np.ndarray  # (n, n_q) speed derivatives
    cm_pos: np.ndarray  # (n, n_body, 2) [m]
    cm_vel: np.ndarray  # (n, n_body, 2) [m/s]
    cm_acc: np.ndarray  # (n, n_body, 2) [m/s²]
    angle: np.ndarray  # (n, n_body) [rad]
    omega: np.ndarray  # (n, n_body) [rad/s]
    alpha: np.ndarray  # (n, n_body) [rad/s²]
    tool_pos: np.ndarray  # (n, n_tool, 2) [m]
    throw: np.ndarray  # (n, n_cyl) lever throw [-]
    supply_pressure: np.ndarray  # (n,) [Pa]
    valve_flow_piston: np.ndarray  # (n, n_cyl) valve flow into the piston chamber [m³/s]
    valve_flow_rod: np.ndarray  # (n, n_cyl) valve flow out of the rod chamber [m³/s]
    pressure_piston: np.ndarray  # (n, n_cyl) [Pa]
    pressure_rod: np.ndarray  # (n, n_cyl) [Pa]
    force: np.ndarray  # (n, n_cyl) axial force, + pushes apart [N]
    loads: np.ndarray  # (n, n_load) load channels
    reactions: Reactions


def time_histories(
    model: NumericModel, arrays: CircuitArrays, sol: Solution, external=None
) -> TimeHistories:
    """Recompute the full state at every output sample of ``sol``."""
    k = model.k
    n = model.n_ind
    ext = np.zeros(len(model.load_names) - 1 - n) if external is None else external
    rows = {name: [] for name in ("q", "u", "du", "throw", "ps", "qvp", "qvr", "f", "lam")}
    kins = []
    qd = None
    for t, y in zip(sol.t, sol.y, strict=True):
        q = model.assemble(y[:n], guess=qd)
        qd = q[n:]
        throw, ps, qvp, qvr, _, _, force = k.circuit_state(t, y, *arrays.args())
        lam = np.concatenate([[model.machine.gravity], force, ext])
        du, u = model.accelerations(q, y[n : 2 * n], lam)
        kins.append(model.body_kinematics(q, u, du))
        for name, value in zip(rows, (q, u, du, throw, ps, qvp, qvr, force, lam), strict=True):
            rows[name].append(value)
    arr = {name: np.array(v) for name, v in rows.items()}
    reac = solve_reactions(model, kins, arr["lam"])
    return TimeHistories(
        t=sol.t,
        q=arr["q"],
        u=arr["u"],
        du=arr["du"],
        cm_pos=np.stack([x.cm_pos for x in kins]),
        cm_vel=np.stack([x.cm_vel for x in kins]),
        cm_acc=np.stack([x.cm_acc for x in kins]),
        angle=np.stack([x.angle for x in kins]),
        omega=np.stack([x.omega for x in kins]),
        alpha=np.stack([x.alpha for x in kins]),
        tool_pos=np.stack([x.tool_pos for x in kins]),
        throw=arr["throw"],
        supply_pressure=arr["ps"],
        valve_flow_piston=arr["qvp"],
        valve_flow_rod=arr["qvr"],
        pressure_piston=sol.y[:, 2 * n : 3 * n],
        pressure_rod=sol.y[:, 3 * n : 4 * n],
        force=arr["f"],
        loads=arr["lam"],
        reactions=reac,
    )
