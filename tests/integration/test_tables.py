"""Self-describing result files: the root attributes of every HDF5 file (version, time, inputs
and their hash, machine), UTF-8 strings, nothing but joints under /joints, the unit column of
peaks.csv, and the DataFrame readers of loadcalc.store.frames against what h5py reads."""

from __future__ import annotations

import csv
import dataclasses
import datetime as dt
import hashlib
import json
import subprocess
import sys

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from loadcalc import __version__
from loadcalc.cli import app
from loadcalc.config.loader import load_run, load_sweep
from loadcalc.loads.channels import channel_unit
from loadcalc.pipeline.case import run_case
from loadcalc.store import frames
from loadcalc.store.read import read_histories as figure_histories
from loadcalc.store.read import read_table
from loadcalc.store.run_store import run_inputs_sha256, write_run
from loadcalc.store.sensitivity_store import write_tables as write_sensitivity
from loadcalc.sweep.expand import expand
from loadcalc.sweep.runner import inputs_hash, run_sweep
from loadcalc.sweep.sensitivity import Parameter, SensitivityTable, Verdict
from tests.conftest import DATA

RUN = DATA / "pendulum_run.yaml"
SWEEP = DATA / "sweep_small.yaml"
HEAD = ["channel", "kind", "time [s]", "value", "unit", "phase", "mechanism"]
runner = CliRunner()


def _write(out, loaded, res, model=None, peaks=None):
    config = yaml.safe_dump(loaded.resolved, sort_keys=False)
    write_run(
        out, dataclasses.replace(res, model=model or res.model, peaks=peaks or res.peaks), config
    )
    return config


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """The hydraulic pendulum run, written as `loadcalc run` writes it."""
    loaded = load_run(RUN)
    res = run_case(loaded.run)
    out = tmp_path_factory.mktemp("run")
    config = _write(out, loaded, res)
    return out, loaded, res, config


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    """The small sweep, keeping each case's full results.h5 (dig cycles: soil, stops)."""
    out = tmp_path_factory.mktemp("sweep")
    spec = load_sweep(SWEEP).model_copy(update={"histories": True})
    summary = run_sweep(spec, SWEEP, out)
    assert summary.cases == 4 and not summary.failed
    return out, spec


def _text(dset, field) -> list[str]:
    """A string field read the documented h5py way: bytes, in the encoding the type names."""
    info = h5py.check_string_dtype(dset.dtype[field])
    assert info is not None and info.encoding == "utf-8" and info.length is None, field
    raw = dset.fields([field])[()][field]
    assert all(type(v) is bytes for v in raw)
    return [v.decode(info.encoding) for v in raw]


def _attr_encoding(obj, key) -> str:
    return h5py.check_string_dtype(obj.attrs.get_id(key).dtype).encoding


def _created_recently(text: str) -> None:
    created = dt.datetime.fromisoformat(text)
    assert created.utcoffset() == dt.timedelta(0)  # UTC, with its offset
    assert abs(dt.datetime.now(dt.UTC) - created) < dt.timedelta(hours=1)


def _canonical_sha256(config: str) -> str:
    """The documented definition of a run's inputs_sha256."""
    doc = yaml.safe_load(config)
    text = json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# -- root attributes -------------------------------------------------------------------------


def test_results_h5_root_attributes(run):
    out, loaded, res, config = run
    with h5py.File(out / "results.h5", "r") as f:
        attrs = dict(f.attrs)
        encodings = {k: _attr_encoding(f, k) for k in ("config", "machine", "inputs_sha256")}
    assert attrs["loadcalc_version"] == __version__
    _created_recently(attrs["created_utc"])
    assert attrs["config"] == config and yaml.safe_load(config) == loaded.resolved
    assert attrs["machine"] == res.model.machine.name == "pendulum_hydraulic"
    assert attrs["inputs_sha256"] == _canonical_sha256(config) == run_inputs_sha256(config)
    assert "config_sha256" not in attrs  # one name for the hash: inputs_sha256
    assert set(encodings.values()) == {"utf-8"}


