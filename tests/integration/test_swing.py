"""Swing on the dredge's turntable (docs/swing.md) against closed forms and conservation laws:
a lateral load held statically by the motor's pressure difference, the closed lines' torsional
stiffness β·D²·(1/V_A + 1/V_B) in the slew's period, a free turntable's yaw angular momentum
J(q)·ω while the linkage moves, the energy balance that the centrifugal coupling (eq S2) keeps,
and the ground pins carrying the centrifugal force (eq S7)."""

from pathlib import Path

import h5py
import html5lib
import numpy as np
import pandas as pd
import pytest
from scipy.integrate import cumulative_trapezoid
from typer.testing import CliRunner

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.numeric.swing_layout import (
    SO_ACC,
    SO_ANGLE,
    SO_J,
    SO_LOAD,
    SO_PA,
    SO_PB,
    SO_RATE,
    SO_TORQUE,
)
from loadcalc.pipeline.case import run_case

RUN = Path(__file__).parents[2] / "configs" / "runs" / "backhoe_case4_swing.yaml"
runner = CliRunner()
X_TIP = 11.6417  # the tooth tip P3's x at the pose `digging` [m]; the slew axis is at x = 0


def _run(**assignments):
    base = {"output_interval": 0.002, "solver.max_step": 0.002}
    return run_case(load_run(RUN, assignments={**base, **assignments}).run)


def test_a_lateral_load_at_rest_is_held_by_the_lines_pressure_difference():
    """A constant 60 kN to the left at the tip from t = 0: the run starts in static balance,
    D·(p_B − p_A) = F·x_tip (eq S3 at rest), and stays there (the slew within 1e-9 rad)."""
    force = 60000.0
    res = _run(duration=0.5, **{"loads.tip_force": _lateral((0.0,), (force,))})
    sw = res.histories.swing
    d = res.model.machine.swing.motor.displacement
    x_tip = res.histories.tool_pos[0, 0, 0]
    assert x_tip == pytest.approx(X_TIP, abs=1e-3)
    assert sw[0, SO_LOAD] == pytest.approx(force * x_tip, rel=1e-12)
    assert d * (sw[0, SO_PB] - sw[0, SO_PA]) == pytest.approx(force * x_tip, rel=1e-12)
    assert np.max(np.abs(sw[:, SO_ANGLE])) < 1e-9


def _lateral(time, values):
    return {"body": "bucket", "point": "P3", "time": list(time), "lateral": list(values)}


def test_closed_lines_period_is_that_of_the_torsional_stiffness():
    """Friction off, the lines at 10 MPa (no make-up), a 0.2 s lateral pulse: the slew rings
    at ω_n = √(K/J), K = β·D²·(1/V_A + 1/V_B) (eq S6, the cylinders' β·A²/V with D for A) and
    J(q) the yaw inertia (eq S1), to 2e-3 (the half-periods between 2 ms samples, read by
    linear interpolation at the rate's zero crossings, over 6 cycles)."""
    res = _run(
        duration=8.0,
        initial_rod_pressure=1.0e7,
        **{
            "machine.swing.motor.friction": {},
            "loads.tip_force": _lateral((0.0, 0.1, 0.2), (0.0, 20000.0, 0.0)),
        },
    )
    th = res.histories
    sw = th.swing
    motor = res.model.machine.swing.motor
    k = motor.stiffness(res.model.machine.hydraulics.bulk_modulus)
    j = sw[-1, SO_J]
    rate, t = sw[:, SO_RATE], th.t
    late = t > 0.5
    s = np.flatnonzero(np.diff(np.sign(rate[late])) != 0)
    tt, rr = t[late], rate[late]
    crossings = tt[s] - rr[s] * (tt[s + 1] - tt[s]) / (rr[s + 1] - rr[s])
    period = 2.0 * np.mean(np.diff(crossings))
    assert len(crossings) > 10
    assert period == pytest.approx(2.0 * np.pi * np.sqrt(j / k), rel=2e-3)
    assert np.min(sw[:, [SO_PA, SO_PB]]) > 1e6  # the lines stayed charged: no make-up flow


