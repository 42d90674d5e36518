"""`loadcalc run` on the hydraulic test arm: circuit behaviour, the written file, failures."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.physics.hydraulics.chamber import piston_area
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.initial import holding_forces
from tests.conftest import DATA

runner = CliRunner()
RUN = DATA / "pendulum_run.yaml"


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    result = runner.invoke(app, ["run", str(RUN), "-o", str(out)])
    assert result.exit_code == 0, result.output
    return out


def _case(*overrides):
    return run_case(load_run(RUN, overrides).run)


def test_hold_settles_to_the_static_pressures():
    """Raise, then hold 2.3 s with the valve closed (viscous seal friction only): the cylinder
    force settles to the holding force from the statics of the linkage (virtual work), to
    1e-4, and the arm comes to rest."""
    res = _case(
        "operator.levers.lift.time=[0.0, 0.2, 1.5, 1.7]",
        "operator.levers.lift.throw=[0.0, 1.0, 1.0, 0.0]",
        "duration=4.0",
    )
    q = res.histories.q[-1]
    expected = holding_forces(res.model, q)[0]
    assert abs(res.histories.force[-1, 0] - expected) < 1e-4 * abs(expected)
    assert abs(res.histories.u[-1, 0]) < 1e-5  # at rest [m/s]
    assert res.histories.q[-1, 0] > res.histories.q[0, 0] + 0.15  # it was raised first


def test_end_stop_holds_a_cylinder_driven_into_it():
    """Full throw for 5.5 s (end of stroke after ~3.3 s): the rod stops within F/k beyond
    length_max and comes to rest there; the pump relief caps the supply at 24.8 MPa."""
    res = _case(
        "operator.levers.lift.time=[0.0, 0.2]",
        "operator.levers.lift.throw=[0.0, 1.0]",
        "duration=5.5",
    )
    cyl = res.model.machine.cylinders["lift"]
    th = res.histories
    over = th.q[:, 0].max() - cyl.length_max
    push = piston_area(cyl.bore) * th.pressure_piston.max()  # what the stop must carry [N]
    stiffness = cyl.end_stop.stiffness  # the rod column E·A_rod/length_max
    assert 0.0 < over < push / stiffness * 1.05
    assert abs(th.q[-1, 0] - cyl.length_max) < 2e-3
    assert abs(th.u[-1, 0]) < 1e-3
    assert th.supply_pressure.max() <= 24.8e6 + 1.0


def test_port_relief_caps_pressure():
    """With port reliefs cracking at 15 MPa below the 24.8 MPa pump relief, driving into the
    stop cannot push the piston side beyond cracking + Q_pump/conductance."""
    res = _case(
        "operator.levers.lift.time=[0.0, 0.2]",
        "operator.levers.lift.throw=[0.0, 1.0]",
        "duration=2.0",
        "machine.hydraulics.functions.lift.port_relief_pressure=15.0e6",
    )
    f = res.model.machine.hydraulics.functions["lift"]
    q_max = np.max(np.abs(res.histories.valve_flow_piston))
    assert res.histories.pressure_piston.max() <= 15e6 + q_max / f.relief_conductance
    assert res.histories.pressure_piston.max() < 16e6


def test_anticavitation_holds_the_floor():
    """Dropping the arm fast (large valve, low margin) pulls the rod side below tank without
    make-up valves; with them the pressure stays above −Q/k_makeup (< 0.1 MPa below tank)."""
    fast = (
        "machine.hydraulics.functions.lift.valve_area=[0.0, 2.0e-5, 4.0e-4]",
        "machine.hydraulics.pump.margin=3.0e5",
    )
    with_valves = _case(*fast)
    without = _case(*fast, "machine.hydraulics.functions.lift.makeup_conductance=1.0e-16")
    assert without.histories.pressure_rod.min() < -1e5
    assert with_valves.histories.pressure_rod.min() > -1e5


def test_written_file_layout_and_momentum_balance(written):
    """The file opens in h5py and pandas with the documented layout, and the ground-pin forces
    plus the weights equal the rate of change of momentum computed from the written body
    positions (second differences at 2 ms; 1 % of the weight)."""
    with h5py.File(written / "results.h5", "r") as f:
        assert f.attrs["loadcalc_version"] and len(f.attrs["inputs_sha256"]) == 64
        t = f["time"][:]
        assert f["time"].attrs["units"] == "s"
        total_force = np.zeros((t.size, 2))
        momentum_rate = np.zeros((t.size, 2))
        weight = 0.0
        for name, g in f["bodies"].items():
            assert g["position"].attrs["units"] == "m"
            m = g.attrs["mass"]
            pos = g["position"][:]
            momentum_rate += m * np.gradient(np.gradient(pos, t, axis=0), t, axis=0)
            total_force[:, 1] -= m * 9.81
            weight += m * 9.81
            del name
        for g in f["joints"].values():
            if isinstance(g, h5py.Group) and g.attrs["by"] == "ground":
                total_force += g["force"][:]
        for c in ("length", "velocity", "pressure_piston", "pressure_rod", "force"):
            assert f["cylinders/lift"][c].attrs["units"]
        assert f["hydraulics/supply_pressure"].attrs["units"] == "Pa"
        peaks = pd.DataFrame(f["peaks"][:])
    inner = slice(2, -2)
    err = np.abs(total_force[inner] - momentum_rate[inner]).max()
    assert err < 0.01 * weight
    assert set(peaks["kind"].str.decode("ascii")) == {"max", "min"}
    csv = pd.read_csv(written / "peaks.csv")
    assert len(csv) == len(peaks)


def test_concurrent_values_are_simultaneous(written):
    """Every peak row's concurrent values equal the time histories at that row's time."""
    with h5py.File(written / "results.h5", "r") as f:
        t = f["time"][:]
        peaks = f["peaks"][:]
        force = f["cylinders/lift/force"][:]
        j1 = f["joints/J1/force"][:]
    for row in peaks:
        k = int(np.argmin(np.abs(t - row["time"])))
        assert row["cylinder.lift.force"] == force[k]
        assert row["joint.J1.fx"] == j1[k, 0]


BAD_RUNS = {
    "machine: no_such_machine.yaml": ("machine", "file not found"),
    "levers.grab": ("levers.grab", "unknown hydraulic function 'grab'"),
    "throw": ("levers.lift", "outside −1…1"),
    "duration": ("duration", "greater than 0"),
}


@pytest.mark.parametrize("case", sorted(BAD_RUNS))
def test_bad_run_files_give_one_line_errors(case, tmp_path):
    text = RUN.read_text()
    op = (DATA / "pendulum_operator.yaml").read_text()
    if case.startswith("machine"):
        text = text.replace("machine: pendulum_hydraulic.yaml", case)
    elif case == "levers.grab":
        op += "  grab: {time: [0.0], throw: [0.0]}\n"
    elif case == "throw":
        op = op.replace("-1.0, -1.0", "-1.5, -1.0")
    else:
        text = text.replace("duration: 5.0", "duration: -5.0")
    (tmp_path / "pendulum_operator.yaml").write_text(op)
    (tmp_path / "pendulum_hydraulic.yaml").write_text(
        (DATA / "pendulum_hydraulic.yaml").read_text()
    )
    run_file = tmp_path / "run.yaml"
    run_file.write_text(text)
    result = runner.invoke(app, ["run", str(run_file), "-o", str(tmp_path / "out")])
    assert result.exit_code == 2
    field, reason = BAD_RUNS[case]
    lines = result.output.strip().splitlines()
    assert any(f": {field}: " in ln and reason in ln for ln in lines), lines
    assert "Traceback" not in result.output
    assert not (tmp_path / "out" / "results.h5").exists()


def test_a_failed_write_leaves_no_output(tmp_path, monkeypatch):
    """An error while writing the HDF5 file is a one-line error (exit 2) and leaves neither
    results.h5 nor temporary files."""
    import loadcalc.store.run_store as store

    def boom(*_args, **_kw):
        raise OSError("disk full")

    monkeypatch.setattr(store, "write_hdf5", boom)
    result = runner.invoke(app, ["run", str(RUN), "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert "cannot write results: disk full" in result.output
    assert list(tmp_path.iterdir()) == []


def test_a_killed_run_leaves_no_results_file(tmp_path):
    """SIGKILL during a long run: no results.h5 appears."""
    env = dict(os.environ)
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "loadcalc",
            "run",
            str(RUN),
            "-o",
            str(tmp_path),
            "--set",
            "duration=600",
            "--set",
            "solver.rtol=1e-11",  # minutes of integration: the kill lands mid-run
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.time() + 120
    while time.time() < deadline and not (tmp_path / ".loadcalc").exists():
        time.sleep(0.2)  # the run has claimed its directory: it is under way
    time.sleep(1.0)
    assert proc.poll() is None, "the run finished before it could be killed"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "results.h5").exists()


def test_pump_flow_limit_sets_the_extension_speed():
    """With the pump limited to 1.2 L/s (below the valve's demand at full throw), the rod
    extends at Q_max/A_pis while the lever is fully open (closed form, 1 %)."""
    q_max = 1.2e-3
    res = _case(
        "machine.hydraulics.pump.unlimited_flow=false", f"machine.hydraulics.pump.max_flow={q_max}"
    )
    cyl = res.model.machine.cylinders["lift"]
    th = res.histories
    steady = (th.t > 0.6) & (th.t < 1.4)
    expected = q_max / piston_area(cyl.bore)
    assert np.allclose(th.u[steady, 0], expected, rtol=1e-2)
    free = _case()
    assert free.histories.u[steady, 0].mean() > 1.2 * expected  # the limit was active


def test_a_diverging_solver_is_a_one_line_error(tmp_path):
    """Driven far past its end with the stop softened to nothing, the cylinder pulls the arm
    out of its assembly: a one-line error naming the run file and the time, exit 2, no
    results."""
    out = tmp_path / "o"
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "loadcalc",
            "run",
            str(DATA / "pendulum_run.yaml"),
            "-o",
            str(out),
            "--set",
            "machine.cylinders.lift.end_stop={stiffness: 1.0}",
            "--set",
            "operator.levers.lift={time: [0, 0.2, 20], throw: [0, 1, 1]}",
            "--set",
            "duration=20",
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 2
    text = res.stderr.strip().splitlines()
    warnings = [x for x in text if x.startswith("warning:")]
    lines = [x for x in text if not x.startswith("warning:")]
    assert len(lines) == 1 and "Traceback" not in res.stderr
    # the 1 N/m stop was flagged as implausible before the run
    assert len(warnings) == 1 and "end_stop.stiffness: 1 N/m is outside" in warnings[0]
    assert lines[0].startswith(f"{DATA / 'pendulum_run.yaml'}: solver: diverged near t = ")
    assert "first out of range: cylinder 'lift' length" in lines[0]  # the state that blew up
    assert not (out / "results.h5").exists()
