"""The [W] Table 1 dig cycle of the shipped Powerllel loader: phase order and triggers, static
balance while crowding, the lift-pressure jump at Phase 2, the payload at the volume limit,
the operator's speed-band law, Newton–Euler closure with the payload, the written /soil group,
determinism and clear errors for incomplete dig runs."""

from __future__ import annotations

import math
import subprocess
import sys

import h5py
import numpy as np
import pytest

from loadcalc.config.loader import load_run
from loadcalc.numeric.kernel_args import Case
from loadcalc.physics.hydraulics.chamber import piston_area
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.initial import holding_forces
from tests.conftest import MACHINES, ROOT, numeric_model

RUN = ROOT / "configs" / "runs" / "dig_table1.yaml"


@pytest.fixture(scope="module")
def dig():
    loaded = load_run(RUN)
    return loaded.run, run_case(loaded.run, numeric_model("powerllel"))


def _phase_samples(result, code):
    return result.histories.soil.values["phase"] == code


def test_phases_run_in_order_and_each_trigger_holds(dig):
    run, res = dig
    soil, t = res.histories.soil, res.histories.t
    tr = soil.transitions
    assert [(x.from_phase, x.to_phase) for x in tr] == [(1, 2), (2, 3), (3, 4)]
    assert soil.end_reason == "settled"
    assert t[-1] == pytest.approx(tr[-1].time + run.dig.settle_time, abs=run.output_interval)
    phase = soil.values["phase"]
    assert np.all(np.diff(phase) >= 0)  # never back to an earlier phase
    # the 1 → 2 trigger: at the last crowding sample one criterion is (just) reached
    i = np.flatnonzero(phase == 1)[-1]
    speed, engaged = soil.values["vehicle_speed"][i], soil.values["engaged_length"][i]
    floor = run.machine.tool.bucket.floor_length
    if tr[0].reason == "critical_speed":
        assert speed == pytest.approx(run.dig.critical_speed, abs=0.01) and engaged < floor
    else:
        assert tr[0].reason == "critical_engagement"
        assert engaged == pytest.approx(floor, abs=0.01) and speed > run.dig.critical_speed
    # F_V vanishes in Phase 1 and not in Phase 2 ([W] 30 vs 36)
    assert np.all(soil.values["f_v"][phase == 1] == 0.0)
    assert np.all(soil.values["f_v"][(phase == 2) & (soil.values["depth"] > 0.05)] > 0.0)


def test_crowding_is_a_static_balance(dig):
    """Levers closed while crowding: the cylinder forces of the dynamic run equal the
    virtual-work holding forces against gravity and the soil loads at each pose (0.1 %: the
    soil load grows slowly against the stiff oil columns)."""
    run, res = dig
    th, model = res.histories, res.model
    n = model.n_ind
    t1 = th.soil.transitions[0].time
    for t in (0.5 * t1, 0.75 * t1, 0.95 * t1):
        i = np.searchsorted(th.t, t)
        assert th.soil.values["f_h"][i] > 1e4  # in the pile
        held = holding_forces(model, th.q[i], th.loads[i, 1 + n :])
        assert th.force[i] == pytest.approx(held, rel=1e-3)


def test_lift_pressure_jumps_when_filling_begins():
    """[W] Fig. 12(b): at Phase 2 the pile's support vanishes and F_V presses the floor. With
    the filling levers held closed (so only the soil load changes), the lift pressure jumps by
    the static amount — holding forces with the Phase 2 instead of the Phase 1 loads at the
    transition pose — and then follows the static balance: the mean lift force over the next
    0.3 s equals the mean of the virtual-work holding forces at those samples within 2 %
    (the oil column rings about it)."""
    held = (
        "operator.dig.filling.lift.throw=[0, 0, 0, 0, 0]",
        "operator.dig.filling.tilt.throw=[0, 0, 0, 0, 0, 0, 0, 0, 0]",
        "operator.dig.band_gain.lift=0",
        "operator.dig.band_gain.tilt=0",
        "duration=1.6",
    )
    run = load_run(RUN, held).run
    res = run_case(run, numeric_model("powerllel"))
    th, model = res.histories, res.model
    n = model.n_ind
    t1 = th.soil.transitions[0].time
    lift = list(model.topology.cylinders).index(run.machine.tool.lift_cylinder)
    cyl = run.machine.cylinders[run.machine.tool.lift_cylinder]
    area = piston_area(cyl.bore) * cyl.count
    i0 = np.flatnonzero(_phase_samples(res, 1))[-1]
    f1 = holding_forces(model, th.q[i0], th.loads[i0, 1 + n :])
    f2 = holding_forces(model, th.q[i0], th.loads[i0 + 1, 1 + n :])
    assert (f2 - f1)[lift] / area > 1e6  # a jump of more than 1 MPa
    window = np.flatnonzero((th.t > t1) & (th.t <= t1 + 0.3))
    static = np.array([holding_forces(model, th.q[i], th.loads[i, 1 + n :]) for i in window])
    assert th.force[window, lift].mean() == pytest.approx(static[:, lift].mean(), rel=0.02)
    before = th.pressure_piston[(th.t > t1 - 0.05) & (th.t < t1), lift].mean()
    after = th.pressure_piston[window, lift].mean()
    assert after - before > 0.8 * (f2 - f1)[lift] / area


