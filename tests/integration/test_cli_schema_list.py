"""CLI conventions: `loadcalc schema` (JSON Schema of the input files as written, with units
and the plausible ranges as notes), `loadcalc list soils|channels`, the global -q/-v options
and shell completion."""

from __future__ import annotations

import copy
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import h5py
import jsonschema
import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.cli import common as cli_common
from loadcalc.config import loader, plausible
from loadcalc.core.errors import ConfigError
from loadcalc.core.jit import cache_dir
from loadcalc.loads.channels import channel_unit
from tests.conftest import DATA, ROOT

runner = CliRunner()
RUN = DATA / "pendulum_run.yaml"
WIDE = {"COLUMNS": "400"}  # one table row per console line
SHIPPED = {
    "machine": "machines",
    "run": "runs",
    "operator": "operators",
    "soil": "soils",
    "sweep": "sweeps",
    "catalogue": "loadcases",
}
HEAD = ("channel", "kind", "case", "time", "value", "unit", "phase", "mechanism")  # not channels


def _schema(kind: str) -> dict:
    result = runner.invoke(app, ["schema", kind])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def _validator(kind: str):
    schema = _schema(kind)
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    return jsonschema.Draft202012Validator(schema)


def _rows(text: str) -> list[list[str]]:
    """The body rows of a rich table (cells between │)."""
    return [[c.strip() for c in line.split("│")[1:-1]] for line in text.splitlines() if "│" in line]


def _header(text: str) -> list[str]:
    line = next(line for line in text.splitlines() if line.startswith("┃"))
    return [c.strip() for c in line.split("┃")[1:-1]]


# --- schema ---------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", list(SHIPPED))
def test_schema_is_draft_2020_12_and_every_shipped_file_of_its_kind_meets_it(kind):
    """Each shipped file as written (parsed with YAML 1.2 floats, `2.0e9` a number, as the
    editors' YAML servers read it; PyYAML's safe_load would read it as text) is valid."""
    validator = _validator(kind)
    files = sorted((ROOT / "configs" / SHIPPED[kind]).glob("*.yaml"))
    assert files
    for path in files:
        data = loader.read_yaml(path)
        assert loader.file_kind(data) == kind, path
        errors = [f"{'.'.join(map(str, e.path))}: {e.message}" for e in validator.iter_errors(data)]
        assert not errors, (path, errors)


def test_schema_refuses_a_negative_mass_as_loadcalc_does():
    validator = _validator("machine")
    data = loader.read_yaml(ROOT / "configs" / "machines" / "powerllel_loader.yaml")
    body = next(iter(data["bodies"]))
    bad = copy.deepcopy(data)
    bad["bodies"][body]["mass"] = -1800.0
    errors = list(validator.iter_errors(bad))
    assert [list(e.path) for e in errors] == [["bodies", body, "mass"]]
    assert errors[0].validator == "exclusiveMinimum"
    with pytest.raises(ConfigError, match=rf"bodies\.{body}\.mass"):
        loader.machine_from_data(bad, "bad.yaml")
    bad = copy.deepcopy(data)
    bad["bodies"][body]["masss"] = 1.0  # an unknown key, refused by both
    assert any(e.validator == "additionalProperties" for e in validator.iter_errors(bad))
    bad = copy.deepcopy(data)
    bad["bodies"]["2nd boom"] = bad["bodies"][body]  # not a name: refused by both
    assert any(e.validator == "additionalProperties" for e in validator.iter_errors(bad))
    with pytest.raises(ConfigError, match="2nd boom"):
        loader.machine_from_data(bad, "bad.yaml")
    bad = copy.deepcopy(data)
    bad["gravity"] = True  # a bool is not a number, for loadcalc either
    assert any(list(e.path) == ["gravity"] for e in validator.iter_errors(bad))


def test_run_schema_takes_the_referenced_files_as_paths_like_the_loader(tmp_path):
    validator = _validator("run")
    runs = ROOT / "configs" / "runs"
    data = loader.read_yaml(runs / "boom_cycle.yaml")
    assert validator.is_valid(data) and isinstance(data["machine"], str)
    inline = {
        **data,
        "machine": loader.read_yaml(ROOT / "configs" / "machines" / "zbar_loader.yaml"),
        "operator": str((runs / data["operator"]).resolve()),
    }
    assert not validator.is_valid(inline)
    assert validator.is_valid({**inline, "machine": "../machines/zbar_loader.yaml"})
    path = tmp_path / "inline.yaml"
    path.write_text(yaml.safe_dump(inline))
    with pytest.raises(ConfigError, match="machine: must be the path of a file"):
        loader.load_run(path)


