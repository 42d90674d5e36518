"""[H]'s cases as shipped runs (configs/runs/backhoe_case*.yaml, docs/backhoe.md "The cases of
[H]"), each against a number that does not come from the run itself:

- every case run and operator validates with `loadcalc validate --strict`;
- case 1 (servos of [H] Table 1 leading the tip along a horizontal cut): the steady deviation
  the digging force causes (the run with the force minus the run without it, held at rest at
  the end of the cut) equals J·(K + K_g)⁻¹·Jᵀ·ΔF at the path's end, J = ∂tip/∂L from
  loadcalc.analysis.chain ([H] eq 10 and the chain rule), K the servos', K_g gravity's stiffness
  (kinematics.gravity_stiffness), within 2 %, at 2 % of the shipped force (0.8 t, ~2 cm):
  what remains is the load's own geometric stiffness, linear in ΔF (0.7 % here, 3 % at 4 t,
  26 % at the shipped 40 t). Without K_g the bare J·K⁻¹·Jᵀ·ΔF is 6 % off (Table 1's bucket
  spring is only 14 × gravity's stiffness on it there), which the test also asserts. At the
  shipped 40 t the deviation is no longer linear; it equals the nonlinear static equilibrium of
  the servos against gravity and the force (Newton on the assembled linkage) within 1 mm;
- case 3 with the servos: after the step release the complex modal coordinates (left
  eigenvectors of the linearised M·x'' + C·x' + (K + K_g)·x = 0, M and K + K_g from
  kinematics.clamped_modes with the servos' K, C their damping) of modes 1 and 2 ring at the
  damped frequencies and decay at the rates of the linearisation, within 2 %; the undamped
  clamped mode 1 is 4 % lower (non-proportional damping: the bucket's c/K is 0.1 s), which
  the test can tell apart;
- case 3 with every valve closed: the make-up valves' linear law bounds every chamber's
  pressure from below by p_tank − q/k_mu, q the largest flow its expansion draws (A·v), and
  the port reliefs' from above; the make-up valves are in play (four of six chambers fall to
  tank pressure); the oil they let in less what the reliefs let out is what the chambers
  gained, A·ΔL + ∫(V/β)·dp (to 1 %); that oil moves the linkage's rest (> 5 cm, [H]: "the
  equilibrium positions of the cylinder pistons change"), and the ringing about it has the
  clamped linkage's mode 1 frequency at that rest (2 %).
"""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from loadcalc.analysis import assembly, stiffness
from loadcalc.analysis import chain as hchain
from loadcalc.analysis.tool_motion import tool_pose
from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.numeric.model import NumericModel
from loadcalc.physics.hydraulics.chamber import piston_area, rod_side_area
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.load_arrays import prescribed_arrays
from tests.conftest import ROOT

runner = CliRunner()
RUNS = ROOT / "configs" / "runs"
OPERATORS = ROOT / "configs" / "operators"
CASE1 = RUNS / "backhoe_case1_dig.yaml"
CASE3_SERVO = RUNS / "backhoe_case3_servo.yaml"
CASE3_CLOSED = RUNS / "backhoe_case3_hydraulic.yaml"
SHIPPED = sorted(RUNS.glob("backhoe_case*.yaml")) + sorted(OPERATORS.glob("backhoe_case*.yaml"))
RELEASE = 5.001  # [s] the shipped case 3 load is gone (configs/runs/backhoe_case3_*.yaml)
_models: dict[tuple, NumericModel] = {}


def _run(path, overrides=()):
    """A shipped run with overrides; the case runs share one model (the same load point)."""
    run = load_run(path, tuple(overrides)).run
    key = run.load_points()
    if key not in _models:
        _models[key] = NumericModel(run.machine, loads=key)
    return run, run_case(run, _models[key])


def _scaled(run, factor: float) -> tuple[str, ...]:
    """Overrides scaling every prescribed force of ``run`` by ``factor``."""
    out = []
    for name, load in run.loads.items():
        for comp in ("fx", "fy"):
            if getattr(load, comp) is not None:
                values = ", ".join(repr(float(factor * v)) for v in load.table(comp))
                out.append(f"loads.{name}.{comp}=[{values}]")
    return tuple(out)


def _steady_error(res, window: float = 1.0) -> np.ndarray:
    """Mean tracking error (tool.ex, tool.ey) over the run's last ``window`` s [m]."""
    t = res.histories.t
    last = t > t[-1] - window
    return np.array([res.channels.column(c)[last].mean() for c in ("tool.ex", "tool.ey")])