def test_payload_at_the_volume_limit(dig):
    """Filling ends at the heaped capacity (an event, located by the integrator): once the last
    wedge has joined (over wedge_transfer_time, continuously from the filling payload), the
    payload is γ × capacity and stays so."""
    run, res = dig
    soil, t = res.histories.soil, res.histories.t
    assert soil.transitions[1].reason == "volume_limit"
    t3 = soil.transitions[1].time
    expected = run.soil.density * run.machine.tool.bucket.heaped_capacity
    full = soil.payload_mass[t > t3 + run.dig.wedge_transfer_time]
    assert full == pytest.approx(np.full(full.size, expected), rel=1e-6)
    filling = soil.payload_mass[_phase_samples(res, 2)]
    assert filling[0] < 0.05 * expected and np.all(filling < expected)
    first = soil.payload_mass[np.flatnonzero(t > t3)[0]]
    step = expected / run.dig.wedge_transfer_time * run.output_interval
    assert first - filling[-1] < 2 * step + 1e-9  # no jump: the transfer is gradual


def test_operator_follows_the_template_within_the_speed_band(dig):
    """Recompute the Phase 2 lever throws from the operator file and the recorded forward
    speed: template(t − t₂) + gain·e, e = V_lo − V below the band, V_hi − V above, clipped;
    the tilt throw's sign flipped where tilt retraction rolls back (not on this machine: its
    extension rolls back, as in [W], and its throws are the template's own). The speed
    never exceeds the band's top (the operator eases off) and is inside the band for at least
    90 % of filling."""
    run, res = dig
    th, ops = res.histories, run.operator.dig
    t2 = th.soil.transitions[0].time
    mask = _phase_samples(res, 2)
    v = th.soil.values["vehicle_speed"][mask]
    lo, hi = ops.speed_band
    assert np.all(v <= hi) and np.mean(v >= lo) >= 0.9
    err = np.where(v < lo, lo - v, np.where(v > hi, hi - v, 0.0))
    cyls = list(res.model.topology.cylinders)
    for fname, f in run.machine.hydraulics.functions.items():
        retract = run.machine.tool.tilt_rollback == "retract"
        sign = -1.0 if f.cylinder == run.machine.tool.tilt_cylinder and retract else 1.0
        lever = ops.filling[fname]
        template = np.interp(th.t[mask] - t2, lever.time, lever.throw)
        # more or less throw in the template's direction, never reversed
        expected = sign * np.clip(template + ops.band_gain[fname] * err, 0.0, 1.0)
        assert th.throw[mask, cyls.index(f.cylinder)] == pytest.approx(expected, abs=1e-12)