def _numeric(node: dict) -> bool:
    if node.get("type") in ("number", "integer"):
        return True
    for key in ("anyOf", "prefixItems"):
        if any(_numeric(n) for n in node.get(key, ())):
            return True
    return any(isinstance(node.get(k), dict) and _numeric(node[k]) for k in ("items",))


def _fields(schema: dict):
    """(name, schema, description) of every field, and of the values of a mapping field
    (described by the mapping's description unless they have their own)."""
    for where in [schema, *schema.get("$defs", {}).values()]:
        for name, node in where.get("properties", {}).items():
            text = node.get("description", "")
            yield f"{where.get('title')}.{name}", node, text
            values = [*node.get("patternProperties", {}).values()]
            if isinstance(node.get("additionalProperties"), dict):
                values.append(node["additionalProperties"])
            for value in values:
                yield f"{where.get('title')}.{name}.*", value, value.get("description", text)


@pytest.mark.parametrize("kind", list(SHIPPED))
def test_every_numeric_field_states_its_unit(kind):
    fields = list(_fields(_schema(kind)))
    missing = [
        name for name, node, text in fields if _numeric(node) and not re.search(r"\[[^\]]+\]", text)
    ]
    assert not missing
    assert sum(_numeric(node) for _, node, _ in fields) >= 5


def test_plausible_ranges_are_notes_not_limits():
    """Every range of config/plausible.py is on its field as x-plausible (and in its
    description); a value outside it stays valid for the schema, as it is for loadcalc (a
    warning), while the hard limit gt=0 is a limit in both."""
    for kind, ranges in (("machine", plausible.MACHINE), ("soil", plausible.SOIL)):
        schema = _schema(kind)
        noted = {e["path"]: (e["low"], e["high"], e["unit"]) for e in schema["x-plausible"]}
        assert noted == {r.pattern: (r.low, r.high, r.unit) for r in ranges}
    schema = _schema("machine")
    mass = schema["$defs"]["Body"]["properties"]["mass"]
    assert mass["x-plausible"] == [
        {"path": "bodies.*.mass", "low": 5.0, "high": 5.0e4, "unit": "kg", "for": "a linkage body"}
    ]
    assert "[kg]" in mass["description"] and "plausible 5–50000 kg" in mass["description"]
    assert "minimum" not in mass and mass["exclusiveMinimum"] == 0
    part = schema["$defs"]["CylinderPart"]["properties"]["mass"]  # barrel and rod share it
    assert [e["path"] for e in part["x-plausible"]] == [
        "cylinders.*.barrel.mass",
        "cylinders.*.rod.mass",
    ]
    validator = jsonschema.Draft202012Validator(schema)
    data = loader.read_yaml(ROOT / "configs" / "machines" / "powerllel_loader.yaml")
    body = next(iter(data["bodies"]))
    light = copy.deepcopy(data)
    light["bodies"][body]["mass"] = 1.0  # below the plausible 5 kg
    assert validator.is_valid(light)
    assert [w.field for w in plausible.machine_warnings(light, "x")] == [f"bodies.{body}.mass"]
    soil = jsonschema.Draft202012Validator(_schema("soil"))
    lete = loader.read_yaml(ROOT / "configs" / "soils" / "lete_sand.yaml")
    assert soil.is_valid({**lete, "density": 900.0})  # implausible, not invalid
    assert not soil.is_valid({**lete, "phi_deg": 95.0})  # lt=90 in the model: invalid


def test_a_wrong_kind_is_a_usage_error_naming_the_choices():
    for args in (["schema", "machin"], ["list", "soil"]):
        result = runner.invoke(app, args, env=WIDE)
        assert result.exit_code == 2
    result = runner.invoke(app, ["schema", "machin"], env=WIDE)
    assert "'machine', 'run', 'operator', 'soil', 'sweep', 'catalogue'" in result.output
    assert "'soils', 'channels'" in runner.invoke(app, ["list", "x"], env=WIDE).output


# --- list soils -----------------------------------------------------------------------------

COLUMNS = {  # header shown → key of the soil file
    "name": "name",
    "moisture [%]": "moisture_pct",
    "γ density [kg/m³]": "density",
    "φ [deg]": "phi_deg",
    "δ soil–tool [deg]": "delta_deg",
    "θ repose [deg]": "repose_deg",
    "c cohesion [Pa]": "cohesion",
    "c_a adhesion [Pa]": "adhesion",
    "q surcharge [Pa]": "surcharge",
    "n [-]": "bekker_n",
    "k_c [N/m^(n+1)]": "bekker_kc",
    "k_φ [N/m^(n+2)]": "bekker_kphi",
}


