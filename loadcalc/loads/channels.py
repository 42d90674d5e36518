"""Flat, named load channels of a run: the columns of every peak and concurrent-load table.

Names are dotted: ``joint.<name>.fx`` (ground frame), ``joint.<name>.fx_local`` (frame of the
joint's ``on`` body), ``joint.<name>.resultant``; ``cylinder.<name>.force`` etc.;
``hydraulics.supply_pressure``; in a dig cycle also ``soil.f_v`` … (cutting-edge loads) and
``vehicle.speed``; every rigid body's mass-centre acceleration, angle, angular velocity and
acceleration ``body.<name>.ax|ay|angle|omega|alpha`` (ground frame: a part's inertial load);
the external loads ``load.<channel>`` (in water also each hydrodynamic member's resultant
``load.Fx_water_<member>`` … and its parts ``water.<member>.drag|inertia|buoyancy.fx|fy|mz``,
:func:`water_channels`); the stop blocks' pad forces ``stop.<name>.force`` …
(:func:`stop_channels`); with a tool, the motion of its reference point, the cutting edge
``tool.x|y|vx|vy|dx|dy|displacement`` (:func:`tool_channels`: a motion, not a load). Units per
channel in :data:`UNITS` (:data:`TOOL_UNITS` for the tool).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from loadcalc.mechanics.stop_geometry import pad_force, penetration
from loadcalc.numeric.model import NumericModel
from loadcalc.numeric.seabed_layout import SEABED_OUT
from loadcalc.numeric.swing_layout import SO_ANGLE, SO_RATE, SWING_OUT
from loadcalc.numeric.water_layout import WATER_COMPONENTS
from loadcalc.simulation.histories import TimeHistories

UNITS = {
    "fx": "N",
    "fy": "N",
    "fx_local": "N",
    "fy_local": "N",
    "resultant": "N",
    "length": "m",
    "velocity": "m/s",
    "pressure_piston": "Pa",
    "pressure_rod": "Pa",
    "force": "N",
    "supply_pressure": "Pa",
    "f_v": "N",
    "f_h": "N",
    "moment": "N*m",
    "wedge_force": "N",
    "penetration": "N",
    "horizontal_load": "N",
    "payload_mass": "kg",
    "speed": "m/s",
    "ax": "m/s^2",
    "ay": "m/s^2",
    "angle": "rad",
    "omega": "rad/s",
    "alpha": "rad/s^2",
    "fx_carrier": "N",
    "fy_carrier": "N",
    "deflection": "m",
    "deflection_along": "m",
    "deflection_across": "m",
    "axial": "N",
    "shear": "N",
    "mz": "N*m",
    "cut_depth": "m",
    "blade_angle": "rad",
    "shear_angle": "rad",
    "cut_rate": "m^3/s",
    "cut_volume": "m^3",
    "mobilised": "-",
    "rate": "rad/s",
    "acceleration": "rad/s^2",
    "yaw_inertia": "kg*m^2",
    "torque": "N*m",
    "friction_torque": "N*m",
    "load_torque": "N*m",
    "pressure_a": "Pa",
    "pressure_b": "Pa",
    "valve_flow_a": "m^3/s",
    "valve_flow_b": "m^3/s",
    "throw": "-",
    "fs": "N",
    "mx": "N*m",
    "my": "N*m",
    "as": "m/s^2",
    "hx": "N*m",
    "hy": "N*m",
}
MEMBER_LOADS = ("axial", "shear", "moment")  # a flexible member's section forces
MEMBER_MOTION = ("deflection_along", "deflection_across")
MEMBER_STATE = ("eta", "eta_rate", "eta_acceleration")  # each elastic coordinate's
SOIL_CHANNELS = ("f_v", "f_h", "moment", "wedge_force", "penetration", "horizontal_load")
TOOL_UNITS = {
    "x": "m",
    "y": "m",
    "vx": "m/s",
    "vy": "m/s",
    "dx": "m",
    "dy": "m",
    "displacement": "m",
    "ex": "m",
    "ey": "m",
    "tracking_error": "m",
    "lateral": "m",
    "lateral_velocity": "m/s",
}
TOOL = "tool."  # the prefix of the tool channels: the tip's motion, not a load


@dataclass(frozen=True)
class Channels:
    """Channel names and values (n_samples × n_channels) with the sample times."""

    t: np.ndarray
    names: tuple[str, ...]
    values: np.ndarray

    def column(self, name: str) -> np.ndarray:
        return self.values[:, self.names.index(name)]

    def unit(self, name: str) -> str:
        return channel_unit(name)


def channel_unit(name: str) -> str:
    """Unit of a named channel."""
    if name.startswith("load."):
        return "N*m" if name.split(".", 1)[1].startswith("Mz") else "N"
    if name.startswith(TOOL):
        return TOOL_UNITS.get(name[len(TOOL) :], "")
    return UNITS.get(name.rsplit(".", 1)[-1], "")


def stop_channels(model: NumericModel, th: TimeHistories) -> dict[str, np.ndarray]:
    """Per stop block: its normal pad force ``stop.<s>.force``; the force on its body in the
    ground frame (``fx``, ``fy``) and the body frame (``fx_local``, ``fy_local``); the force on
    the carrier in the carrier frame (``fx_carrier``, ``fy_carrier``); the pad's penetration
    into the block ``deflection`` [m] (loadcalc/mechanics/stop_geometry.py)."""
    out: dict[str, np.ndarray] = {}
    bodies = [b.name for b in model.topology.bodies]
    for name in model.machine.stops:
        geo = model.stops[name]
        force = th.loads[:, list(model.load_names).index(f"Fn_{name}")]
        a_body = th.angle[:, bodies.index(geo.body)]
        a_carrier = th.angle[:, bodies.index(geo.carrier)] if geo.carrier else np.zeros_like(force)
        eta = th.q[:, model.n_cyl : model.n_ind] if model.n_el else None
        world = pad_force(geo, force, a_carrier, eta)
        local = _to_frame(world, a_body)
        carrier = _to_frame(-world, a_carrier)
        out[f"stop.{name}.force"] = force
        out[f"stop.{name}.fx"], out[f"stop.{name}.fy"] = world[:, 0], world[:, 1]
        out[f"stop.{name}.fx_local"], out[f"stop.{name}.fy_local"] = local[:, 0], local[:, 1]
        out[f"stop.{name}.fx_carrier"] = carrier[:, 0]
        out[f"stop.{name}.fy_carrier"] = carrier[:, 1]
        out[f"stop.{name}.deflection"] = penetration(geo, a_body, a_carrier, eta)
    return out


def member_channels(model: NumericModel, th: TimeHistories) -> dict[str, np.ndarray]:
    """Per flexible body and each of its points (the root, its pins, the tip …): the point's
    displacement from the chord's rigid position along and across it
    ``member.<body>.<point>.deflection_along|deflection_across`` [m], and the member's section
    forces at the point's station ``member.<body>.<point>.axial|shear`` [N], ``.moment`` [N·m]
    (mechanics.flexible_member.BodyMember.deflection, .section_forces; docs/flexible.md); and
    each elastic coordinate k, its rate and its acceleration
    ``member.<body>.coordinate_<k>.eta|eta_rate|eta_acceleration`` (m or rad for a pin's
    coordinate, a mode's amplitude for a mode; per s, per s²): the state a flexible part's
    free body is rebuilt from (export.free_bodies)."""
    out: dict[str, np.ndarray] = {}
    start = model.n_cyl
    for info in model.topology.flexible:
        member = model.members[info.body]
        cols = slice(start, start + info.n_q)
        eta = th.q[:, cols]
        start += info.n_q
        for k in range(info.n_q):
            prefix = f"member.{info.body}.coordinate_{k}."
            for name, values in zip(MEMBER_STATE, (th.q, th.u, th.du), strict=True):
                out[prefix + name] = values[:, cols][:, k]
        for point in sorted(member.point_shapes):
            d = member.deflection(point, eta)
            forces = member.section_forces(member.stations[point], eta)
            prefix = f"member.{info.body}.{point}."
            out[prefix + "deflection_along"], out[prefix + "deflection_across"] = d[:, 0], d[:, 1]
            for k, name in enumerate(MEMBER_LOADS):
                out[prefix + name] = forces[:, k]
    return out


def water_channels(th: TimeHistories) -> dict[str, np.ndarray]:
    """Each hydrodynamic member's water load by part, drag, inertia (added mass) and buoyancy,
    each ``fx``, ``fy`` [N] at the member's end A (ground frame) and ``mz`` [N·m]; their sum is
    the member's load channels (docs/water.md), ``resultant`` its magnitude [N]."""
    out = {}
    if th.water is None:
        return out
    for m, member in enumerate(th.water_members):
        for c, part in enumerate(WATER_COMPONENTS):
            for a, axis in enumerate(("fx", "fy", "mz")):
                out[f"water.{member}.{part}.{axis}"] = th.water[:, m, c, a]
        total = th.water[:, m, :, :].sum(axis=1)
        out[f"water.{member}.resultant"] = np.hypot(total[:, 0], total[:, 1])
    return out


def seabed_channels(th: TimeHistories) -> dict[str, np.ndarray]:
    """The cut of a run with a seabed (docs/cutting.md): ``seabed.cut_depth`` h_i [m],
    ``blade_angle`` α and ``shear_angle`` β [rad], ``f_h`` (against the edge's motion) and
    ``f_v`` (towards the bed) [N], ``cut_rate`` [m³/s], ``mobilised`` [-], the bank volume cut
    so far ``cut_volume`` [m³] (a state of the run: the integral of the cut rate) and its mass
    in the bucket ``payload_mass`` [kg]."""
    if th.seabed is None:
        return {}
    out = {f"seabed.{name}": th.seabed[:, k] for k, name in enumerate(SEABED_OUT)}
    out["seabed.payload_mass"] = th.payload
    return out


def swing_channels(model: NumericModel, th: TimeHistories) -> dict[str, np.ndarray]:
    """The slew of a run that swings (docs/swing.md): ``swing.<q>`` for every quantity of
    numeric.swing_layout.SWING_OUT (angle [rad], rate, yaw inertia J, the motor's torque on
    the turntable, its lines' pressures, ...); the cutting edge's displacement across the
    initial working plane ``tool.lateral`` = (x − x_s)·sin ψ [m] and its rate
    ``tool.lateral_velocity``; every rigid body's mass-centre acceleration across the plane
    ``body.<b>.as`` [m/s²] (eq S7: its ``ax``, ``ay`` are the in-plane part of the inertial
    acceleration, the turntable's centripetal term included) and the x, y rates of its
    angular momentum ``body.<b>.hx``, ``hy`` [N·m] (eq S8, T's axes); per joint of the
    boom–stick–bucket chain what its pins pass outboard across the plane,
    ``lateral.<joint>.fs`` [N] (+ to the left), ``.mx``, ``.my``
    about the joint [N·m] (eq S9); each lateral load ``load.Fs_<name>`` [N]. Empty for a run
    whose swing is braked."""
    if th.swing is None:
        return {}
    out = {f"swing.{name}": th.swing[:, k] for k, name in enumerate(SWING_OUT)}
    ref = tool_point(model)
    if ref is not None:
        arm = th.tool_pos[:, ref[2], 0] - model.machine.swing.axis_x
        psi, rate = th.swing[:, SO_ANGLE], th.swing[:, SO_RATE]
        out["tool.lateral"] = arm * np.sin(psi)
        out["tool.lateral_velocity"] = th.tool_vel[:, ref[2], 0] * np.sin(psi) + (
            arm * np.cos(psi) * rate
        )
    for joint, values in (th.lateral or {}).items():
        for k, axis in enumerate(("fs", "mx", "my")):
            out[f"lateral.{joint}.{axis}"] = values[:, k]
    for name, force in (th.lateral_loads or {}).items():
        out[f"load.Fs_{name}"] = force
    for b, body in enumerate(model.topology.bodies):
        if body.kind == "rigid" and th.slewing is not None:
            out[f"body.{body.name}.as"] = th.slewing.lateral_acc[:, b]
            out[f"body.{body.name}.hx"] = th.slewing.spin_x[:, b]
            out[f"body.{body.name}.hy"] = th.slewing.spin_y[:, b]
    return out


def tool_point(model: NumericModel) -> tuple[str, str, int] | None:
    """The tool's reference point, its cutting edge (P3): (body, point, index into the tool
    points of :class:`~loadcalc.simulation.histories.TimeHistories`); None without a tool."""
    tool = model.machine.tool
    if tool is None:
        return None
    points = [(e.body, e.point) for e in model.topology.external_loads if e.kind == "fx"]
    return tool.body, tool.cutting_edge, points.index((tool.body, tool.cutting_edge))


def tool_channels(model: NumericModel, th: TimeHistories) -> dict[str, np.ndarray]:
    """The motion of the tool's reference point (:func:`tool_point`) in the ground frame:
    position ``tool.x``, ``tool.y`` [m], velocity ``tool.vx``, ``tool.vy`` [m/s], displacement
    from the first sample ``tool.dx``, ``tool.dy`` [m] and its magnitude ``tool.displacement``
    [m]; empty without a tool."""
    ref = tool_point(model)
    if ref is None:
        return {}
    pos, vel = th.tool_pos[:, ref[2], :], th.tool_vel[:, ref[2], :]
    d = pos - pos[0]
    return {
        "tool.x": pos[:, 0],
        "tool.y": pos[:, 1],
        "tool.vx": vel[:, 0],
        "tool.vy": vel[:, 1],
        "tool.dx": d[:, 0],
        "tool.dy": d[:, 1],
        "tool.displacement": np.hypot(d[:, 0], d[:, 1]),
    }


def _to_frame(vec: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Ground-frame vectors (n, 2) in the frame of a body at ``angle`` (n,)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * vec[:, 0] + s * vec[:, 1], -s * vec[:, 0] + c * vec[:, 1]], axis=-1)


