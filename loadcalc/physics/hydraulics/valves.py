"""Pump, control-valve switching and line valves ([W] §2.2, eqs 15–16): the load-sensing
supply and how the pump's flow is shared between the functions it feeds.

Scalar functions (compiled by numba when present). Pressures in Pa, flows in m³/s; a
function's ``throw`` > 0 extends its cylinder (the pump feeds the piston side), < 0 retracts
it (the pump feeds the rod side).
"""

from __future__ import annotations

import math

from loadcalc.core.jit import kernel
from loadcalc.physics.hydraulics.orifice import orifice_flow, series_area


@kernel
def supply_pressure(highest_load: float, margin: float, relief: float, standby: float) -> float:
    """Load-sensing supply P_S = min(max(highest load pressure + margin, standby), relief) [Pa].

    ``highest_load`` is the highest pressure of the chambers being fed (−inf when no function
    is active, which leaves the pump at ``standby``).
    """
    return min(max(highest_load + margin, standby), relief)


@kernel
def fed_pressure(throw: float, open_area: float, p_pis: float, p_rod: float) -> float:
    """The load-sensing signal of one function [Pa]: the pressure of the chamber its valve
    feeds from the pump (the piston side extending, the rod side retracting); −inf while its
    spool is closed (throw 0, or no open area), so that it does not raise the supply."""
    if throw > 0.0 and open_area > 0.0:
        return p_pis
    if throw < 0.0 and open_area > 0.0:
        return p_rod
    return -math.inf


@kernel
def pump_demand(throw: float, q_pis: float, q_rod: float) -> float:
    """The flow one function draws from the pump [m³/s]: its meter-in flow, into the piston
    side extending (``q_pis`` > 0), into the rod side retracting (``q_rod`` < 0: flow out of
    the rod chamber is positive); 0 while its spool is centred."""
    if throw > 0.0:
        return max(q_pis, 0.0)
    if throw < 0.0:
        return max(-q_rod, 0.0)
    return 0.0


@kernel
def flow_share(demand: float, pump_flow: float) -> float:
    """The factor every meter-in flow is scaled by when the functions together draw more than
    the pump delivers (``pump_flow`` [m³/s]; the pump's flow shared in proportion): 1 when it
    suffices."""
    return pump_flow / demand if demand > pump_flow else 1.0


@kernel
def shared_flows(throw: float, q_pis: float, q_rod: float, share: float):
    """(Q_pis, Q_rod) of one function with its meter-in flow scaled by :func:`flow_share`."""
    if throw > 0.0 and q_pis > 0.0:
        return q_pis * share, q_rod
    if throw < 0.0 and q_rod < 0.0:
        return q_pis, q_rod * share
    return q_pis, q_rod


@kernel
def valve_flows(
    throw: float,
    area: float,
    p_supply: float,
    p_tank: float,
    p_pis: float,
    p_rod: float,
    c1_in: float,
    c1_out: float,
    c2_in: float,
    c2_out: float,
    density: float,
    p_laminar: float,
    throttle_pis: float,
    throttle_rod: float,
):
    """(Q_pis into the piston chamber, Q_rod out of the rod chamber) [m³/s], [W] eqs (15)–(16).

    Throw ≥ 0 extends: the piston side is fed from the pump (C1 = C1_in) and the rod side
    exhausts to tank (C2 = C2_out). Throw < 0 retracts: the roles of pump and tank swap and the
    coefficients are C1_out, C2_in (meter-in/meter-out switch of [W]). Flow leaving a chamber
    passes its cushion throttle g [1/m²] in series (``loadcalc.physics.hydraulics.cushion``; 0:
    none).
    """
    if throw >= 0.0:
        dp_pis, c1 = p_supply - p_pis, c1_in
        dp_rod, c2 = p_rod - p_tank, c2_out
    else:
        dp_pis, c1 = p_tank - p_pis, c1_out
        dp_rod, c2 = p_rod - p_supply, c2_in
    a_pis = area if dp_pis >= 0.0 else series_area(area, throttle_pis)
    a_rod = series_area(area, throttle_rod) if dp_rod > 0.0 else area
    q_pis = orifice_flow(a_pis, c1, dp_pis, density, p_laminar)
    q_rod = orifice_flow(a_rod, c2, dp_rod, density, p_laminar)
    return q_pis, q_rod


@kernel
def relief_flow(pressure: float, cracking: float, conductance: float) -> float:
    """Flow out of a chamber through its port relief valve [m³/s]: linear above cracking."""
    return conductance * max(pressure - cracking, 0.0)


@kernel
def makeup_flow(pressure: float, p_tank: float, conductance: float) -> float:
    """Flow into a chamber through its anti-cavitation (make-up) check valve from tank [m³/s]."""
    return conductance * max(p_tank - pressure, 0.0)