def test_every_sample_satisfies_newton_euler_with_the_payload(dig):
    """The accelerations come from Kane's equations with the payload merged into the bucket
    (parallel-axis theorem); the reactions from Newton–Euler on the bare bucket loaded by the
    payload's weight and inertial force. They agree to round-off."""
    run, res = dig
    reac = res.histories.reactions
    assert np.max(reac.residual / reac.scale) < 1e-10
    # the payload channel is −m·(a + g) with a the payload centre's acceleration, here by
    # finite differences of its sampled position (independent of the kinematics code)
    names = list(res.model.load_names)
    th = res.histories
    dt = run.output_interval
    i = np.flatnonzero(th.soil.values["phase"] >= 3)[3:-3]
    p = th.tool_pos[:, 1, :]
    acc = (-p[i + 2] + 16 * p[i + 1] - 30 * p[i] + 16 * p[i - 1] - p[i - 2]) / (12 * dt**2)
    mass = th.soil.payload_mass[i]
    fx = th.loads[i, names.index("Fx_payload")]
    fy = th.loads[i, names.index("Fy_payload")]
    scale = max(np.max(np.abs(fx)), np.max(np.abs(fy)))
    # fourth-order differences resolve the ringing after the roll-back-stop impact (~70 Hz)
    # to ≈ (ω·Δt)⁴/90 < 1 %; they fail only across the contact instants, where the stop's
    # damper makes the acceleration jump (the impact's first 25 ms: 95th percentile)
    assert np.percentile(np.abs(fx + mass * acc[:, 0]), 95) < 0.005 * scale
    assert np.percentile(np.abs(fy + mass * (acc[:, 1] + 9.81)), 95) < 0.005 * scale
    assert np.median(np.abs(fy + mass * (acc[:, 1] + 9.81))) < 1e-3 * scale


def test_payload_merge_equals_a_point_load_statically():
    """Holding forces with the payload merged into the bucket's mass properties equal those
    with its weight applied as a load at the payload centre."""
    model = numeric_model("powerllel")
    run = load_run(RUN).run
    from loadcalc.simulation.dig_arrays import dig_arrays

    arr = dig_arrays(model, run)
    q = model.assemble([1.9, 1.5])  # inside both strokes
    mass = 3000.0
    prm = model.k.payload_parameters(model.prm, mass, arr.digi, arr.digf)
    _, x = model.k.dependent_speeds(q, np.zeros(model.n_ind), model.prm)
    _, _, b = model.k.mass_forcing(q, np.zeros(q.size), x.ravel(), prm)
    names = list(model.load_names)
    cyl = [names.index(f"F_{c}") for c in model.topology.cylinders]
    merged = np.linalg.solve(b[: model.n_ind, cyl], -b[: model.n_ind, 0] * 9.81)
    ext = np.zeros(len(names) - 1 - model.n_ind)
    ext[names.index("Fy_payload") - 1 - model.n_ind] = -mass * 9.81
    assert merged == pytest.approx(holding_forces(model, q, ext), rel=1e-10)


