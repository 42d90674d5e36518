"""`loadcalc sensitivity` end to end on a 2 s raise of the shipped loader into its end stop and
the relief: every tabulated change and tornado bar is the peak of a separate ordinary run with
the same override, the verdicts name exactly the parameters past the threshold, an invalid
variation fails cleanly, and bad input is one line with exit code 2 and no output."""

from __future__ import annotations

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.cli import common as cli_common
from loadcalc.config.loader import load_run
from loadcalc.core.errors import ConfigError
from loadcalc.loads.extremes import extreme_requests
from loadcalc.loads.peaks import tool_requests
from loadcalc.pipeline.case import run_case
from loadcalc.sweep import sensitivity as sens
from tests.conftest import DATA, ROOT

RUN = DATA / "sensitivity_run.yaml"
SET = ("duration=2.0",)
PARAMS = (
    "machine.hydraulics.pump.relief_pressure",
    "machine.hydraulics.laminar_band",
    "machine.tool.bucket.penetration_width_factor",  # ×3 = 1.5 > 1: invalid
)
FACTORS = (0.5, 3.0)
runner = CliRunner()


def _args(out, *extra):
    params = [x for p in PARAMS for x in ("--param", p)]
    return [
        "sensitivity",
        str(RUN),
        "-o",
        str(out),
        "--factor",
        "0.5,3",
        "--set",
        SET[0],
        *params,
        *extra,
    ]


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    out = tmp_path_factory.mktemp("sensitivity")
    width = cli_common.out._width  # None: the console follows $COLUMNS / the terminal
    cli_common.out.width = 400  # one table row per console line
    try:
        res = runner.invoke(app, _args(out, "--workers", "2"))
    finally:
        cli_common.out._width = width
    assert res.exit_code == 0, res.output
    csv = pd.read_csv(out / "sensitivity.csv", keep_default_na=False, na_values=["nan"])
    with h5py.File(out / "sensitivity.h5", "r") as f:
        h5 = _frame(f["sensitivity"][()])
        verdicts = _frame(f["verdicts"][()])
        units = dict(
            zip(f["sensitivity"].dtype.names, f["sensitivity"].attrs["units"], strict=True)
        )
    return out, res, csv, h5, verdicts, units


def _frame(records) -> pd.DataFrame:
    df = pd.DataFrame(records)
    for col in df.columns:
        if not pd.api.types.is_numeric_dtype(df[col]):
            df[col] = df[col].str.decode("utf-8")
    return df


def _yaml(value: float) -> str:
    return yaml.safe_dump(value).splitlines()[0]  # a float text YAML reads back exactly


def _value(path: str) -> float:
    node = load_run(RUN, SET).run.model_dump()
    for key in path.split("."):
        node = node[key]
    return float(node)


def _peaks(*overrides: str) -> dict[tuple[str, str], float]:
    """An ordinary run's peak table: the load rows a sweep case carries (its extreme rows; the
    tool's motion rows are not loads, and no sensitivity is judged on them)."""
    result = run_case(load_run(RUN, SET + overrides).run)
    tool = set(tool_requests(result.channels.names))
    carried = set(extreme_requests(result.channels.names)) - tool
    p = result.peaks
    rows = zip(p.channel, p.kind, map(float, p.value), strict=True)
    return {(c, k): v for c, k, v in rows if (c, k) in carried}


def _table(csv: pd.DataFrame) -> sens.SensitivityTable:
    return sens.SensitivityTable(
        **{
            c: csv[c].to_numpy() if pd.api.types.is_numeric_dtype(csv[c]) else tuple(csv[c])
            for c in csv.columns
        }
    )


