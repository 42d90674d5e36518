"""The static states of a catalogue case (loadcalc.config.catalogue): one function per kind,
each through the solver's own statics (loadcalc.statics.equilibrium, breakout, tipping, stall),
giving the states as a :class:`~loadcalc.statics.stall.StaticSet` and the case's headline result.

Units: m, N, kg. Pure: no I/O.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.tool_motion import inverse_lengths
from loadcalc.config.catalogue import CatalogueCase
from loadcalc.numeric.model import NumericModel
from loadcalc.statics.breakout import breakout
from loadcalc.statics.equilibrium import StaticState, point_load, static_state
from loadcalc.statics.stall import StaticSet, stall_states
from loadcalc.statics.tipping import lift_capacity, tipping_load, tipping_pose


@dataclass(frozen=True)
class CaseStates:
    """A catalogue case's states and headline result (before the design factor)."""

    states: StaticSet
    result: float  # the case's headline number, in ``unit`` (NaN: none)
    unit: str
    note: str  # what the number is, and what limits it


def _one(state: StaticState, what: str) -> StaticSet:
    return StaticSet(state.q[None], np.zeros(1, int), state.lam[None], (what,))


def _combined(model: NumericModel, q: np.ndarray, loads) -> dict[str, float]:
    """The model's tool channels of several bucket loads (loadcalc.statics.equilibrium.point_load);
    a bucket point in the ground frame is c + R(θ)·(p − c_body) from its body's mass centre."""
    name = model.machine.tool.body
    body = model.machine.bodies[name]
    zero = np.zeros(q.size)
    kin = model.body_kinematics(q, zero, zero)
    k = [b.name for b in model.topology.bodies].index(name)
    c, s = np.cos(kin.angle[k]), np.sin(kin.angle[k])
    out: dict[str, float] = {}
    for load in loads:
        d = np.asarray(body.points[load.point]) - np.asarray(body.mass_centre)
        point = kin.cm_pos[k] + np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
        for key, value in point_load(model, q, point, load.fx, load.fy).items():
            out[key] = out.get(key, 0.0) + value
    return out


def case_states(model: NumericModel, case: CatalogueCase) -> CaseStates:
    """The states of ``case`` on ``model`` (module doc)."""
    g = model.machine.gravity
    if case.kind == "breakout":
        b = breakout(model, case.lift_length, case.circuit, offset=case.offset)
        what = (
            f"breakout by the {b.circuit} circuit, set by {b.limit} "
            f"({b.force / 1e3:.1f} kN; at relief {b.hydraulic / 1e3:.1f} kN)"
        )
        return CaseStates(_one(b.state, what), b.force, "N", what)
    if case.kind in ("tipping", "rated_load"):
        q = tipping_pose(model)
        tip = tipping_load(model, q)
        fraction = 1.0 if case.kind == "tipping" else case.fraction
        w = fraction * tip.force
        state = static_state(model, q, point_load(model, q, tip.payload, 0.0, -w))
        what = (
            f"static tipping load {tip.load:.0f} kg at the payload centre, rear axle unloaded"
            if case.kind == "tipping"
            else f"{fraction:g} × the static tipping load: {w / g:.0f} kg at the payload centre"
        )
        return CaseStates(_one(state, what), w / g, "kg", what)
    if case.kind == "lift_capacity":
        cap = lift_capacity(model)
        what = (
            f"hydraulic lift capacity {cap.load:.0f} kg at lift {cap.at.lift_length:.4f} m, "
            f"set by the {cap.at.limit} relief"
        )
        return CaseStates(_one(cap.state, what), cap.load, "kg", what)
    if case.kind == "relief_stall":
        states = stall_states(model, case.against, case.grid, case.refine, case.tyre_friction)
        what = f"relief stall against the {'pinned edge' if case.against == 'edge' else 'stops'}"
        return CaseStates(states, float(len(states)), "states", what)
    if case.edge is not None:  # the lengths that put the edge there (analysis/tool_motion)
        q = inverse_lengths(model, case.edge, 0.0, model.design_pose())
        where = f"edge at ({case.edge[0]:g}, {case.edge[1]:g}) m"
    else:
        lengths = case.pose if isinstance(case.pose, dict) else model.machine.poses[case.pose]
        q = model.assemble([lengths[c] for c in model.topology.cylinders])
        where = f"pose {case.pose}" if isinstance(case.pose, str) else "the given lengths"
    state = static_state(model, q, _combined(model, q, case.loads))
    what = f"static, {where}, with bucket loads"
    return CaseStates(_one(state, what), float("nan"), "", what)
