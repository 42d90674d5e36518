"""The motion of the tool's reference point (the cutting edge): ``/tool`` of results.h5, the
``tool.*`` channels and their peak rows, the run's figure, and how ``compare`` treats them."""

from __future__ import annotations

import csv
import json

import h5py
import numpy as np
import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import load_run
from loadcalc.gate.compare import MOTION, compare, failing
from loadcalc.loads.channels import tool_channels, tool_point
from loadcalc.loads.extremes import extreme_requests
from loadcalc.loads.peaks import peak_requests, tool_requests
from loadcalc.pipeline.case import run_case
from loadcalc.store.run_store import write_run
from tests.conftest import ROOT, numeric_model

RUN = ROOT / "configs" / "runs" / "boom_cycle.yaml"
TOOL = ("x", "y", "vx", "vy", "dx", "dy", "displacement")
runner = CliRunner()


@pytest.fixture(scope="module")
def boom(tmp_path_factory):
    """The first 3 s of the shipped boom cycle (the boom starts rising at 0.5 s), in memory
    and written as `loadcalc run` writes it."""
    loaded = load_run(RUN, ["duration=3.0"])
    result = run_case(loaded.run)
    out = tmp_path_factory.mktemp("tool")
    config = yaml.safe_dump(loaded.resolved, sort_keys=False)
    write_run(out, result, config)
    return result, out


def _rotation(angle: np.ndarray) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)  # (n, 2, 2)


def test_tool_position_is_the_cutting_edge_of_the_stored_bucket_motion(boom):
    """/tool/position is the machine file's cutting-edge point carried by the stored bucket
    motion: r = c + R(θ)·(p − c_local) from /bodies/<tool>/position (mass centre) and angle
    (1e-9 m); /tool/velocity is v_c + ω × (r − c) from the stored velocity and angular
    velocity (1e-9 m/s). The group names the body and the point."""
    result, out = boom
    tool = result.model.machine.tool
    body = result.model.machine.bodies[tool.body]
    with h5py.File(out / "results.h5") as f:
        g = f["tool"]
        assert (g.attrs["body"], g.attrs["point"]) == (tool.body, tool.cutting_edge)
        assert g["position"].attrs["units"] == "m" and g["velocity"].attrs["units"] == "m/s"
        b = f[f"bodies/{tool.body}"]
        c, angle = b["position"][()], b["angle"][()]
        v_c, omega = b["velocity"][()], b["angular_velocity"][()]
        arm = np.asarray(body.points[tool.cutting_edge]) - np.asarray(body.mass_centre)
        r = _rotation(angle) @ arm  # (n, 2): mass centre to edge, ground frame
        assert np.max(np.abs(g["position"][()] - (c + r))) < 1e-9
        v = v_c + omega[:, None] * np.column_stack([-r[:, 1], r[:, 0]])
        assert np.max(np.abs(g["velocity"][()] - v)) < 1e-9
        assert np.ptp(g["position"][()][:, 1]) > 0.3  # the boom did lift the edge [m]


def test_tool_velocity_is_the_time_derivative_of_the_position(boom):
    """Central differences of /tool/position match /tool/velocity within 0.5 % of the peak tip
    speed: the truncation error h²/6·|d³r/dt³| of the 2 ms sampling, largest while the oil
    columns ring after the lever opens (measured 0.2 %)."""
    _, out = boom
    with h5py.File(out / "results.h5") as f:
        t, p, v = f["time"][()], f["tool/position"][()], f["tool/velocity"][()]
    central = (p[2:] - p[:-2]) / (t[2:] - t[:-2])[:, None]
    peak = np.max(np.hypot(v[:, 0], v[:, 1]))
    assert peak > 0.1  # [m/s]: the edge moved
    assert np.max(np.abs(central - v[1:-1])) < 5e-3 * peak


def test_tool_displacement_starts_at_zero_and_is_position_minus_start(boom):
    _, out = boom
    with h5py.File(out / "results.h5") as f:
        p, d = f["tool/position"][()], f["tool/displacement"][()]
        mag = f["tool/displacement_magnitude"][()]
        assert f["tool/displacement"].attrs["units"] == "m"
    assert np.all(d[0] == 0.0)
    assert np.array_equal(d, p - p[0])
    assert np.array_equal(mag, np.hypot(d[:, 0], d[:, 1]))