def test_every_change_and_tornado_bar_is_the_peak_of_a_separate_run(done):
    from loadcalc.report.plotting import tornado_figure

    out, _, csv, h5, _, units = done
    pd.testing.assert_frame_equal(csv, h5, check_dtype=False)  # the CSV and the HDF5 agree
    assert units["relative_change"] == "1" and units["factor"] == "1"
    base = _peaks()  # the peak table, in order
    assert list(dict.fromkeys(zip(csv.channel, csv.kind, strict=True))) == list(base)
    floors: dict[str, float] = {}
    for (channel, _), value in base.items():
        unit = csv.unit[csv.channel == channel].iloc[0]
        floors[unit] = max(floors.get(unit, 0.0), 0.01 * abs(value))
    ran = 0
    for (path, factor), rows in csv.groupby(["parameter", "factor"], sort=False):
        value = _value(path) * factor
        assert (rows.parameter_value == value).all()
        if path.endswith("penetration_width_factor") and factor == 3.0:
            continue  # invalid: see the next test
        varied = _peaks(f"{path}={_yaml(value)}")
        for row in rows.itertuples():
            b, v = base[(row.channel, row.kind)], varied[(row.channel, row.kind)]
            assert row.base_value == pytest.approx(b, rel=1e-9, abs=1e-9)
            assert row.varied_value == pytest.approx(v, rel=1e-9, abs=1e-9)
            change = (abs(v) - abs(b)) / max(abs(b), floors[row.unit])
            assert row.relative_change == pytest.approx(change, rel=1e-9, abs=1e-12)
            assert row.error == ""
        ran += 1
    assert ran == len(PARAMS) * len(FACTORS) - 1
    assert (csv.relative_change.abs() > 0.05).any() and (csv.relative_change.abs() < 0.05).any()
    table = _table(csv)
    for channel, kind in sens.peaks_of(table):
        assert (out / "tornado" / f"{channel}.{kind}.png").read_bytes()[:4] == b"\x89PNG"
        names, factors, changes = sens.tornado_data(table, channel, kind)
        ax = tornado_figure(channel, names, factors, changes, 0.05).axes[0]
        labels = [t.get_text() for t in ax.get_yticklabels()]
        for k, bars in enumerate(ax.containers):
            assert bars.get_label() == f"×{FACTORS[k]:g}"
            for bar, label in zip(bars, labels, strict=True):
                sel = csv[(csv.channel == channel) & (csv.kind == kind) & (csv.parameter == label)]
                want = sel[sel.factor == FACTORS[k]].relative_change.iloc[0]
                assert bar.get_width() == pytest.approx(100 * np.nan_to_num(want), rel=1e-9)
        effect = np.nanmax(np.abs(changes), axis=1)
        assert list(effect) == sorted(effect, reverse=True)  # largest effect first (top)


def test_one_variation_through_loadcalc_run_set(done, tmp_path):
    _, _, csv, _, _, _ = done
    path = PARAMS[0]
    value = _value(path) * 0.5
    res = runner.invoke(
        app,
        ["run", str(RUN), "-o", str(tmp_path), "--set", SET[0], "--set", f"{path}={_yaml(value)}"],
    )
    assert res.exit_code == 0, res.output
    with h5py.File(tmp_path / "results.h5", "r") as f:
        rec = f["peaks"][()]
    peaks = {
        (c.decode(), k.decode()): v
        for c, k, v in zip(rec["channel"], rec["kind"], rec["value"], strict=True)
    }
    rows = csv[(csv.parameter == path) & (csv.factor == 0.5)]
    assert len(rows) == len(csv.groupby(["channel", "kind"]))
    for row in rows.itertuples():
        assert row.varied_value == pytest.approx(peaks[(row.channel, row.kind)], rel=1e-9, abs=1e-9)


def test_an_invalid_value_fails_that_case_cleanly(done):
    _, res, csv, _, verdicts, _ = done
    path = PARAMS[2]
    bad = csv[(csv.parameter == path) & (csv.factor == 3.0)]
    assert bad.varied_value.isna().all() and bad.relative_change.isna().all()
    assert bad.error.str.contains("penetration_width_factor").all()
    assert f"{path} ×3 failed: " in res.stderr
    assert "Traceback" not in res.output
    no_soil = csv[(csv.parameter == path) & (csv.factor == 0.5)]
    assert (no_soil.relative_change == 0.0).all()  # no soil: Bekker b does nothing
    assert verdicts.verdict.str.endswith("; 1 variation(s) failed").all()


