"""Pack a dig run (soil, pile, bucket, vehicle, operator commands) into the arrays of the
compiled dig kernels (:mod:`loadcalc.numeric.kernels.dig`); SI units, angles in rad."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from loadcalc.config.run import Run
from loadcalc.numeric import dig_layout as L
from loadcalc.numeric.kernel_args import Dig, Levers
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.soil import cutting as C
from loadcalc.physics.soil.vehicle import rimpull_max
from loadcalc.simulation.arrays import pad_rows

END_TOLERANCE = 0.005  # tilt stroke left when the bucket counts as fully rolled [m]


@dataclass(frozen=True)
class DigArrays:
    """Everything the dig kernels need besides the state and the circuit arrays."""

    sp: np.ndarray  # soil parameters (C.SP_*)
    dp: np.ndarray  # dig parameters (C.DP_*); DP_WEDGE_END, DP_T_END set per phase
    table: np.ndarray  # β(ρ) [rad]
    digi: np.ndarray  # int64 (L.DI_*)
    digf: np.ndarray  # float (L.DF_*); DF_T0 set per phase
    gains: np.ndarray  # speed-band gain per cylinder [s/m], tilt sign included
    lever_time: np.ndarray  # (5, n_cyl, k): lever tables per phase code 0…4
    lever_throw: np.ndarray  # (5, n_cyl, k)
    lever_n: np.ndarray  # (5, n_cyl)

    def phase(self, code: int, t0: float, wedge_end: float = 0.0, t_end: float = 0.0) -> Dig:
        """The Dig of one phase: its code, its start time, and the wedge area and time at the
        end of filling (for the wedge's transfer into the payload)."""
        dp, digf = self.dp.copy(), self.digf.copy()
        dp[C.DP_WEDGE_END] = wedge_end
        dp[C.DP_T_END] = t_end
        digf[L.DF_T0] = t0
        return Dig(code, self.gains, self.sp, dp, self.table, self.digi, digf)

    def levers(self, code: int) -> Levers:
        """The lever tables of phase ``code``."""
        return Levers(self.lever_time[code], self.lever_throw[code], self.lever_n[code])

    def levers_by_phase(self) -> tuple[Levers, ...]:
        """The lever tables of every phase code 0…4."""
        return tuple(self.levers(code) for code in range(self.lever_n.shape[0]))


def _tables(model: NumericModel, run: Run) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Lever tables per phase: 2 the filling template, 3 the rollback throws, 4 their release
    to closed; crowding keeps the levers closed.
    The tilt function's throws are flipped where tilt retraction rolls back."""
    machine, dig = run.machine, run.operator.dig
    tool = machine.tool
    sign = {f: 1.0 for f in machine.hydraulics.functions}
    for fname, f in machine.hydraulics.functions.items():
        if f.cylinder == tool.tilt_cylinder and tool.tilt_rollback == "retract":
            sign[fname] = -1.0
    by_cyl = {f.cylinder: name for name, f in machine.hydraulics.functions.items()}
    rows: list[list[tuple[tuple[float, ...], tuple[float, ...]]]] = []
    for code in range(5):
        row = []
        for cname in model.topology.cylinders:
            fname = by_cyl.get(cname)
            if code == 2 and fname in dig.filling:
                lever = dig.filling[fname]
                row.append((lever.time, tuple(sign[fname] * w for w in lever.throw)))
            elif code == 3 and fname in dig.rollback:
                row.append(((0.0,), (sign[fname] * dig.rollback[fname],)))
            elif code == 4 and fname in dig.rollback:  # release the levers after full roll
                row.append(((0.0, dig.release_time), (sign[fname] * dig.rollback[fname], 0.0)))
            else:
                row.append(((), ()))
        rows.append(row)
    width = max([len(t) for row in rows for t, _ in row] + [1])
    lt, lw, ln = [], [], []
    for row in rows:
        times, n = pad_rows([t for t, _ in row], width)
        throws, _ = pad_rows([w for _, w in row], width)
        lt.append(times)
        lw.append(throws)
        ln.append(n)
    return np.stack(lt), np.stack(lw), np.stack(ln)


def payload_layout(model: NumericModel) -> tuple[np.ndarray, np.ndarray]:
    """(digi, digf) with what the kernels' payload_parameters needs to merge a payload into
    the tool body: the prm indices of its mass, inertia and mass centre, and its mass, inertia,
    mass centre and payload centre (dig_layout DI_MASS…DI_CY, DF_PX…DF_CY); the rest zero. A
    dig cycle fills in the rest; a seabed cut takes these alone (simulation.seabed_arrays)."""
    machine, keys = model.machine, list(model.compiled.param_keys)
    tool = machine.tool
    body = machine.bodies[tool.body]
    digi = np.zeros(L.N_DI, dtype=np.int64)
    digi[L.DI_MASS] = keys.index(("mass", tool.body))
    digi[L.DI_INERTIA] = keys.index(("inertia", tool.body))
    digi[L.DI_CX] = keys.index(("cm", tool.body, "x"))
    digi[L.DI_CY] = keys.index(("cm", tool.body, "y"))
    digf = np.zeros(L.N_DF)
    digf[[L.DF_PX, L.DF_PY]] = body.points[tool.payload_centre]
    digf[[L.DF_MB, L.DF_IB]] = body.mass, body.inertia
    digf[[L.DF_CX, L.DF_CY]] = body.mass_centre
    return digi, digf


def dig_arrays(model: NumericModel, run: Run, q0: np.ndarray | None = None) -> DigArrays:
    """Arrays for a dig run (the run has passed ``check_run``: soil, dig, bucket, vehicle);
    q0 the assembled initial pose (solved here if not given)."""
    machine, soil, dig, ops = run.machine, run.soil, run.dig, run.operator.dig
    tool, bucket, vehicle = machine.tool, machine.tool.bucket, machine.vehicle
    phi, delta, theta = (math.radians(a) for a in (soil.phi_deg, soil.delta_deg, soil.repose_deg))
    rho_lo, rho_hi, table = C.beta_table(phi, delta, theta)
    sp = np.zeros(C.N_SP)
    sp[[C.SP_GAMMA, C.SP_PHI, C.SP_DELTA, C.SP_C, C.SP_CA, C.SP_Q, C.SP_THETA]] = [
        soil.density,
        phi,
        delta,
        soil.cohesion,
        soil.adhesion,
        soil.surcharge,
        theta,
    ]
    sp[[C.SP_N, C.SP_KC, C.SP_KPHI]] = [soil.bekker_n, soil.bekker_kc, soil.bekker_kphi]
    if q0 is None:
        q0 = model.assemble([run.initial_pose[c] for c in model.topology.cylinders])
    rest = np.zeros(q0.size)
    edge_x0 = model.body_kinematics(q0, rest, rest).tool_pos[0, 0]
    dp = np.zeros(C.N_DP)
    dp[C.DP_G] = machine.gravity
    dp[C.DP_WIDTH] = bucket.width
    dp[C.DP_B] = bucket.penetration_width_factor * bucket.edge_thickness
    dp[C.DP_LBOC] = bucket.edge_length
    dp[C.DP_FLOOR] = bucket.floor_length
    dp[C.DP_TOE] = edge_x0 + dig.pile_distance
    dp[C.DP_VGEAR] = vehicle.first_gear_speed
    dp[C.DP_RIMPULL] = rimpull_max(vehicle.operating_mass, vehicle.tyre_friction, machine.gravity)
    dp[C.DP_RHO_LO], dp[C.DP_RHO_HI] = rho_lo, rho_hi
    dp[C.DP_VMOB] = dig.mobilisation_speed
    dp[C.DP_TRANSFER] = dig.wedge_transfer_time
    dp[C.DP_VMAX] = ops.speed_band[1]

    n = model.n_cyl
    q_dep = list(model.topology.q_dep)
    ext_names = list(model.load_names[1 + n :])
    digi, digf = payload_layout(model)
    digi[L.DI_BUCKET] = model.n_ind + q_dep.index(f"th_{tool.body}")
    stops = [  # the roll-back stop: on the tool, closing as the bucket curls (+ rotation)
        k
        for k, s in enumerate(machine.stops.values())
        if s.body == tool.body and s.closes == "increasing"
    ]
    digi[L.DI_ROLLSTOP] = stops[0] if stops else -1
    digi[L.DI_TILT] = model.topology.cylinders.index(tool.tilt_cylinder)
    digi[L.DI_TILTDIR] = 1 if tool.tilt_rollback == "extend" else -1
    digi[L.DI_FX] = ext_names.index("Fx_edge")
    digi[L.DI_FY] = ext_names.index("Fy_edge")
    digi[L.DI_MZ] = ext_names.index("Mz_tool")

    digf[L.DF_ALPHA0] = math.radians(bucket.edge_angle_deg)
    digf[L.DF_ENDTOL] = END_TOLERANCE
    digf[[L.DF_BAND_LO, L.DF_BAND_HI]] = ops.speed_band

    by_cyl = {f.cylinder: name for name, f in machine.hydraulics.functions.items()}
    gains = np.zeros(n)
    for i, cname in enumerate(model.topology.cylinders):
        fname = by_cyl.get(cname)
        sign = -1.0 if (cname == tool.tilt_cylinder and tool.tilt_rollback == "retract") else 1.0
        gains[i] = sign * ops.band_gain.get(fname, 0.0)
    lt, lw, ln = _tables(model, run)
    return DigArrays(sp, dp, table, digi, digf, gains, lt, lw, ln)
