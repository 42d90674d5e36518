"""The shipped Powerllel loader's boom and bucket cycles ([W] §4) end to end."""

from __future__ import annotations

import numpy as np
import pytest

from loadcalc.analysis.workspace import workspace
from loadcalc.config.loader import load_run
from loadcalc.mechanics.stop_geometry import stop_geometry
from loadcalc.pipeline.case import run_case
from tests.conftest import ROOT

RUNS = ROOT / "configs" / "runs"


@pytest.fixture(scope="module")
def boom():
    return run_case(load_run(RUNS / "boom_cycle.yaml").run)


@pytest.fixture(scope="module")
def bucket():
    return run_case(load_run(RUNS / "bucket_cycle.yaml").run)


def test_boom_cycle_reaches_full_lift_holds_and_returns(boom):
    """Full lift (hinge ≈ 4.09 m, the stroke end) is reached and held, then the boom returns
    to the bottom; the pump relief caps the lift pressure while the lever holds into the stop."""
    th, machine = boom.histories, boom.model.machine
    lift = machine.cylinders["lift"]
    t = th.t
    hold = (t > 10.2) & (t < 11.4)
    assert np.all(np.abs(th.q[hold, 0] - lift.length_max) < 3e-3)
    assert abs(th.q[-1, 0] - lift.length_min) < 3e-3
    assert np.max(th.pressure_piston[:, 0]) <= machine.hydraulics.pump.relief_pressure * 1.01
    hinge = workspace(boom.model, n=3).hinge_height
    assert 3.9 < hinge[-1].max() < 4.2


def _bucket_rotation(res):
    """Bucket rotation relative to the boom from the design pose [deg] at every sample."""
    names = res.model.topology.q_dep
    n = res.model.n_ind
    q = res.histories.q
    return np.degrees(q[:, n + names.index("th_bucket")] - q[:, n + names.index("th_boom")])


def test_bucket_cycle_reaches_full_roll(bucket):
    """From the dump stop the bucket rolls back (tilt extending, tool.tilt_rollback = extend, as
    in [W]) onto its roll-back block on the boom and holds there, then dumps back onto the dump
    block; at rest on a block the pad penetrates by F/k: the rotation is the contact angle plus
    asin(F/(k·r)) (the Hunt–Crossley law at zero rate, n = 1; 0.01°). The block, not the
    cylinder's end, holds the bucket: the tilt stays short of full extension (the shipped
    geometry reaches the roll-back stop 6 mm before it at this boom height)."""
    th, machine = bucket.histories, bucket.model.machine
    assert machine.tool.tilt_rollback == "extend"
    rotation = _bucket_rotation(bucket)
    hold = (th.t > 5.8) & (th.t < 6.9)
    for name, when in (("rollback", hold), ("dump", th.t > th.t[-1] - 0.2)):
        stop, geo = machine.stops[name], stop_geometry(machine, name)
        force = th.loads[when, bucket.model.load_names.index(f"Fn_{name}")]
        assert np.all(force > 0.0)
        past = np.degrees(np.arcsin(force / (stop.stiffness * geo.radius)))
        assert np.allclose(rotation[when], stop.contact_angle_deg + geo.sign * past, atol=1e-2)
    i = list(machine.cylinders).index("tilt")
    assert np.all(th.q[hold, i] < machine.cylinders["tilt"].length_max)  # the stop acted first


def test_initial_pose_against_a_stop_is_a_clear_error(tmp_path):
    """A run starting inside a stop is refused before anything is written: the bucket-cycle
    pose with the tilt at 0.965 m, inside its stroke (from 0.963 m) but past the dump stop (at
    0.969 m for this boom height; the file's 0.985 m is 4° clear of it)."""
    from typer.testing import CliRunner

    from loadcalc.cli import app

    text = (RUNS / "bucket_cycle.yaml").read_text().replace("tilt: 0.985", "tilt: 0.965")
    run_file = RUNS / "_tmp_bad_stop.yaml"
    run_file.write_text(text)
    try:
        result = CliRunner().invoke(app, ["run", str(run_file), "-o", str(tmp_path)])
    finally:
        run_file.unlink()
    assert result.exit_code == 2
    assert f"{run_file}: initial_pose: stop 'dump' is at" in result.output
    assert not (tmp_path / "results.h5").exists()


def test_every_sample_satisfies_newton_euler(boom, bucket):
    """The per-sample Newton–Euler residual of the written reactions stays at round-off."""
    for res in (boom, bucket):
        r = res.histories.reactions
        assert np.max(r.residual / r.scale) < 1e-9
