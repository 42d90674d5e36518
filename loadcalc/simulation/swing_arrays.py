"""A run's swing packed as the kernels take it (loadcalc.numeric.kernel_args.Swing, evaluated by
loadcalc.numeric.kernels.swing; columns: loadcalc.numeric.swing_layout; docs/swing.md)."""

from __future__ import annotations

import numpy as np

from loadcalc.analysis.turntable import yaw_properties
from loadcalc.config.run import Run
from loadcalc.config.swing import SWING_FUNCTION
from loadcalc.numeric import swing_layout as S
from loadcalc.numeric.kernel_args import Swing, no_swing
from loadcalc.numeric.model import NumericModel
from loadcalc.simulation.arrays import pad_rows


def swing_arrays(model: NumericModel, run: Run) -> Swing:
    """The turntable, the motor and its valve, the swing lever and the lateral loads (each with
    the row of its point among the model's tool points); inactive unless the run swings."""
    if not run.swing:
        return no_swing()
    turntable = run.machine.swing
    motor = turntable.motor
    par = np.zeros(S.N_SW)
    par[S.SW_AXIS] = turntable.axis_x
    par[S.SW_J0] = turntable.upper_inertia
    valve = (np.array([0.0, 1.0]), np.zeros(2))
    if motor is not None:
        fr = motor.friction
        par[S.SW_D] = motor.displacement
        par[S.SW_VA], par[S.SW_VB] = motor.dead_volume_a, motor.dead_volume_b
        par[S.SW_CIN], par[S.SW_COUT] = motor.c_in, motor.c_out
        par[S.SW_PPORT] = motor.port_relief_pressure
        par[S.SW_KREL], par[S.SW_KMU] = motor.relief_conductance, motor.makeup_conductance
        par[S.SW_LEAK] = motor.leakage_area
        par[S.SW_TC], par[S.SW_MUS] = fr.coulomb, fr.load_coefficient
        par[S.SW_CV], par[S.SW_WS] = fr.viscous, fr.velocity_scale
        valve = (np.array(motor.valve_throw, float), np.array(motor.valve_area, float))
    lever = run.operator.levers.get(SWING_FUNCTION)
    lever_time = np.array(lever.time if lever else (0.0,), float)
    lever_throw = np.array(lever.throw if lever else (0.0,), float)
    props = yaw_properties(model)
    lateral = {n: ld for n, ld in run.loads.items() if ld.lateral is not None}
    fx_points = [e.name for e in model.topology.external_loads if e.kind == "fx"]
    if lateral:
        lat_time, lat_n = pad_rows([ld.time for ld in lateral.values()])
        lat_value, _ = pad_rows([ld.lateral for ld in lateral.values()])
    else:
        lat_time, lat_value = np.zeros((0, 1)), np.zeros((0, 1))
        lat_n = np.zeros(0, dtype=np.int64)
    lat_tool = np.array([fx_points.index(f"Fx_{n}") for n in lateral], dtype=np.int64)
    return Swing(
        1,
        par,
        props.mass,
        props.tensor,
        props.angle_index,
        valve[0],
        valve[1],
        lever_time,
        lever_throw,
        len(lever.time) if lever else 0,
        lat_time,
        lat_value,
        lat_n,
        lat_tool,
    )


def initial_swing_state(run: Run, lateral_torque: float) -> np.ndarray:
    """The swing's states at t = 0: ψ = 0, at rest, the lines at the run's initial rod
    pressure, the one that holds ``lateral_torque`` [N·m] (the lateral loads' moment at t = 0)
    raised by T/D (the static balance D·(p_A − p_B) = −T, eq S3 at rest)."""
    p0 = run.initial_rod_pressure
    motor = run.machine.swing.motor
    y = np.array([0.0, 0.0, p0, p0])
    if motor is not None and lateral_torque != 0.0:
        dp = abs(lateral_torque) / motor.displacement
        y[S.ST_PA if lateral_torque < 0.0 else S.ST_PB] += dp
    return y