def _path_end(res):
    """The servos' reference lengths at the end of the path, the assembled pose there."""
    servo, model = res.arrays.servo, res.model
    l_end = servo.length[np.arange(model.n_ind), servo.n - 1]
    return l_end, assembly.assemble_path(model, l_end[None, :], q_start=res.histories.q[-1])[0]


def test_every_case_run_and_operator_validates_strictly():
    assert len(SHIPPED) == 11, SHIPPED  # seven runs (two in water, one swinging), 4 operators
    for path in SHIPPED:
        result = runner.invoke(app, ["validate", "--strict", str(path)])
        assert result.exit_code == 0, (path, result.output)
        assert result.output.strip().endswith("ok"), (path, result.output)


def test_case1_steady_deviation_is_j_kinv_jt_df():
    base = load_run(CASE1).run
    factor = 0.02
    run, loaded = _run(CASE1, _scaled(base, factor))
    _, unloaded = _run(CASE1, _scaled(base, 0.0))
    due = _steady_error(loaded) - _steady_error(unloaded)
    model = loaded.model
    _, q_end = _path_end(loaded)
    chain = hchain.build_chain(run.machine)
    jac = hchain.tip_jacobian_lengths(chain, hchain.engine_joint_angles(chain, model, q_end))[:2]
    k = np.diag([run.operator.servo.cylinders[c].stiffness for c in model.topology.cylinders])
    df = np.array([factor * base.loads["tip_force"].fx[-1], 0.0])
    bare = jac @ np.linalg.solve(k, jac.T @ df)
    with_gravity = jac @ np.linalg.solve(k + stiffness.gravity_stiffness(model, q_end), jac.T @ df)
    assert np.linalg.norm(due) > 0.015  # a deviation the test can see (2 cm)
    assert np.linalg.norm(due - with_gravity) < 0.02 * np.linalg.norm(with_gravity)
    assert 0.03 < np.linalg.norm(due - bare) / np.linalg.norm(bare) < 0.10


def _cases_tool():
    """tools/backhoe_cases.py, which makes the numbers of docs/backhoe.md: its servo statics
    (Newton on the lengths over assembled poses) and its damped linearised modes, both
    independent of the integrator."""
    import importlib.util
    import sys

    if "backhoe_cases" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "backhoe_cases", ROOT / "tools" / "backhoe_cases.py"
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules["backhoe_cases"] = module  # its dataclasses look their module up there
        spec.loader.exec_module(module)
    return sys.modules["backhoe_cases"]


def _static_servo_pose(model, k, l_ref, f0, ext, q_guess):
    return _cases_tool().static_servo_pose(model, k, l_ref, f0, ext, q_guess)


def test_case1_at_40_t_is_the_nonlinear_static_equilibrium_of_the_servos():
    run, res = _run(CASE1)
    model = res.model
    l_end, q_end = _path_end(res)
    k = np.array([run.operator.servo.cylinders[c].stiffness for c in model.topology.cylinders])
    ext = np.zeros(model.n_ext)
    ext = model.k.prescribed_loads(
        res.histories.t[-1], q_end, prescribed_arrays(model, run.loads), ext
    )
    q_static = _static_servo_pose(model, k, l_end, res.arrays.servo.f0, ext, q_end)
    static = tool_pose(model, q_static)[0] - tool_pose(model, q_end)[0]
    steady = _steady_error(res)
    assert np.max(np.abs(steady - static)) < 1e-3
    assert np.linalg.norm(steady) > 1.0  # 40 t on Table 1's springs: a metre off the path
    jac = stiffness.tip_per_length(model, q_end)
    slot = model.load_names.index("Fx_tip_force") - 1 - model.n_ind
    linear = jac @ np.linalg.solve(np.diag(k), jac.T @ ext[slot : slot + 2])
    assert np.linalg.norm(steady - linear) > 0.1 * np.linalg.norm(steady)  # not linear at 40 t


def _damped_modes(mass, stiffness, damping):
    """Eigenvalues (upper half plane, by frequency) and left eigenvectors of the state matrix
    of M·x'' + C·x' + K·x = 0 (tools/backhoe_cases.damped_modes)."""
    lam, _, left = _cases_tool().damped_modes(mass, stiffness, damping)
    return lam, left


