"""Figures (matplotlib, no display): the linkage drawn at a few poses.

Functions return a Figure; writing it to a file is the CLI's job.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from loadcalc.kinematics import all_point_positions  # noqa: E402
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
            0.5 * (t[a] + t[b]), 1.02, names[code], transform=axes[0].get_xaxis_transform(),
            ha="center", va="bottom", fontsize=8,
        )  # fmt: skip


def dig_cycle_figure(model: NumericModel, th, joints: tuple[str, ...] | None = None) -> Figure:
    """A dig cycle over time, phases shaded: chamber pressures [MPa]; soil loads F_V, F_H [kN]
    and M [kN·m] at the cutting edge; pin-force resultants [kN]; forward speed [m/s] and payload
    [t]. ``th`` is the run's TimeHistories (with soil)."""
    soil = th.soil
    t = th.t
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True, layout="constrained")
    _shade_phases(axes, t, soil.values["phase"].astype(int), soil.phase_names)
    ax = axes[0]
    for i, c in enumerate(model.topology.cylinders):
        ax.plot(t, th.pressure_piston[:, i] / 1e6, label=f"{c} piston")
        ax.plot(t, th.pressure_rod[:, i] / 1e6, "--", label=f"{c} rod")
    ax.set_ylabel("pressure [MPa]")
    ax.legend(ncol=4, fontsize=8, loc="upper left")
    ax = axes[1]
    ax.plot(t, soil.values["f_h"] / 1e3, label="F_H")
    ax.plot(t, soil.values["f_v"] / 1e3, label="F_V")
    ax.plot(t, soil.values["moment"] / 1e3, ":", label="M [kN·m]")
    ax.plot(t, soil.values["horizontal_load"] / 1e3, "--", label="H (rimpull used)")
    ax.set_ylabel("soil load at P3 [kN]")
    ax.legend(ncol=4, fontsize=8, loc="upper left")
    ax = axes[2]
    names = th.reactions.joint_names
    chosen = joints or names
    for k, j in enumerate(names):
        if j in chosen:
            ax.plot(t, np.hypot(*th.reactions.force[:, k, :].T) / 1e3, label=j, lw=1)
    ax.set_ylabel("pin force [kN]")
    ax.legend(ncol=6, fontsize=8, loc="upper left")
    ax = axes[3]
    ax.plot(t, soil.values["vehicle_speed"], color="k", label="forward speed")
    ax.set_ylabel("V_FWD [m/s]")
    ax.set_xlabel("time [s]")
    twin = ax.twinx()
    twin.plot(t, soil.payload_mass / 1e3, color="tab:brown", label="payload")
    twin.set_ylabel("payload [t]", color="tab:brown")
    for a in axes:
        a.grid(alpha=0.3)
    return fig
