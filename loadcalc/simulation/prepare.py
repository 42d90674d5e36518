"""A run prepared once for its solve: the numeric model, the assembled initial pose, every
array the kernels take (circuit, levers, prescribed loads, servo, dig phases) and the initial
state at rest. Each is derived here, once; the solve, the histories and the tables take them
from the :class:`PreparedCase` and derive nothing again."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from loadcalc.analysis.assembly import assemble_on_design_branch
from loadcalc.config.run import Run
from loadcalc.core.errors import LoadcalcError
from loadcalc.mechanics.stop_geometry import relative_rotation
from loadcalc.numeric.model import NumericModel
from loadcalc.numeric.state_layout import LENGTH, N_DIG, P_PISTON, P_ROD, RATE, columns, size
from loadcalc.simulation.arrays import CircuitArrays, circuit_arrays
from loadcalc.simulation.dig_arrays import DigArrays, dig_arrays
from loadcalc.simulation.initial import elastic_equilibrium, holding_forces, static_pressures
from loadcalc.simulation.load_arrays import prescribed_arrays
from loadcalc.simulation.seabed_arrays import seabed_arrays
from loadcalc.simulation.servo_arrays import PathReference, servo_arrays
from loadcalc.simulation.swing_arrays import initial_swing_state, swing_arrays
from loadcalc.simulation.water_arrays import static_water_loads, water_arrays


class InitialStateError(LoadcalcError):
    """The run's initial pose is not a valid starting state (message names the field)."""


@dataclass(frozen=True)
class PreparedCase:
    """Everything the solve of one run needs, derived once."""

    run: Run
    model: NumericModel
    q0: np.ndarray  # the assembled initial pose (lengths, then the dependent angles)
    arrays: CircuitArrays  # circuit, levers, prescribed loads and servo, as the kernels take them
    path: PathReference | None  # a servo operator's tool path, else None
    y0: np.ndarray  # the initial state (numeric.state_layout): at rest, pressures holding it
    dig: DigArrays | None  # a dig cycle's soil, pile, bucket and phase tables, else None


def run_topology(run: Run):
    """The topology of the model a run needs (:func:`run_model`), without building it."""
    from loadcalc.mechanics.topology import build_topology

    return build_topology(run.machine, run.load_points(), run.wet_bodies())


def run_model(run: Run) -> NumericModel:
    """The numeric model a run needs: its machine, with its prescribed loads' points and, in
    water, its hydrodynamic members' points and bodies."""
    return NumericModel(run.machine, loads=run.load_points(), wet=run.wet_bodies())


def initial_pose(model: NumericModel, run: Run) -> np.ndarray:
    """q at the run's initial cylinder lengths (of a flexible machine, with its members at rest
    under gravity and the loads at t = 0: elastic_equilibrium)."""
    lengths = [run.initial_pose[c] for c in model.topology.cylinders]
    q = assemble_on_design_branch(model, lengths)
    if model.n_el:
        q = elastic_equilibrium(model, lengths, initial_loads(model, run, q))
    return q


def initial_loads(model: NumericModel, run: Run, q0: np.ndarray) -> np.ndarray | None:
    """The external-load vector at t = 0 [N, N·m] of a run's prescribed loads (their value
    at t = 0, turned with the body at q0 when in its frame) and, in water, of the water on
    the machine at rest (buoyancy, the current's drag), or None without either."""
    if not run.loads and run.water is None:
        return None
    ext = static_water_loads(model, water_arrays(model, run), q0)
    if not run.loads:
        return ext
    return model.k.prescribed_loads(0.0, q0, prescribed_arrays(model, run.loads), ext)


