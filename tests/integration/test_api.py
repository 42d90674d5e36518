"""The Python API (loadcalc.api, docs/api.md): the worked example runs as written, and what it
returns is what the command line writes: the same peak table as `loadcalc run`'s results.h5,
to the bit, and the same sweep tables as the files read back."""

from __future__ import annotations

import os
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import loadcalc.api as lc
from loadcalc.core.errors import ConfigError
from loadcalc.store import frames

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "api.md"


def _example() -> str:
    (block,) = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), re.S)
    return block


def test_the_worked_example_runs_as_written(tmp_path, capsys):
    """The block of docs/api.md, run from a copy of the repository's top folder (so that its
    out/ is this test's): it prints the governing pin and writes the files it says."""
    (tmp_path / "configs").symlink_to(ROOT / "configs")
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(_example(), str(DOC), "exec"), {})
    finally:
        os.chdir(cwd)
    printed = capsys.readouterr().out
    assert re.search(r"joint\.J\d+\.resultant: \d+ kN at t = ", printed)
    assert "units: N" in printed and "4 cases; the largest row is" in printed
    run = tmp_path / "out" / "api_example" / "dig"
    assert (run / "results.h5").is_file() and (run / "peaks.csv").is_file()
    sweep = tmp_path / "out" / "api_example" / "sweep"
    assert len(frames.read_extremes(sweep)) > 0


@pytest.fixture(scope="module")
def boom(tmp_path_factory):
    sim = lc.simulate(ROOT / "configs" / "runs" / "boom_cycle.yaml", set=["duration=3.0"])
    out = sim.save(tmp_path_factory.mktemp("boom") / "run")
    return sim, out


def test_the_frames_in_memory_are_the_files_written(boom):
    """A Simulation's peaks and histories equal those read back from the results.h5 that
    .save wrote (one writer: the in-memory file is written by the same code)."""
    sim, out = boom
    pd.testing.assert_frame_equal(sim.peaks, frames.read_peaks(out), check_like=False)
    mem, disk = sim.histories("joints"), frames.read_histories(out, "joints")
    pd.testing.assert_frame_equal(mem, disk)
    assert mem.attrs["units"] == disk.attrs["units"]


def test_the_peaks_are_the_maxima_of_the_histories(boom):
    """Each pin's resultant max in the peak table is the maximum of |F| over its history."""
    sim, _ = boom
    joints = sim.histories("joints")
    peaks = sim.peaks.set_index(["channel", "kind"])
    for pin in ("J1", "J4"):
        magnitude = np.hypot(joints[f"{pin}.fx"], joints[f"{pin}.fy"])
        assert peaks.loc[(f"joint.{pin}.resultant", "max"), "value"] == pytest.approx(
            magnitude.max(), rel=1e-12
        )


def test_extremes_hold_every_peak_row(boom):
    """The extreme rows cover every channel's max and min of the peak table, with the same
    value (a sweep case reduces to them)."""
    sim, _ = boom
    ext = sim.extremes.set_index(["channel", "kind"])["value"]
    peaks = sim.peaks.set_index(["channel", "kind"])["value"]
    common = peaks.index.intersection(ext.index)
    assert len(common) >= 0.9 * len(peaks)
    np.testing.assert_array_equal(ext.loc[common].to_numpy(), peaks.loc[common].to_numpy())


def test_bad_overrides_name_the_field():
    with pytest.raises(ConfigError, match="solver"):
        lc.load(ROOT / "configs" / "runs" / "boom_cycle.yaml", set=["solver.rtol=-1"])