def test_inputs_sha256_changes_with_the_inputs_only(run, tmp_path):
    """`loadcalc run` of the same file gives the same hash (another write, another time); a
    heavier arm gives another; the key order of the YAML text does not count."""
    out, loaded, _, _ = run
    same, heavier = tmp_path / "same", tmp_path / "heavier"
    assert runner.invoke(app, ["run", str(RUN), "-o", str(same)]).exit_code == 0
    mass = "machine.bodies.arm.mass=1900.0"
    assert runner.invoke(app, ["run", str(RUN), "-o", str(heavier), "--set", mass]).exit_code == 0
    hashes = {}
    for name, where in (("fixture", out), ("same", same), ("heavier", heavier)):
        with h5py.File(where / "results.h5", "r") as f:
            hashes[name] = f.attrs["inputs_sha256"]
            arm = yaml.safe_load(f.attrs["config"])["machine"]["bodies"]["arm"]["mass"]
            assert arm == (1900.0 if name == "heavier" else 1800.0)
    assert hashes["same"] == hashes["fixture"]
    assert hashes["heavier"] != hashes["fixture"] and len(hashes["heavier"]) == 64
    assert run_inputs_sha256(yaml.safe_dump(loaded.resolved, sort_keys=True)) == hashes["same"]


def test_sweep_files_root_attributes(swept):
    """extremes.h5 names the sweep (its text, its cases, the manifest's hash of its input
    files) and its machine; each case file, and the case's full results.h5, carries the hash
    of its own resolved run: equal for the two files of a case, different between cases."""
    out, spec = swept
    manifest = json.loads((out / "manifest.json").read_text())
    order = sorted(manifest["cases"], key=lambda c: manifest["cases"][c]["index"])
    base = (SWEEP.resolve().parent / spec.base).resolve()
    with h5py.File(out / "extremes.h5", "r") as f:
        attrs = {k: v.tolist() if isinstance(v, np.ndarray) else v for k, v in f.attrs.items()}
        assert {_attr_encoding(f, k) for k in ("sweep", "cases", "machine")} == {"utf-8"}
        case_column = set(_text(f["extremes"], "case"))
    assert attrs["loadcalc_version"] == __version__
    _created_recently(attrs["created_utc"])
    assert attrs["sweep"] == SWEEP.read_text(encoding="utf-8")
    assert attrs["cases"] == order and attrs["failed_cases"] == []
    assert case_column <= set(order)
    assert attrs["inputs_sha256"] == manifest["inputs"]
    assert attrs["inputs_sha256"] == inputs_hash(SWEEP, base, expand(spec, SWEEP))
    case_hashes, machines = set(), set()
    for case in order:
        with h5py.File(out / "cases" / f"{case}.h5", "r") as f:
            config = f.attrs["config"]
            assert f.attrs["case"] == case and f.attrs["loadcalc_version"] == __version__
            _created_recently(f.attrs["created_utc"])
            assert f.attrs["inputs_sha256"] == _canonical_sha256(config)
            assert f.attrs["machine"] == yaml.safe_load(config)["machine"]["name"]
            case_hashes.add(f.attrs["inputs_sha256"])
            machines.add(f.attrs["machine"])
            for key in ("channel", "kind", "names", "phase", "mechanism"):
                info = h5py.check_string_dtype(f["extremes"][key].dtype)
                assert info.encoding == "utf-8" and info.length is None, key
        with h5py.File(out / "cases" / case / "results.h5", "r") as f:
            assert f.attrs["inputs_sha256"] == _canonical_sha256(config)
    assert len(case_hashes) == 4  # soil and lift gain differ between the cases
    assert attrs["machine"] == sorted(machines) and len(machines) == 1


# -- strings ---------------------------------------------------------------------------------