def tracking_channels(th: TimeHistories, ref_index: int, path) -> dict[str, np.ndarray]:
    """The tool edge's deviation from a servo operator's path (simulation.servo_arrays
    PathReference, interpolated to the samples): ``tool.ex``, ``tool.ey`` [m] (edge minus
    reference, ground frame) and its length ``tool.tracking_error`` [m]."""
    pos = th.tool_pos[:, ref_index, :]
    ref = np.column_stack([np.interp(th.t, path.time, path.edge[:, k]) for k in range(2)])
    e = pos - ref
    return {"tool.ex": e[:, 0], "tool.ey": e[:, 1], "tool.tracking_error": np.hypot(*e.T)}


def channels(model: NumericModel, th: TimeHistories, path=None) -> Channels:
    """Every pin force and cylinder quantity of a run as named columns; with a servo
    operator's tool ``path`` also its tracking error (:func:`tracking_channels`)."""
    names, cols = [], []
    reac = th.reactions
    for k, jname in enumerate(reac.joint_names):
        f, fl = reac.force[:, k, :], reac.force_local[:, k, :]
        for suffix, col in (
            ("fx", f[:, 0]),
            ("fy", f[:, 1]),
            ("fx_local", fl[:, 0]),
            ("fy_local", fl[:, 1]),
            ("resultant", np.hypot(f[:, 0], f[:, 1])),
        ):
            names.append(f"joint.{jname}.{suffix}")
            cols.append(col)
    for i, cname in enumerate(model.topology.cylinders):
        for suffix, col in (
            ("length", th.q[:, i]),
            ("velocity", th.u[:, i]),
            ("pressure_piston", th.pressure_piston[:, i]),
            ("pressure_rod", th.pressure_rod[:, i]),
            ("force", th.force[:, i]),
        ):
            names.append(f"cylinder.{cname}.{suffix}")
            cols.append(col)
    names.append("hydraulics.supply_pressure")
    cols.append(th.supply_pressure)
    for b, body in enumerate(model.topology.bodies):  # inertial loads of each structural part
        if body.kind != "rigid":
            continue
        for suffix, col in (
            ("ax", th.cm_acc[:, b, 0]),
            ("ay", th.cm_acc[:, b, 1]),
            ("angle", th.angle[:, b]),
            ("omega", th.omega[:, b]),
            ("alpha", th.alpha[:, b]),
        ):
            names.append(f"body.{body.name}.{suffix}")
            cols.append(col)
    n_cyl = len(model.topology.cylinders)
    for k, ext in enumerate(model.topology.external_loads):
        names.append(f"load.{ext.name}")
        cols.append(th.loads[:, 1 + n_cyl + k])
    tool = tool_channels(model, th)
    if path is not None and tool:
        tool |= tracking_channels(th, tool_point(model)[2], path)
    more = stop_channels(model, th) | tool | member_channels(model, th) | water_channels(th)
    more |= seabed_channels(th) | swing_channels(model, th)
    for name, col in more.items():
        names.append(name)
        cols.append(col)
    if th.soil is not None:
        for key in SOIL_CHANNELS:
            names.append(f"soil.{key}")
            cols.append(th.soil.values[key])
        names += ["soil.payload_mass", "vehicle.speed"]
        cols += [th.soil.payload_mass, th.soil.values["vehicle_speed"]]
    return Channels(th.t, tuple(names), np.column_stack(cols))
