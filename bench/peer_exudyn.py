"""The boom cycle of the shipped Powerllel loader in a peer multibody engine, Exudyn 1.13.6.

The model is built from our machine and run files (``configs/runs/boom_cycle.yaml``); no number
is typed in twice: every rigid body with its mass [kg] and central inertia [kg·m²], every pin,
every cylinder with its bore and rod [m], dead volumes [m³], stroke range [m], seal friction
and end stops, the oil's bulk modulus [Pa] and density [kg/m³], the pump's relief [Pa] and
delivery [m³/s], the tank pressure [Pa] and the operator's lever table [-]. The initial pose
(cylinder lengths [m] in the run file) is assembled by loadcalc itself: its body-kinematics
kernel gives the mass-centre positions [m] and angles [rad] where the Exudyn bodies are placed,
and its static initial state the chamber pressures [Pa] that hold the pose, so neither engine
starts with a transient.

Exudyn model (redundant coordinates x, y, φ of every body):

- ``ObjectRigidBody2D`` for each of the 6 rigid bodies and for each cylinder's barrel and rod
  (4 more bodies, as in loadcalc: the cylinder parts are not lumped; masses and inertias ×
  ``count``); gravity as ``LoadMassProportional``;
- ``ObjectJointRevolute2D`` at every pin J1…J12 between the same two points (first marker on
  the body loadcalc's reaction acts on); ``ObjectJointPrismatic2D`` between barrel and rod;
- per cylinder, ``HydraulicActuatorSimple`` between the barrel's and the rod's pin (so the
  axial force passes the pins J3, J5, J2, J8 as in loadcalc): chamber areas A_pis, A_rod
  (× count), chamber volumes A·stroke + dead volume (``useChamberVolumeChange``), our
  effective bulk modulus, supply pS = the pump's relief, tank pT, our viscous seal friction as
  ``actuatorDamping``;
- per cylinder, an ``ObjectConnectorSpringDamper`` on the same two pins whose force is an
  Exudyn *symbolic* user function (evaluated in C++, no Python per call): our Hunt–Crossley
  stroke-end stops (stiffness, restitution, reference speed of the machine file) and our
  Coulomb seal friction F_c·tanh(v/v_s).

The valve. Exudyn's orifice law per chamber is Q = a·Qn·sign(Δp)·sqrt(|Δp|), a ∈ [−1, 1] the
opening, + towards the supply, − towards tank. Ours is Q = Cd·A(throw)·sqrt(2·Δp/ρ)
(loadcalc/hydraulics/valves.py), so Qn = Cd·A(1)·sqrt(2/ρ) [m³/(s·Pa^½)], A(1) the spool
area at full throw, and a = Cd_chamber·A(|throw|)/(Cd·A(1)) with A from the spool table of the
machine file (as loadcalc/simulation/arrays.py packs it), meter-in and meter-out switched with
the sign of the throw. The openings are set once per time step, in a ``preStepUserFunction``,
from the operator's lever table at the end of the step. That function also applies, with the
state at the start of the step (the cylinder length extrapolated to the step's end):

- the pump's delivery limit (displacement × speed × volumetric efficiency): the meter-in
  opening is scaled so that the meter-in flow at the current pressures is at most the pump's
  delivery, shared alike between the active functions (loadcalc's flow sharing);
- the anti-cavitation (make-up) valve of a fed chamber: a meter-in chamber at or below tank
  pressure that takes more oil than its share of the pump is opened to tank instead;
- the end-of-stroke cushions: within ``cushion_length`` of an end the meter-out opening is that
  of the valve in series with the cushion groove (loadcalc/hydraulics/cushion.py);
- the laminar band of loadcalc/hydraulics/orifice.py, as a factor on each opening at the
  current pressure drop (without it Newton stalls on the root's infinite slope when a chamber
  settles at supply or tank pressure at a stroke end); a path whose drop falls below
  SETTLE_CLOSE of the band counts as settled and closes until the drop exceeds SETTLE_OPEN.

What the peer does not have (its differences to loadcalc's circuit): no load-sensing supply
(the supply stays at the relief pressure where loadcalc's pump follows the highest load +
margin, so the peer's boom starts with a harder jerk), no port reliefs, no make-up valve on a
closed valve (the closed tilt chambers dip to about −4 MPa when the boom lands; loadcalc's
check valves hold every chamber within 0.03 MPa of tank), the make-up of a fed chamber through
the valve's own orifice (about 1 MPa below tank), and delivery limit, make-up, cushions and
laminar band follow the state once per step instead of continuously. The peer's pressures
therefore differ from loadcalc's in places; its peaks are of the same order
(``bench/bench_peer.py`` prints both).

Time integration: Exudyn's implicit generalised-α (index 3, spectral radius 0.9, modified
Newton, relative tolerance 1e-7: at the default 1e-8 Newton stalls just above it once the boom
rests on its stop) at a fixed step h [s], its C++ build without range checks
(``sys.exudynFast``). The pin forces are the joints' Lagrange multipliers
(``ObjectJointRevolute2D`` has no force output variable, so no sensor can read one): λ of a
joint with markers (on, by) is the force on ``on`` by ``by`` [N], ground frame, loadcalc's
convention. They, the chamber pressures [Pa] and the cylinder lengths [m] are read once per
step, at its start.

    python bench/peer_exudyn.py                 # build, solve at the converged step, print
    python bench/peer_exudyn.py --convergence   # the step study behind CONVERGED_STEP

Needs the optional package ``exudyn`` (``pip install exudyn==1.13.6``).
"""