def _free_spin():
    """A free turntable (no drive) spun up by a lateral push over 0.5 s, then the boom raised by
    its lever from 0.6 s: the yaw inertia changes while nothing turns the plane."""
    boom = {"time": [0.6, 0.8, 2.6, 2.8], "throw": [0.0, 1.0, 1.0, 0.0]}
    return _run(
        duration=3.5,
        **{
            "machine.swing.motor": None,
            "operator.levers": {"boom": boom},
            "loads.tip_force": _lateral((0.0, 0.05, 0.45, 0.5), (0.0, 4.0e5, 4.0e5, 0.0)),
        },
    )


@pytest.fixture(scope="module")
def free_spin():
    return _free_spin()


def test_a_free_turntable_keeps_its_yaw_angular_momentum(free_spin):
    """After the push, J(q)·ω is constant (eq S3 with no torque) to 2e-5 (the integrator's
    tolerance on ω ≈ 0.22 rad/s, 1e-6 rad/s absolute, over 1,500 steps) while the boom's rise
    changes J by several per cent: the slew's rate follows the yaw inertia (the skater's
    pirouette), J' = ∂J/∂q·u consistent with J."""
    sw = free_spin.histories.swing
    t = free_spin.histories.t
    after = t >= 0.52
    h = sw[after, SO_J] * sw[after, SO_RATE]
    assert np.ptp(sw[after, SO_J]) / sw[after, SO_J][0] > 0.03
    assert np.ptp(sw[after, SO_RATE]) / abs(sw[after, SO_RATE][0]) > 0.03
    assert np.ptp(h) / abs(h[0]) < 2e-5


def test_energy_balance_on_the_slewing_turntable_holds_the_centrifugal_coupling(free_spin):
    """T_plane + ½·J·ω² + V changes by the cylinders' work ∫Σ F·L' and the push's ∫T·ω: the
    centrifugal generalised force ½·ω²·∂J/∂q (eq S2) is the exchange between the slew's and
    the plane's kinetic energy, ∫½·ω²·J' dt; the balance closes to 1 % of that exchange (the
    trapezoid rule over 2 ms samples)."""
    res = free_spin
    th = res.histories
    sw = th.swing
    mass, inertia = body_mass_properties(res.model)
    n = res.model.n_cyl
    t_plane = 0.5 * np.sum(mass * np.sum(th.cm_vel**2, axis=2) + inertia * th.omega**2, axis=1)
    g = res.model.machine.gravity
    energy = t_plane + 0.5 * sw[:, SO_J] * sw[:, SO_RATE] ** 2 + g * th.cm_pos[:, :, 1] @ mass
    power = np.sum(th.loads[:, 1 : 1 + n] * th.u[:, :n], axis=1) + sw[:, SO_LOAD] * sw[:, SO_RATE]
    work = cumulative_trapezoid(power, th.t, initial=0.0)
    jdot = np.gradient(sw[:, SO_J], th.t)
    exchange = cumulative_trapezoid(0.5 * sw[:, SO_RATE] ** 2 * jdot, th.t, initial=0.0)
    residual = energy - energy[0] - work
    assert np.max(np.abs(exchange)) > 1e3  # [J]: the coupling is not negligible here
    assert np.max(np.abs(residual)) < 0.01 * np.max(np.abs(exchange))


