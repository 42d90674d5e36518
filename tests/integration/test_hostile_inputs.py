"""Hostile input: every malformed, non-finite, mistyped or unbounded value is a one-line error
naming the file and the field, exit code 2, no traceback and nothing written."""

from __future__ import annotations

import shutil
import string

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from loadcalc.cli import app
from tests.conftest import DATA, ROOT

runner = CliRunner()
RUN = DATA / "pendulum_run.yaml"


def _one_line_error(result, *needles: str) -> str:
    assert result.exit_code == 2, result.output
    text = result.output.strip()
    assert "Traceback" not in text
    lines = text.splitlines()
    assert len(lines) == 1, text
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


@pytest.fixture()
def copied(tmp_path):
    """The test arm's run, operator and machine files in a scratch directory."""
    for name in ("pendulum_run.yaml", "pendulum_operator.yaml", "pendulum_hydraulic.yaml"):
        shutil.copy(DATA / name, tmp_path / name)
    return tmp_path


def _run(path, *extra, out=None):
    out = out or path.parent / "out"
    return runner.invoke(app, ["run", str(path), "-o", str(out), *extra]), out


def test_a_file_that_is_not_utf8_text(copied):
    """A binary or mis-encoded file names the file and the byte."""
    (copied / "pendulum_hydraulic.yaml").write_bytes(b"name: arm\nmass: \xff\xfe\x00\x01\n")
    result, out = _run(copied / "pendulum_run.yaml")
    _one_line_error(result, "pendulum_hydraulic.yaml", "not UTF-8")
    assert not out.exists()


def test_duplicated_keys_are_an_error_not_last_wins(copied):
    path = copied / "pendulum_hydraulic.yaml"
    text = path.read_text()
    path.write_text(text.replace("name:", "name: first\nname:", 1))
    result, _ = _run(copied / "pendulum_run.yaml")
    _one_line_error(result, "pendulum_hydraulic.yaml", "duplicated key 'name'", "line ")


@pytest.mark.parametrize(
    ("override", "field", "reason"),
    [
        ("machine.gravity=true", "gravity", "expected a number, got true"),
        ("machine.gravity='9.81'", "gravity", "expected a number, got the text"),
        ("duration=.inf", "duration", "finite"),
        ("output_interval=.nan", "output_interval", "finite"),
        ("duration=1e9", "duration", "limits.max_duration"),
        ("output_interval=1e-12", "output_interval", "limits.max_samples"),
        ("solver.max_step=1e-9", "solver.max_step", "limits.min_step"),
        ("output_interval=100", "output_interval", "longer than the run"),
        ("duration=!!python/object/apply:os.system [true]", "duration", "malformed value"),
        ("duration={a: 1, a: 2}", "duration", "duplicated key"),
    ],
)
def test_bad_values_name_the_field(copied, override, field, reason):
    """Numbers are numbers (no bool, no text), finite, within the documented bounds; --set
    values go through the same safe loader."""
    result, out = _run(copied / "pendulum_run.yaml", "--set", override)
    _one_line_error(result, field, reason)
    assert not out.exists()


def test_the_bounds_can_be_raised_on_purpose(copied):
    """limits.* raise a bound (here the step floor, for a short run)."""
    result, _ = _run(
        copied / "pendulum_run.yaml",
        "--set",
        "duration=0.05",
        "--set",
        "solver.max_step=5e-7",
        "--set",
        "limits.min_step=1e-7",
    )
    assert result.exit_code == 0, result.output


def test_an_alias_bomb_is_refused_before_it_expands(tmp_path):
    """Nested YAML aliases that would expand to 10^9 values: refused by size."""
    lines = ['a0: &a0 ["x"]'] + [
        f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, 10)
    ]
    path = tmp_path / "bomb.yaml"
    path.write_text("\n".join(lines) + "\nbodies: *a9\n")
    result = runner.invoke(app, ["validate", str(path)])
    _one_line_error(result, "bomb.yaml", "too large")


def test_an_empty_filling_template_is_refused(tmp_path):
    run = ROOT / "configs" / "runs" / "dig_table1.yaml"
    result = runner.invoke(
        app, ["run", str(run), "-o", str(tmp_path / "o"), "--set", "operator.dig.filling={}"]
    )
    _one_line_error(result, "dig.filling", "at least 1")


_JUNK = st.one_of(
    st.booleans(),
    st.text(alphabet=string.ascii_letters + string.digits + ".-", min_size=1, max_size=6),
    st.sampled_from([float("inf"), float("-inf"), float("nan"), 1e308, -1e308, 0.0, -1.0]),
    st.lists(st.floats(allow_nan=False, allow_infinity=False), max_size=3),
    st.none(),
)


def _numeric_paths(node, prefix=()):
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _numeric_paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _numeric_paths(v, (*prefix, i))
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield prefix