from __future__ import annotations

import math
import os
import sys
import time
from bisect import bisect_right
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RUN_FILE = ROOT / "configs" / "runs" / "boom_cycle.yaml"
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))
sys.exudynFast = True  # the peer's build without range checks

import exudyn as exu  # noqa: E402
import exudyn.itemInterface as ei  # noqa: E402
from exudyn.utilities import CreateSymbolicUserFunction  # noqa: E402

from loadcalc.config.loader import load_run  # noqa: E402
from loadcalc.numeric.model import NumericModel  # noqa: E402
from loadcalc.physics.contact import hunt_crossley_alpha  # noqa: E402
from loadcalc.physics.hydraulics.chamber import piston_area, rod_side_area  # noqa: E402
from loadcalc.simulation.prepare import initial_state  # noqa: E402

GROUND = "ground"
# Largest step [s] whose peak pin forces agree within PIN_TOLERANCE with h/4 (--convergence).
CONVERGED_STEP = 0.001
PIN_TOLERANCE = 0.01  # relative, peak resultant pin forces [-]
SPECTRAL_RADIUS = 0.9  # ρ∞ of generalised-α [-]
NEWTON_RTOL = 1e-7  # Newton's relative tolerance [-]
SETTLE_CLOSE = 1e-3  # |Δp|/p_lam below which a valve path counts as settled, closed [-]
SETTLE_OPEN = 1e-2  # |Δp|/p_lam above which a settled path opens again [-]
esym = exu.symbolic


def interp(x: float, xs: tuple[float, ...], ys: tuple[float, ...]) -> float:
    """Piecewise-linear y(x), held constant outside the table (as numpy.interp)."""
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    i = bisect_right(xs, x)
    x0, x1 = xs[i - 1], xs[i]
    return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - x0) / (x1 - x0)