def test_tool_peak_rows_carry_the_histories_at_their_sample(boom):
    """Every tool row of /peaks and peaks.csv: its value is the history's extreme, and the
    concurrent tool values are those of the histories at the row's time. The rows are those of
    peaks.tool_requests, after the load rows."""
    result, out = boom
    peaks = result.peaks
    want = tool_requests(result.channels.names)
    assert len(want) == 13
    rows = [(c, k) for c, k in zip(peaks.channel, peaks.kind, strict=True) if c.startswith("tool.")]
    assert rows == want
    assert list(zip(peaks.channel, peaks.kind, strict=True))[-len(want) :] == want
    with h5py.File(out / "results.h5") as f:
        t = f["time"][()]
        hist = {
            "x": f["tool/position"][:, 0],
            "y": f["tool/position"][:, 1],
            "vx": f["tool/velocity"][:, 0],
            "vy": f["tool/velocity"][:, 1],
            "dx": f["tool/displacement"][:, 0],
            "dy": f["tool/displacement"][:, 1],
            "displacement": f["tool/displacement_magnitude"][()],
        }
        table = f["peaks"][()]
        units = dict(zip(table.dtype.names, f["peaks"].attrs["units"], strict=True))
    assert units["tool.x"] == "m" and units["tool.vy"] == "m/s"
    with open(out / "peaks.csv", newline="", encoding="utf-8") as fh:
        csv_rows = {(r["channel"], r["kind"]): r for r in csv.DictReader(fh)}
    for rec in table:
        channel, kind = rec["channel"].decode(), rec["kind"].decode()
        if not channel.startswith("tool."):
            continue
        name = channel.split(".", 1)[1]
        (k,) = np.flatnonzero(t == rec["time"])
        extreme = hist[name].max() if kind == "max" else hist[name].min()
        assert rec["value"] == extreme == hist[name][k]
        for other in TOOL:
            assert rec[f"tool.{other}"] == hist[other][k]
        assert rec["unit"].decode() == ("m/s" if name.startswith("v") else "m")
        row = csv_rows[(channel, kind)]
        assert float(row["value"]) == pytest.approx(extreme, rel=1e-8, abs=1e-12)
        assert float(row[f"tool.{name} [{row['unit']}]"]) == pytest.approx(
            extreme, rel=1e-8, abs=1e-12
        )


def test_a_sweep_carries_the_tool_rows_and_the_load_studies_do_not(boom):
    """A sweep case's extreme rows include the tool rows (the sweep's extremes then take their
    max and min over cases); the load-study rows (peak_requests, which the sensitivity study
    builds on) do not."""
    result, _ = boom
    names = result.channels.names
    assert set(tool_requests(names)) <= set(extreme_requests(names))
    assert not [c for c, _ in peak_requests(names) if c.startswith("tool.")]


def test_a_machine_without_a_tool_has_no_tool_channels():
    model = numeric_model("pendulum")
    assert model.machine.tool is None and tool_point(model) is None
    assert tool_channels(model, None) == {}
    assert tool_requests(("joint.J1.resultant",)) == []


def test_the_run_figure_draws_the_edge_path_and_its_displacement(boom):
    """`run --plot`'s figure ends with the tool panels: the edge's path (y over x) and its
    displacement components over time, the data of /tool."""
    import matplotlib.pyplot as plt

    from loadcalc.report.plotting import dig_cycle_figure

    result, out = boom
    fig = dig_cycle_figure(result.model, result.histories)
    with h5py.File(out / "results.h5") as f:
        p, d = f["tool/position"][()], f["tool/displacement"][()]
    path, dxy = fig.subfigs[1].axes
    xy = path.lines[0].get_xydata()
    assert np.array_equal(xy, p)
    assert np.array_equal(dxy.lines[0].get_ydata(), d[:, 0])
    assert np.array_equal(dxy.lines[1].get_ydata(), d[:, 1])
    assert len(fig.subfigs[0].axes) == 2  # the pressures and pin forces above
    plt.close(fig)


def _peaks_dir(where, rows):
    where.mkdir()
    lines = ["channel,kind,time [s],value,unit"] + [",".join(map(str, r)) for r in rows]
    (where / "peaks.csv").write_text("\n".join(lines) + "\n")
    return where


