"""Figures (matplotlib, no display): the linkage at a few poses, time histories (pressures,
soil loads, pin forces, phases), pin-force envelopes.

Functions return a Figure; writing it to a file is the CLI's job.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")


import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from loadcalc.analysis.assembly import all_point_positions  # noqa: E402
from loadcalc.loads.channels import tool_channels  # noqa: E402
from loadcalc.loads.history_data import HistoryData, history_data  # noqa: E402
from loadcalc.numeric.model import NumericModel  # noqa: E402


def draw_poses(model: NumericModel, poses: list[np.ndarray], labels: list[str]) -> Figure:
    """Side view of the linkage at each pose: bodies as polygons through their points, cylinders
    as thick lines, ground pivots as triangles. Axes in metres, ground frame."""
    fig, ax = plt.subplots(figsize=(8, 6), layout="constrained")
    colours = plt.cm.viridis(np.linspace(0.0, 0.85, max(len(poses), 1)))
    m = model.machine
    for q, label, colour in zip(poses, labels, colours, strict=True):
        pts = all_point_positions(model, q)
        for name, body in m.bodies.items():
            xy = np.array([pts[(name, p)] for p in body.points])
            if len(xy) > 2:
                centre = xy.mean(axis=0)
                order = np.argsort(np.arctan2(*(xy - centre).T[::-1]))
                xy = np.vstack([xy[order], xy[order][:1]])
            ax.plot(xy[:, 0], xy[:, 1], "-", color=colour, lw=1.5)
        for cyl in m.cylinders.values():
            a = pts[tuple(cyl.barrel_end.split("."))]
            b = pts[tuple(cyl.rod_end.split("."))]
            ax.plot([a[0], b[0]], [a[1], b[1]], "-", color=colour, lw=4, alpha=0.6)
        if m.tool is not None:
            edge = pts[(m.tool.body, m.tool.cutting_edge)]
            ax.plot(*edge, "o", color=colour, ms=5, label=label)
    for p, xy in m.ground.points.items():
        ax.plot(*xy, "k^", ms=8)
        ax.annotate(p, xy, textcoords="offset points", xytext=(4, -10), fontsize=7)
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x forward [m]")
    ax.set_ylabel("y up [m]")
    ax.set_title(f"{m.name}: linkage at {len(poses)} poses (dots: cutting edge)")
    ax.legend(fontsize=7, loc="best")
    return fig


_PHASE_COLOURS = {1: "#fde0c5", 2: "#c9e4f5", 3: "#d9f0d3", 4: "#eeeeee"}


def _shade_phases(axes, t: np.ndarray, phase: np.ndarray, names: tuple[str, ...]) -> None:
    edges = np.flatnonzero(np.diff(phase)) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges, [t.size - 1]])
    for a, b in zip(starts, ends, strict=True):
        code = int(phase[a])
        for ax in axes:
            ax.axvspan(t[a], t[b], color=_PHASE_COLOURS.get(code, "white"), lw=0, zorder=0)
        axes[0].text(
            0.5 * (t[a] + t[b]),
            1.02,
            names[code],
            transform=axes[0].get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=8,
        )


def history_figure(data: HistoryData, title: str = "", into=None) -> Figure:
    """Chamber pressures [MPa] and pin-force resultants [kN] over time; for a dig cycle also
    the soil loads F_V, F_H [kN] and M [kN·m] at the cutting edge, the forward speed [m/s] and
    the payload [t], phases shaded. ``into``: a (sub)figure to draw in, default a new one."""
    dig = data.soil is not None
    n = 4 if dig else 2
    fig = plt.figure(figsize=(9, 2.5 * n), layout="constrained") if into is None else into
    axes = fig.subplots(n, 1, sharex=True)
    if title:
        fig.suptitle(title, fontsize=10)
    t = data.t
    if dig and data.phase is not None:
        _shade_phases(axes, t, data.phase, data.phase_names)
    ax = axes[0]
    for c, (pis, rod) in data.pressures.items():
        ax.plot(t, pis / 1e6, label=f"{c} piston")
        ax.plot(t, rod / 1e6, "--", label=f"{c} rod")
    ax.set_ylabel("pressure [MPa]")
    ax.legend(ncol=4, fontsize=8, loc="upper left")
    k = 1
    if dig:
        ax = axes[1]
        ax.plot(t, data.soil["f_h"] / 1e3, label="F_H")
        ax.plot(t, data.soil["f_v"] / 1e3, label="F_V")
        ax.plot(t, data.soil["moment"] / 1e3, ":", label="M [kN·m]")
        ax.plot(t, data.soil["horizontal_load"] / 1e3, "--", label="H (rimpull used)")
        ax.set_ylabel("soil load at P3 [kN]")
        ax.legend(ncol=4, fontsize=8, loc="upper left")
        k = 2
    ax = axes[k]
    for j, f in data.pins.items():
        ax.plot(t, f / 1e3, label=j, lw=1)
    ax.set_ylabel("pin force [kN]")
    ax.legend(ncol=6, fontsize=8, loc="upper left")
    if dig:
        ax = axes[3]
        ax.plot(t, data.soil["vehicle_speed"], color="k", label="forward speed")
        ax.set_ylabel("V_FWD [m/s]")
        twin = ax.twinx()
        twin.plot(t, data.payload / 1e3, color="tab:brown", label="payload")
        twin.set_ylabel("payload [t]", color="tab:brown")
    axes[-1].set_xlabel("time [s]")
    for a in axes:
        a.grid(alpha=0.3)
    return fig


def dig_cycle_figure(model: NumericModel, th) -> Figure:
    """The figure of a run in memory: the time histories of :func:`history_figure`, then, for a
    machine with a tool, the path and displacement of its cutting edge (:func:`tool_panels`)."""
    data = history_data(model, th)
    tip = tool_channels(model, th)
    if not tip:
        return history_figure(data)
    n = 4 if data.soil is not None else 2
    fig = plt.figure(figsize=(9, 2.5 * n + _TOOL_HEIGHT), layout="constrained")
    top, bottom = fig.subfigures(2, 1, height_ratios=[2.5 * n, _TOOL_HEIGHT])
    history_figure(data, into=top)
    position = np.column_stack([tip["tool.x"], tip["tool.y"]])
    displacement = np.column_stack([tip["tool.dx"], tip["tool.dy"]])
    tool_panels(bottom, data.t, position, displacement, data.phase, data.phase_names)
    return fig


_TOOL_HEIGHT = 3.6  # [in], the tool panels' row


def tool_panels(into, t, position, displacement, phase=None, phase_names=()) -> None:
    """Into a (sub)figure: the path of the tool's cutting edge in the ground frame [m] (start
    and end marked, the first sample of each dig phase ticked) and its displacement from the
    first sample over time [m] (x, y and magnitude, dig phases shaded). ``position`` and
    ``displacement`` are n×2 (``/tool/position``, ``/tool/displacement`` of results.h5)."""
    ax, bx = into.subplots(1, 2, width_ratios=[1.0, 1.6])
    ax.plot(position[:, 0], position[:, 1], color="k", lw=1.2)
    ax.plot(*position[0], "o", color="tab:green", label="start")
    ax.plot(*position[-1], "s", color="tab:red", label="end")
    if phase is not None:
        for k in np.flatnonzero(np.diff(phase)) + 1:
            ax.plot(*position[k], "|", color="0.3", ms=10)
            ax.annotate(
                phase_names[int(phase[k])],
                position[k],
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=7,
            )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x forward [m]")
    ax.set_ylabel("y up [m]")
    ax.set_title("cutting-edge path", fontsize=9)
    ax.legend(fontsize=7, loc="best")
    if phase is not None:
        _shade_phases([bx], t, phase, phase_names)
    bx.plot(t, displacement[:, 0], label="dx")
    bx.plot(t, displacement[:, 1], label="dy")
    bx.plot(t, np.hypot(displacement[:, 0], displacement[:, 1]), "k:", label="|d|")
    bx.set_xlabel("time [s]")
    bx.set_ylabel("edge displacement from t₀ [m]")
    bx.legend(ncol=3, fontsize=8, loc="upper left")
    for a in (ax, bx):
        a.grid(alpha=0.3)


def _two_per_row(rows: int, title: str):
    """A figure of ``rows`` rows of two panels (one row per member), with its title."""
    fig, axes = plt.subplots(rows, 2, figsize=(9, 2.6 * rows), layout="constrained", squeeze=False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig, axes


def member_figure(t: np.ndarray, members: dict[str, dict[str, np.ndarray]], title: str = ""):
    """Per flexible member (a row): the bending moment at each of its points [kN·m] and
    each point's deflection across the chord [mm] over time; ``members[body][point]`` is the
    (n, 2) of (moment [N·m], deflection across [m]) (results.h5 ``/members``)."""
    fig, axes = _two_per_row(len(members), title)
    for (body, points), (ax, bx) in zip(members.items(), axes, strict=True):
        for point, values in points.items():
            ax.plot(t, values[:, 0] / 1e3, label=point)
            bx.plot(t, values[:, 1] * 1e3, label=point)
        ax.set_ylabel(f"{body}: moment [kN·m]")
        bx.set_ylabel(f"{body}: deflection across [mm]")
        for a in (ax, bx):
            a.set_xlabel("time [s]")
            a.grid(alpha=0.3)
            a.legend(fontsize=7, ncol=3, loc="best")
    return fig


def water_figure(t: np.ndarray, members: dict[str, dict[str, np.ndarray]], title: str = ""):
    """Per hydrodynamic member (a row): the magnitude of its drag, inertia (added mass) and
    buoyancy forces [kN] and the moment of their sum about the member's end A [kN·m] over time;
    ``members[member][part]`` is the (n, 3) of fx, fy [N], mz [N·m] (results.h5 ``/water``)."""
    fig, axes = _two_per_row(len(members), title)
    for (member, parts), (ax, bx) in zip(members.items(), axes, strict=True):
        for part in ("drag", "inertia", "buoyancy"):
            ax.plot(t, np.hypot(parts[part][:, 0], parts[part][:, 1]) / 1e3, label=part)
        bx.plot(t, parts["total"][:, 2] / 1e3, color="k")
        ax.set_ylabel(f"{member}: force [kN]")
        bx.set_ylabel(f"{member}: moment about A [kN·m]")
        for a in (ax, bx):
            a.set_xlabel("time [s]")
            a.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=3, loc="best")
    return fig


def seabed_figure(t: np.ndarray, cut: dict[str, np.ndarray], title: str = ""):
    """The seabed cut over time (results.h5 ``/seabed``): F_h and F_v [kN]; the cut depth
    [m] and the volume cut [m³]."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 2.8), layout="constrained")
    if title:
        fig.suptitle(title, fontsize=10)
    ax.plot(t, cut["f_h"] / 1e3, label="F_h (against the cut)")
    ax.plot(t, cut["f_v"] / 1e3, label="F_v (into the bed)")
    ax.set_ylabel("force [kN]")
    ax.legend(fontsize=7, loc="best")
    bx.plot(t, cut["cut_depth"], label="cut depth h_i [m]")
    bx.plot(t, cut["cut_volume"], label="volume cut [m³]")
    bx.legend(fontsize=7, loc="best")
    for a in (ax, bx):
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
    return fig


