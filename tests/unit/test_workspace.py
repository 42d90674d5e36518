"""Workspace quantities of the shipped loaders against finite differences of assembled poses."""

from __future__ import annotations

import numpy as np

from loadcalc.analysis.assembly import assemble_path
from loadcalc.analysis.workspace import workspace


def _hinge_and_edge(model, q):
    topo = model.topology
    kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
    hinge = topo.joints.index(topo.joint(model.machine.tool.hinge_joint))
    return kin.joint_pos[hinge], kin.tool_pos[0]


def test_mechanical_advantage_by_virtual_work(loader):
    """Lift MA = 1/|∂y_hinge/∂L_lift| and tilt MA = 1/|∂y_edge/∂L_tilt| (the other length held),
    checked against central differences of assembled poses (h = 1e-5 m, tolerance 1e-6)."""
    ws = workspace(loader, n=3)
    tool = loader.machine.tool
    names = list(loader.machine.cylinders)
    il, it = names.index(tool.lift_cylinder), names.index(tool.tilt_cylinder)
    h = 1e-5
    for i, ll in enumerate(ws.lift_length):
        for j, lt in enumerate(ws.tilt_length):
            lengths = np.zeros(loader.n_ind)
            lengths[il], lengths[it] = ll, lt
            q0 = assemble_path(loader, lengths)[0]
            for k, pick, ma in ((il, 0, ws.lift_advantage), (it, 1, ws.tilt_advantage)):
                d = np.zeros(loader.n_ind)
                sign = (
                    1.0 if lengths[k] + h <= loader.machine.cylinders[names[k]].length_max else -1.0
                )
                d[k] = sign * h
                qa = assemble_path(loader, lengths + d, q_start=q0)[0]
                qb = assemble_path(loader, lengths - d, q_start=q0)[0]
                dy = _hinge_and_edge(loader, qa)[pick][1] - _hinge_and_edge(loader, qb)[pick][1]
                fd = abs(dy / (2 * h))
                assert abs(1.0 / fd - ma[i, j]) < 1e-6 * ma[i, j]


def test_loader_reaches_its_class_height(loader):
    """Hinge pin ≈ 4 m at full lift (3.8–4.3 m) and near the ground fully lowered (< 0.8 m)."""
    ws = workspace(loader, n=3)
    assert 3.8 < np.max(ws.hinge_height[-1]) < 4.3
    assert np.min(ws.hinge_height[0]) < 0.8
