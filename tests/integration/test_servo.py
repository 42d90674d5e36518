"""The servo operator (config.operator.Servo): cylinders as position servos of stiffness K and
damping c ([H] Table 1 read as such a servo), holding their lengths or following a tool path
by inverse kinematics on the engine's own linkage.

- A load step ΔF at the tip of the undamped, servo-held pendulum: the static length change is
  K⁻¹·Jᵀ·ΔF and the tip's shift J·K⁻¹·Jᵀ·ΔF (J = ∂tip/∂L by central differences of the
  assembled pose); undamped, the first overshoot is twice the static shift (the step response
  of a linear oscillator). 1 %: the geometric stiffness of gravity (m·g·r against K·(∂L/∂θ)²,
  ~3e-4 here) and the 0.1 ms ramp of the step stay below it.
- The tool's pose, its Jacobian and the inverse lengths on the loader: round trip 1e-9 m,
  Jacobian against central differences 1e-6 (relative; the differences' truncation error).
- The loader's edge led along a straight line: within 5 mm of the line at every sample (the
  largest error is the lag at the start, where the reference speed jumps from 0 to 0.4 m/s),
  and within 0.2 mm once it has stopped (the servo has no integral action: gravity's change
  over the move stays as an offset ΔF/K).
"""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from loadcalc.analysis.tool_motion import inverse_lengths, tool_jacobian, tool_pose
from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.prepare import initial_pose
from tests.conftest import DATA, numeric_model

runner = CliRunner()


def _tip(machine, theta):
    arm = machine.bodies["arm"]
    r = np.array(arm.points["tip"]) - np.array(arm.points["J1"])
    c, s = np.cos(theta), np.sin(theta)
    return np.array(machine.ground.points["J1"]) + np.array(
        [c * r[0] - s * r[1], s * r[0] + c * r[1]]
    )


def test_a_load_step_on_the_servo_shifts_the_tip_by_j_kinv_jt_and_overshoots_twice():
    run = load_run(DATA / "servo_step_run.yaml").run
    res = run_case(run)
    model, machine = res.model, run.machine
    q0 = initial_pose(model, run)
    h = 1e-6
    k_arm = model.topology.q_dep.index("th_arm") + model.n_ind
    tips = [_tip(machine, model.assemble([q0[0] + d])[k_arm]) for d in (-h, h)]
    jac = (tips[1] - tips[0]) / (2 * h)  # ∂tip/∂L (2,)
    stiffness = run.operator.servo.cylinders["lift"].stiffness
    df = np.array([0.0, -20000.0])
    dl_static = jac @ df / stiffness  # K⁻¹·Jᵀ·ΔF
    th = res.histories
    after = th.t > 0.051
    lengths = th.q[after, 0]
    # undamped: the length swings between L0 and L0 + 2·δL about the static shift
    mid = 0.5 * (lengths.max() + lengths.min()) - q0[0]
    assert mid == pytest.approx(dl_static, rel=0.01)
    overshoot = (lengths.min() if dl_static < 0 else lengths.max()) - q0[0]
    assert overshoot == pytest.approx(2 * dl_static, rel=0.01)
    tip = np.array([_tip(machine, a) for a in th.q[after, k_arm]])
    shift_mid = 0.5 * (tip[:, 1].max() + tip[:, 1].min()) - _tip(machine, q0[k_arm])[1]
    assert shift_mid == pytest.approx(jac[1] * dl_static, rel=0.01)  # J·K⁻¹·Jᵀ·ΔF
    assert abs(dl_static) > 1e-4  # a shift the test can see