def test_case3_servo_rings_at_the_damped_linearised_modes():
    run, res = _run(CASE3_SERVO)
    th, model = res.histories, res.model
    n = model.n_ind
    names = model.topology.cylinders
    k = np.array([run.operator.servo.cylinders[c].stiffness for c in names])
    c = np.diag([run.operator.servo.cylinders[c].damping for c in names])
    modes = stiffness.clamped_modes(model, th.q[0], stiffness=k)  # the servos hold q₀ at rest
    lam, left = _damped_modes(modes.mass, modes.stiffness, c)
    after = th.t >= RELEASE
    state = np.hstack([th.q[:, :n] - th.q[0, :n], th.u[:, :n]])[after]
    for mode in (0, 1):
        eta = state @ left[mode]
        use = np.abs(eta) > 1e-3 * np.abs(eta).max()
        t = th.t[after][use]
        freq = np.polyfit(t, np.unwrap(np.angle(eta[use])), 1)[0] / (2.0 * np.pi)
        decay = -np.polyfit(t, np.log(np.abs(eta[use])), 1)[0]
        assert freq == pytest.approx(lam[mode].imag / (2.0 * np.pi), rel=0.02)
        assert decay == pytest.approx(-lam[mode].real, rel=0.02)
        if mode == 0:
            assert abs(freq / modes.frequency_hz[0] - 1.0) > 0.03  # damping moves it
    assert np.abs(th.tool_pos[after, 0] - th.tool_pos[0, 0]).max() > 1.0  # 40 t: it rings


def test_case3_closed_valves_make_up_valves_bound_and_refill_the_chambers():
    run, res = _run(CASE3_CLOSED)
    th, model, machine = res.histories, res.model, run.machine
    hyd = machine.hydraulics
    by_cylinder = {f.cylinder: f for f in hyd.functions.values()}
    p_t = hyd.tank_pressure
    at_tank = 0
    for i, name in enumerate(model.topology.cylinders):
        cyl, f = machine.cylinders[name], by_cylinder[name]
        a_p = piston_area(cyl.bore) * cyl.count
        a_r = rod_side_area(cyl.bore, cyl.rod_diameter) * cyl.count
        length, v = th.q[:, i], th.u[:, i]
        stroke, full = length - cyl.length_min, cyl.length_max - cyl.length_min
        for p, area, volume, expanding, sign in (
            (th.pressure_piston[:, i], a_p, a_p * stroke + f.dead_volume_piston, v, 1.0),
            (th.pressure_rod[:, i], a_r, a_r * (full - stroke) + f.dead_volume_rod, -v, -1.0),
        ):
            draw = np.max(np.maximum(area * expanding, 0.0))  # the flow its expansion draws
            push = np.max(np.maximum(-area * expanding, 0.0))
            assert p.min() >= p_t - 1.05 * draw / f.makeup_conductance - 1.0, (name, sign)
            assert p.max() <= f.port_relief_pressure + 1.05 * push / f.relief_conductance + 1.0
            at_tank += int(p.min() < p_t)
            makeup = np.trapezoid(f.makeup_conductance * np.maximum(p_t - p, 0.0), th.t)
            relief = np.trapezoid(
                f.relief_conductance * np.maximum(p - f.port_relief_pressure, 0.0), th.t
            )
            gained = (
                sign * area * (length[-1] - length[0])
                + np.sum(0.5 * (volume[1:] + volume[:-1]) * np.diff(p)) / hyd.bulk_modulus
            )
            assert makeup - relief == pytest.approx(gained, rel=0.01, abs=5e-5), (name, sign)
    assert at_tank >= 4  # cavitation: the make-up valves are in play
    rest = th.tool_pos[th.t > th.t[-1] - 1.0, 0].mean(axis=0) - th.tool_pos[0, 0]
    assert np.linalg.norm(rest) > 0.05  # the oil let in moved the rest
    modes = stiffness.clamped_modes(model, th.q[-1])
    eta = modes.vectors[:, 0] @ modes.mass @ th.u[:, : model.n_ind].T
    ring = (th.t > RELEASE + 1.5) & (th.t < RELEASE + 6.0)
    s = np.sign(eta[ring])
    i = np.flatnonzero(s[:-1] * s[1:] < 0)
    t, y = th.t[ring], eta[ring]
    tz = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    assert (len(tz) - 1) / (2.0 * (tz[-1] - tz[0])) == pytest.approx(
        modes.frequency_hz[0], rel=0.02
    )