def check_clear_of_stops(model: NumericModel, q0: np.ndarray) -> None:
    """Raises InitialStateError when the pose q0 presses a stop block (a run starts clear of
    its stops)."""
    angle = dict(zip(model.topology.q_dep, q0[model.n_ind :], strict=True))
    eta = q0[model.n_cyl : model.n_ind] if model.n_el else None
    for name, geo in model.stops.items():
        th_carrier = angle.get(f"th_{geo.carrier}", 0.0)
        rel = relative_rotation(geo, angle[f"th_{geo.body}"], th_carrier, eta)
        if geo.sign * (rel - geo.contact) > 0.0:
            side = "above" if geo.sign > 0 else "below"
            raise InitialStateError(
                f"initial_pose: stop '{name}' is at {np.degrees(rel):.1f}° there, {side} its "
                f"contact angle {np.degrees(geo.contact):.1f}°"
            )


def initial_state(model: NumericModel, run: Run, q0: np.ndarray | None = None) -> np.ndarray:
    """y0 (without the dig states): the pose q0 (default: :func:`initial_pose`) at rest with
    chamber pressures holding it statically. Raises InitialStateError when the pose presses a
    stop block."""
    q0 = initial_pose(model, run) if q0 is None else q0
    check_clear_of_stops(model, q0)
    forces = holding_forces(model, q0, initial_loads(model, run, q0))
    p_tank = run.machine.hydraulics.tank_pressure
    p_pis, p_rod = static_pressures(run.machine, forces, run.initial_rod_pressure, p_tank)
    n = model.n_cyl
    y0 = np.empty(size(n, dig=False))
    y0[columns(LENGTH, n)] = q0[:n]
    y0[columns(RATE, n)] = 0.0
    y0[columns(P_PISTON, n)] = p_pis
    y0[columns(P_ROD, n)] = p_rod
    return y0


def with_elastic(model: NumericModel, y0: np.ndarray, q0: np.ndarray) -> np.ndarray:
    """y0 with the elastic block last: η of the pose q0, at rest (state_layout)."""
    if not model.n_el:
        return y0
    eta = q0[model.n_cyl : model.n_ind]
    return np.concatenate([y0, eta, np.zeros(model.n_el)])


def run_arrays(model: NumericModel, run: Run, q0: np.ndarray) -> tuple[CircuitArrays, object]:
    """The circuit, lever, prescribed-load and servo tables of a run from pose q0, and the
    servo's tool path (None without one)."""
    arrays = circuit_arrays(run.machine, run.operator, model.stops, model.n_ind)
    if run.loads:
        arrays = replace(arrays, loads=prescribed_arrays(model, run.loads))
    if run.water is not None:
        arrays = replace(arrays, water=water_arrays(model, run))
    if run.seabed is not None:
        arrays = replace(arrays, seabed=seabed_arrays(model, run))
    if run.swing:
        arrays = replace(arrays, swing=swing_arrays(model, run))
    servo = run.operator.servo
    if servo is None:
        return arrays, None
    f0 = holding_forces(model, q0, initial_loads(model, run, q0))
    packed, path = servo_arrays(model, servo, q0, f0, run.duration)
    return replace(arrays, servo=packed), path


def prepare(run: Run, model: NumericModel | None = None) -> PreparedCase:
    """The run prepared for its solve (``model``: a numeric model of its machine to reuse)."""
    model = model or run_model(run)
    q0 = initial_pose(model, run)
    arrays, path = run_arrays(model, run, q0)
    y0 = initial_state(model, run, q0)
    dig = None
    if run.soil is not None:
        dig = dig_arrays(model, run, q0)
    if run.soil is not None or run.seabed is not None:
        y0 = np.concatenate([y0, np.zeros(N_DIG)])  # travel and payload (area, volume) at 0
    if run.swing:  # at ψ = 0, at rest, the lines holding the lateral loads at t = 0
        lateral = model.k.lateral_torque(0.0, q0, np.zeros(q0.size), model.prm, arrays.swing)
        y0 = np.concatenate([y0, initial_swing_state(run, lateral)])
    y0 = with_elastic(model, y0, q0)
    return PreparedCase(run, model, q0, arrays, path, y0, dig)
