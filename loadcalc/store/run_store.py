"""The result store: ``results.h5`` (self-describing HDF5) and ``peaks.csv`` of one run.

Layout (every dataset has a ``units`` attribute; see docs/results.md):

    /time
    /bodies/<body>/position, velocity, acceleration (n×2, mass centre, ground frame),
                   angle, angular_velocity, angular_acceleration; attrs mass, inertia
    /joints/<joint>/force, force_local (n×2); attrs on, by (nothing else under /joints)
    /checks/newton_euler_residual, force_scale (n): the recovered reactions' check
    /cylinders/<cyl>/length, velocity, pressure_piston, pressure_rod, force,
                     guide_side_force, guide_moment
    /hydraulics/supply_pressure; /hydraulics/<function>/throw, flow_piston, flow_rod
    /loads/<channel> (external loads, with attrs body and point)
    /tool/position, velocity, displacement (n×2), displacement_magnitude: the tool's reference
          point, its cutting edge; attrs body, point (a machine with a tool)
    /soil/phase (int, attr names), soil loads and states, transitions (dig cycles only)
    /water/<member>/drag, inertia, buoyancy, total (n×3: fx, fy at the member's end A, mz);
          attrs body, point; /water attrs level, density (runs in water only)
    /seabed/cut_depth, blade_angle, shear_angle, f_h, f_v, cut_rate, mobilised, cut_volume,
          payload_mass (runs with a seabed only)
    /swing/angle, rate, acceleration, yaw_inertia, torque, friction_torque, load_torque,
          pressure_a, pressure_b, valve_flow_a, valve_flow_b, throw, tool_lateral,
          tool_lateral_velocity; /swing/lateral/<joint> (n×3: F_s, M_x, M_y, attr pins);
          /swing/loads/<load> (n: the lateral force); attrs axis_x (runs that swing only)
    /peaks (compound table: channel, kind, time, value, unit, phase, mechanism, then every
            concurrent channel; attr units: one entry per field)
    root attrs (:func:`write_root_attrs`): loadcalc_version, created_utc, inputs_sha256,
            machine, config (the resolved run, YAML), suspect (the channels whose extreme no
            relief or stall force allows, one line each: loadcalc.loads.suspect; empty when none)

Every string, in attributes and in tables, is variable-length UTF-8 (:data:`TEXT`).

Files are written to temporary names in the output directory and renamed at the end, so an
interrupted or failed run leaves no ``results.h5`` behind.
"""

from __future__ import annotations

import contextlib
import csv
import datetime as dt
import hashlib
import json
import os
import tempfile
import time
from pathlib import Path

import h5py
import numpy as np
import yaml

from loadcalc import __version__
from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.analysis.turntable import lateral_sections
from loadcalc.loads.channels import Channels, channel_unit, tool_point
from loadcalc.loads.peaks import PeakTable
from loadcalc.loads.suspect import suspects
from loadcalc.numeric.water_layout import WATER_COMPONENTS, WG_DENSITY, WG_LEVEL
from loadcalc.physics.soil.cutting import OUT_MEANING, OUT_NAMES, OUT_UNITS
from loadcalc.pipeline.case import CaseResult
from loadcalc.simulation.histories import TimeHistories

RESULTS = "results.h5"
PEAKS = "peaks.csv"
TEXT = h5py.string_dtype("utf-8")  # every string field and dataset: variable-length UTF-8
LIBVER = ("v108", "v108")  # HDF5 1.8 file format: attributes beyond 64 kB (long case lists)
PER_ROW = "per row: unit"  # the units entry of a table's value field