def test_the_ground_pins_carry_the_centrifugal_force(free_spin):
    """Summed over the bodies, the pins to ground carry Σ m·(a_rel − ω²·(x − x_s)·x̂) in x
    (eq S7): a_rel from the sampled relative velocities by central differences, where the
    boom's valve is steady (1.0–2.5 s: their error there, largest where the relief cracks, below
    5e-3 of the centrifugal force), so
    the planar reactions see the turntable's centripetal acceleration."""
    res = free_spin
    th, model = res.histories, res.model
    mass, _ = body_mass_properties(model)
    w = th.swing[:, SO_RATE]
    a_rel = np.gradient(th.cm_vel[:, :, 0], th.t, axis=0)
    centrifugal = w**2 * ((th.cm_pos[:, :, 0] - model.machine.swing.axis_x) @ mass)
    need = a_rel @ mass - centrifugal
    ground = np.zeros_like(need)
    for k, j in enumerate(model.topology.joints):
        if j.by == "ground":
            ground += th.reactions.force[:, k, 0]
        elif j.on == "ground":
            ground -= th.reactions.force[:, k, 0]
    inner = (th.t > 1.0) & (th.t < 2.5)
    assert np.max(centrifugal) > 2e4  # [N]
    np.testing.assert_allclose(ground[inner], need[inner], atol=5e-3 * np.max(centrifugal))


def test_the_slew_ring_carries_the_motor_torque_and_the_pins_the_lateral_load():
    """[H] case 4 as shipped: across the plane, the loads of every body about the slew axis
    (what the pins at J1, J7 pass to the linkage, eq S9, moved from J1 to the axis) are the
    motor's torque less the upper works' own J_0·ω' (eq S3, the kernel's path), to 1e-6; while
    the 98.1 kN lateral load is held, the lateral force through each chain joint is the load
    and the stick's root J2 bends out of the plane by M_x ≈ F·(y_tip − y_J2) (the tip 11.3 m
    below J2), both to 5 %: the slew still rings after the ramp, and the bodies' lateral
    inertia swings the joints' share by ±4 %."""
    res = run_case(load_run(RUN).run)
    th, machine = res.histories, res.model.machine
    sw, lat = th.swing, th.lateral
    x_j1 = machine.ground.points["J1"][0]
    about_axis = lat["J1"][:, 2] + (x_j1 - machine.swing.axis_x) * lat["J1"][:, 0]
    expected = sw[:, SO_TORQUE] - machine.swing.upper_inertia * sw[:, SO_ACC]
    assert np.max(np.abs(expected)) > 1e6  # [N·m]
    np.testing.assert_allclose(about_axis, expected, atol=1e-6 * np.max(np.abs(expected)))
    held = (th.t > 4.0) & (th.t < 5.0)
    force = 98100.0
    for joint in ("J1", "J2", "J3"):
        np.testing.assert_allclose(lat[joint][held, 0], -force, rtol=0.05)
    y_j2 = machine.bodies["stick"].points["J2"][1]
    arm = th.tool_pos[held, 0, 1] - y_j2
    np.testing.assert_allclose(lat["J2"][held, 1], force * arm, rtol=0.05)


@pytest.fixture(scope="module")
def case4_dir(tmp_path_factory):
    """[H] case 4 as shipped, run by the CLI."""
    out = tmp_path_factory.mktemp("swing") / "case4"
    res = runner.invoke(app, ["run", str(RUN), "-o", str(out)])
    assert res.exit_code == 0, res.output
    return out