def _check_verdicts(csv: pd.DataFrame, verdicts, threshold: float) -> set[str]:
    """Each verdict against the table: "robust" exactly when no |change| reaches the threshold,
    else "sensitive to" exactly the parameters that reach it, largest first."""
    kinds = set()
    for v in verdicts:
        rows = csv[(csv.channel == v.channel) & (csv.kind == v.kind)]
        effect = rows.groupby("parameter", sort=False).relative_change.apply(
            lambda c: c.abs().max()
        )
        past = effect[effect >= threshold].sort_values(ascending=False)
        text = v.verdict if hasattr(v, "verdict") else v.text
        if past.empty:
            assert text.startswith("robust")
            kinds.add("robust")
        else:
            assert text.startswith("sensitive to ")
            kinds.add("sensitive")
            at = [text.index(f"{p} (") for p in past.index]
            assert at == sorted(at)  # largest first
        for p in effect.index.difference(past.index):
            assert p not in text
    return kinds


def test_verdicts_name_exactly_the_parameters_past_the_threshold(done):
    _, res, csv, _, verdicts, _ = done
    _check_verdicts(csv, verdicts.itertuples(), 0.05)
    for v in verdicts.itertuples():
        assert f"{v.channel} " in res.stdout and v.verdict in res.stdout  # the console table
    table = _table(csv)
    effects = sorted(v.largest for v in sens.verdicts(table, 0.0))
    middle = 0.5 * (effects[0] + effects[-1])  # some peaks on either side of it
    assert effects[0] < middle < effects[-1]
    assert _check_verdicts(csv, sens.verdicts(table, middle), middle) == {"robust", "sensitive"}


def test_verdict_threshold_is_inclusive_and_sorted():
    def table(changes):
        n = len(changes)
        return sens.SensitivityTable(
            ("joint.J1.resultant",) * n,
            ("max",) * n,
            ("N",) * n,
            tuple(p for p, _, _ in changes),
            np.array([f for _, f, _ in changes]),
            np.ones(n),
            np.ones(n),
            np.full(n, 100.0),
            np.full(n, 100.0),
            np.array([c for _, _, c in changes]),
            ("",) * n,
        )

    robust = sens.verdicts(table([("a", 0.5, -0.0499), ("a", 2, 0.0499)]), 0.05)[0]
    assert robust.text == "robust" and robust.sensitive == ()
    hit = sens.verdicts(
        table([("a", 0.5, 0.05), ("a", 2, 0.0), ("b", 0.5, -0.2), ("b", 2, 0.01)]), 0.05
    )[0]
    assert hit.sensitive == ("b", "a")
    assert hit.text == "sensitive to b (−20.0 % / +1.0 %), a (+5.0 % / +0.0 %)"


def test_default_parameters_are_the_candidates_this_run_has():
    boom, dig = load_run(RUN), load_run(ROOT / "configs" / "runs" / "dig_table1.yaml")
    for loaded, soil in ((boom, False), (dig, True)):
        params = sens.default_parameters(loaded.resolved, loaded.run.model_dump())
        paths = {p.path: p for p in params}
        for name in loaded.run.machine.hydraulics.functions:
            port = paths[f"machine.hydraulics.functions.{name}.port_relief_pressure"]
            assert port.value == loaded.run.machine.hydraulics.functions[name].port_relief_pressure
        assert ("dig.wedge_transfer_time" in paths) == soil
        for p in params:
            assert p.value != 0 and np.isfinite(p.value) and p.source in ("run", "default")
            assert any(sens._matches(pattern, p.path.split(".")) for pattern, _ in sens.CANDIDATES)
    doc = {"machine": {"stops": {"a": {"stiffness": "2.0e7", "restitution": 0.0}, "b": {}}}}
    valid = {
        "machine": {
            "stops": {"a": {"stiffness": 2e7, "restitution": 0.0}, "b": {"restitution": 5.0}}
        }
    }
    found = sens.default_parameters(doc, valid)
    assert [(p.path, p.value, p.source) for p in found] == [
        ("machine.stops.a.stiffness", 2e7, "run"),  # YAML text, the validated number
        ("machine.stops.b.restitution", 5.0, "default"),  # a zero is left out
    ]
    chosen = sens.chosen_parameters(doc, valid, ["machine.stops.*.restitution"], "run.yaml")
    assert [(p.path, p.description) for p in chosen] == [
        ("machine.stops.b.restitution", dict(sens.CANDIDATES)["machine.stops.*.restitution"])
    ]
    for path, reason in (
        ("machine.stops.a.restitution", "is 0: a factor cannot vary it"),
        ("machine.stops.*.mass", "matches no non-zero number of the run run.yaml"),
    ):
        with pytest.raises(ConfigError) as exc:
            sens.chosen_parameters(doc, valid, [path], "run.yaml")
        assert str(exc.value) == f"--param: {path}: {reason}"


