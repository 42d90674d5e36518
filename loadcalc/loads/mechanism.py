"""What governs a load at each sample: the dig phase and the mechanisms active at that instant.

Pure: channels, lever throws and the machine's limits in, one label per sample out. The
mechanism label lists every active mechanism in the priority order of :data:`ORDER`, joined
by `` + `` (e.g. ``"pump relief tilt + stop rollback"``); a sample with none of them is
``"static hold"`` or ``"motion"``. Vocabulary, tolerances and examples: docs/results.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from loadcalc.config.machine import Machine
from loadcalc.loads.channels import Channels
from loadcalc.mechanics.topology import cylinder_joint_names

PRESSURE_TOL = 0.01  # a relief is reached within 1 % of its setting [-]
TRAPPED = 0.90  # a stall pressure stays trapped while the chamber keeps this share of it [-]
# (the closed oil column rings a few % about the trapped pressure)
END_TOL = 1e-4  # a cylinder is at its end within 0.1 mm of it [m]
SPEED_TOL = 1e-3  # "moving towards an end": faster than 1 mm/s [m/s]
REVERSAL_WINDOW = 0.3  # a valve reversal counts this long after it [s]
OPEN_THROW = 0.2  # a lever at ≥ 20 % of full throw is open [-]
CLOSED_THROW = 0.02  # a lever at ≤ 2 % of full throw is closed [-]
STATIC_SPEED = 5e-3  # static hold: every cylinder slower than this [m/s]
STATIC_ACCEL = 0.05  # … and every rigid body's mass centre below this × g
NO_SOIL_PHASE = "lever cycle"  # the phase of every sample of a run without soil
SOIL_PHASES = ("crowding", "filling")  # soil loads act in these phases only
HYDRO_SHARE = 0.05  # a water or cutting load counts from 5 % of the largest pin force on its body

ORDER = (
    "relief",  # relief <cylinder> piston port | rod port
    "pump relief",  # pump relief <cylinder>
    "stop",  # stop <stop>
    "end stop",  # end stop <cylinder> retracted | extended
    "cushion",  # cushion <cylinder> retracted | extended
    "soil loading",
    "prescribed load",  # prescribed load <name> (a run's loads: section, while not zero)
    "hydrodynamic",  # hydrodynamic <member>: its drag and added mass, a share of the pins'
    "seabed cutting",  # the cutting edge cuts the run's seabed (docs/cutting.md)
    "swing relief",  # a swing motor line at its relief (docs/swing.md)
    "swing make-up",  # a swing motor line drawn to tank pressure: its make-up valve feeds it
    "payload transfer",
    "valve reversal",  # valve reversal <function>
    "static hold",  # only when nothing above is active
    "motion",  # only when nothing above is active and the linkage moves
)


@dataclass(frozen=True)
class Limits:
    """The machine's numbers the classifier needs, per cylinder in machine order."""

    cylinders: tuple[str, ...]
    functions: tuple[str | None, ...]  # the function driving each cylinder
    length_min: np.ndarray  # [m]
    length_max: np.ndarray  # [m]
    cushion: np.ndarray  # cushioned stroke at each end [m] (0: none)
    port_relief: np.ndarray  # cracking pressure of the function's port reliefs [Pa] (nan: none)
    dead_band: np.ndarray  # largest |throw| at which the valve is still shut [-] (inf: no valve)
    pump_relief: float  # [Pa] (inf: no hydraulics)
    stops: tuple[str, ...]  # bucket stop blocks
    gravity: float  # [m/s²]
    member_pins: Mapping[str, tuple[str, ...]] = field(default_factory=dict)  # per hydrodynamic
    # member, the joints of its body (machine and cylinder pins)
    tool_pins: tuple[str, ...] = ()  # the joints of the tool body
    swing_relief: float = np.inf  # the swing motor lines' relief [Pa] (inf: no swing motor)
    tank_pressure: float = 0.0  # [Pa]


@dataclass(frozen=True)
class SampleLabels:
    """Per sample: the dig phase and the mechanism label (object arrays of str)."""

    phase: np.ndarray  # (n,)
    mechanism: np.ndarray  # (n,)