def test_results_h5_and_the_report_carry_the_swing(case4_dir, tmp_path):
    """`run` writes /swing (read with h5py: its quantities, the edge across the plane, each
    chain section with the pins that share it) and the peak table has the swing's rows (read
    with pandas); `report` (parsed as a browser does, html5lib) has a Swing table whose
    values are those of /swing/lateral."""
    out = case4_dir
    with h5py.File(out / "results.h5", "r") as f:
        g = f["swing"]
        assert g.attrs["axis_x"] == 0.0
        assert g["angle"].attrs["units"] == "rad"
        assert g["pressure_b"].attrs["units"] == "Pa"
        assert list(g["lateral"]["J2"].attrs["pins"]) == ["J2", "J9"]
        assert list(g["lateral"]["J3"].attrs["pins"]) == ["J3", "J4", "J11"]
        sections = {j: d[()] for j, d in g["lateral"].items()}
        lateral = g["tool_lateral"][()]
        assert np.max(lateral) == pytest.approx(0.0734, abs=5e-4)
        np.testing.assert_array_equal(g["loads"]["tip_force"][()].max(), 98100.0)
    peaks = pd.read_csv(out / "peaks.csv")
    row = peaks[(peaks.channel == "lateral.J2.mx") & (peaks.kind == "min")].iloc[0]
    assert row["value"] == pytest.approx(sections["J2"][:, 1].min(), rel=1e-8)
    assert "prescribed load tip_force" in row["mechanism"]
    assert {"swing.torque", "tool.lateral", "swing.pressure_b"} <= set(peaks.channel)
    html = tmp_path / "report.html"
    res = runner.invoke(app, ["report", str(out), "-o", str(html)])
    assert res.exit_code == 0, res.output
    root = html5lib.parse(html.read_text(encoding="utf-8"), namespaceHTMLElements=False)
    (table,) = [
        t
        for t in root.iter("table")
        if t.find("caption") is not None
        and "".join(t.find("caption").itertext()).startswith("Loads across the working plane")
    ]
    rows = {
        "".join(tr.findall("td")[0].itertext()): ["".join(td.itertext()) for td in tr.findall("td")]
        for tr in table.find("tbody").findall("tr")
    }
    assert set(rows) == {"J1", "J2", "J3"}
    assert float(rows["J2"][3]) == pytest.approx(np.abs(sections["J2"][:, 1]).max() / 1e3, abs=0.5)


@pytest.mark.parametrize(
    ("sets", "field", "reason"),
    [
        (("machine.swing=null",), "swing", "no swing section"),
        (("machine.bodies.boom.out_of_plane_inertia=null",), "out_of_plane_inertia", "missing"),
        (("swing=false",), "loads.tip_force.lateral", "needs a run that swings"),
        (
            ("machine.bodies.boom.out_of_plane_inertia={xx: 1.0, yy: 1.0}",),
            "out_of_plane_inertia",
            "not a body's",
        ),
    ],
)
def test_a_run_that_cannot_swing_is_refused_in_one_line(sets, field, reason, tmp_path):
    """Exit code 2, one line naming the field and the reason, no traceback, no output."""
    out = tmp_path / "out"
    args = ["run", str(RUN), "-o", str(out)]
    for s in sets:
        args += ["--set", s]
    res = runner.invoke(app, args)
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.splitlines() if field in ln]
    assert lines and reason in lines[0], res.output
    assert "Traceback" not in res.output
    assert not out.exists()