BAD = {
    "missing run file": (["no_such_run.yaml"], "no_such_run.yaml: file not found"),
    "unknown parameter": (
        [str(RUN), "--param", "machine.hydraulics.pump.relief_presure"],
        "--param: machine.hydraulics.pump.relief_presure: not a field of the run "
        f"{RUN} (did you mean 'machine.hydraulics.pump.relief_pressure'?)",
    ),
    "not a number": (
        [str(RUN), "--param", "operator.name"],
        "--param: operator.name: holds 'sensitivity_raise', not a number",
    ),
    "bad factor": (
        [str(RUN), "--factor", "0.5,x"],
        "--factor: 0.5,x: expected factors above 0 and not 1, comma-separated (e.g. 0.5,2)",
    ),
    "factor 1": (
        [str(RUN), "--factor", "1"],
        "--factor: 1: expected factors above 0 and not 1, comma-separated (e.g. 0.5,2)",
    ),
    "bad threshold": (
        [str(RUN), "--threshold", "lots"],
        "--threshold: lots: expected a number or a percentage",
    ),
}


@pytest.mark.parametrize("case", list(BAD))
def test_bad_input_is_one_line_exit_2_and_writes_nothing(case, tmp_path):
    args, line = BAD[case]
    out = tmp_path / "out"
    res = runner.invoke(app, ["sensitivity", *args, "-o", str(out), "--set", SET[0]])
    assert res.exit_code == 2, res.output
    assert res.stderr.splitlines() == [line]
    assert "Traceback" not in res.output and res.stdout == ""
    assert not out.exists()


def test_a_directory_of_other_files_is_refused_untouched(tmp_path):
    (tmp_path / "sweep").mkdir()
    mine = tmp_path / "sweep" / "manifest.json"
    mine.write_text('{"sweep": "soil_library"}')
    res = runner.invoke(app, _args(tmp_path))
    assert res.exit_code == 2
    assert (
        res.stderr.strip()
        == f"{tmp_path / 'sweep'}: exists and was not written by loadcalc sensitivity"
    )
    assert sorted(p.name for p in tmp_path.rglob("*")) == ["manifest.json", "sweep"]
    assert mine.read_text() == '{"sweep": "soil_library"}'


def test_resume_keeps_every_finished_case(done):
    out, _, csv, _, _, _ = done
    res = runner.invoke(app, _args(out, "--resume"))
    assert res.exit_code == 0, res.output
    assert f"{1 + len(PARAMS) * len(FACTORS)} cases (0 run now)" in res.stdout
    again = pd.read_csv(out / "sensitivity.csv", keep_default_na=False, na_values=["nan"])
    pd.testing.assert_frame_equal(csv, again)
    sweep_file = (out / "sweep" / "sweep.yaml").read_bytes()
    other = runner.invoke(app, _args(out, "--factor", "0.5,2", "--resume"))  # the last --factor
    assert other.exit_code == 2
    assert other.stderr.splitlines() == [
        f"{out / 'sweep'}: --resume: holds other cases (parameters, factors or --set changed): "
        "run without --resume"
    ]
    assert (out / "sweep" / "sweep.yaml").read_bytes() == sweep_file
