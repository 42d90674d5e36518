"""Prescribed loads of a run file (``loads:``, config.run.PrescribedLoad): the static
equilibrium at t = 0 carries them, the written histories are their tables (turned with the
body for a body-frame load), the pin reactions and every exported free body include them, and
bad input is a one-line error.

The run: tests/data/pendulum_loads_run.yaml, the hydraulic pendulum with its valve closed and
three loads (a preload present at t = 0, a ramp in the ground frame, a body-frame force with a
couple)."""

from __future__ import annotations

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.export.free_bodies import part_cases, residual
from loadcalc.pipeline.case import run_case
from loadcalc.simulation.initial import holding_forces
from loadcalc.simulation.prepare import initial_loads, initial_pose
from loadcalc.store.read import read_table
from loadcalc.store.run_store import write_run
from tests.conftest import DATA

RUN = DATA / "pendulum_loads_run.yaml"
runner = CliRunner()


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    loaded = load_run(RUN)
    res = run_case(loaded.run)
    out = tmp_path_factory.mktemp("loads")
    config = yaml.safe_dump(loaded.resolved, sort_keys=False)
    write_run(out, res, config)
    return loaded.run, res, out


def _tip(machine, theta, point):
    """A point of the arm (pinned at J1) at arm angle theta: J1 + R(θ)(p − J1) (ground frame)."""
    arm = machine.bodies["arm"]
    j1_g = np.array(machine.ground.points["J1"])
    r = np.array(arm.points[point]) - np.array(arm.points["J1"])
    c, s = np.cos(theta), np.sin(theta)
    return j1_g + np.array([c * r[0] - s * r[1], s * r[0] + c * r[1]])


def test_the_static_equilibrium_carries_the_preload_by_virtual_work(written):
    """At t = 0 the preload (10 kN down at the tip) is held: the cylinder force added to the
    unloaded holding force is F·∂p_tip/∂L (virtual work, ∂θ/∂L by central differences of the
    assembled pose), and the arm stays at rest until the next load starts (t < 0.2 s)."""
    run, res, _ = written
    model = res.model
    q0 = initial_pose(model, run)
    loaded = holding_forces(model, q0, initial_loads(model, run, q0))[0]
    bare = holding_forces(model, q0)[0]
    h = 1e-6
    L0 = q0[0]
    th = [model.assemble([L0 + d])[model.topology.q_dep.index("th_arm") + 1] for d in (-h, h)]
    dp_dl = (_tip(run.machine, th[1], "tip") - _tip(run.machine, th[0], "tip")) / (2 * h)
    assert loaded - bare == pytest.approx(-(np.array([0.0, -10000.0]) @ dp_dl), rel=1e-7)
    th_ = res.histories
    before = th_.t < 0.2
    lengths = th_.q[before, 0]
    assert np.max(np.abs(lengths - lengths[0])) < 1e-9  # no start-up transient
    assert abs(loaded) > abs(bare) + 1000.0  # the preload matters
    pins = [k for k, c in enumerate(res.peaks.channel) if c.startswith("joint.")]
    assert all("prescribed load preload" in res.peaks.mechanism[k] for k in pins)


def test_written_loads_are_the_tables_turned_with_the_body(written):
    """/loads/Fx_ramp is the ramp's table at the sample times; the body-frame load's ground
    components are R(θ_arm(t))·(fx, fy) of its table, its couple the table itself."""
    run, res, out = written
    with h5py.File(out / "results.h5", "r") as f:
        t = f["time"][()]
        fx = f["loads/Fx_ramp"][()]
        tx, ty, tm = (f[f"loads/{c}_turning"][()] for c in ("Fx", "Fy", "Mz"))
        pre = f["loads/Fy_preload"][()]
        theta = f["bodies/arm/angle"][()]
        assert f["loads/Fx_ramp"].attrs["units"] == "N"
    np.testing.assert_allclose(fx, np.interp(t, [0.2, 0.5], [0.0, 8000.0]), atol=1e-9)
    np.testing.assert_allclose(pre, -10000.0)
    s = np.interp(t, [0.6, 0.7], [0.0, 1.0])
    c, sn = np.cos(theta), np.sin(theta)
    np.testing.assert_allclose(tx, s * (3000.0 * c + 2000.0 * sn), atol=1e-9)
    np.testing.assert_allclose(ty, s * (3000.0 * sn - 2000.0 * c), atol=1e-9)
    np.testing.assert_allclose(tm, 1500.0 * s, atol=1e-9)
    assert np.min(np.abs(theta)) > 0.04  # read in the ground frame, tx would miss ~150 N


def test_reactions_and_exported_free_bodies_include_the_loads(written):
    """The Newton–Euler check of the pin reactions (which takes every applied load) stays at
    round-off, and every load case of the arm exported from the peak table closes its free
    body with the three loads at their points (without them it would miss up to 10 kN); the
    two loads at the tip are one node there."""
    _, res, out = written
    assert np.max(res.histories.reactions.residual) < 1e-6 * np.max(res.histories.reactions.scale)
    cases = part_cases(read_table(out), "arm", every=True)
    assert cases
    for lc in cases:
        names = {p.name for p in lc.loads}
        assert {"preload", "turning"} <= names and "ramp" not in names  # ramp: the tip's node
        force, moment = residual(lc)
        scale = max(np.hypot(*p.force) for p in lc.loads)
        assert np.hypot(*force) < 1e-6 * scale and abs(moment) < 1e-6 * scale


@pytest.mark.parametrize(
    "old, new, words",
    [
        (
            "    body: arm\n    point: tip\n    time: [0.0]",
            "    body: boom\n    point: tip\n    time: [0.0]",
            "loads.preload.body: 'boom' is not a body",
        ),
        (
            "    point: tip\n    time: [0.0]",
            "    point: nose\n    time: [0.0]",
            "loads.preload.point: 'nose' is not a point of arm",
        ),
        ("    fy: [-10000.0]", "    fy: [-10000.0, 0.0]", "fy: 2 values for 1 breakpoints"),
        ("    frame: body", "    frame: arm", "frame"),
    ],
)
def test_bad_loads_are_one_line_errors(tmp_path, old, new, words):
    """A load on a body or point the machine lacks, a table of the wrong length or an unknown
    frame: one line naming the file and the field, exit code 2."""
    text = RUN.read_text()
    assert text.count(old) == 1
    path = tmp_path / "run.yaml"
    path.write_text(
        text.replace(old, new)
        .replace("pendulum_hydraulic.yaml", str(DATA / "pendulum_hydraulic.yaml"))
        .replace("closed_operator.yaml", str(DATA / "closed_operator.yaml"))
    )
    res = runner.invoke(app, ["validate", str(path)])
    assert res.exit_code == 2
    lines = [x for x in res.output.strip().splitlines() if x]
    assert len(lines) == 1 and words in lines[0] and str(path) in lines[0], lines