def run_inputs_sha256(config_yaml: str) -> str:
    """``inputs_sha256`` of a run (and of a sweep case): sha256 of the resolved run as
    canonical JSON (keys sorted, no whitespace), so that the same inputs give the same hash
    whatever order or YAML writer produced the text."""
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    doc = yaml.load(config_yaml, Loader=loader)
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False, default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def write_root_attrs(f: h5py.File, inputs_sha256: str, machine, **inputs) -> None:
    """The root attributes of every HDF5 file loadcalc writes: ``loadcalc_version``,
    ``created_utc`` (ISO 8601), ``inputs_sha256``, ``machine`` (a name, or the names of a
    sweep's machines) and the inputs themselves (``config``, or ``sweep`` and ``cases``)."""
    f.attrs["loadcalc_version"] = __version__
    f.attrs["created_utc"] = dt.datetime.now(dt.UTC).isoformat(timespec="seconds")
    f.attrs["inputs_sha256"] = inputs_sha256
    for key, value in {"machine": machine, **inputs}.items():
        if isinstance(value, list | tuple) and all(isinstance(v, str) for v in value):
            f.attrs.create(key, list(value), shape=(len(value),), dtype=TEXT)  # empty too
        else:
            f.attrs[key] = value


def text_array(values) -> np.ndarray:
    """Strings as an array of the variable-length UTF-8 type (for a dataset or a field)."""
    return np.array([str(v) for v in values], dtype=TEXT)


def _ds(group: h5py.Group, name: str, data, units: str, **attrs) -> None:
    d = group.create_dataset(name, data=np.asarray(data, dtype=float))
    d.attrs["units"] = units
    for k, v in attrs.items():
        d.attrs[k] = v


def _peak_records(peaks: PeakTable) -> np.ndarray:
    fields = [("channel", TEXT), ("kind", TEXT), ("time", "f8"), ("value", "f8")]
    fields += [("unit", TEXT), ("phase", TEXT), ("mechanism", TEXT)]
    fields += [(name, "f8") for name in peaks.names]
    rec = np.zeros(len(peaks.channel), dtype=fields)
    rec["channel"], rec["kind"] = text_array(peaks.channel), text_array(peaks.kind)
    rec["time"] = peaks.time
    rec["value"] = peaks.value
    rec["unit"] = text_array(channel_unit(c) for c in peaks.channel)
    rec["phase"], rec["mechanism"] = text_array(peaks.phase), text_array(peaks.mechanism)
    for j, name in enumerate(peaks.names):
        rec[name] = peaks.concurrent[:, j]
    return rec


def write_hdf5(path: Path, result: CaseResult, config_yaml: str) -> None:
    """Write the HDF5 result file of ``result`` at ``path`` (not atomically; see
    :func:`write_run`)."""
    with h5py.File(path, "w", libver=LIBVER) as f:
        fill_results(f, result, config_yaml)


def results_in_memory(result: CaseResult, config_yaml: str) -> h5py.File:
    """The result file of ``result`` as an HDF5 file held in memory (nothing on disk), open
    for reading: the same layout as results.h5 for the readers of :mod:`loadcalc.store.frames`."""
    f = h5py.File(f"loadcalc-{id(result)}.h5", "w", driver="core", backing_store=False)
    fill_results(f, result, config_yaml)
    return f


@contextlib.contextmanager
def table_in_memory(name: str, peaks: PeakTable, ch: Channels):
    """An HDF5 file in memory holding the peak table ``name`` as results.h5 holds /peaks."""
    f = h5py.File(f"loadcalc-{name}-{id(peaks)}.h5", "w", driver="core", backing_store=False)
    try:
        write_peak_table(f, name, peaks, ch)
        yield f
    finally:
        f.close()


def fill_results(f: h5py.File, result: CaseResult, config_yaml: str) -> None:
    """Every group, dataset and attribute of results.h5 (module docstring) into ``f``."""
    model, th, ch, peaks = result.model, result.histories, result.channels, result.peaks
    write_root_attrs(
        f,
        run_inputs_sha256(config_yaml),
        model.machine.name,
        config=config_yaml,
        suspect=[str(s) for s in suspects(model.machine, ch)],
    )
    _ds(f, "time", th.t, "s")
    _write_bodies(f, model, th)
    _write_joints(f, model, th)
    _write_cylinders(f, model, th)
    _write_hydraulics(f, model, result.arrays, th)
    _write_loads(f, model, th)
    _write_stops(f, model, ch)
    _write_tool(f, model, ch)
    _write_members(f, model, ch, th)
    _write_water(f, model, result.arrays, ch)
    _write_seabed(f, ch)
    _write_swing(f, model, ch)
    if th.soil is not None:
        _write_soil(f, th)
    write_peak_table(f, "peaks", peaks, ch)