MACHINE = yaml.safe_load((DATA / "pendulum_hydraulic.yaml").read_text())
PATHS = sorted(_numeric_paths(MACHINE), key=str)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(path=st.sampled_from(PATHS), junk=_JUNK)
def test_any_number_replaced_by_junk_is_valid_or_a_clear_error(tmp_path_factory, path, junk):
    """Property: replace any number of the machine file by junk (bool, text, ±inf, NaN, huge,
    zero, negative, a list, null); `validate` either accepts it (exit 0) or answers with one
    line naming the file, exit 2, never a traceback."""
    doc = yaml.safe_load((DATA / "pendulum_hydraulic.yaml").read_text())
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = junk
    target = tmp_path_factory.mktemp("mut") / "machine.yaml"
    target.write_text(yaml.safe_dump(doc))
    result = runner.invoke(app, ["validate", str(target)])
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    if result.exit_code != 0:
        assert result.exit_code == 2, result.output
        first = result.output.strip().splitlines()[0]
        assert str(target) in first


def _sweep(tmp_path, parameters, **extra):
    doc = {
        "name": "hostile",
        "base": str(ROOT / "configs" / "runs" / "dig_table1.yaml"),
        "parameters": parameters,
        **extra,
    }
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(doc))
    return runner.invoke(app, ["sweep", str(path), "-o", str(tmp_path / "out")]), path


@pytest.mark.parametrize(
    ("parameters", "extra", "field", "reason"),
    [
        (
            [{"zip": {"dig.pile_distance": [0.2, 0.3], "weight": ["a", 1]}}],
            {},
            "weight[0]",
            "expected a number",
        ),
        (
            [{"zip": {"dig.pile_distance": [0.2, 0.3], "weight": [-1.0, 2.0]}}],
            {},
            "weight[0]",
            "≥ 0",
        ),
        ([{"grid": {"dig.pile_distance": []}}], {}, "parameters[0]", "no cases"),
        (
            [
                {"grid": {"dig.pile_distance": list(range(100))}},
                {"grid": {"dig.critical_speed": list(range(1, 101))}},
            ],
            {"max_cases": 1000},
            "parameters",
            "max_cases",
        ),
    ],
)
def test_bad_sweeps_are_refused_before_any_case_runs(tmp_path, parameters, extra, field, reason):
    result, path = _sweep(tmp_path, parameters, **extra)
    _one_line_error(result, str(path), field, reason)
    assert not (tmp_path / "out").exists()


def test_an_implausible_value_is_said_and_strict_refuses_it(copied):
    """A 1e14 Pa bulk modulus validates (it is a number) but is outside the plausible range
    for oil: a warning naming file, field, value and range; --strict makes it an error."""
    bulk = "machine.hydraulics.bulk_modulus=1e14"
    result, out = _run(copied / "pendulum_run.yaml", "--set", bulk, "--set", "duration=0.1")
    assert result.exit_code == 0, result.output
    warning = next(line for line in result.output.splitlines() if line.startswith("warning:"))
    assert "pendulum_hydraulic.yaml" in warning and "hydraulics.bulk_modulus" in warning
    assert "1e+14 Pa" in warning and "3e+08–2.5e+09 Pa" in warning
    result, out = _run(copied / "pendulum_run.yaml", "--set", bulk, "--strict", out=out / "s")
    _one_line_error(result, "hydraulics.bulk_modulus", "--strict")
    assert not (out / "s").exists()


def test_every_plausible_range_is_documented():
    """docs/errors.md lists every range with its bounds, and every field without one with the
    reason."""
    from loadcalc.config import plausible as p

    text = (ROOT / "docs" / "errors.md").read_text()
    for r in p.MACHINE + p.OPERATOR + p.SOIL + p.RUN:
        assert f"`{r.pattern}` | {r.low:g} – {r.high:g} {r.unit} |" in text, r.pattern
    for pattern, why in p.MACHINE_NO_RANGE + p.OPERATOR_NO_RANGE + p.RUN_NO_RANGE:
        assert f"`{pattern}` | {why} |" in text, pattern


def _number_fields(model, prefix=()):
    """Every number field of a schema, as a dotted pattern ("*" for a name, key or index)."""
    import types
    import typing

    from pydantic import BaseModel

    def walk(ann, path):
        origin, args = typing.get_origin(ann), typing.get_args(ann)
        if origin is typing.Annotated:
            yield from walk(args[0], path)
        elif origin in (typing.Union, types.UnionType):
            for a in args:
                yield from walk(a, path)
        elif isinstance(ann, type) and issubclass(ann, BaseModel):
            for name, f in ann.model_fields.items():
                yield from walk(f.annotation, (*path, name))
        elif origin is dict:
            yield from walk(args[1], (*path, "*"))
        elif origin in (list, tuple):
            for a in set(args) - {Ellipsis}:
                yield from walk(a, (*path, "*"))
        elif ann in (int, float):
            yield ".".join(path)

    return set(walk(model, prefix))


