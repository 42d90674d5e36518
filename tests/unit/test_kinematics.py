"""Kinematics: loop closure over the stroke grid, velocities and accelerations against finite
differences of the assembled positions."""

from __future__ import annotations

import numpy as np

from loadcalc.analysis.assembly import assemble_path
from loadcalc.analysis.workspace import grid_poses, stroke_grid
from tests.conftest import random_poses


def test_loop_closure_residual_over_grid(model):
    """Every grid pose closes every loop to < 1e-10 m (Newton plus one extra correction)."""
    poses, failures = grid_poses(model, stroke_grid(model, 7))
    assert not failures
    worst = max(np.max(np.abs(model.closure(q)[0])) for q in poses.values())
    assert worst < 1e-10


def _path(model, t):
    """A smooth stroke path L(t) through the workspace and its first two derivatives."""
    cyl = list(model.machine.cylinders.values())
    lo = np.array([c.length_min for c in cyl])
    hi = np.array([c.length_max for c in cyl])
    mid, amp = 0.5 * (lo + hi), 0.3 * (hi - lo)
    w = 1.0 + np.arange(len(cyl)) * 0.37
    phase = np.arange(len(cyl)) * 0.9
    s = np.sin(np.outer(t, w) + phase)
    c = np.cos(np.outer(t, w) + phase)
    return mid + amp * s, amp * w * c, -amp * w**2 * s


def test_velocities_and_accelerations_match_finite_differences(model):
    """Mass-centre velocities/accelerations and angular rates equal central differences of the
    assembled positions along a path (h = 1e-4 s: truncation ~1e-8 relative; tolerance 1e-6)."""
    h = 1e-4
    for t0 in (0.3, 1.7, 2.9):
        t = np.array([t0 - h, t0, t0 + h])
        lengths, rates, accs = _path(model, t)
        poses = assemble_path(model, lengths)
        kins = []
        for q, r, a in zip(poses, rates, accs, strict=True):
            u, du = model.dependent_accelerations(q, r, a)
            kins.append(model.body_kinematics(q, u, du))
        k0 = kins[1]
        fd_vel = (kins[2].cm_pos - kins[0].cm_pos) / (2 * h)
        fd_acc = (kins[2].cm_pos - 2 * k0.cm_pos + kins[0].cm_pos) / h**2
        fd_omega = (kins[2].angle - kins[0].angle) / (2 * h)
        fd_alpha = (kins[2].omega - kins[0].omega) / (2 * h)
        scale_v = np.max(np.abs(k0.cm_vel)) + 1e-3
        scale_a = np.max(np.abs(k0.cm_acc)) + 1e-3
        assert np.max(np.abs(fd_vel - k0.cm_vel)) < 1e-6 * scale_v
        assert np.max(np.abs(fd_acc - k0.cm_acc)) < 1e-4 * scale_a  # h² error, roundoff/h²
        assert np.max(np.abs(fd_omega - k0.omega)) < 1e-6 * (np.max(np.abs(k0.omega)) + 1e-3)
        assert np.max(np.abs(fd_alpha - k0.alpha)) < 1e-6 * (np.max(np.abs(k0.alpha)) + 1e-3)


def test_speeds_satisfy_velocity_constraints(model):
    """A_i·u_ind + A_d·u_dep = 0 at random poses and rates ([W] eqs 11–14)."""
    rng = np.random.default_rng(3)
    for q in random_poses(model, 5):
        u = model.speeds(q, rng.normal(size=model.n_ind) * 0.1)
        _, jd, ji = model.closure(q)
        residual = ji @ u[: model.n_ind] + jd @ u[model.n_ind :]
        assert np.max(np.abs(residual)) < 1e-12