def write_peak_table(f: h5py.Group, name: str, peaks: PeakTable, ch: Channels) -> None:
    """A peak table (compound: channel, kind, time, value, unit, phase, mechanism, then every
    concurrent channel) as the dataset ``name``, with its units attributes."""
    table = f.create_dataset(name, data=_peak_records(peaks))
    units = [ch.unit(n) for n in peaks.names]
    table.attrs["units"] = ["", "", "s", PER_ROW, "", "", ""] + units
    table.attrs["channel_units"] = units


def _write_bodies(f: h5py.File, model, th: TimeHistories) -> None:
    """/bodies/<body>: mass-centre motion, angles and rates, mass properties."""
    mass, inertia = body_mass_properties(model)
    bodies = f.create_group("bodies")
    for i, b in enumerate(model.topology.bodies):
        g = bodies.create_group(b.name)
        g.attrs["mass"] = mass[i]
        g.attrs["inertia"] = inertia[i]
        g.attrs["mass_units"] = "kg"
        g.attrs["inertia_units"] = "kg*m^2"
        g.attrs["kind"] = b.kind
        _ds(g, "position", th.cm_pos[:, i], "m", frame="ground", point="mass centre")
        _ds(g, "velocity", th.cm_vel[:, i], "m/s", frame="ground")
        _ds(g, "acceleration", th.cm_acc[:, i], "m/s^2", frame="ground")
        _ds(g, "angle", th.angle[:, i], "rad")
        _ds(g, "angular_velocity", th.omega[:, i], "rad/s")
        _ds(g, "angular_acceleration", th.alpha[:, i], "rad/s^2")


def _write_joints(f: h5py.File, model, th: TimeHistories) -> None:
    """/joints/<joint>: the pin forces; /checks: the Newton–Euler residual of the reactions."""
    joints = f.create_group("joints")
    reac = th.reactions
    for k, j in enumerate(model.topology.joints):
        g = joints.create_group(j.name)
        g.attrs["on"] = j.on
        g.attrs["by"] = j.by
        g.attrs["meaning"] = f"force on {j.on} exerted by {j.by}"
        _ds(g, "force", reac.force[:, k], "N", frame="ground")
        _ds(g, "force_local", reac.force_local[:, k], "N", frame=f"{j.on} body frame")
    checks = f.create_group("checks")
    _ds(
        checks,
        "newton_euler_residual",
        reac.residual,
        "N",
        meaning="norm of the per-sample residual of the 3·n_body Newton–Euler equations the "
        "reactions are recovered from (zero when the accelerations satisfy the equations of "
        "motion); relative: divide by force_scale",
    )
    _ds(checks, "force_scale", reac.scale, "N", meaning="largest applied or inertial force")


def _write_cylinders(f: h5py.File, model, th: TimeHistories) -> None:
    """/cylinders/<cyl>: stroke, rate, chamber pressures, force and the guide reactions."""
    reac = th.reactions
    cyls = f.create_group("cylinders")
    for i, c in enumerate(model.topology.cylinders):
        g = cyls.create_group(c)
        _ds(g, "length", th.q[:, i], "m", meaning="pin-to-pin length")
        _ds(g, "velocity", th.u[:, i], "m/s", meaning="+ extends")
        _ds(g, "pressure_piston", th.pressure_piston[:, i], "Pa")
        _ds(g, "pressure_rod", th.pressure_rod[:, i], "Pa")
        _ds(g, "force", th.force[:, i], "N", meaning="axial, + pushes the pins apart")
        _ds(g, "guide_side_force", reac.guide_side[:, i], "N", meaning="on rod by barrel")
        _ds(g, "guide_moment", reac.guide_moment[:, i], "N*m", meaning="on rod by barrel")


def _write_hydraulics(f: h5py.File, model, arrays, th: TimeHistories) -> None:
    """/hydraulics: the supply pressure, each valve function's throw and flows."""
    hyd = f.create_group("hydraulics")
    _ds(hyd, "supply_pressure", th.supply_pressure, "Pa")
    for i, fname in enumerate(arrays.functions):
        if fname is None:
            continue
        g = hyd.create_group(fname)
        g.attrs["cylinder"] = model.topology.cylinders[i]
        _ds(g, "throw", th.throw[:, i], "1")
        _ds(g, "flow_piston", th.valve_flow_piston[:, i], "m^3/s", meaning="into piston side")
        _ds(g, "flow_rod", th.valve_flow_rod[:, i], "m^3/s", meaning="out of rod side")