def machine_limits(machine: Machine) -> Limits:
    """The end stops, cushions, reliefs, valve dead bands and stop names of ``machine``."""
    hyd = machine.hydraulics
    by_cyl = {f.cylinder: (n, f) for n, f in hyd.functions.items()} if hyd is not None else {}
    names, funcs, lo, hi, cushion, relief, dead = [], [], [], [], [], [], []
    for cname, cyl in machine.cylinders.items():
        fname, f = by_cyl.get(cname, (None, None))
        names.append(cname)
        funcs.append(fname)
        lo.append(cyl.length_min)
        hi.append(cyl.length_max)
        cushion.append(getattr(cyl.end_stop, "cushion_length", 0.0))
        port = hyd.port_relief(cname) if hyd is not None else None
        relief.append(np.nan if port is None else port)
        dead.append(np.inf if f is None else _dead_band(f.valve_throw, f.valve_area))
    return Limits(
        tuple(names),
        tuple(funcs),
        np.array(lo),
        np.array(hi),
        np.array(cushion),
        np.array(relief),
        np.array(dead),
        np.inf if hyd is None else hyd.pump.relief_pressure,
        tuple(machine.stops),
        machine.gravity,
        {m: _body_pins(machine, h.body) for m, h in getattr(machine, "hydrodynamics", {}).items()},
        _body_pins(machine, machine.tool.body) if getattr(machine, "tool", None) else (),
        _swing_relief(machine),
        hyd.tank_pressure if hyd is not None else 0.0,
    )


def _swing_relief(machine: Machine) -> float:
    """The swing motor lines' relief [Pa], inf without a swing motor."""
    swing = getattr(machine, "swing", None)
    return swing.motor.port_relief_pressure if swing and swing.motor else np.inf


def _body_pins(machine: Machine, body: str) -> tuple[str, ...]:
    """The joints of ``body``: its revolute joints and the pins of cylinders that end on it."""
    pins = [n for n, j in machine.joints.items() if any(r.split(".")[0] == body for r in j.between)]
    for cname, (barrel, rod) in cylinder_joint_names(machine).items():
        cyl = machine.cylinders[cname]
        pins += [
            p
            for p, end in ((barrel, cyl.barrel_end), (rod, cyl.rod_end))
            if end.startswith(f"{body}.")
        ]
    return tuple(pins)


def _dead_band(throws, areas) -> float:
    """The largest throw up to which the valve's area table stays at zero [-]."""
    shut = 0.0
    for t, a in zip(throws, areas, strict=True):
        if a > 0.0:
            break
        shut = t
    return shut


def stop_contact(ch: Channels, name: str) -> np.ndarray:
    """(n,) bool: stop block ``name`` touches wherever its channel is nonzero. The channel is
    its pad force ``stop.<name>.force`` or ``load.Fn_<name>`` [N], or the stop couple
    ``load.Mz_<name>`` [N·m] of the older stop model; a stop without a channel never does."""
    for channel in (f"stop.{name}.force", f"load.Fn_{name}", f"load.Mz_{name}"):
        if channel in ch.names:
            return ch.column(channel) != 0.0
    return np.zeros(ch.t.size, dtype=bool)


def reversed_lever(t: np.ndarray, throw: np.ndarray, window: float = REVERSAL_WINDOW):
    """(n,) bool: the lever is closed or thrown the other way at the sample and was open
    (|throw| ≥ OPEN_THROW) in the opposite direction at some sample of the last ``window`` s."""
    start = np.searchsorted(t, t - window, side="left")
    hi, lo = throw.copy(), throw.copy()
    k = np.arange(t.size)
    for lag in range(1, int(np.max(k - start, initial=0)) + 1):
        inside = k - lag >= start
        prev = np.roll(throw, lag)
        hi = np.where(inside, np.maximum(hi, prev), hi)
        lo = np.where(inside, np.minimum(lo, prev), lo)
    return ((hi >= OPEN_THROW) & (throw <= CLOSED_THROW)) | (
        (lo <= -OPEN_THROW) & (throw >= -CLOSED_THROW)
    )


class _CylinderFlags(NamedTuple):
    """(label, mask) pairs of the cylinders' mechanisms, by kind."""

    relief: list
    pump: list
    ends: list
    cushions: list