def laminar_factor(dp: float, p_laminar: float, was_closed: bool) -> tuple[float, bool]:
    """(opening factor [-], closed) of a valve path at the drop ``dp`` [Pa]: the factor turns
    the peer's sign(Δp)·sqrt(|Δp|) into loadcalc's laminar band (loadcalc/hydraulics/orifice.py:
    within |Δp| < ``p_laminar`` [Pa] the root becomes sqrt(p_lam)·x·(5 − x²)/4, x = Δp/p_lam),
    i.e. sqrt(|x|)·(5 − x²)/4. A path whose drop falls below SETTLE_CLOSE·p_lam is closed
    (settled) until it exceeds SETTLE_OPEN·p_lam."""
    x = abs(dp) / p_laminar
    closed = x < (SETTLE_OPEN if was_closed else SETTLE_CLOSE)
    if closed:
        return 0.0, True
    return (1.0 if x >= 1.0 else math.sqrt(x) * (5.0 - x * x) / 4.0), False


def cushion_throttle(distance_to_end: float, length: float, entry: float, g: float) -> float:
    """Cushion throttle g·s [1/m²] at ``distance_to_end`` [m] from a stroke end: s rises as a
    smoothstep over the first ``entry`` [m] of the cushion ``length`` [m]
    (loadcalc/hydraulics/cushion.py)."""
    into = length - distance_to_end
    if g <= 0.0 or into <= 0.0:
        return 0.0
    x = min(into / entry, 1.0)
    return x * x * (3.0 - 2.0 * x) * g


def series_area(area: float, throttle: float) -> float:
    """Valve ``area`` [m²] in series with a throttle of inverse area g [1/m²]:
    A/sqrt(1 + (A·g)²) (loadcalc/hydraulics/orifice.py)."""
    return area / math.sqrt(1.0 + (area * throttle) ** 2)


@dataclass(frozen=True)
class CylinderSpec:
    """One of our cylinders (all ``count`` of them together) as the peer sees it; SI units."""

    name: str
    barrel: str  # barrel body name
    rod: str  # rod body name
    a_pis: float  # piston-side area [m²]
    a_rod: float  # rod-side area [m²]
    length_min: float  # pin to pin [m]
    length_max: float  # [m]
    dead_pis: float  # [m³]
    dead_rod: float  # [m³]
    qn: float  # nominal flow Cd·A(1)·sqrt(2/ρ) [m³/(s·Pa^½)]
    opening_per_area: tuple[float, float, float, float]  # (c1_in … c2_out)/(Cd·A(1)) [1/m²]
    valve_throw: tuple[float, ...]  # [-]
    valve_area: tuple[float, ...]  # [m²]
    leakage_area: float  # [m²]
    lever_time: tuple[float, ...]  # [s] (empty: no lever, valve closed)
    lever_throw: tuple[float, ...]  # [-]
    cushion: tuple[float, float, float, float]  # length [m], entry [m], g_pis, g_rod [1/m²]
    stop_stiffness: float  # [N/m]
    stop_alpha: float  # Hunt–Crossley damping factor [s/m]
    coulomb: float  # [N]
    viscous: float  # [N·s/m]
    velocity_scale: float  # [m/s]
    p_pis0: float  # initial chamber pressures [Pa]
    p_rod0: float  # [Pa]


@dataclass(frozen=True)
class PeerResult:
    """One solve of the peer: wall time of the solve alone, steps, sampled histories."""

    step: float  # [s]
    wall_time: float  # [s], the solver call only (model building excluded)
    n_steps: int
    newton_iterations: int
    t: np.ndarray  # (n,) [s]
    pin_force: dict[str, np.ndarray]  # (n, 2) on the joint's first body by its second [N]
    pressure_piston: dict[str, np.ndarray]  # (n,) [Pa]
    pressure_rod: dict[str, np.ndarray]  # (n,) [Pa]
    length: dict[str, np.ndarray]  # (n,) pin to pin [m]

    def peak_pin_forces(self) -> dict[str, float]:
        """Largest resultant of every pin [N]."""
        return {j: float(np.max(np.hypot(f[:, 0], f[:, 1]))) for j, f in self.pin_force.items()}

    def peak_pressures(self) -> dict[str, float]:
        """Largest chamber pressure of every cylinder and side [Pa], keys 'lift.piston' …"""
        out = {}
        for name in self.pressure_piston:
            out[f"{name}.piston"] = float(self.pressure_piston[name].max())
            out[f"{name}.rod"] = float(self.pressure_rod[name].max())
        return out