def _write_loads(f: h5py.File, model, th: TimeHistories) -> None:
    """/loads/<channel>: the external loads (ground frame), with their body and point."""
    loads = f.create_group("loads")
    n_cyl = len(model.topology.cylinders)
    for k, ext in enumerate(model.topology.external_loads):
        unit = "N*m" if ext.kind == "mz" else "N"
        _ds(
            loads,
            ext.name,
            th.loads[:, 1 + n_cyl + k],
            unit,
            body=ext.body,
            point=ext.point or "",
            frame="ground",
        )


def _write_stops(f: h5py.File, model, ch: Channels) -> None:
    """/stops/<name>: each stop block's pad force (results/channels.stop_channels)."""
    if not model.machine.stops:
        return
    g = f.create_group("stops")
    for name, stop in model.machine.stops.items():
        s = g.create_group(name)
        s.attrs["body"], s.attrs["carrier"], s.attrs["pad"] = stop.body, stop.relative_to, stop.pad

        def pair(suffix: str, _name=name) -> np.ndarray:
            return np.column_stack(
                [ch.column(f"stop.{_name}.fx{suffix}"), ch.column(f"stop.{_name}.fy{suffix}")]
            )

        _ds(s, "normal_force", ch.column(f"stop.{name}.force"), "N", meaning="pad force, >= 0")
        _ds(s, "force", pair(""), "N", meaning="on the body by the block", frame="ground")
        _ds(s, "force_local", pair("_local"), "N", meaning="on the body", frame=stop.body)
        _ds(
            s,
            "force_carrier",
            pair("_carrier"),
            "N",
            meaning="on the carrier by the pad",
            frame=stop.relative_to,
        )
        _ds(s, "deflection", ch.column(f"stop.{name}.deflection"), "m", meaning="pad into block")


def _write_members(f: h5py.File, model, ch: Channels, th: TimeHistories) -> None:
    """``/members/<body>``: a flexible body's elastic coordinates (n, n_q) and, per point,
    its deflection along and across the chord [m] and the section forces there (axial, shear
    [N], moment [N·m]; loads.channels.member_channels). Nothing for a rigid machine."""
    if not model.topology.flexible:
        return
    g = f.create_group("members")
    start = model.n_cyl
    for info in model.topology.flexible:
        b = g.create_group(info.body)
        eta = th.q[:, start : start + info.n_q]
        start += info.n_q
        _ds(
            b,
            "elastic_coordinates",
            eta,
            "m (interfaces), kg^0.5*m (modes)",
            meaning="Craig-Bampton coordinates, docs/flexible.md",
        )
        for point in sorted(model.members[info.body].point_shapes):
            p = b.create_group(point)
            prefix = f"member.{info.body}.{point}."
            d = [ch.column(prefix + "deflection_along"), ch.column(prefix + "deflection_across")]
            _ds(p, "deflection", np.column_stack(d), "m", meaning="along, across the chord")
            for name in ("axial", "shear", "moment"):
                _ds(p, name, ch.column(prefix + name), channel_unit(prefix + name))


def _write_water(f: h5py.File, model, arrays, ch: Channels) -> None:
    """``/water/<member>``: each hydrodynamic member's water load by part (drag, inertia,
    buoyancy; each (n, 3): fx, fy [N] at the member's end A, ground frame, and mz [N·m]) and
    their sum ``total`` (loads.channels.water_channels; docs/water.md); the water's level and
    density as attributes. Nothing for a dry run."""
    water = arrays.water
    if not water.active:
        return
    g = f.create_group("water")
    g.attrs["level"] = float(water.gpar[WG_LEVEL])
    g.attrs["level_unit"] = "m"
    g.attrs["density"] = float(water.gpar[WG_DENSITY])
    g.attrs["density_unit"] = "kg/m^3"
    by_name = {e.name: e for e in model.topology.external_loads}
    members = [
        n.split(".")[1] for n in ch.names if n.startswith("water.") and n.endswith(".drag.fx")
    ]
    for member in members:
        ext = by_name[f"Fx_water_{member}"]
        m = g.create_group(member)
        m.attrs["body"], m.attrs["point"] = ext.body, ext.point
        total = 0.0
        for part in WATER_COMPONENTS:
            v = np.column_stack(
                [ch.column(f"water.{member}.{part}.{a}") for a in ("fx", "fy", "mz")]
            )
            total = total + v
            _ds(m, part, v, "N, N, N*m", meaning="fx, fy at the point (ground frame), mz")
        _ds(m, "total", total, "N, N, N*m", meaning="the member's load channels Fx, Fy, Mz")