def _check_listed(output: str, files: list[Path]) -> None:
    assert _header(output) == list(COLUMNS)  # the units survive rich markup
    rows = {r[0]: dict(zip(COLUMNS.values(), r, strict=True)) for r in _rows(output)}
    expected = {d["name"]: d for d in (yaml.safe_load(f.read_text()) for f in files)}
    assert sorted(rows) == sorted(expected)
    for name, row in rows.items():
        for key, shown in row.items():
            value = expected[name].get(key, 0.0 if key == "surcharge" else None)
            if key == "name":
                assert shown == value
            elif value is None:
                assert shown == "–", (name, key)
            else:
                assert float(shown) == pytest.approx(float(value), rel=1e-5), (name, key)


def test_list_soils_shows_every_shipped_soil_with_its_values():
    result = runner.invoke(app, ["list", "soils"], env=WIDE)
    assert result.exit_code == 0, result.output
    files = sorted((ROOT / "configs" / "soils").glob("*.yaml"))
    assert len(files) == 19
    _check_listed(result.stdout, files)


def test_list_soils_of_another_library_and_a_bad_soil(tmp_path):
    lete = yaml.safe_load((ROOT / "configs" / "soils" / "lete_sand.yaml").read_text())
    one = {**lete, "name": "pit_a", "density": 1712.5, "moisture_pct": 12.0}
    two = {**lete, "name": "pit_b", "bekker_kphi": 1234567.0}
    for doc in (one, two):
        (tmp_path / f"{doc['name']}.yaml").write_text(yaml.safe_dump(doc))
    result = runner.invoke(app, ["list", "soils", str(tmp_path)], env=WIDE)
    assert result.exit_code == 0, result.output
    _check_listed(result.stdout, sorted(tmp_path.glob("*.yaml")))
    result = runner.invoke(app, ["list", "soils", str(tmp_path / "pit_a.yaml")], env=WIDE)
    assert [r[0] for r in _rows(result.stdout)] == ["pit_a"]
    (tmp_path / "pit_c.yaml").write_text(yaml.safe_dump({**lete, "name": "pit_c", "density": -1}))
    result = runner.invoke(app, ["list", "soils", str(tmp_path)], env=WIDE)
    assert result.exit_code == 2 and "pit_c.yaml: density" in result.stderr


# --- list channels --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "o"
    result = runner.invoke(app, ["run", str(RUN), "-o", str(out), "--set", "duration=0.2"])
    assert result.exit_code == 0, result.output
    return out


def _columns(h5: Path, table: str) -> list[str]:
    with h5py.File(h5, "r") as f:
        return [n for n in f[table].dtype.names if n not in HEAD]


def test_list_channels_of_a_run_are_the_concurrent_columns_of_its_peak_table(run_dir):
    result = runner.invoke(app, ["list", "channels", str(run_dir)], env=WIDE)
    assert result.exit_code == 0, result.output
    assert _header(result.stdout) == ["channel", "unit", "what it is"]
    rows = _rows(result.stdout)
    names = _columns(run_dir / "results.h5", "peaks")
    assert [r[0] for r in rows] == names and len(names) > 20
    assert [r[1] for r in rows] == [channel_unit(n) or "-" for n in names]
    assert all(r[2] for r in rows)  # each says what it is
    with h5py.File(run_dir / "results.h5", "r") as f:  # on/by as the file records them
        for r in rows:
            if r[0].startswith("joint.") and r[0].endswith(".fx"):
                attrs = f["joints"][r[0].split(".")[1]].attrs
                assert f"on {attrs['on']} by {attrs['by']}" in r[2], r
    by_file = runner.invoke(app, ["list", "channels", str(run_dir / "results.h5")], env=WIDE)
    assert by_file.stdout == result.stdout
    assert runner.invoke(app, ["list", "channels"]).exit_code == 2
    missing = runner.invoke(app, ["list", "channels", str(run_dir / "nothing")])
    assert missing.exit_code == 2 and "nothing" in missing.stderr