def test_every_number_field_has_a_plausible_range_or_a_reason_for_none():
    """Walk the schemas: each number field of the machine, operator, soil and run files is in
    exactly one of its file's range table or no-range table (a new field without either fails
    here)."""
    from loadcalc.config import plausible as p
    from loadcalc.config.machine import Machine
    from loadcalc.config.operator import Operator
    from loadcalc.config.run import Run
    from loadcalc.config.soil import Soil

    tables = [
        (Machine, p.MACHINE, p.MACHINE_NO_RANGE),
        (Operator, p.OPERATOR, p.OPERATOR_NO_RANGE),
        (Soil, p.SOIL, ()),
        (Run, p.RUN, p.RUN_NO_RANGE),
    ]
    for model, ranges, none in tables:
        fields = _number_fields(model)
        if model is Run:  # its machine, operator and soil are checked as their own files
            fields = {f for f in fields if f.split(".")[0] not in ("machine", "operator", "soil")}
        covered = [r.pattern for r in ranges] + [pattern for pattern, _ in none]
        assert sorted(fields) == sorted(covered), (model.__name__, set(fields) ^ set(covered))


def test_an_operator_and_a_run_value_out_of_range_are_said(copied):
    """The run's own fields are checked too (the operator's as well, by the same table walk):
    an rtol of 0.5 is a warning naming the run file and the field; --strict refuses it."""
    run = copied / "pendulum_run.yaml"
    result = runner.invoke(app, ["validate", str(run)])
    assert result.exit_code == 0 and "warning" not in result.output, result.output
    run.write_text(run.read_text() + "solver: {rtol: 0.5}\n")
    result = runner.invoke(app, ["validate", str(run)])
    warnings = [line for line in result.output.splitlines() if line.startswith("warning:")]
    assert warnings == [
        f"warning: {run}: solver.rtol: 0.5 - is outside the plausible range "
        "1e-10–0.01 - for an integrator's relative tolerance"
    ], result.output
    _one_line_error(runner.invoke(app, ["validate", "--strict", str(run)]), "solver.rtol")


def test_validate_checks_every_case_of_a_sweep(tmp_path):
    """validate expands a sweep and loads every case as its worker would: a bad value in one
    case and a misspelt parameter path are reported with the sweep file, the case and the
    field; a missing base file too."""
    doc = {
        "name": "bad",
        "base": str(ROOT / "configs" / "runs" / "dig_table1.yaml"),
        "parameters": [{"grid": {"dig.pile_distance": [0.2, -0.3], "dig.critical_spead": [0.5]}}],
    }
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(doc))
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2 and "Traceback" not in result.output
    lines = result.output.strip().splitlines()
    assert all(line.startswith(f"{path}: case c000") for line in lines)
    assert (
        sum(
            "dig.critical_spead: unknown field (did you mean 'critical_speed'?)" in x for x in lines
        )
        == 2
    )
    assert sum("dig.pile_distance" in x for x in lines) == 1
    path.write_text(yaml.safe_dump({**doc, "base": "missing.yaml"}))
    _one_line_error(runner.invoke(app, ["validate", str(path)]), "base", "file not found")


RUN_DOC = yaml.safe_load((DATA / "pendulum_run.yaml").read_text())
RUN_PATHS = sorted(_numeric_paths(RUN_DOC), key=str)
OPERATOR_DOC = yaml.safe_load((DATA / "pendulum_operator.yaml").read_text())
OPERATOR_PATHS = sorted(_numeric_paths(OPERATOR_DOC), key=str)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    which=st.sampled_from(["run", "operator"]),
    pick=st.integers(min_value=0, max_value=10_000),
    junk=_JUNK,
)
def test_any_number_of_the_run_or_operator_replaced_by_junk(tmp_path_factory, which, pick, junk):
    """Property: the same contract for the run and operator files, through `validate` of the
    run (which also assembles the initial pose and checks the strokes): exit 0, or exit 2 with
    a first line naming the run file, never a traceback."""
    tmp = tmp_path_factory.mktemp("mutrun")
    for name in ("pendulum_run.yaml", "pendulum_operator.yaml", "pendulum_hydraulic.yaml"):
        shutil.copy(DATA / name, tmp / name)
    name, base, paths = (
        ("pendulum_run.yaml", RUN_DOC, RUN_PATHS)
        if which == "run"
        else ("pendulum_operator.yaml", OPERATOR_DOC, OPERATOR_PATHS)
    )
    doc = yaml.safe_load(yaml.safe_dump(base))
    path = paths[pick % len(paths)]
    node = doc
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = junk
    (tmp / name).write_text(yaml.safe_dump(doc))
    result = runner.invoke(app, ["validate", str(tmp / "pendulum_run.yaml")])
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    if result.exit_code != 0:
        assert result.exit_code == 2, result.output
        assert str(tmp / "pendulum_run.yaml") in result.output.strip().splitlines()[0]