def _write_tool(f: h5py.File, model, ch: Channels) -> None:
    """/tool: the motion of the tool's reference point, its cutting edge (the tool.* channels
    of results/channels.tool_channels); nothing without a tool."""
    ref = tool_point(model)
    if ref is None:
        return
    g = f.create_group("tool")
    g.attrs["body"], g.attrs["point"] = ref[0], ref[1]
    g.attrs["meaning"] = f"the tool's reference point: {ref[0]}.{ref[1]}, the cutting edge"

    def pair(x: str, y: str) -> np.ndarray:
        return np.column_stack([ch.column(f"tool.{x}"), ch.column(f"tool.{y}")])

    _ds(g, "position", pair("x", "y"), "m", frame="ground")
    _ds(g, "velocity", pair("vx", "vy"), "m/s", frame="ground")
    _ds(
        g,
        "displacement",
        pair("dx", "dy"),
        "m",
        frame="ground",
        meaning="position minus the position at the first sample (/time[0])",
    )
    _ds(
        g,
        "displacement_magnitude",
        ch.column("tool.displacement"),
        "m",
        meaning="length of displacement",
    )
    if "tool.tracking_error" in ch.names:  # a servo operator's path
        _ds(
            g,
            "tracking_error",
            pair("ex", "ey"),
            "m",
            frame="ground",
            meaning="position minus the servo path's reference position at the sample",
        )
        _ds(
            g,
            "tracking_error_magnitude",
            ch.column("tool.tracking_error"),
            "m",
            meaning="length of tracking_error",
        )


def _write_seabed(f: h5py.File, ch: Channels) -> None:
    """``/seabed/<quantity>``: the cut of a run with a seabed (loads.channels.seabed_channels:
    cut depth, blade and shear angles, F_h, F_v, cut rate, mobilisation, volume cut and its
    mass in the bucket; docs/cutting.md). Nothing without a seabed."""
    names = [n for n in ch.names if n.startswith("seabed.")]
    if not names:
        return
    g = f.create_group("seabed")
    for name in names:
        _ds(g, name.split(".", 1)[1], ch.column(name), channel_unit(name))


def _write_swing(f: h5py.File, model, ch: Channels) -> None:
    """``/swing``: the slew of a run that swings (loads.channels.swing_channels; docs/swing.md):
    its quantities, the cutting edge's displacement across the initial working plane, per
    chain joint what its pins pass outboard across the plane (eq S9, with the pins that share
    it) and each lateral load. Nothing for a run whose swing is braked."""
    if "swing.angle" not in ch.names:
        return
    g = f.create_group("swing")
    g.attrs["axis_x"] = float(model.machine.swing.axis_x)
    g.attrs["lateral_direction"] = "+ to the left of an operator looking forward (−z)"
    for name in (n for n in ch.names if n.startswith("swing.")):
        _ds(g, name.split(".", 1)[1], ch.column(name), channel_unit(name))
    for name in ("tool.lateral", "tool.lateral_velocity"):
        if name in ch.names:
            _ds(g, name.replace(".", "_"), ch.column(name), channel_unit(name))
    pins = {s.joint: s.pins for s in lateral_sections(model)}
    lat = g.create_group("lateral")
    for joint in (
        n.split(".")[1] for n in ch.names if n.startswith("lateral.") and n.endswith(".fs")
    ):
        v = np.column_stack([ch.column(f"lateral.{joint}.{a}") for a in ("fs", "mx", "my")])
        _ds(
            lat,
            joint,
            v,
            "N, N*m, N*m",
            pins=list(pins.get(joint, ())),
            meaning="F_s, M_x, M_y about the joint: what these pins pass outboard across the plane",
        )
    loads = g.create_group("loads")
    for name in (n for n in ch.names if n.startswith("load.Fs_")):
        _ds(loads, name.removeprefix("load.Fs_"), ch.column(name), "N")