def test_the_stick_free_body_across_the_plane(case4_dir, tmp_path):
    """`export --part stick` (read with pandas): in every case the stick carries at J3 minus
    the J3 section's load (/swing/lateral, read with h5py, at that instant), at J2 the load
    that balances it with the stick's own lateral inertia (the CSV's rows close: Σ F_s =
    m·a_s and the moments about the part origin, to 1e-6 of the largest), and the J2 load is
    the J2 section's less the lateral inertia of the members between the sections (the stick
    cylinder's: within 5 % while the load is held; in the ringing after the release, where
    inertia is all there is, their share is larger)."""
    csv = tmp_path / "stick.csv"
    res = runner.invoke(app, ["export", str(case4_dir), "--part", "stick", "-o", str(csv)])
    assert res.exit_code == 0, res.output
    d = pd.read_csv(csv)
    with h5py.File(case4_dir / "results.h5", "r") as f:
        t = f["time"][()]
        sections = {j: f["swing"]["lateral"][j][()] for j in ("J2", "J3")}
        theta = f["bodies"]["stick"]["angle"][()]
    checked = 0
    for _, rows in d.groupby("load_case"):
        k = int(np.argmin(np.abs(t - rows["time [s]"].iloc[0])))
        j2, j3 = rows[rows.point == "J2"].iloc[0], rows[rows.point == "J3"].iloc[0]
        c, s_ = np.cos(theta[k]), np.sin(theta[k])
        mx, my = sections["J3"][k, 1], sections["J3"][k, 2]
        assert j3["fs [N]"] == pytest.approx(-sections["J3"][k, 0], rel=1e-9)
        assert j3["mx [N*m]"] == pytest.approx(-(c * mx + s_ * my), rel=1e-9, abs=1e-6)
        assert j3["my [N*m]"] == pytest.approx(-(-s_ * mx + c * my), rel=1e-9, abs=1e-6)
        m, a_s = rows["mass [kg]"].iloc[0], rows["as_cm [m/s^2]"].iloc[0]
        fs = rows["fs [N]"].to_numpy()
        scale = np.max(np.abs(fs))
        assert abs(fs.sum() - m * a_s) < 1e-6 * scale
        xc, yc = rows["xc [m]"].iloc[0], rows["yc [m]"].iloc[0]
        moment_x = np.sum(-rows["y [m]"] * fs + rows["mx [N*m]"]) + yc * m * a_s
        moment_y = np.sum(rows["x [m]"] * fs + rows["my [N*m]"]) - xc * m * a_s
        arm = np.max(np.abs(rows[["x [m]", "y [m]"]].to_numpy()))
        assert abs(moment_x - rows["hx [N*m]"].iloc[0]) < 1e-6 * scale * arm
        assert abs(moment_y - rows["hy [N*m]"].iloc[0]) < 1e-6 * scale * arm
        if 2.5 <= t[k] <= 5.0:  # while the lateral load is held (not inertia alone)
            assert j2["fs [N]"] == pytest.approx(sections["J2"][k, 0], rel=0.05)
            checked += 1
    assert checked >= 1


def test_a_swing_sweep_runs_through_sweep_compare_report_and_export(tmp_path):
    """Two cases of [H] case 4 (6 t and 14 t across the plane) as a sweep: its extremes (read
    with pandas) hold each chain section's rows with their mechanism, the larger load governs
    J2's out-of-plane moment, the gate compares the sweep with itself, and the report and the
    stick's export are written from it."""
    sweep = tmp_path / "swing.yaml"
    sweep.write_text(
        "name: swing_pair\n"
        f"base: {RUN}\n"
        "parameters:\n"
        "  - grid:\n"
        "      loads.tip_force.lateral:\n"
        "        - [0.0, 0.0, 58860.0, 58860.0, 0.0]\n"
        "        - [0.0, 0.0, 137340.0, 137340.0, 0.0]\n"
    )
    out = tmp_path / "out"
    res = runner.invoke(app, ["sweep", str(sweep), "-o", str(out)])
    assert res.exit_code == 0, res.output
    from loadcalc.store import frames

    ext = frames.read_extremes(out)
    row = ext[(ext.channel == "lateral.J2.mx") & (ext.kind == "min")].iloc[0]
    cases = pd.read_csv(out / "cases.csv")
    assert "137340" in str(cases[cases.case == row.case].iloc[0].to_dict())
    assert "prescribed load tip_force" in row.mechanism
    assert {"swing.torque", "tool.lateral", "lateral.J3.fs"} <= set(ext.channel)
    res = runner.invoke(app, ["compare", str(out), str(out)])
    assert res.exit_code == 0, res.output
    res = runner.invoke(app, ["report", str(out), "-o", str(tmp_path / "r.html")])
    assert res.exit_code == 0, res.output
    csv = tmp_path / "stick.csv"
    res = runner.invoke(app, ["export", str(out), "--part", "stick", "-o", str(csv)])
    assert res.exit_code == 0, res.output
    assert {"fs [N]", "mx [N*m]", "my [N*m]"} <= set(pd.read_csv(csv).columns)