@pytest.mark.parametrize("lengths", [(1.70, 1.47), (2.2, 1.25), (2.8, 1.05)])
def test_tool_pose_jacobian_and_inverse_on_the_engine(lengths):
    model = numeric_model("powerllel")
    q = model.assemble(list(lengths))
    jac = tool_jacobian(model, q)
    h = 1e-6
    for i in range(model.n_ind):
        dq = np.eye(model.n_ind)[i] * h
        (ep, ap), (em, am) = (tool_pose(model, model.assemble(q[:2] + s * dq)) for s in (1, -1))
        fd = np.array([*(ep - em), ap - am]) / (2 * h)
        np.testing.assert_allclose(jac[:, i], fd, rtol=1e-6, atol=1e-9)
    edge, angle = tool_pose(model, q)
    start = model.assemble([lengths[0] - 0.05, lengths[1] + 0.04])
    back = inverse_lengths(model, edge, angle, start)
    np.testing.assert_allclose(tool_pose(model, back)[0], edge, atol=1e-9)
    np.testing.assert_allclose(back[:2], lengths, atol=1e-9)


def test_the_servo_leads_the_edge_along_a_straight_line():
    run = load_run(DATA / "servo_line_run.yaml").run
    res = run_case(run)
    th, path = res.histories, res.path
    edge = th.tool_pos[:, 0]
    ref = np.column_stack([np.interp(th.t, path.time, path.edge[:, k]) for k in range(2)])
    start, end = path.edge[0], path.edge[-1]
    assert np.hypot(*(end - start)) == pytest.approx(np.hypot(0.3, 0.8), rel=1e-12)
    # the reference is the straight line, at the path's speed
    u = (end - start) / np.hypot(*(end - start))
    off_line = (ref - start) @ np.array([-u[1], u[0]])
    assert np.max(np.abs(off_line)) < 1e-12
    err = np.hypot(*(edge - ref).T)
    np.testing.assert_allclose(res.channels.column("tool.tracking_error"), err, atol=1e-15)
    row = res.peaks.channel.index("tool.tracking_error")
    assert res.peaks.value[row] == pytest.approx(err.max(), rel=1e-12)
    assert err.max() < 5e-3
    stopped = th.t > 0.2 + np.hypot(0.3, 0.8) / 0.4 + 0.5
    assert err[stopped].max() < 2e-4
    assert np.hypot(*(edge[-1] - edge[0])) > 0.8  # it moved


def test_an_unreachable_path_is_a_one_line_error(tmp_path):
    op = (DATA / "servo_line_operator.yaml").read_text().replace("[[0.3, 0.8]]", "[[0.0, 9.0]]")
    (tmp_path / "op.yaml").write_text(op)
    text = (DATA / "servo_line_run.yaml").read_text()
    text = text.replace(
        "../../configs/machines/", str(DATA.parent.parent / "configs/machines") + "/"
    )
    (tmp_path / "run.yaml").write_text(text.replace("servo_line_operator.yaml", "op.yaml"))
    res = runner.invoke(app, ["run", str(tmp_path / "run.yaml"), "-o", str(tmp_path / "out")])
    assert res.exit_code == 2
    lines = [x for x in res.output.strip().splitlines() if x]
    assert len(lines) == 1 and "op.yaml: servo.path: at t = " in lines[0], lines
    assert not (tmp_path / "out" / "results.h5").exists()


def test_a_servo_driven_past_its_stroke_meets_the_end_stop():
    """[H] case 1 started from the digging pose drives the soft bucket servo past its
    retracted end: the stroke-end contact (as in a valve-driven run) holds it there, within
    a few mm of penetration, instead of the run failing."""
    from loadcalc.config.loader import load_run as load

    pose = (
        "initial_pose.boom_cyl=6.88",
        "initial_pose.stick_cyl=7.1103",
        "initial_pose.bucket_cyl=2.9384",
    )
    run = load(DATA.parent.parent / "configs" / "runs" / "backhoe_case1_dig.yaml", pose).run
    res = run_case(run)
    i = res.model.topology.cylinders.index("bucket_cyl")
    lmin = run.machine.cylinders["bucket_cyl"].length_min
    lengths = res.histories.q[:, i]
    assert lengths.min() < lmin  # it reached the end ...
    assert lengths.min() > lmin - 5e-3  # ... and the end stop held it
    assert any("end stop bucket_cyl retracted" in m for m in res.peaks.mechanism)
