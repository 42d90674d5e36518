"""Pack a machine's circuit and an operator's levers into the arrays of the compiled
right-hand side (:mod:`loadcalc.numeric.kernels.circuit`). Cylinders in topology order; a
cylinder without a function keeps its valve closed."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from loadcalc.config.machine import Machine
from loadcalc.config.operator import Operator
from loadcalc.mechanics.stop_geometry import StopGeometry, stop_geometry
from loadcalc.numeric.circuit_layout import (
    FP_AP,
    FP_AR,
    FP_AS,
    FP_C1I,
    FP_C1O,
    FP_C2I,
    FP_C2O,
    FP_ECU,
    FP_FC,
    FP_FV,
    FP_GCP,
    FP_GCR,
    FP_KMU,
    FP_KREL,
    FP_KS,
    FP_LCU,
    FP_LEAK,
    FP_LMAX,
    FP_LMIN,
    FP_MUS,
    FP_NS,
    FP_PPORT,
    FP_VDP,
    FP_VDR,
    FP_VS,
    GP_BETA,
    GP_G,
    GP_MARGIN,
    GP_PLAM,
    GP_PT,
    GP_QMAX,
    GP_RELIEF,
    GP_RHO,
    GP_STANDBY,
    N_FPAR,
    N_GPAR,
    N_SPAR,
    SP_ALPHA,
    SP_K,
    SP_LIM,
    SP_N,
    SP_R,
    SP_REF,
    SP_SIGN,
)
from loadcalc.numeric.kernel_args import (
    Circuit,
    Levers,
    Prescribed,
    Seabed,
    Servo,
    Swing,
    Water,
    no_loads,
    no_seabed,
    no_servo,
    no_swing,
    no_water,
)
from loadcalc.physics.contact import hunt_crossley_alpha
from loadcalc.physics.hydraulics.chamber import piston_area, rod_side_area


@dataclass(frozen=True)
class CircuitArrays:
    """The circuit and lever tables of a run; columns: loadcalc.numeric.circuit_layout."""

    fpar: np.ndarray  # (n_cyl, N_FPAR)
    valve_throw: np.ndarray  # (n_cyl, m) padded
    valve_area: np.ndarray  # (n_cyl, m) [m²]
    valve_n: np.ndarray  # (n_cyl,) int
    lever_time: np.ndarray  # (n_cyl, k) [s]
    lever_throw: np.ndarray  # (n_cyl, k) [-]
    lever_n: np.ndarray  # (n_cyl,) int (0: no lever, valve closed)
    gpar: np.ndarray  # rho, beta, p_tank, p_lam, relief, margin, standby, g, max pump flow
    functions: tuple[str | None, ...]  # function name driving each cylinder
    stop_index: np.ndarray  # (n_stop, 2) int: q index of the body angle, of the other (-1)
    stop_par: np.ndarray  # (n_stop, 7): see stop_arrays
    stop_turn: np.ndarray  # (n_stop, n_el): φ per elastic coordinate (StopGeometry.turn)
    loads: Prescribed = field(default_factory=no_loads)  # the run's (simulation/load_arrays)
    servo: Servo | None = None  # a servo operator's (simulation/servo_arrays); None: valves
    water: Water = field(default_factory=no_water)  # a run's in water (simulation/water_arrays)
    seabed: Seabed = field(default_factory=no_seabed)  # a run's (simulation/seabed_arrays)
    swing: Swing = field(default_factory=no_swing)  # a run's that swings (simulation/swing_arrays)

    @property
    def servo_args(self) -> Servo:
        """The servo as the kernels take it (inactive without a servo operator)."""
        return self.servo if self.servo is not None else no_servo(self.fpar.shape[0])

    @property
    def circuit(self) -> Circuit:
        """The circuit as the kernels take it."""
        return Circuit(
            self.fpar,
            self.valve_throw,
            self.valve_area,
            self.valve_n,
            self.gpar,
            self.stop_index,
            self.stop_par,
            self.stop_turn,
        )

    @property
    def levers(self) -> Levers:
        """The operator's lever tables as the kernels take them."""
        return Levers(self.lever_time, self.lever_throw, self.lever_n)