def _write_soil(f: h5py.File, th: TimeHistories) -> None:
    """/soil: the dig cycle's phase (names in attrs), soil loads and states, transitions."""
    soil = th.soil
    g = f.create_group("soil")
    phase = g.create_dataset("phase", data=soil.values["phase"].astype(np.int8))
    phase.attrs["units"] = "1"
    phase.attrs["names"] = list(soil.phase_names)
    phase.attrs["meaning"] = "index into names"
    for name, unit in zip(OUT_NAMES[1:], OUT_UNITS[1:], strict=True):
        _ds(g, name, soil.values[name], unit, meaning=OUT_MEANING[name])
    _ds(g, "payload_mass", soil.payload_mass, "kg", meaning="mass carried at the payload centre")
    _ds(g, "position", soil.travel, "m", meaning="vehicle travel since t = 0")
    _ds(
        g,
        "rimpull",
        np.minimum(soil.values["horizontal_load"], soil.rimpull_max),
        "N",
        meaning="tractive effort used: H, at most rimpull_max (the wheels slip beyond)",
    )
    g.attrs["rimpull_max"] = soil.rimpull_max
    g.attrs["rimpull_max_units"] = "N"
    g.attrs["end_reason"] = soil.end_reason
    rec = np.zeros(
        len(soil.transitions),
        dtype=[("time", "f8"), ("from_phase", TEXT), ("to_phase", TEXT), ("reason", TEXT)],
    )
    for i, tr in enumerate(soil.transitions):
        names = soil.phase_names
        rec[i] = (tr.time, names[tr.from_phase], names[tr.to_phase], tr.reason)
    tab = g.create_dataset("transitions", data=rec)
    tab.attrs["units"] = ["s", "", "", ""]


def write_peaks_csv(path: Path, peaks: PeakTable, ch: Channels) -> None:
    """peaks.csv: one row per peak, its channel, kind, time, value, the value's unit, phase,
    mechanism and every concurrent value."""
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        head = ["channel", "kind", "time [s]", "value", "unit", "phase", "mechanism"]
        w.writerow(head + [f"{n} [{ch.unit(n)}]" for n in peaks.names])
        for r in range(len(peaks.channel)):
            w.writerow(
                [peaks.channel[r], peaks.kind[r], f"{peaks.time[r]:.6g}", f"{peaks.value[r]:.9g}"]
                + [channel_unit(peaks.channel[r]), peaks.phase[r], peaks.mechanism[r]]
                + [f"{v:.9g}" for v in peaks.concurrent[r]]
            )


def write_run(out_dir: Path, result: CaseResult, config_yaml: str) -> dict[str, float]:
    """Write results.h5 and peaks.csv of ``result`` atomically into ``out_dir``; returns write
    timings [s]."""
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp_files = []
    try:
        t0 = time.perf_counter()
        fd, h5_tmp = tempfile.mkstemp(dir=out_dir, prefix=".results-", suffix=".h5.tmp")
        os.close(fd)
        tmp_files.append(h5_tmp)
        write_hdf5(Path(h5_tmp), result, config_yaml)
        t1 = time.perf_counter()
        fd, csv_tmp = tempfile.mkstemp(dir=out_dir, prefix=".peaks-", suffix=".csv.tmp")
        os.close(fd)
        tmp_files.append(csv_tmp)
        write_peaks_csv(Path(csv_tmp), result.peaks, result.channels)
        umask = os.umask(0)
        os.umask(umask)
        for tmp in (csv_tmp, h5_tmp):
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; results are ordinary files
        os.replace(csv_tmp, out_dir / PEAKS)
        os.replace(h5_tmp, out_dir / RESULTS)  # last: its presence means the run completed
        return {"hdf5": t1 - t0}
    finally:
        for tmp in tmp_files:
            if os.path.exists(tmp):
                os.unlink(tmp)
