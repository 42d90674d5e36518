"""The tool's pose on the engine's own kinematics: where the cutting edge is and at what angle
the tool body stands for given cylinder lengths, the Jacobian of both with respect to the
lengths, and the inverse — the lengths that put the edge at a point with the tool at an angle
([H] eq 9, solved on the assembled linkage rather than on a separate chain model, so it holds
for any linkage the machine file describes). SI units: m, rad.
"""

from __future__ import annotations

import numpy as np

from loadcalc.core.errors import LoadcalcError
from loadcalc.numeric.model import AssemblyError, NumericModel


class UnreachableError(LoadcalcError):
    """No cylinder lengths within the strokes put the tool where asked."""


def _tool_index(model: NumericModel) -> tuple[int, int]:
    tool = model.machine.tool
    if tool is None:
        raise UnreachableError("the machine has no tool section")
    names = [b.name for b in model.topology.bodies]
    return 0, names.index(tool.body)  # the edge is the first tool point (topology)


def tool_pose(model: NumericModel, q: np.ndarray) -> tuple[np.ndarray, float]:
    """Cutting-edge position [m] (ground frame) and tool-body angle [rad] at pose q."""
    edge, body = _tool_index(model)
    zero = np.zeros(q.size)
    kin = model.body_kinematics(q, zero, zero)
    return kin.tool_pos[edge].copy(), float(kin.angle[body])


def tool_jacobian(model: NumericModel, q: np.ndarray) -> np.ndarray:
    """∂(edge x, edge y, tool angle)/∂(cylinder lengths) at pose q: (3, n) [m/m, rad/m], from
    the dependent speeds of unit cylinder rates (exact, no differencing)."""
    edge, body = _tool_index(model)
    n = model.n_cyl
    out = np.empty((3, n))
    zero = np.zeros(q.size)
    for i in range(n):  # a flexible machine's elastic rates held at zero
        u = model.speeds(q, np.eye(model.n_ind)[i])
        kin = model.body_kinematics(q, u, zero)
        out[:2, i] = kin.tool_vel[edge]
        out[2, i] = kin.omega[body]
    return out


def inverse_lengths(
    model: NumericModel,
    edge,
    angle: float,
    guess: np.ndarray,
    tol: float = 1e-10,
    max_iter: int = 30,
) -> np.ndarray:
    """The pose q whose cutting edge is at ``edge`` [m] with the tool at ``angle`` [rad], by
    Newton on the cylinder lengths from the pose ``guess`` (three cylinders: exact; two: the
    edge only, the angle follows). Raises UnreachableError outside the strokes or when Newton
    does not converge (a pose beyond the reach or through a singular configuration)."""
    n = model.n_cyl
    if n not in (2, 3):
        raise UnreachableError(f"a tool path needs two or three cylinders, not {n}")
    want = np.array([*np.asarray(edge, float), angle])[:n]
    cyls = model.machine.cylinders
    lo = np.array([cyls[c].length_min for c in model.topology.cylinders])
    hi = np.array([cyls[c].length_max for c in model.topology.cylinders])
    q = np.asarray(guess, float)
    for _ in range(max_iter):
        e, a = tool_pose(model, q)
        r = np.array([*e, a])[:n] - want
        if n == 3:  # an angle, not a number: the engine's angle may be 2π away from the target
            r[2] = (r[2] + np.pi) % (2.0 * np.pi) - np.pi
        if np.max(np.abs(r)) < tol:
            if np.any(q[:n] < lo - 1e-12) or np.any(q[:n] > hi + 1e-12):
                raise UnreachableError(
                    f"edge at ({want[0]:.4g}, {want[1]:.4g}) m{_at(angle, n)} needs cylinder "
                    "lengths outside their strokes"
                )
            return q
        step = np.linalg.solve(tool_jacobian(model, q)[:n], -r)
        step *= min(1.0, 0.1 / np.max(np.abs(step)))  # at most 0.1 m a step
        try:
            q = model.assemble(q[:n] + step, q[model.n_ind :])
        except AssemblyError:
            break
    raise UnreachableError(
        f"edge at ({want[0]:.4g}, {want[1]:.4g}) m{_at(angle, n)} is not reached (no convergence)"
    )


def _at(angle: float, n: int) -> str:
    return f" with the tool at {np.degrees(angle):.4g}°" if n == 3 else ""