class PeerSetup:
    """Everything taken from loadcalc, once: the run, the initial pose and the circuit."""

    def __init__(self, run_file: Path = RUN_FILE):
        self.run = load_run(run_file).run
        self.machine = self.run.machine
        model = NumericModel(self.machine)
        topo = model.topology
        y0 = initial_state(model, self.run)
        n = model.n_ind
        q0 = model.assemble(y0[:n])
        zero = np.zeros_like(q0)
        kin = model.body_kinematics(q0, zero, zero)
        self.body_names = [b.name for b in topo.bodies]
        self.cm_pos = {b: kin.cm_pos[i].tolist() for i, b in enumerate(self.body_names)}
        self.angle = {b: float(kin.angle[i]) for i, b in enumerate(self.body_names)}
        self.joints = topo.joints
        self.cylinders = [
            self._cylinder(name, y0[2 * n + i], y0[3 * n + i])
            for i, name in enumerate(topo.cylinders)
        ]
        hyd = self.machine.hydraulics
        self.flow_limit = hyd.pump.flow_limit()  # [m³/s]
        self.supply = hyd.pump.relief_pressure  # [Pa]
        self.tank = hyd.tank_pressure  # [Pa]
        self.laminar_band = hyd.laminar_band  # [Pa]
        self.bulk_modulus = hyd.bulk_modulus  # [Pa]
        self.gravity = self.machine.gravity  # [m/s²]
        self.duration = self.run.duration  # [s]

    def _cylinder(self, name: str, p_pis: float, p_rod: float) -> CylinderSpec:
        cyl = self.machine.cylinders[name]
        hyd = self.machine.hydraulics
        fname, f = next((k, v) for k, v in hyd.functions.items() if v.cylinder == name)
        lever = self.run.operator.levers.get(fname)
        stop = cyl.end_stop
        grooves = [
            0.0 if a is None or stop.cushion_length == 0.0 else 1.0 / (a * cyl.count)
            for a in (stop.cushion_area_piston, stop.cushion_area_rod)
        ]
        area_full = f.valve_area[-1] + f.leakage_area
        ref = f.c1_in * area_full
        return CylinderSpec(
            name=name,
            barrel=f"{name}_barrel",
            rod=f"{name}_rod",
            a_pis=piston_area(cyl.bore) * cyl.count,
            a_rod=rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count,
            length_min=cyl.length_min,
            length_max=cyl.length_max,
            dead_pis=f.dead_volume_piston,
            dead_rod=f.dead_volume_rod,
            qn=ref * math.sqrt(2.0 / hyd.oil_density),
            opening_per_area=tuple(c / ref for c in (f.c1_in, f.c1_out, f.c2_in, f.c2_out)),
            valve_throw=tuple(f.valve_throw),
            valve_area=tuple(f.valve_area),
            leakage_area=f.leakage_area,
            lever_time=tuple(lever.time) if lever else (),
            lever_throw=tuple(lever.throw) if lever else (),
            cushion=(stop.cushion_length, stop.cushion_entry, *grooves),
            stop_stiffness=stop.stiffness * cyl.count,
            stop_alpha=hunt_crossley_alpha(stop.restitution, stop.reference_speed),
            coulomb=cyl.friction.coulomb * cyl.count,
            viscous=cyl.friction.viscous * cyl.count,
            velocity_scale=cyl.friction.velocity_scale,
            p_pis0=float(p_pis),
            p_rod0=float(p_rod),
        )

    def mass_properties(self, body: str) -> tuple[float, float]:
        """(mass [kg], central inertia [kg·m²]) of a body, cylinder parts × count."""
        if body in self.machine.bodies:
            b = self.machine.bodies[body]
            return b.mass, b.inertia
        spec = next(c for c in self.cylinders if body in (c.barrel, c.rod))
        cyl = self.machine.cylinders[spec.name]
        part = cyl.barrel if body == spec.barrel else cyl.rod
        return part.mass * cyl.count, part.inertia * cyl.count

    def local_point(self, body: str, point: str) -> list[float]:
        """A body's point relative to its mass centre in its frame [m] (3D for Exudyn); a
        cylinder part's only point is its pin, on the axis (the part's x axis)."""
        if body in self.machine.bodies:
            b = self.machine.bodies[body]
            (px, py), (cx, cy) = b.points[point], b.mass_centre
            return [px - cx, py - cy, 0.0]
        spec = next(c for c in self.cylinders if body in (c.barrel, c.rod))
        cyl = self.machine.cylinders[spec.name]
        if body == spec.barrel:
            return [-cyl.barrel.cg_distance, 0.0, 0.0]
        return [cyl.rod.cg_distance, 0.0, 0.0]