def test_list_channels_of_a_sweep_are_the_concurrent_columns_of_its_extremes(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(
        f"name: tiny\nbase: {RUN}\nparameters:\n  - grid:\n      duration: [0.2, 0.25]\n"
    )
    out = tmp_path / "s"
    result = runner.invoke(app, ["sweep", str(sweep), "-o", str(out)])
    assert result.exit_code == 0, result.output
    listed = runner.invoke(app, ["list", "channels", str(out / "extremes.h5")], env=WIDE)
    assert listed.exit_code == 0, listed.output
    assert [r[0] for r in _rows(listed.stdout)] == _columns(out / "extremes.h5", "extremes")


# --- -q / -v --------------------------------------------------------------------------------


def test_quiet_keeps_the_result_line_and_verbose_adds_detail_on_stderr(run_dir):
    args = ["run", str(RUN), "-o", str(run_dir), "--set", "duration=0.2"]
    normal = runner.invoke(app, args, env=WIDE)
    quiet = runner.invoke(app, ["-q", *args], env=WIDE)
    verbose = runner.invoke(app, ["--verbose", *args], env=WIDE)
    assert normal.exit_code == quiet.exit_code == verbose.exit_code == 0
    wrote = f"wrote {run_dir / 'results.h5'} and {run_dir / 'peaks.csv'}"
    assert "peak loads" in normal.stdout and wrote in normal.stdout
    assert quiet.stdout.strip() == wrote  # no table: the result line only
    assert verbose.stdout == normal.stdout  # stdout unchanged: the detail goes to stderr
    for line in (
        f"cache directory: {cache_dir()}",
        f"machine file: {(DATA / 'pendulum_hydraulic.yaml').resolve()}",
        f"output directory: {run_dir.resolve()}",
        "simulated 0.2 s in ",
    ):
        assert line in verbose.stderr, line
    assert "cache directory" not in normal.stderr
    ok = runner.invoke(app, ["-q", "validate", str(RUN)])
    assert ok.exit_code == 0 and ok.stdout.strip() == "ok"
    both = runner.invoke(app, ["-q", "-v", "validate", str(RUN)])
    assert both.exit_code == 2 and "not both" in both.output
    assert "peak loads" in runner.invoke(app, args, env=WIDE).stdout  # quiet did not stick


def test_quiet_turns_spinners_and_progress_bars_off():
    """Every spinner and progress bar shows only when stderr is a terminal; quiet stderr
    says it is none."""
    console = type(cli_common.err)(force_terminal=True)
    before = cli_common.settings.verbosity
    try:
        cli_common.settings.verbosity = cli_common.NORMAL
        assert console.is_terminal
        cli_common.settings.verbosity = cli_common.QUIET
        assert not console.is_terminal
    finally:
        cli_common.settings.verbosity = before


# --- completion -----------------------------------------------------------------------------

LOADCALC = Path(sys.executable).parent / "loadcalc"


def _complete(words: str, cword: int) -> list[str]:
    env = {**os.environ, "_LOADCALC_COMPLETE": "complete_bash"}
    env.update(COMP_WORDS=words, COMP_CWORD=str(cword))
    done = subprocess.run([LOADCALC], env=env, capture_output=True, text=True, timeout=60)
    return done.stdout.split()


def test_shell_completion_script_and_choices():
    assert LOADCALC.exists()
    shown = subprocess.run(  # from bash (not exec'd, so bash is the parent shell)
        ["bash", "-c", f"'{LOADCALC}' --show-completion; true"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert "complete -o default -F _loadcalc_completion loadcalc" in shown.stdout
    assert "_LOADCALC_COMPLETE=complete_bash" in shown.stdout
    kinds = ["machine", "run", "operator", "soil", "sweep", "catalogue"]
    assert _complete("loadcalc schema ", 2) == kinds
    assert _complete("loadcalc list ", 2) == ["soils", "channels"]
    assert "schema" in _complete("loadcalc sch", 1)


# --- docs/cli.md ----------------------------------------------------------------------------


def test_docs_cli_names_every_command_and_option():
    import typer.main

    text = (ROOT / "docs" / "cli.md").read_text()
    root = typer.main.get_command(app)

    def section(title: str) -> str:
        start = text.index(title)
        ends = [i for i in (text.find("\n## ", start), text.find("\n### ", start + 1)) if i > 0]
        return text[start : min(ends, default=len(text))]

    def options(cmd) -> list[str]:
        return [o for p in cmd.params for o in (*p.opts, *p.secondary_opts)]

    glob = section("## Global options")
    assert [o for o in options(root) if f"`{o}`" not in glob] == []
    for name, cmd in root.commands.items():
        part = section(f"### `loadcalc {name} ")
        missing = [o for o in options(cmd) if o.startswith("-") and f"`{o}" not in part]
        assert missing == [], (name, missing)