def test_every_string_field_is_variable_length_utf8(run, swept):
    out, _, res, _ = run
    with h5py.File(out / "results.h5", "r") as f:
        peaks = f["peaks"]
        assert _text(peaks, "channel") == list(res.peaks.channel)
        assert _text(peaks, "kind") == list(res.peaks.kind)
        assert _text(peaks, "phase") == list(res.peaks.phase)
        assert _text(peaks, "mechanism") == list(res.peaks.mechanism)
        assert _text(peaks, "unit") == [channel_unit(c) for c in res.peaks.channel]
    sweep, _ = swept
    case = sorted((sweep / "cases").glob("*/results.h5"))[0]
    with h5py.File(case, "r") as f:  # a dig cycle: its phase transitions
        tr = f["soil/transitions"]
        phases = [str(p) for p in f["soil/phase"].attrs["names"]]
        assert set(_text(tr, "from_phase") + _text(tr, "to_phase")) <= set(phases)
        assert all(_text(tr, "reason"))
    table = read_table(sweep)  # str, from the same file
    with h5py.File(sweep / "extremes.h5", "r") as f:
        for field in ("channel", "kind", "case", "phase", "mechanism"):
            assert _text(f["extremes"], field) == list(getattr(table, field)), field
        assert _text(f["extremes"], "unit") == [channel_unit(c) for c in table.channel]


class _Renamed:
    """The numeric model of ``model`` with its machine under another name."""

    def __init__(self, model, name: str):
        self._model = model
        self.machine = model.machine.model_copy(update={"name": name})

    def __getattr__(self, key):
        return getattr(self._model, key)