def swing_figure(t: np.ndarray, swing: dict[str, np.ndarray], title: str = ""):
    """The slew of a run that swings (results.h5 ``/swing``): the cutting edge across the
    initial working plane [mm] and the slew angle [mrad]; the motor lines' pressures [MPa] and
    the swing torque on the turntable [MN·m] (docs/swing.md)."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(9, 2.8), layout="constrained")
    if title:
        fig.suptitle(title, fontsize=10)
    ax.plot(t, swing["tool_lateral"] * 1e3, label="edge across the plane [mm]")
    ax.plot(t, swing["angle"] * 1e3, label="slew angle [mrad]")
    ax.legend(fontsize=7, loc="best")
    bx.plot(t, swing["pressure_a"] / 1e6, label="line A [MPa]")
    bx.plot(t, swing["pressure_b"] / 1e6, label="line B [MPa]")
    bx.plot(t, swing["torque"] / 1e6, color="k", label="torque [MN·m]")
    bx.legend(fontsize=7, loc="best")
    for a in (ax, bx):
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
    return fig


def tool_figure(t, position, displacement, phase=None, phase_names=(), title: str = "") -> Figure:
    """The tool panels (:func:`tool_panels`) as a figure of their own."""
    fig = plt.figure(figsize=(9, _TOOL_HEIGHT), layout="constrained")
    if title:
        fig.suptitle(title, fontsize=10)
    tool_panels(fig, t, position, displacement, phase, phase_names)
    return fig


def envelope_figure(joints: tuple[str, ...], envelope: np.ndarray) -> Figure:
    """Polar envelopes of the pin forces [kN] in their body frames: for each 10° direction
    sector the largest force over all cases."""
    n = len(joints)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(3 * cols, 3 * rows), layout="constrained")
    sectors = envelope.shape[1]
    theta = (np.arange(sectors) + 0.5) * 2 * np.pi / sectors
    for j, name in enumerate(joints):
        ax = fig.add_subplot(rows, cols, j + 1, projection="polar")
        r = np.append(envelope[j], envelope[j][0]) / 1e3
        ax.plot(np.append(theta, theta[0]), r, lw=1.2)
        ax.fill(np.append(theta, theta[0]), r, alpha=0.2)
        ax.set_title(f"{name} [kN]", fontsize=9)
        ax.tick_params(labelsize=7)
    return fig


def stall_set_figure(
    joints: tuple[str, ...],
    hulls: list[np.ndarray],
    forces: np.ndarray,
    ratios: list[float],
    setting: list[int],
) -> Figure:
    """Per pin, in its body frame [kN]: the relief-stall set (the convex hull of its stall
    forces and zero, filled), the force of every extreme row of a sweep (dots), and the row
    ``setting[j]`` that sets the load ratio r (ringed; r in the title, ≤ 1 inside)."""
    n = len(joints)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(3.2 * cols, 3.2 * rows), layout="constrained")
    for j, name in enumerate(joints):
        ax = fig.add_subplot(rows, cols, j + 1)
        h = np.vstack([hulls[j], hulls[j][:1]]) / 1e3
        ax.fill(h[:, 0], h[:, 1], alpha=0.25, color="tab:blue", label="relief stall")
        ax.plot(h[:, 0], h[:, 1], lw=1.0, color="tab:blue")
        f = forces[:, j, :] / 1e3
        ax.scatter(f[:, 0], f[:, 1], s=6, color="tab:red", label="dig cycles", zorder=3)
        r = ratios[j]
        if setting[j] >= 0:
            ax.scatter(
                *f[setting[j]], s=45, facecolors="none", edgecolors="k", zorder=4, label="sets r"
            )
        ax.axhline(0.0, color="0.6", lw=0.5)
        ax.axvline(0.0, color="0.6", lw=0.5)
        ax.set_aspect("equal", adjustable="datalim")
        verdict = "inside" if r <= 1.0 else "outside"
        ax.set_title(f"{name}: r = {r:.3f} ({verdict})", fontsize=9)
        ax.set_xlabel("x, body frame [kN]", fontsize=7)
        ax.set_ylabel("y [kN]", fontsize=7)
        ax.tick_params(labelsize=7)
    fig.axes[0].legend(fontsize=7, loc="best")
    return fig


def workspace_peaks_figure(
    cylinders: tuple[str, ...],
    lengths: np.ndarray,
    joints: tuple[str, ...],
    peaks: np.ndarray,
    title: str = "",
) -> Figure:
    """Per pin, over the workspace (the first two cylinders' lengths [m]): its largest force
    [kN] at each pose of a case, as coloured dots, the pose of its largest ringed."""
    n = len(joints)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig = plt.figure(figsize=(3.4 * cols, 3.0 * rows), layout="constrained")
    if title:
        fig.suptitle(title, fontsize=10)
    x, y = lengths[:, 0], lengths[:, 1]
    for j, name in enumerate(joints):
        ax = fig.add_subplot(rows, cols, j + 1)
        dots = ax.scatter(x, y, c=peaks[:, j] / 1e3, s=4, cmap="viridis")
        k = int(np.argmax(peaks[:, j]))
        ax.scatter(x[k], y[k], s=50, facecolors="none", edgecolors="r")
        fig.colorbar(dots, ax=ax, shrink=0.8).ax.tick_params(labelsize=6)
        ax.set_title(
            f"{name}: {peaks[k, j] / 1e3:.0f} kN at ({x[k]:.3f}, {y[k]:.3f}) m", fontsize=8
        )
        ax.set_xlabel(f"{cylinders[0]} length [m]", fontsize=7)
        ax.set_ylabel(f"{cylinders[1]} length [m]", fontsize=7)
        ax.tick_params(labelsize=7)
    return fig


def trigger_figure(rows: list[dict], critical_speed: float, floor_length: float) -> Figure:
    """[W] Fig. 12 for a set of soils. Left: depth and forward speed when crowding ended, by
    trigger. Right: the lift piston pressure around that instant (t = 0), soil by soil.
    ``rows``: name, trigger, depth [m], speed [m/s], t [s] and p [Pa] arrays (relative time)."""
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5), layout="constrained")
    marks = {"critical_speed": ("o", "speed"), "critical_engagement": ("s", "engagement")}
    for trigger, (marker, label) in marks.items():
        sel = [r for r in rows if r["trigger"] == trigger]
        ax.scatter(
            [r["speed"] for r in sel],
            [r["depth"] for r in sel],
            marker=marker,
            label=f"{label} ({len(sel)})",
        )
    ax.axvline(critical_speed, color="k", lw=0.8, ls="--")
    ax.set_xlabel("forward speed at the end of crowding [m/s]")
    ax.set_ylabel("cutting depth d [m]")
    ax.set_title(
        f"what ends crowding (V_crit = {critical_speed} m/s, L_T,crit = {floor_length} m)",
        fontsize=9,
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    for r in rows:
        bx.plot(r["t"], r["p"] / 1e6, lw=1, label=r["name"])
    bx.axvline(0.0, color="k", lw=0.8, ls="--")
    bx.set_xlabel("time from the start of filling [s]")
    bx.set_ylabel("lift piston pressure [MPa]")
    bx.set_title("the lift-pressure jump when the pile's support vanishes", fontsize=9)
    bx.legend(fontsize=6, ncol=2)
    bx.grid(alpha=0.3)
    return fig


def tornado_figure(
    title: str,
    parameters: list[str],
    factors: list[float],
    changes: np.ndarray,
    threshold: float | None = None,
) -> Figure:
    """Tornado chart of one peak: per parameter (in the given order, top down) one bar per
    factor, the relative change of the peak [%] (``changes``: n_parameter × n_factor, [-]);
    a failed case (NaN) has no bar and reads "failed"; dashed lines at ± ``threshold``."""
    fig = Figure(figsize=(9, 1.4 + 0.5 * max(len(parameters), 1)), layout="constrained")
    ax = fig.add_subplot()
    y = np.arange(len(parameters))[::-1].astype(float)
    height = 0.8 / max(len(factors), 1)
    colours = matplotlib.colormaps["coolwarm"](np.linspace(0.1, 0.9, max(len(factors), 1)))
    for k, factor in enumerate(factors):
        at = y + (0.5 * (len(factors) - 1) - k) * height
        percent = 100.0 * changes[:, k]
        ax.barh(at, np.nan_to_num(percent), height, color=colours[k], label=f"×{factor:g}")
        for j in np.flatnonzero(np.isnan(percent)):
            ax.text(0.0, at[j], " failed", va="center", fontsize=7, color="0.3")
    ax.set_yticks(y, parameters, fontsize=8)
    ax.axvline(0.0, color="k", lw=0.8)
    if threshold is not None:
        for edge in (-100.0 * threshold, 100.0 * threshold):
            ax.axvline(edge, color="0.5", lw=0.8, ls="--")
    ax.set_xlabel("relative change of the peak [%] (+: its magnitude grew)")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8, loc="best", title="factor", title_fontsize=8)
    ax.grid(axis="x", alpha=0.3)
    return fig


def envelope_bars_figure(names, nominal, worst, excess, margin: float) -> Figure:
    """Worst case against nominal per pin (docs/robustness.md): for each joint resultant its
    nominal and worst value over the tolerance bands [N, drawn in kN], the excess written
    beside it, red where it is beyond ``margin``."""
    n = max(len(names), 1)
    fig = Figure(figsize=(9, 1.2 + 0.42 * n), layout="constrained")
    ax = fig.add_subplot()
    y = np.arange(len(names))[::-1].astype(float)
    nominal, worst, excess = (np.asarray(a, float) for a in (nominal, worst, excess))
    bad = excess > margin
    ax.barh(y + 0.2, nominal / 1e3, 0.4, color="0.65", label="nominal")
    ax.barh(y - 0.2, worst / 1e3, 0.4, color=np.where(bad, "tab:red", "tab:blue"), label="worst")
    for yi, h, e in zip(y, worst / 1e3, excess, strict=True):
        ax.text(h, yi - 0.2, f" {e:+.0%}", va="center", fontsize=7)
    ax.set_yticks(y, list(names), fontsize=8)
    ax.set_xlabel("pin resultant [kN]")
    ax.set_title(f"worst case over the tolerance bands against nominal (red: > +{margin:.0%})")
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(axis="x", alpha=0.3)
    return fig


def convergence_figure(labels, running, excess, margin: float) -> Figure:
    """The search's convergence (docs/robustness.md): for every governing peak its worst value
    so far over the runs, beyond its nominal [-, drawn in %] (``running``: one array a peak);
    the peaks flagged beyond ``margin`` drawn bold and labelled."""
    fig = Figure(figsize=(9, 4.2), layout="constrained")
    ax = fig.add_subplot()
    for label, rel, e in zip(labels, running, excess, strict=True):
        rel = np.asarray(rel, float)
        flagged = e > margin
        ax.plot(
            np.arange(1, rel.size + 1),
            100.0 * rel,
            lw=1.2 if flagged else 0.6,
            alpha=1.0 if flagged else 0.35,
            label=label if flagged else None,
        )
    ax.axhline(100.0 * margin, color="0.4", ls="--", lw=0.8)
    ax.set_xlabel("runs")
    ax.set_ylabel("worst so far, beyond nominal [%]")
    ax.set_title("convergence of the worst case per governing peak")
    if any(e > margin for e in excess):
        ax.legend(fontsize=7, loc="lower right")
    ax.grid(alpha=0.3)
    return fig


def probability_figure(fits, exceedance: float, cycles: float) -> Figure:
    """Per channel (a panel): the sweep's per-case maxima [kN] against the Gumbel reduced
    variate −ln(−ln F) of their weighted plotting positions, the fitted GEV's quantile curve
    out to the return period, and the return level with its interval at −ln(−ln q),
    q = (1 − p)^(1/N) (docs/robustness.md). ``fits``: a loads.extreme_value.ReturnLevel per
    channel."""
    from loadcalc.loads.extreme_value import cycle_quantile

    n = max(len(fits), 1)
    cols = min(3, n)
    rows = (n + cols - 1) // cols
    fig = Figure(figsize=(4.0 * cols, 3.2 * rows), layout="constrained")
    y_target = -np.log(-np.log(cycle_quantile(exceedance, cycles)))
    for i, r in enumerate(fits):
        name, fit, level, low, high = r.channel, r.fit, r.level, r.low, r.high
        ax = fig.add_subplot(rows, cols, i + 1)
        check = r.check
        if not check.positions.size:  # nothing was fitted
            ax.set_title(f"{name.removesuffix('.resultant')}: not fitted", fontsize=9)
            continue
        yp = -np.log(-np.log(check.positions))
        ax.plot(yp, check.sorted_x / 1e3, "o", ms=3, label="cases")
        grid = np.linspace(min(yp.min(), 0.0), y_target, 200)
        q = np.exp(-np.exp(-grid))
        ax.plot(grid, fit.frozen.ppf(q) / 1e3, color="k", lw=1.0, label="GEV fit")
        ax.errorbar(
            [y_target],
            [level / 1e3],
            yerr=[[(level - low) / 1e3], [(high - level) / 1e3]],
            fmt="s",
            color="tab:red",
            capsize=3,
            label=f"return level ({exceedance:g} in {cycles:g})",
        )
        ax.set_title(name.removesuffix(".resultant"), fontsize=9)
        ax.set_xlabel("−ln(−ln F)")
        ax.set_ylabel("per-cycle maximum [kN]")
        ax.grid(alpha=0.3)
        if i == 0:
            ax.legend(fontsize=7, loc="upper left")
    return fig


def reach_envelope_figure(
    model: NumericModel, envelope, grid_tips: np.ndarray, poses: list[np.ndarray], labels
) -> Figure:
    """The tool tip's reach: the linkage at ``poses`` (:func:`draw_poses`), the tip at every
    point of the stroke grid (``grid_tips``, n×2 [m]), its positions on the faces of the stroke
    box (``envelope.faces``, grey) and their outer boundary (``envelope.outline``)."""
    fig = draw_poses(model, poses, list(labels))
    ax = fig.axes[0]
    for face in envelope.faces:
        pts = face.reshape(-1, 2)
        ax.plot(pts[:, 0], pts[:, 1], ".", color="0.8", ms=1.5, zorder=0)
    ax.plot(
        grid_tips[:, 0],
        grid_tips[:, 1],
        "+",
        color="tab:blue",
        ms=4,
        lw=0.6,
        label="tip on the stroke grid",
        zorder=1,
    )
    line = envelope.outline
    ax.plot(line[:, 0], line[:, 1], "-", color="tab:red", lw=1.6, label="reach envelope", zorder=2)
    ax.set_title(
        f"{model.machine.name}: tool-tip reach over the strokes, linkage at {len(poses)} poses",
        fontsize=10,
    )
    ax.legend(fontsize=7, loc="best")
    return fig
