"""Time histories of a run: every body's motion, every pin's reaction, the circuit's pressures
and flows — recomputed at the output samples from the solved states."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.numeric.model import BodyKinematics, NumericModel
from loadcalc.reactions import Reactions, solve_reactions
from loadcalc.simulation.arrays import CircuitArrays
from loadcalc.simulation.integrate import SimulationError, Solution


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
    """Recompute the full state at every output sample of ``sol`` (one compiled loop)."""
    n = model.n_ind
    ext = np.zeros(len(model.load_names) - 1 - n) if external is None else external
    qd0 = model.assemble(sol.y[0, :n])[n:]
    (q, u, du, lam, throw, ps, qvp, qvr, force, cm_p, cm_v, cm_a, ang, om, al, jp, tp, tv, ok) = (
        model.k.sample_histories(
            sol.t,
            sol.y,
            qd0,
            model.prm,
            *arrays.args(),
            ext,
            model.newton_tol,
            model.newton_max_iter,
        )
    )
    if not ok:
        raise SimulationError("the linkage left its assembly between output samples")
    kins = [
        BodyKinematics(cm_p[s], cm_v[s], cm_a[s], ang[s], om[s], al[s], jp[s], tp[s], tv[s])
        for s in range(len(sol.t))
    ]
    reac = solve_reactions(model, kins, lam)
    return TimeHistories(
        t=sol.t,
        q=q,
        u=u,
        du=du,
        cm_pos=cm_p,
        cm_vel=cm_v,
        cm_acc=cm_a,
        angle=ang,
        omega=om,
        alpha=al,
        tool_pos=tp,
        throw=throw,
        supply_pressure=ps,
        valve_flow_piston=qvp,
        valve_flow_rod=qvr,
        pressure_piston=sol.y[:, 2 * n : 3 * n],
        pressure_rod=sol.y[:, 3 * n : 4 * n],
        force=force,
        loads=lam,
        reactions=reac,
    )