def test_compare_reports_a_moved_tip_and_never_fails_on_it(tmp_path):
    """A tip that reaches 50 % further, or swings from −0.1 to +0.1 m (the same magnitude),
    has moved (the signed change over the row's scale): listed, the gate passes; an unchanged
    tool row is the same, a new one new; a load row that grew still fails the gate."""
    base = _peaks_dir(
        tmp_path / "base",
        [
            ("joint.J1.resultant", "max", 1.0, 1.0e5, "N"),
            ("tool.x", "max", 2.0, 4.0, "m"),
            ("tool.dx", "min", 2.0, -0.1, "m"),
            ("tool.vy", "min", 2.0, -0.5, "m/s"),
        ],
    )
    cur = _peaks_dir(
        tmp_path / "cur",
        [
            ("joint.J1.resultant", "max", 1.0, 1.0e5, "N"),
            ("tool.x", "max", 2.0, 6.0, "m"),
            ("tool.dx", "min", 2.0, 0.1, "m"),
            ("tool.vy", "min", 2.0, -0.5, "m/s"),
            ("tool.dy", "max", 2.0, 1.5, "m"),
        ],
    )
    changes = {c.key: c for c in compare(base, cur, 0.05)}
    assert changes["tool.x max"].status == MOTION and changes["tool.x max"].relative == 0.5
    assert changes["tool.dx min"].status == MOTION
    assert changes["tool.dx min"].relative == pytest.approx(0.2 / 0.1)
    assert changes["tool.vy min"].status == "same" and changes["tool.dy max"].status == "new"
    assert failing(list(changes.values())) == []
    res = runner.invoke(app, ["compare", str(base), str(cur), "--tolerance", "5%"])
    assert res.exit_code == 0, res.output
    assert "2 moved" in res.output and "gate passed" in res.output
    grown = _peaks_dir(
        tmp_path / "grown",
        [
            ("joint.J1.resultant", "max", 1.0, 1.2e5, "N"),
            ("tool.x", "max", 2.0, 4.0, "m"),
            ("tool.dx", "min", 2.0, -0.1, "m"),
            ("tool.vy", "min", 2.0, -0.5, "m/s"),
        ],
    )
    assert [c.key for c in failing(compare(base, grown, 0.05))] == ["joint.J1.resultant max"]


def test_compare_junit_and_json_carry_a_moved_row_as_passed(tmp_path):
    from junitparser import JUnitXml

    base = _peaks_dir(tmp_path / "base", [("tool.y", "min", 2.0, 0.5, "m")])
    cur = _peaks_dir(tmp_path / "cur", [("tool.y", "min", 2.0, 0.3, "m")])
    junit, js = tmp_path / "gate.xml", tmp_path / "gate.json"
    argv = ["compare", str(base), str(cur), "--junit", str(junit), "--json", str(js)]
    res = runner.invoke(app, argv)
    assert res.exit_code == 0, res.output
    (case,) = [c for suite in JUnitXml.fromfile(str(junit)) for c in suite]
    assert case.is_passed and case.name == "tool.y min"
    doc = json.loads(js.read_text())
    assert doc["passed"] is True and doc["counts"]["moved"] == 1
    (row,) = doc["rows"]
    assert row["status"] == "moved" and not row["fails"] and row["relative"] == pytest.approx(-0.4)


def test_tool_rows_set_no_load_floor(tmp_path):
    """Tool rows neither set nor take the noise floor of the load rows: a stop deflection of
    1 mm that grows by 20 % fails the 5 % gate although a 4 m tip position shares its unit."""
    rows = [("stop.rollback.deflection", "max", 1.0, 0.001, "m"), ("tool.x", "max", 2.0, 4.0, "m")]
    base = _peaks_dir(tmp_path / "base", rows)
    cur = _peaks_dir(
        tmp_path / "cur",
        [
            ("stop.rollback.deflection", "max", 1.0, 0.0012, "m"),
            ("tool.x", "max", 2.0, 4.0, "m"),
        ],
    )
    changes = {c.key: c for c in compare(base, cur, 0.05)}
    assert changes["stop.rollback.deflection max"].status == "grew"
    assert changes["stop.rollback.deflection max"].relative == pytest.approx(0.2)
    assert changes["tool.x max"].status == "same"