def pad_rows(rows: list[tuple[float, ...]], width: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Rows of unequal length as a zero-padded array (at least ``width`` wide) and the lengths."""
    width = max([len(r) for r in rows] + [width])
    out = np.zeros((len(rows), width))
    for i, r in enumerate(rows):
        out[i, : len(r)] = r
    return out, np.array([len(r) for r in rows], dtype=np.int64)


def circuit_arrays(
    machine: Machine,
    operator: Operator | None,
    stops: dict[str, StopGeometry] | None = None,
    n_ind: int | None = None,
) -> CircuitArrays:
    """Arrays for the compiled right-hand side from the machine's hydraulics and the levers;
    ``stops``: the stop blocks' geometry when already derived (``NumericModel.stops``);
    ``n_ind``: the model's independent coordinates (NumericModel.n_ind: the cylinders, then
    a flexible machine's elastic coordinates), where the body angles start in q."""
    hyd = machine.hydraulics
    if hyd is None:
        raise ValueError("the machine has no hydraulics section")
    by_cylinder = {f.cylinder: (name, f) for name, f in hyd.functions.items()}
    fpar = np.zeros((len(machine.cylinders), N_FPAR))
    vt, va, lt, lw, names = [], [], [], [], []
    for i, (cname, cyl) in enumerate(machine.cylinders.items()):
        a_p = piston_area(cyl.bore) * cyl.count
        a_r = rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count
        fname, f = by_cylinder.get(cname, (None, None))
        names.append(fname)
        row = fpar[i]
        row[[FP_AP, FP_AR, FP_LMIN, FP_LMAX]] = a_p, a_r, cyl.length_min, cyl.length_max
        if f is None:  # no valve: closed, tiny dead volumes, relief at the pump's
            row[[FP_VDP, FP_VDR, FP_C1I, FP_C1O, FP_C2I, FP_C2O]] = 1e-3, 1e-3, 0.7, 0.7, 0.7, 0.7
            row[[FP_PPORT, FP_KREL, FP_KMU]] = hyd.pump.relief_pressure, 1e-7, 1e-7
            vt.append(())
            va.append(())
        else:
            row[[FP_VDP, FP_VDR]] = f.dead_volume_piston, f.dead_volume_rod
            row[[FP_C1I, FP_C1O, FP_C2I, FP_C2O]] = f.c1_in, f.c1_out, f.c2_in, f.c2_out
            row[FP_PPORT] = hyd.port_relief(cname)
            row[[FP_KREL, FP_KMU]] = f.relief_conductance, f.makeup_conductance
            row[FP_LEAK] = f.leakage_area
            vt.append(f.valve_throw)
            va.append(f.valve_area)
        fr, stop = cyl.friction, cyl.end_stop
        row[[FP_FC, FP_FV, FP_VS]] = (
            fr.coulomb * cyl.count,
            fr.viscous * cyl.count,
            fr.velocity_scale,
        )
        row[FP_MUS] = fr.load_coefficient  # of the areas' force, which counts every cylinder
        alpha = hunt_crossley_alpha(stop.restitution, stop.reference_speed)
        row[[FP_KS, FP_NS, FP_AS]] = stop.stiffness * cyl.count, 1.0, alpha
        grooves = [
            0.0 if a is None or stop.cushion_length == 0.0 else 1.0 / (a * cyl.count)
            for a in (stop.cushion_area_piston, stop.cushion_area_rod)
        ]
        row[[FP_LCU, FP_ECU, FP_GCP, FP_GCR]] = stop.cushion_length, stop.cushion_entry, *grooves
        lever = operator.levers.get(fname) if (operator is not None and fname) else None
        lt.append(lever.time if lever else ())
        lw.append(lever.throw if lever else ())
    vt_a, vn = pad_rows(vt)
    va_a, _ = pad_rows(va)
    lt_a, ln = pad_rows(lt)
    lw_a, _ = pad_rows(lw)
    standby = (
        hyd.pump.standby_pressure if hyd.pump.standby_pressure is not None else hyd.pump.margin
    )
    gpar = np.zeros(N_GPAR)
    gpar[[GP_RHO, GP_BETA, GP_PT, GP_PLAM]] = (
        hyd.oil_density,
        hyd.bulk_modulus,
        hyd.tank_pressure,
        hyd.laminar_band,
    )
    gpar[[GP_RELIEF, GP_MARGIN, GP_STANDBY]] = hyd.pump.relief_pressure, hyd.pump.margin, standby
    gpar[[GP_G, GP_QMAX]] = machine.gravity, hyd.pump.flow_limit()
    stop_index, stop_par, stop_turn = stop_arrays(machine, stops, n_ind)
    return CircuitArrays(
        fpar, vt_a, va_a, vn, lt_a, lw_a, ln, gpar, tuple(names), stop_index, stop_par, stop_turn
    )


def stop_arrays(
    machine: Machine, stops: dict[str, StopGeometry] | None = None, n_ind: int | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Index, parameter and elastic-rotation arrays of the stop blocks (q = [lengths,
    (elastic coordinates,) body angles, ...]); the parameter columns are the SP_* of
    loadcalc/numeric/circuit_layout.py, the rotation rows StopGeometry.turn. ``stops``: their
    geometry when already derived (a flexible machine's: NumericModel.stops), else derived here
    (rigid); ``n_ind``: where the body angles start in q (default: the cylinder count, a rigid
    machine's)."""
    start = len(machine.cylinders) if n_ind is None else n_ind
    bodies = list(machine.bodies)
    index = np.zeros((len(machine.stops), 2), dtype=np.int64)
    par = np.zeros((len(machine.stops), N_SPAR))
    n_el = start - len(machine.cylinders)
    turn = np.zeros((len(machine.stops), n_el))
    for k, (name, stop) in enumerate(machine.stops.items()):
        geo = stops[name] if stops is not None else stop_geometry(machine, name)
        if geo.turn.size:
            turn[k] = geo.turn
        index[k, 0] = start + bodies.index(stop.body)
        index[k, 1] = -1 if geo.carrier is None else start + bodies.index(geo.carrier)
        alpha = hunt_crossley_alpha(stop.restitution, stop.reference_speed)
        par[k, [SP_REF, SP_LIM, SP_SIGN, SP_R]] = geo.reference, geo.contact, geo.sign, geo.radius
        par[k, [SP_K, SP_N, SP_ALPHA]] = stop.stiffness, 1.0, alpha
    return index, par, turn
