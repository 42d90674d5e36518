"""The reach envelope of the tool tip: the outline of every position the cutting edge reaches
over the cylinders' strokes (the faces of the stroke box mapped by the linkage, rasterised).
Lengths in m."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from loadcalc.analysis.workspace import grid_poses
from loadcalc.core.errors import AssemblyError
from loadcalc.numeric.model import NumericModel


@dataclass(frozen=True)
class ReachEnvelope:
    """The tool tip over the stroke box: its positions on the box's 2-faces (two cylinders
    over their strokes, the others at an end) and the outer boundary of their image."""

    faces: tuple[np.ndarray, ...]  # per 2-face: (m, m, 2) tip positions [m]
    outline: np.ndarray  # (k, 2) closed outer boundary [m]
    resolution: float  # pixel of the rasterised union the outline is traced on [m]


def stroke_faces(model: NumericModel, m: int) -> list[list[np.ndarray]]:
    """The 2-faces of the stroke box as stroke axes: two cylinders over m points of their
    strokes, every other cylinder at one end (one face per choice). One cylinder: its stroke."""
    cyl = list(model.machine.cylinders.values())
    full = [np.linspace(c.length_min, c.length_max, m) for c in cyl]
    ends = [np.array([c.length_min, c.length_max]) for c in cyl]
    n = len(cyl)
    if n < 2:
        return [full]
    faces = []
    for pair in itertools.combinations(range(n), 2):
        others = [d for d in range(n) if d not in pair]
        for pick in itertools.product(*(range(2) for _ in others)):
            axes = [full[d] for d in range(n)]
            for d, k in zip(others, pick, strict=True):
                axes[d] = ends[d][k : k + 1]
            faces.append(axes)
    return faces


def reach_envelope(model: NumericModel, m: int = 25, pixels: int = 700) -> ReachEnvelope:
    """Tip positions on every 2-face of the stroke box and the outer boundary of their union.

    Where the tip's Jacobian ∂(x, y)/∂L has rank 2 an interior point of the box maps to an
    interior point of the reach, so the boundary of the reach lies in the image of the faces;
    the reach need not be convex (a convex hull would claim unreachable ground). The faces'
    images are triangulated, rasterised on ``pixels`` cells across the larger extent and the
    boundary of the union traced (contourpy): the outline is good to about one cell."""
    faces = []
    for axes in stroke_faces(model, m):
        poses, failures = grid_poses(model, axes)
        if failures:
            raise AssemblyError(f"linkage does not assemble at lengths {failures[0]} m")
        shape = tuple(len(a) for a in axes)
        tips = np.empty((*shape, 2))
        for idx, q in poses.items():
            tips[idx] = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q)).tool_pos[0]
        faces.append(tips.reshape(-1 if len(axes) == 1 else m, m if len(axes) > 1 else 1, 2))
    outline, h = _outline(faces, pixels)
    return ReachEnvelope(tuple(faces), outline, h)


def _outline(faces: list[np.ndarray], pixels: int) -> tuple[np.ndarray, float]:
    import contourpy

    pts = np.concatenate([f.reshape(-1, 2) for f in faces])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    h = float(np.max(hi - lo)) / pixels
    lo = lo - 3 * h
    nx, ny = (np.ceil((hi - lo) / h).astype(int) + 4).tolist()
    xs, ys = lo[0] + h * np.arange(nx), lo[1] + h * np.arange(ny)
    mask = np.zeros((ny, nx))
    tris = []
    for f in faces:
        if f.shape[1] == 1:  # a curve (one cylinder): its polyline, one cell thick
            tris += [np.array([a, b, b]) for a, b in zip(f[:-1, 0], f[1:, 0], strict=True)]
            continue
        for i in range(f.shape[0] - 1):
            for j in range(f.shape[1] - 1):
                a, b, c, d = f[i, j], f[i + 1, j], f[i + 1, j + 1], f[i, j + 1]
                tris += [np.array([a, b, c]), np.array([a, c, d])]
    for t in tris:
        i0, j0 = np.floor((t.min(axis=0) - lo) / h).astype(int) - 1
        i1, j1 = np.ceil((t.max(axis=0) - lo) / h).astype(int) + 1
        gx, gy = np.meshgrid(xs[i0:i1], ys[j0:j1])
        mask[j0:j1, i0:i1] = np.maximum(mask[j0:j1, i0:i1], _inside(t, gx, gy, h))
    lines = contourpy.contour_generator(xs, ys, mask).lines(0.5)
    outline = max(lines, key=len)
    return outline, h


def _inside(t: np.ndarray, gx: np.ndarray, gy: np.ndarray, h: float) -> np.ndarray:
    """1 where a cell centre lies in triangle t or within half a cell of it, else 0."""
    (x0, y0), (x1, y1), (x2, y2) = t
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if abs(area) < 1e-300:
        near = np.zeros_like(gx)
        for p, r in ((t[0], t[1]), (t[1], t[2])):
            near = np.maximum(near, _near_segment(p, r, gx, gy, h))
        return near
    w0 = ((x1 - gx) * (y2 - gy) - (x2 - gx) * (y1 - gy)) / area
    w1 = ((x2 - gx) * (y0 - gy) - (x0 - gx) * (y2 - gy)) / area
    w2 = 1.0 - w0 - w1
    tol = 0.5 * h / max(np.sqrt(abs(area)), h)
    return ((w0 >= -tol) & (w1 >= -tol) & (w2 >= -tol)).astype(float)


def _near_segment(p, r, gx, gy, h):
    d = r - p
    s = np.clip(((gx - p[0]) * d[0] + (gy - p[1]) * d[1]) / max(d @ d, 1e-300), 0.0, 1.0)
    dist = np.hypot(gx - p[0] - s * d[0], gy - p[1] - s * d[1])
    return (dist <= 0.75 * h).astype(float)