def _cylinder_flags(ch: Channels, lim: Limits, throw: Mapping[str, np.ndarray]):
    """(label, mask) of the relief, pump-relief, end-stop and cushion mechanisms."""
    n = ch.t.size
    relief, pump, ends, cushions = [], [], [], []
    supply = ch.column("hydraulics.supply_pressure")
    at_pump_relief = supply >= (1.0 - PRESSURE_TOL) * lim.pump_relief
    for i, c in enumerate(lim.cylinders):
        p_pis = ch.column(f"cylinder.{c}.pressure_piston")
        p_rod = ch.column(f"cylinder.{c}.pressure_rod")
        length, speed = ch.column(f"cylinder.{c}.length"), ch.column(f"cylinder.{c}.velocity")
        # in its cushion a chamber's pressure is the cushion's: the port relief downstream of
        # the groove sees the lower line pressure (loadcalc/hydraulics/cushion.py)
        cap_cushion = length < lim.length_min[i] + lim.cushion[i]
        head_cushion = length > lim.length_max[i] - lim.cushion[i]
        if np.isfinite(lim.port_relief[i]):
            cracking = (1.0 - PRESSURE_TOL) * lim.port_relief[i]
            relief += [
                (f"relief {c} piston port", (p_pis >= cracking) & ~cap_cushion),
                (f"relief {c} rod port", (p_rod >= cracking) & ~head_cushion),
            ]
        u = throw.get(c, np.zeros(n))
        held = np.zeros(n, dtype=bool)
        for p, side in ((p_pis, 1.0), (p_rod, -1.0)):
            fed = side * u > lim.dead_band[i]  # the valve open, feeding this chamber
            stall = fed & at_pump_relief & (p >= supply - PRESSURE_TOL * lim.pump_relief)
            held |= _held(stall, p >= TRAPPED * lim.pump_relief)
        pump.append((f"pump relief {c}", held))
        at_min = length <= lim.length_min[i] + END_TOL
        at_max = length >= lim.length_max[i] - END_TOL
        ends += [(f"end stop {c} retracted", at_min), (f"end stop {c} extended", at_max)]
        near_min = cap_cushion & (speed < -SPEED_TOL)
        near_max = head_cushion & (speed > SPEED_TOL)
        cushions += [
            (f"cushion {c} retracted", near_min & ~at_min),
            (f"cushion {c} extended", near_max & ~at_max),
        ]
    return _CylinderFlags(relief, pump, ends, cushions)


def _held(stall: np.ndarray, high: np.ndarray) -> np.ndarray:
    """(n,) bool: ``high`` samples reached from a ``stall`` sample without leaving ``high``:
    a function stalled at the pump relief, and its chamber's relief pressure trapped after
    the valve closes on it."""
    k = np.arange(stall.size)
    last = np.maximum.accumulate(np.where(stall, k, -1))
    run = np.cumsum(~high)  # constant along every run of high samples
    return high & (last >= 0) & (run[np.maximum(last, 0)] == run)


def _static(ch: Channels, lim: Limits) -> np.ndarray:
    """(n,) bool: every cylinder slower than STATIC_SPEED and every rigid body's mass centre
    accelerating less than STATIC_ACCEL·g (in a run that swings, across the plane too)."""
    still = np.ones(ch.t.size, dtype=bool)
    for c in lim.cylinders:
        still &= np.abs(ch.column(f"cylinder.{c}.velocity")) <= STATIC_SPEED
    for name in ch.names:
        if name.startswith("body.") and name.endswith(".ax"):
            body = name[: -len(".ax")]
            acc = np.hypot(ch.column(name), ch.column(f"{body}.ay"))
            if f"{body}.as" in ch.names:  # a run that swings: across the plane too
                acc = np.hypot(acc, ch.column(f"{body}.as"))
            still &= acc <= STATIC_ACCEL * lim.gravity
    return still


def sample_mechanisms(
    ch: Channels,
    lim: Limits,
    throw: Mapping[str, np.ndarray],
    phase: np.ndarray,
    transfer: tuple[float, float] | None = None,
    loads: tuple[str, ...] = (),
) -> np.ndarray:
    """(n,) object array of str: the mechanism label of every sample; ``loads`` names the
    run's prescribed loads (config.run.PrescribedLoad).

    ``throw`` maps cylinder → lever throw per sample (cylinder sense: + extends), ``phase``
    is :func:`sample_phases`, ``transfer`` the (start, end) times [s] over which the last
    wedge joins the payload (dig cycles)."""
    n = ch.t.size
    cyl = _cylinder_flags(ch, lim, throw)
    flags = cyl.relief + cyl.pump + [(f"stop {s}", stop_contact(ch, s)) for s in lim.stops]
    flags += cyl.ends + cyl.cushions
    soil = np.zeros(n, dtype=bool)
    for key in ("soil.f_v", "soil.f_h", "soil.moment"):
        if key in ch.names:
            soil |= ch.column(key) != 0.0
    flags.append(("soil loading", soil & np.isin(phase, SOIL_PHASES)))
    for name in loads:
        on = np.zeros(n, dtype=bool)
        for c in ("Fx", "Fy", "Mz", "Fs"):
            if f"load.{c}_{name}" in ch.names:
                on |= ch.column(f"load.{c}_{name}") != 0.0
        flags.append((f"prescribed load {name}", on))
    flags += _hydrodynamic(ch, lim) + _swing_lines(ch, lim)
    if "seabed.f_h" in ch.names:
        flags.append(("seabed cutting", _share(ch, lim.tool_pins, "seabed.f_h", "seabed.f_v")))
    if transfer is not None:
        flags.append(("payload transfer", (ch.t >= transfer[0]) & (ch.t < transfer[1])))
    for c, fname in zip(lim.cylinders, lim.functions, strict=True):
        if fname is not None and c in throw:
            flags.append((f"valve reversal {fname}", reversed_lever(ch.t, throw[c])))
    active = np.array([m for _, m in flags]).reshape(len(flags), n)
    quiet = ~active.any(axis=0)
    still = _static(ch, lim)
    flags += [("static hold", quiet & still), ("motion", quiet & ~still)]
    active = np.vstack([active, quiet & still, quiet & ~still])
    # each sample's combination of flags as the bits of one integer (object ints: any count)
    bits = np.zeros(n, dtype=object) if len(flags) > 62 else np.zeros(n, dtype=np.int64)
    for k in range(len(flags)):
        bits = bits + active[k].astype(bits.dtype) * (1 << k)
    keys, first, inverse = np.unique(bits, return_index=True, return_inverse=True)
    text = [
        " + ".join(label for (label, _), on in zip(flags, active[:, i], strict=True) if on)
        for i in first
    ]
    return np.array(text, dtype=object)[np.ravel(inverse)]