def test_written_soil_group(tmp_path):
    out = tmp_path / "dig"
    proc = subprocess.run(
        [sys.executable, "-m", "loadcalc", "run", str(RUN), "-o", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    assert "dig phases" in proc.stdout and "volume_limit" in proc.stdout
    with h5py.File(out / "results.h5", "r") as f:
        soil = f["soil"]
        names = list(soil["phase"].attrs["names"])
        assert names[1:4] == ["crowding", "filling", "rollback"]
        phase = soil["phase"][()]
        assert set(np.unique(phase)) == {1, 2, 3, 4}
        assert np.all(soil["f_v"][()][phase == 1] == 0.0)
        for name in ("f_v", "f_h", "moment", "wedge_force", "beta", "rake", "depth"):
            assert soil[name].attrs["units"]
        rimpull, speed = soil["rimpull"][()], soil["vehicle_speed"][()]
        assert rimpull.max() <= soil.attrs["rimpull_max"]
        # H of (35) is the horizontal resistance of the force the soil puts on the bucket,
        # which the pin loads see as Fx_edge: the rimpull carries −Fx_edge exactly
        np.testing.assert_allclose(rimpull, -soil["force_x"][()], rtol=1e-12, atol=1e-6)
        v_gear, v_top = 2.0, 0.5
        free = (speed > 0) & ((phase == 1) | ((phase == 2) & (speed < v_top)))
        # (33): V = V_gear1·(1 − rimpull/rimpull_max) while the vehicle moves freely …
        expected = v_gear * (1 - rimpull / soil.attrs["rimpull_max"])
        assert speed[free] == pytest.approx(expected[free], abs=1e-9)
        # … and filling is held at most at the speed band's top, below what (33) would give
        held = (phase == 2) & ~free
        assert np.all(speed[held] == v_top) and np.all(expected[held] >= v_top - 1e-9)
        np.testing.assert_array_equal(f["loads/Fx_edge"][()], soil["force_x"][()])
        np.testing.assert_array_equal(f["loads/Mz_tool"][()], soil["moment"][()])
        tr = soil["transitions"][()]
        assert [r.decode() for r in tr["reason"]][0] in ("critical_speed", "critical_engagement")
        assert np.all(np.diff(tr["time"]) > 0)
        # the vehicle position is the integral of its speed
        t = f["time"][()]
        travel = np.concatenate(
            [
                [0.0],
                np.cumsum(
                    np.diff(t) * 0.5 * (soil["vehicle_speed"][1:] + soil["vehicle_speed"][:-1])
                ),
            ]
        )
        assert soil["position"][()] == pytest.approx(travel, abs=2e-3)
        peaks = [c.decode() for c in f["peaks"]["channel"]]
        assert "soil.f_h" in peaks and "soil.f_v" in peaks


def test_same_inputs_same_results(dig):
    run, res = dig
    again = run_case(run, numeric_model("powerllel"))
    np.testing.assert_array_equal(again.peaks.value, res.peaks.value)
    np.testing.assert_array_equal(
        again.histories.soil.payload_mass, res.histories.soil.payload_mass
    )


@pytest.mark.parametrize(
    "change, field",
    [
        ({"soil": None}, "soil"),
        ({"dig": None}, "dig"),
        ({"operator": "../operators/bucket_cycle.yaml"}, "dig"),
    ],
)
def test_incomplete_dig_runs_are_clear_errors(tmp_path, change, field):
    import yaml

    doc = yaml.safe_load(RUN.read_text())
    for key, value in change.items():
        if value is None:
            doc.pop(key)
        else:
            doc[key] = value
    for key in ("machine", "operator", "soil"):
        if key in doc:
            doc[key] = str((RUN.parent / doc[key]).resolve())
    path = tmp_path / "run.yaml"
    path.write_text(yaml.safe_dump(doc))
    proc = subprocess.run(
        [sys.executable, "-m", "loadcalc", "run", str(path), "-o", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 2
    lines = [x for x in proc.stderr.strip().splitlines() if x]
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert f": {field}:" in lines[0] or f" {field}:" in lines[0]
    assert not (tmp_path / "o" / "results.h5").exists()


def test_rake_stays_in_the_wedge_table(dig):
    """The rake the cycle passes through while cutting stays above θ − δ, where the wedge
    minimum is interior, so no clipping reading is needed for this run."""
    run, res = dig
    soil = res.histories.soil
    cutting = (soil.values["phase"] <= 2) & (soil.values["depth"] > 0)
    theta, delta = math.radians(run.soil.repose_deg), math.radians(run.soil.delta_deg)
    assert soil.values["rake"][cutting].min() > theta - delta


LIBRARY_RUNS = sorted(p.name for p in (ROOT / "configs" / "runs").glob("dig_*.yaml"))


@pytest.mark.parametrize("name", LIBRARY_RUNS)
def test_shipped_dig_runs_follow_their_triggers(name):
    """Every shipped dig run (both loaders) passes crowding → filling → rollback → settle; the
    wedge's contact length never exceeds the bucket floor and the payload never decreases from
    filling on, most of it arriving while filling when the bucket fills to its limit; it reaches
    the bucket in full after the wedge transfer; the 1 → 2
    trigger it reports is the criterion that holds at the last crowding sample (the speed has
    fallen to V_crit with the engagement short of L_T,crit, or the reverse)."""
    run = load_run(ROOT / "configs" / "runs" / name).run
    key = run.machine.name.removesuffix("_loader")  # a machine variant builds its own model
    res = run_case(run, numeric_model(key) if key in MACHINES else None)
    soil = res.histories.soil
    assert [(x.from_phase, x.to_phase) for x in soil.transitions] == [(1, 2), (2, 3), (3, 4)]
    i = np.flatnonzero(soil.values["phase"] == 1)[-1]
    speed, engaged = soil.values["vehicle_speed"][i], soil.values["engaged_length"][i]
    floor, v_crit = run.machine.tool.bucket.floor_length, run.dig.critical_speed
    if soil.transitions[0].reason == "critical_speed":
        assert speed == pytest.approx(v_crit, abs=0.02) and engaged < floor
    else:
        assert engaged == pytest.approx(floor, abs=0.01) and speed > v_crit
    assert res.histories.reactions.residual.max() < 1e-8 * res.histories.reactions.scale.max()
    # the wedge never reaches past the bucket floor, and the payload never falls (beyond the
    # integrator's interpolation between steps, rtol 1e-6 of the state)
    assert np.all(soil.values["contact_length"] <= floor * (1.0 + 1e-12))
    mass = soil.payload_mass[soil.values["phase"] >= 2]
    assert np.all(np.diff(mass) >= -1e-5 * mass.max())
    # a bucket filled to its limit accumulated it while filling: the last wedge brings at most
    # a third (filling that stops early, on the rake limit, leaves mostly the wedge)
    if soil.transitions[1].reason in ("volume_limit", "mass_limit"):
        filled = soil.payload_mass[np.flatnonzero(soil.values["phase"] == 2)[-1]]
        assert filled >= 2.0 / 3.0 * soil.payload_mass[-1]
    # the last wedge joins the payload linearly over wedge_transfer_time after filling
    t, mass = res.histories.t, soil.payload_mass
    t3 = soil.transitions[1].time
    late = t > t3 + run.dig.wedge_transfer_time + 0.01
    if late.any():
        assert np.ptp(mass[late]) < 1e-9 * mass[late].max()
        ramp = (t > t3 + 0.05) & (t < t3 + run.dig.wedge_transfer_time - 0.05)
        assert np.all(np.diff(mass[ramp]) > 0)


def test_dig_right_hand_side_without_numba_matches(dig):
    """The generated dig right-hand side run as plain Python (the model compiled without numba)
    gives the compiled derivatives, soil loads and payload included, in every phase."""
    from loadcalc.numeric.model import NumericModel
    from loadcalc.simulation.arrays import circuit_arrays
    from loadcalc.simulation.dig_arrays import dig_arrays

    run, res = dig
    jit = res.model
    py = NumericModel(run.machine, jit=False)
    arrays = circuit_arrays(run.machine, run.operator)
    dig_a = dig_arrays(jit, run)
    sol = res.solution
    n = jit.n_ind
    for phase in (1, 2, 3):
        i = np.flatnonzero(sol.phase == phase)[len(np.flatnonzero(sol.phase == phase)) // 2]
        cur = dig_a.phase(phase, sol.phase_start[i], sol.wedge_end[i], sol.t_end[i])
        y = np.ascontiguousarray(sol.y[i])
        ext = np.zeros(jit.n_ext)
        out = []
        for m in (jit, py):
            qd = m.assemble(y[:n])[n:].copy()
            case = Case(
                m.linkage,
                arrays.circuit,
                dig_a.levers(phase),
                ext,
                cur,
                arrays.loads,
                arrays.servo_args,
                arrays.water,
                arrays.seabed,
                arrays.swing,
            )
            out.append(m.k.case_rhs(sol.t[i], y, qd, case))
        scale = np.abs(out[0]) + 1e-9 * np.max(np.abs(out[0]))
        assert np.all(np.abs(out[0] - out[1]) <= 1e-9 * scale), phase


# [W] Fig. 17 and its text: filling over about 4–7 s, the final rollback over about 7–9 s
W_FILLING, W_ROLLBACK = 3.0, 2.0  # [s]


def test_table1_cycle_beside_w_fig17(dig):
    """The Table 1 cycle has [W]'s shape (docs/dig_cycle.md): filling and rollback last within
    a factor of 3 of [W]'s ≈ 3 s and ≈ 2 s (an illustrative machine, bucket and template: [W]
    publish none of them), tilt extension rolls back so breakout is on the piston side, and
    the tilt piston pressure rises over the final rollback (the last 30 % of it averages more
    than the rest and than filling), as [W] Fig. 17 shows from 7 to 9 s."""
    run, res = dig
    tr = res.histories.soil.transitions
    filling, rollback = tr[1].time - tr[0].time, tr[2].time - tr[1].time
    assert W_FILLING / 3 <= filling <= 3 * W_FILLING
    assert W_ROLLBACK / 3 <= rollback <= 3 * W_ROLLBACK
    assert run.machine.tool.tilt_rollback == "extend"
    p = res.histories.pressure_piston[:, list(res.model.topology.cylinders).index("tilt")]
    rows = np.flatnonzero(_phase_samples(res, 3))
    late, early = rows[int(0.7 * rows.size) :], rows[: int(0.7 * rows.size)]
    assert p[late].mean() > 1.5 * p[early].mean()
    assert p[late].mean() > p[_phase_samples(res, 2)].mean()
