"""Pump, control-valve switching and line valves ([W] §2.2, eqs 15–16; MODEL.md §3).

Scalar functions (compiled by numba when present). Pressures in Pa, flows in m³/s.
"""

from __future__ import annotations

from loadcalc.hydraulics.orifice import orifice_flow
from loadcalc.numeric.jit import kernel


@kernel
def supply_pressure(highest_load: float, margin: float, relief: float, standby: float) -> float:
    """Load-sensing supply P_S = min(max(highest load pressure + margin, standby), relief) [Pa].

    ``highest_load`` is the highest pressure of the chambers being fed (−inf when no function
    is active, which leaves the pump at ``standby``).
    """
    return min(max(highest_load + margin, standby), relief)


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
):
    """(Q_pis into the piston chamber, Q_rod out of the rod chamber) [m³/s], [W] eqs (15)–(16).

    Throw ≥ 0 extends: the piston side is fed from the pump (C1 = C1_in) and the rod side
    exhausts to tank (C2 = C2_out). Throw < 0 retracts: the roles of pump and tank swap and the
    coefficients are C1_out, C2_in (meter-in/meter-out switch of [W]).
    """
    if throw >= 0.0:
        q_pis = orifice_flow(area, c1_in, p_supply - p_pis, density, p_laminar)
        q_rod = orifice_flow(area, c2_out, p_rod - p_tank, density, p_laminar)
    else:
        q_pis = orifice_flow(area, c1_out, p_tank - p_pis, density, p_laminar)
        q_rod = orifice_flow(area, c2_in, p_rod - p_supply, density, p_laminar)
    return q_pis, q_rod


@kernel
def relief_flow(pressure: float, cracking: float, conductance: float) -> float:
    """Flow out of a chamber through its port relief valve [m³/s]: linear above cracking."""
    return conductance * max(pressure - cracking, 0.0)


@kernel
def makeup_flow(pressure: float, p_tank: float, conductance: float) -> float:
    """Flow into a chamber through its anti-cavitation (make-up) check valve from tank [m³/s]."""
    return conductance * max(p_tank - pressure, 0.0)
