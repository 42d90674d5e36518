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