def test_non_ascii_names_round_trip(run, tmp_path):
    """A machine named "Radlader Ü" and non-ASCII labels come back as the same str from h5py,
    from the frames and from peaks.csv."""
    _, loaded, res, _ = run
    labels = tuple(f"{m} · Überlast" for m in res.peaks.mechanism)
    peaks = dataclasses.replace(res.peaks, mechanism=labels, phase=("Hub ①",) * len(labels))
    _write(tmp_path, loaded, res, model=_Renamed(res.model, "Radlader Ü"), peaks=peaks)
    with h5py.File(tmp_path / "results.h5", "r") as f:
        assert f.attrs["machine"] == "Radlader Ü" and _attr_encoding(f, "machine") == "utf-8"
        assert _text(f["peaks"], "mechanism") == list(labels)
        assert _text(f["peaks"], "phase") == ["Hub ①"] * len(labels)
    df = frames.read_peaks(tmp_path)
    assert df["mechanism"].tolist() == list(labels) and df.attrs["file"]["machine"] == "Radlader Ü"
    with open(tmp_path / "peaks.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["mechanism"] for r in rows] == list(labels)


def test_sensitivity_h5_names_its_sweep_and_keeps_text_utf8(swept, tmp_path):
    """sensitivity.h5 carries the root attributes of the sweep it ran, and its text fields (a
    description with "·", a verdict with "−") are UTF-8 str."""
    sweep, _ = swept
    (tmp_path / "sweep").symlink_to(sweep, target_is_directory=True)
    table = SensitivityTable(
        channel=("joint.J1.resultant",),
        kind=("max",),
        unit=("N",),
        parameter=("a.b",),
        factor=np.array([0.5]),
        parameter_base=np.array([2.0]),
        parameter_value=np.array([1.0]),
        base_value=np.array([1e5]),
        varied_value=np.array([1.1e5]),
        relative_change=np.array([0.1]),
        error=("",),
    )
    params = [Parameter("a.b", 2.0, "run", "Reibwert µ · Länge [kg·m²]")]
    verdicts = [
        Verdict(
            "joint.J1.resultant",
            "max",
            "N",
            1e5,
            ("a.b",),
            ((0.1,),),
            (),
            0.1,
            "sensitive: a.b (−10.0 %)",
        )
    ]
    write_sensitivity(tmp_path, table, params, verdicts, {"run_file": "r.yaml", "threshold": 0.05})
    manifest = json.loads((sweep / "manifest.json").read_text())
    with h5py.File(tmp_path / "sensitivity.h5", "r") as f:
        assert f.attrs["inputs_sha256"] == manifest["inputs"]
        assert f.attrs["sweep"] == SWEEP.read_text(encoding="utf-8")
        assert sorted(f.attrs["cases"]) == sorted(manifest["cases"])
        assert f.attrs["threshold"] == 0.05 and f.attrs["loadcalc_version"] == __version__
        assert _text(f["parameters"], "description") == ["Reibwert µ · Länge [kg·m²]"]
        assert _text(f["verdicts"], "verdict") == ["sensitive: a.b (−10.0 %)"]
    df = frames.read_records(tmp_path, "verdicts")
    assert df["verdict"].tolist() == ["sensitive: a.b (−10.0 %)"]
    assert df.attrs["units"]["largest_change"] == "1"


# -- layout ----------------------------------------------------------------------------------


def test_joints_hold_only_joints_and_checks_hold_the_residual(run):
    out, _, res, _ = run
    reac = res.histories.reactions
    with h5py.File(out / "results.h5", "r") as f:
        joints = f["joints"]
        assert list(joints) == sorted(j.name for j in res.model.topology.joints)
        for g in joints.values():
            assert isinstance(g, h5py.Group) and set(g) == {"force", "force_local"}
            assert g.attrs["on"] and g.attrs["by"]
        residual = f["checks/newton_euler_residual"]
        assert residual.attrs["units"] == "N" and "Newton–Euler" in residual.attrs["meaning"]
        np.testing.assert_array_equal(residual[()], reac.residual)
        np.testing.assert_array_equal(f["checks/force_scale"][()], reac.scale)
        assert f["checks/force_scale"].attrs["units"] == "N"
    pins = figure_histories(out / "results.h5").pins
    assert set(pins) == {j.name for j in res.model.topology.joints}


def test_peaks_csv_has_the_unit_after_the_value(run, swept):
    out, _, res, _ = run
    with open(out / "peaks.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:7] == HEAD
    units = [r[4] for r in rows[1:]]
    assert units == [channel_unit(c) for c in res.peaks.channel]
    assert {"N", "Pa"} <= set(units)  # pins and chamber pressures: not one constant
    assert [float(r[3]) for r in rows[1:]] == pytest.approx(list(res.peaks.value), rel=1e-8)
    sweep, _ = swept
    with open(sweep / "extremes.csv", newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0][:8] == HEAD[:2] + ["case"] + HEAD[2:]
    assert [r[5] for r in rows[1:]] == [channel_unit(r[0]) for r in rows[1:]]


# -- frames ----------------------------------------------------------------------------------


def _same_table(df: pd.DataFrame, dset: h5py.Dataset) -> None:
    """The frame holds the table's fields, in order: the same numbers, the same text as str."""
    assert list(df.columns) == list(dset.dtype.names)
    rec = dset[()]
    for name in dset.dtype.names:
        if h5py.check_string_dtype(dset.dtype[name]) is not None:
            assert pd.api.types.is_string_dtype(df[name]), name
            assert all(type(v) is str for v in df[name]), name
            assert df[name].tolist() == _text(dset, name)
        else:
            np.testing.assert_array_equal(df[name].to_numpy(), rec[name], err_msg=name)


def test_frames_of_a_run_equal_the_file(run):
    out, _, res, _ = run
    peaks = frames.read_peaks(out)
    hist = frames.read_histories(out / "results.h5")
    joints = frames.read_histories(out, group="joints")
    lift = frames.read_histories(out, group="cylinders/lift/pressure_piston")
    with h5py.File(out / "results.h5", "r") as f:
        _same_table(peaks, f["peaks"])
        t = f["time"][()]
        for frame in (hist, joints, lift):
            np.testing.assert_array_equal(frame.index.to_numpy(), t)
            assert frame.index.name == "time" and frame.attrs["units"]["time"] == "s"
        for j in f["joints"]:
            force, local = f[f"joints/{j}/force"][()], f[f"joints/{j}/force_local"][()]
            np.testing.assert_array_equal(joints[f"{j}.fx"], force[:, 0])
            np.testing.assert_array_equal(joints[f"{j}.fy"], force[:, 1])
            np.testing.assert_array_equal(joints[f"{j}.fy_local"], local[:, 1])
            np.testing.assert_array_equal(hist[f"joints.{j}.fx"], force[:, 0])
            assert joints.attrs["units"][f"{j}.fx"] == "N"
        assert list(joints.columns) == [
            f"{j}.{c}" for j in sorted(f["joints"]) for c in ("fx", "fy", "fx_local", "fy_local")
        ]
        acc = f["bodies/arm/acceleration"][()]
        np.testing.assert_array_equal(hist["bodies.arm.ay"], acc[:, 1])
        assert hist.attrs["units"]["bodies.arm.ay"] == "m/s^2"
        np.testing.assert_array_equal(
            lift["pressure_piston"], f["cylinders/lift/pressure_piston"][()]
        )
        assert list(lift.columns) == ["pressure_piston"]
        assert lift.attrs["units"] == {"time": "s", "pressure_piston": "Pa"}
        residual = f["checks/newton_euler_residual"][()]
        np.testing.assert_array_equal(hist["checks.newton_euler_residual"], residual)
        widths = []  # every history of the file is a column: one per scalar, two per n×2

        def width(name, d):
            if isinstance(d, h5py.Dataset) and d.dtype.names is None and name != "time":
                widths.append(1 if d.ndim == 1 else d.shape[1])

        f.visititems(width)
        assert hist.shape == (t.size, sum(widths))
        assert hist.attrs["file"]["inputs_sha256"] == f.attrs["inputs_sha256"]
    assert peaks.attrs["units"]["time"] == "s" and peaks.attrs["units"]["value"] == "per row: unit"
    assert peaks.attrs["units"]["cylinder.lift.pressure_piston"] == "Pa"
    assert peaks["unit"].tolist() == [channel_unit(c) for c in res.peaks.channel]
    assert peaks.attrs["file"]["machine"] == "pendulum_hydraulic"


def test_frames_of_a_sweep_equal_the_files(swept):
    out, _ = swept
    extremes = frames.read_extremes(out)
    envelopes = frames.read_envelopes(out)
    case = sorted(p.parent for p in (out / "cases").glob("*/results.h5"))[0]
    hist = frames.read_histories(case, group="soil")
    transitions = frames.read_records(case, "soil/transitions")
    one_case = frames.read_envelopes(out / "cases" / f"{case.name}.h5")
    with h5py.File(out / "extremes.h5", "r") as f:
        _same_table(extremes, f["extremes"])
        env, joints = f["envelope"][()], list(f["envelope"].attrs["joints"])
        names = f["extremes"].dtype.names[8:]
        units = dict(zip(names, f["extremes"].attrs["channel_units"], strict=True))
        assert extremes.attrs["file"]["cases"] == list(f.attrs["cases"])
    np.testing.assert_array_equal(envelopes.to_numpy(), env)
    assert envelopes.index.tolist() == joints
    assert envelopes.columns.tolist() == list(range(0, 360, 10))  # sector start angles [deg]
    assert set(envelopes.attrs["units"].values()) == {"N"}
    assert (envelopes.to_numpy() >= one_case.reindex(envelopes.index).to_numpy()).all()
    assert all(extremes.attrs["units"][n] == units[n] for n in names)
    assert extremes.attrs["units"]["joint.J12.fx"] == "N"
    with h5py.File(case / "results.h5", "r") as f:
        soil = f["soil"]
        phase = hist["phase"]
        assert isinstance(phase.dtype, pd.CategoricalDtype)
        assert phase.cat.categories.tolist() == [str(n) for n in soil["phase"].attrs["names"]]
        np.testing.assert_array_equal(phase.cat.codes.to_numpy(), soil["phase"][()])
        np.testing.assert_array_equal(hist["f_h"], soil["f_h"][()])
        assert hist.attrs["units"]["f_h"] == "N" and hist.attrs["units"]["moment"] == "N*m"
        _same_table(transitions, soil["transitions"])
        assert transitions.attrs["units"] == {"time": "s"}


def test_frames_need_pandas_only_when_called(monkeypatch, run):
    """Importing the module imports no pandas; calling a reader without it says what to install."""
    code = "import sys, loadcalc.store.frames; print('pandas' in sys.modules)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "False"
    monkeypatch.setitem(sys.modules, "pandas", None)  # as if it were not installed
    with pytest.raises(ImportError, match=r"pip install pandas"):
        frames.read_peaks(run[0])