def _share(ch: Channels, pins: tuple[str, ...], fx: str, fy: str) -> np.ndarray:
    """Where the force (fx, fy) is nonzero and at least :data:`HYDRO_SHARE` of the largest pin
    resultant among ``pins`` at that sample."""
    cols = [ch.column(f"joint.{j}.resultant") for j in pins]
    largest = np.max(cols, axis=0) if cols else np.zeros(ch.t.size)
    force = np.hypot(ch.column(fx), ch.column(fy))
    return (force > 0.0) & (force >= HYDRO_SHARE * largest)


def _swing_lines(ch: Channels, lim: Limits) -> list[tuple[str, np.ndarray]]:
    """``swing relief`` where a swing motor line is at or above its relief's cracking
    pressure, ``swing make-up`` where one is at or below tank pressure (a run that swings)."""
    if "swing.pressure_a" not in ch.names or not np.isfinite(lim.swing_relief):
        return []
    p = np.vstack([ch.column("swing.pressure_a"), ch.column("swing.pressure_b")])
    return [
        ("swing relief", np.any(p >= lim.swing_relief, axis=0)),
        ("swing make-up", np.any(p <= lim.tank_pressure, axis=0)),
    ]


def _hydrodynamic(ch: Channels, lim: Limits) -> list[tuple[str, np.ndarray]]:
    """``hydrodynamic <member>`` where a hydrodynamic member's moving-water load (drag and
    added mass; buoyancy is static, as gravity) is at least :data:`HYDRO_SHARE` of the largest
    pin resultant on its body at that sample (loads.channels.water_channels)."""
    drag = [n for n in ch.names if n.startswith("water.") and n.endswith(".drag.fx")]
    out = []
    for m in (n.split(".")[1] for n in drag):
        pins = [ch.column(f"joint.{j}.resultant") for j in lim.member_pins.get(m, ())]
        largest = np.max(pins, axis=0) if pins else np.zeros(ch.t.size)
        fx = ch.column(f"water.{m}.drag.fx") + ch.column(f"water.{m}.inertia.fx")
        fy = ch.column(f"water.{m}.drag.fy") + ch.column(f"water.{m}.inertia.fy")
        moving = np.hypot(fx, fy)
        out.append((f"hydrodynamic {m}", (moving > 0.0) & (moving >= HYDRO_SHARE * largest)))
    return out


def sample_phases(n: int, codes: np.ndarray | None = None, names=()) -> np.ndarray:
    """(n,) object array of str: the dig phase name of each sample from its phase code (an
    index into ``names``), or NO_SOIL_PHASE for a run without soil (``codes`` None)."""
    if codes is None:
        return np.full(n, NO_SOIL_PHASE, dtype=object)
    return np.array(names, dtype=object)[np.asarray(codes, dtype=int)]


def classify(
    machine: Machine,
    ch: Channels,
    throw: Mapping[str, np.ndarray],
    soil=None,
    wedge_transfer_time: float = 0.0,
    loads: tuple[str, ...] = (),
) -> SampleLabels:
    """Phase and mechanism of every sample of a run; ``soil`` is the run's
    :class:`~loadcalc.simulation.histories.SoilHistories` (None without soil),
    ``wedge_transfer_time`` [s] the run's ``dig.wedge_transfer_time`` and ``loads`` the names
    of its prescribed loads."""
    n = ch.t.size
    if soil is None:
        phase, transfer = sample_phases(n), None
    else:
        phase = sample_phases(n, soil.values["phase"], soil.phase_names)
        ends = [tr.time for tr in soil.transitions if soil.phase_names[tr.from_phase] == "filling"]
        transfer = (ends[0], ends[0] + wedge_transfer_time) if ends else None
    return SampleLabels(
        phase, sample_mechanisms(ch, machine_limits(machine), throw, phase, transfer, loads)
    )