def _stop_and_friction(spec: CylinderSpec):
    """Axial force [N] of the stroke-end stops (loadcalc/physics/contact.py, exponent 1) and the
    Coulomb seal friction, tension positive (the spring-damper's sign), as a symbolic function of
    the pin distance L [m] (reference length 0) and its rate [m/s]."""
    k, alpha = spec.stop_stiffness, spec.stop_alpha
    l_min, l_max = spec.length_min, spec.length_max
    fc, vs = spec.coulomb, spec.velocity_scale

    def force(mbs, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
        into_cap = esym.max(l_min - deltaL, 0.0)
        into_head = esym.max(deltaL - l_max, 0.0)
        cap = esym.max(k * into_cap * (1.0 - alpha * deltaL_t), 0.0)
        head = esym.max(k * into_head * (1.0 + alpha * deltaL_t), 0.0)
        return head - cap + fc * esym.tanh(deltaL_t / vs)

    return force


class PeerSystem:
    """The Exudyn system at the initial pose, with the per-step valve function."""

    def __init__(self, setup: PeerSetup):
        self.setup = setup
        self.sc = exu.SystemContainer()
        self.mbs = mbs = self.sc.AddSystem()
        self._keep = []  # the symbolic user functions must outlive the solve
        ground = mbs.AddObject(ei.ObjectGround())
        self.body = {}
        for name in setup.body_names:
            mass, inertia = setup.mass_properties(name)
            x, y = setup.cm_pos[name]
            node = mbs.AddNode(ei.NodeRigidBody2D(referenceCoordinates=[x, y, setup.angle[name]]))
            obj = mbs.AddObject(ei.ObjectRigidBody2D(mass=mass, inertia=inertia, nodeNumber=node))
            centre = mbs.AddMarker(ei.MarkerBodyMass(bodyNumber=obj))
            gravity = [0.0, -setup.gravity, 0.0]
            mbs.AddLoad(ei.LoadMassProportional(markerNumber=centre, loadVector=gravity))
            self.body[name] = obj

        def marker(body: str, point: str):
            if body == GROUND:
                x, y = setup.machine.ground.points[point]
                local, number = [x, y, 0.0], ground
            else:
                local, number = setup.local_point(body, point), self.body[body]
            return mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=number, localPosition=local))

        self.joint = {
            j.name: mbs.AddObject(
                ei.ObjectJointRevolute2D(
                    markerNumbers=[marker(j.on, j.on_point), marker(j.by, j.by_point)]
                )
            )
            for j in setup.joints
        }
        self.actuator, self.pressure_node = {}, {}
        for spec in setup.cylinders:
            pins = [marker(spec.barrel, "pin"), marker(spec.rod, "pin")]
            mbs.AddObject(ei.ObjectJointPrismatic2D(markerNumbers=pins, constrainRotation=True))
            node = mbs.AddNode(
                ei.NodeGenericODE1(
                    referenceCoordinates=[0.0, 0.0],
                    initialCoordinates=[spec.p_pis0, spec.p_rod0],
                    numberOfODE1Coordinates=2,
                )
            )
            self.pressure_node[spec.name] = node
            self.actuator[spec.name] = mbs.AddObject(
                ei.HydraulicActuatorSimple(
                    markerNumbers=pins,
                    nodeNumbers=[node],
                    offsetLength=spec.length_min,
                    strokeLength=spec.length_max - spec.length_min,
                    chamberCrossSection0=spec.a_pis,
                    chamberCrossSection1=spec.a_rod,
                    hoseVolume0=spec.dead_pis,
                    hoseVolume1=spec.dead_rod,
                    actuatorDamping=spec.viscous,
                    oilBulkModulus=setup.bulk_modulus,
                    nominalFlow=spec.qn,
                    systemPressure=setup.supply,
                    tankPressure=setup.tank,
                    useChamberVolumeChange=True,
                    visualization=ei.VHydraulicActuatorSimple(show=False),
                )
            )
            law = CreateSymbolicUserFunction(
                mbs,
                _stop_and_friction(spec),
                "springForceUserFunction",
                itemTypeName="ObjectConnectorSpringDamper",
            )
            self._keep.append(law)
            mbs.AddObject(
                ei.ObjectConnectorSpringDamper(
                    markerNumbers=pins,
                    referenceLength=0.0,
                    springForceUserFunction=law,
                    visualization=ei.VObjectConnectorSpringDamper(show=False),
                )
            )
        mbs.Assemble()
        sd = mbs.systemData
        self.ae_index = {j: list(sd.GetObjectLTGAE(o)) for j, o in self.joint.items()}
        self.p_index = {c: mbs.GetNodeODE1Index(n) for c, n in self.pressure_node.items()}
        self.cylinders = [
            (spec, self.actuator[spec.name], self.p_index[spec.name]) for spec in setup.cylinders
        ]
        self._openings = {obj: (0.0, 0.0) for obj in self.actuator.values()}
        self.samples_t: list[float] = []
        self.samples_ae: list[np.ndarray] = []
        self.samples_p: list[np.ndarray] = []
        self.samples_l: list[list[float]] = []
        self.step = 0.0
        self._settled: dict[tuple, bool] = {}
        mbs.SetPreStepUserFunction(self._pre_step)

    # ---- once per step --------------------------------------------------------------------------
    def _laminar(self, path: tuple, dp: float) -> float:
        """laminar_factor of a valve path, remembering whether it is settled."""
        factor, self._settled[path] = laminar_factor(
            dp, self.setup.laminar_band, self._settled.get(path, False)
        )
        return factor

    def _record(self, t: float) -> np.ndarray:
        """Store the state at time t [s]; return the ODE1 coordinates (pressures [Pa])."""
        mbs = self.mbs
        sd = mbs.systemData
        p = sd.GetODE1Coordinates()
        distance = exu.OutputVariableType.Distance
        self.samples_t.append(t)
        self.samples_ae.append(sd.GetAECoordinates())
        self.samples_p.append(p)
        self.samples_l.append([mbs.GetObjectOutput(a, distance) for a in self.actuator.values()])
        return p

    def _pre_step(self, mbs, t: float) -> bool:
        """Called with t [s] the end of the step about to be taken, the state still that at its
        start: record it, then set every valve for the step (module docstring)."""
        setup = self.setup
        p = self._record(t - self.step)
        lengths = self.samples_l[-1]
        ps, pt = setup.supply, setup.tank
        velocity = exu.OutputVariableType.VelocityLocal
        plans = []
        demand = 0.0  # meter-in flow the open valves would pass [m³/s]
        for k, (spec, obj, i0) in enumerate(self.cylinders):
            throw = interp(t, spec.lever_time, spec.lever_throw) if spec.lever_time else 0.0
            area = interp(abs(throw), spec.valve_throw, spec.valve_area) + spec.leakage_area
            extend = throw >= 0.0
            if area == 0.0:
                plans.append((k, obj, extend, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
                continue
            rate = mbs.GetObjectOutput(obj, velocity)
            length = lengths[k] + rate * self.step  # predicted at the end of the step [m]
            c1i, c1o, c2i, c2o = spec.opening_per_area
            cushion, entry, g_pis, g_rod = spec.cushion
            if extend:  # pump → piston side, rod side → tank
                p_in, p_out, c_in, c_out = p[i0], p[i0 + 1], c1i, c2o
                need = spec.a_pis * max(rate, 0.0)  # oil the filling chamber takes [m³/s]
                g_out = cushion_throttle(spec.length_max - length, cushion, entry, g_rod)
            else:  # retract: pump → rod side, piston side → tank
                p_in, p_out, c_in, c_out = p[i0 + 1], p[i0], c2i, c1o
                need = spec.a_rod * max(-rate, 0.0)
                g_out = cushion_throttle(length - spec.length_min, cushion, entry, g_pis)
            a_out = c_out * series_area(area, g_out) * self._laminar((k, extend, "out"), p_out - pt)
            a_in = c_in * area  # towards the supply [-]
            a_in_now = a_in * self._laminar((k, extend, "in"), ps - p_in)
            q_in = a_in_now * spec.qn * math.sqrt(max(ps - p_in, 0.0))
            demand += q_in
            plans.append((k, obj, extend, a_in, a_in_now, a_out, q_in, p_in, need))
        share = min(1.0, setup.flow_limit / demand) if demand > 0.0 else 1.0
        for k, obj, extend, a_in, a_in_now, a_out, q_in, p_in, need in plans:
            if share < 1.0 and p_in <= pt and need > share * q_in:
                # cavitating, taking more than the pump's share: make-up from tank through
                # the valve's own orifice
                feed = -a_in * self._laminar((k, extend, "make-up"), pt - p_in)
            else:
                feed = a_in_now * share
            openings = (feed, -a_out) if extend else (-a_out, feed)
            if openings != self._openings[obj]:
                self._openings[obj] = openings
                mbs.SetObjectParameter(obj, "valveOpening0", openings[0])
                mbs.SetObjectParameter(obj, "valveOpening1", openings[1])
        return True

    # ---- solve ----------------------------------------------------------------------------------
    def settings(self, step: float) -> exu.SimulationSettings:
        """Fixed-step generalised-α over the run's duration, no file output."""
        s = exu.SimulationSettings()
        ti = s.timeIntegration
        ti.numberOfSteps = int(round(self.setup.duration / step))
        ti.endTime = self.setup.duration
        ti.verboseMode = 0
        ti.adaptiveStep = False  # a fixed step: a step Newton cannot take fails the solve
        ti.newton.useModifiedNewton = True
        ti.newton.relativeTolerance = NEWTON_RTOL
        ti.generalizedAlpha.spectralRadius = SPECTRAL_RADIUS
        s.solution.file.write = False
        s.solution.sensors.active = False
        s.show.statistics = False
        s.show.globalTimers = False
        return s

    def solve(self, step: float) -> PeerResult:
        """Integrate the run at the fixed step ``step`` [s] (one solve per system)."""
        settings = self.settings(step)
        self.step = self.setup.duration / settings.timeIntegration.numberOfSteps
        solver = exu.MainSolverImplicitSecondOrder()
        t0 = time.perf_counter()
        ok = solver.SolveSystem(self.mbs, settings)
        wall = time.perf_counter() - t0
        if not ok:
            t_fail = self.samples_t[-1] if self.samples_t else 0.0
            raise RuntimeError(f"Exudyn failed near t = {t_fail:.4f} s at h = {step * 1e3:g} ms")
        self._record(self.setup.duration)
        ae = np.array(self.samples_ae)
        p = np.array(self.samples_p)
        lengths = np.array(self.samples_l)
        names = [c.name for c in self.setup.cylinders]
        return PeerResult(
            step=self.step,
            wall_time=wall,
            n_steps=int(solver.it.currentStepIndex),
            newton_iterations=int(solver.it.newtonStepsCount),
            t=np.array(self.samples_t),
            pin_force={j: ae[:, idx] for j, idx in self.ae_index.items()},
            pressure_piston={c: p[:, self.p_index[c]] for c in names},
            pressure_rod={c: p[:, self.p_index[c] + 1] for c in names},
            length={c: lengths[:, i] for i, c in enumerate(names)},
        )


_SETUP: PeerSetup | None = None


def setup() -> PeerSetup:
    """The loadcalc side of the peer model (built once per process)."""
    global _SETUP
    if _SETUP is None:
        _SETUP = PeerSetup()
    return _SETUP


def solve(step: float = CONVERGED_STEP) -> PeerResult:
    """Build the peer model afresh and solve the boom cycle at the fixed step ``step`` [s];
    the result's ``wall_time`` [s] is that of the solver call alone."""
    return PeerSystem(setup()).solve(step)


def relative_change(a: dict[str, float], b: dict[str, float]) -> float:
    """Largest |a − b|/|b| over the keys of b [-]."""
    return max(abs(a[k] - b[k]) / abs(b[k]) for k in b)


def convergence(steps=(0.016, 0.008, 0.004, 0.002, 0.001)) -> float | None:
    """Print the step study: peak pin forces and pressures at h against h/4; return the largest
    h [s] whose peak pin forces agree within PIN_TOLERANCE with h/4 (None: none does)."""
    results: dict[float, PeerResult | None] = {}
    for h in sorted({h for s in steps for h in (s, s / 4)}, reverse=True):
        try:
            results[h] = solve(h)
        except RuntimeError as exc:
            results[h] = None
            print(f"  {exc}")
    print(
        f"{'h [ms]':>8} {'steps':>7} {'Newton':>7} {'solve [s]':>9} {'pins vs h/4':>12} "
        f"{'pressures vs h/4':>17} {'largest pin [kN]':>17} {'lift piston [MPa]':>18}"
    )
    best = None
    for h in sorted(steps, reverse=True):
        r, ref = results.get(h), results.get(h / 4)
        if r is None or ref is None:
            print(f"{h * 1e3:8.3f}  (h or h/4 failed)")
            continue
        d_pin = relative_change(r.peak_pin_forces(), ref.peak_pin_forces())
        d_p = relative_change(r.peak_pressures(), ref.peak_pressures())
        print(
            f"{h * 1e3:8.3f} {r.n_steps:7d} {r.newton_iterations:7d} {r.wall_time:9.3f} "
            f"{100 * d_pin:11.2f}% {100 * d_p:16.2f}% "
            f"{max(r.peak_pin_forces().values()) / 1e3:17.1f} "
            f"{r.peak_pressures()['lift.piston'] / 1e6:18.2f}"
        )
        if best is None and d_pin <= PIN_TOLERANCE:
            best = h
    if best is not None:
        print(f"largest step with peak pin forces within 1 % of h/4: {best * 1e3:g} ms")
    return best


def main(argv: list[str]) -> None:
    if "--convergence" in argv:
        convergence()
        return
    res = solve(CONVERGED_STEP)
    print(
        f"exudyn {exu.__version__}: boom cycle {setup().duration:g} s at h = "
        f"{res.step * 1e3:g} ms: solve {res.wall_time:.3f} s, {res.n_steps} steps, "
        f"{res.newton_iterations} Newton iterations"
    )
    peaks = res.peak_pin_forces()
    print("peak pin forces [kN]: " + ", ".join(f"{j} {v / 1e3:.1f}" for j, v in peaks.items()))
    pressures = res.peak_pressures()
    print("peak pressures [MPa]: " + ", ".join(f"{k} {v / 1e6:.2f}" for k, v in pressures.items()))


if __name__ == "__main__":
    main(sys.argv[1:])
