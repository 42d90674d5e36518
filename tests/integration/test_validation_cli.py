"""`loadcalc validate` on bad machine files: every problem as one line naming file and field,
exit code 2, no traceback; and `loadcalc validate` / `kinematics` on good files."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from loadcalc.cli import app
from tests.conftest import DATA, MACHINES, ROOT

runner = CliRunner()

# file → (field, words of the reason) for every line expected
BAD = {
    "bad_unknown_body.yaml": [
        ("joints.J1.between[1]", "unknown body 'grund' (did you mean 'ground'?)")
    ],
    "bad_unknown_point.yaml": [
        ("cylinders.lift.rod_end", "unknown point 'J6' of 'arm' (did you mean 'J5'?)")
    ],
    "bad_negative_mass.yaml": [("bodies.arm.mass", "greater than 0")],
    "bad_zero_inertia.yaml": [("cylinders.lift.barrel.inertia", "greater than 0")],
    "bad_stroke.yaml": [("cylinders.lift", "length_min 1.7 m must be below length_max 1.6 m")],
    "bad_mobility.yaml": [
        ("joints", "mobility (Gruebler) is -1 but the machine has 1 cylinder(s)")
    ],
    "bad_assembly.yaml": [("cylinders", "lift = 2.300 m (2 of the 9 grid points)")],
    "bad_near_singular.yaml": [("cylinders", "constraint Jacobian near singular")],
    "bad_malformed.yaml": [("line 7, column 7", "malformed YAML")],
    "bad_several.yaml": [
        ("bodies.arm.mass", "greater than 0"),
        ("bodies.arm.mass_center", "unknown field (did you mean 'mass_centre'?)"),
        ("cylinders.lift", "length_min 1.7 m must be below length_max 1.6 m"),
        ("cylinders.lift.rod_end", "unknown point 'J6'"),
    ],
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_machine_file_gives_one_line_errors_and_exit_2(name):
    path = DATA / name
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    assert "Traceback" not in result.output
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    for field, reason in BAD[name]:
        assert any(ln.startswith(f"{path}: {field}: ") and reason in ln for ln in lines), (
            field,
            reason,
            lines,
        )


def test_missing_file_is_a_clear_error():
    result = runner.invoke(app, ["validate", str(DATA / "no_such_machine.yaml")])
    assert result.exit_code == 2
    assert result.output.strip() == f"{DATA / 'no_such_machine.yaml'}: file not found"


@pytest.mark.parametrize("name", list(MACHINES))
def test_shipped_and_test_machines_validate(name):
    result = runner.invoke(app, ["validate", str(MACHINES[name])])
    assert result.exit_code == 0, result.output
    assert result.output.strip().endswith("ok")


SHIPPED = sorted(
    str(p.relative_to(ROOT))
    for sub in ("soils", "operators", "runs", "sweeps")
    for p in (ROOT / "configs" / sub).glob("*.yaml")
)


@pytest.mark.parametrize("name", SHIPPED)
def test_every_shipped_config_validates(name):
    """Soil, operator, run and sweep files are recognised by their keys and pass their checks."""
    result = runner.invoke(app, ["validate", str(ROOT / name)])
    assert result.exit_code == 0, result.output
    assert result.output.strip().endswith("ok")


def test_a_dig_operator_with_a_reversed_band_is_a_clear_error(tmp_path):
    text = (ROOT / "configs" / "operators" / "dig_short_cycle.yaml").read_text()
    bad = tmp_path / "op.yaml"
    bad.write_text(text.replace("speed_band: [0.25, 0.5]", "speed_band: [0.5, 0.25]"))
    result = runner.invoke(app, ["validate", str(bad)])
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{bad}: dig: speed_band")


def _run_file(tmp_path, first_line: str):
    """The shipped boom-cycle run file with ``first_line`` on top, beside the shipped files."""
    runs = ROOT / "configs" / "runs"
    text = (runs / "boom_cycle.yaml").read_text()
    text = text.replace("../machines/", f"{ROOT}/configs/machines/")
    text = text.replace("../operators/", f"{ROOT}/configs/operators/")
    path = tmp_path / "run.yaml"
    path.write_text(first_line + "\n" + text.replace("../../out/", f"{tmp_path}/out/"))
    return path


def test_a_run_file_may_carry_a_description(tmp_path):
    """Every input file takes a free-text description; a run file too (it used to be refused
    as an unknown field 'description' with the advice to write 'description')."""
    path = _run_file(tmp_path, 'description: "the boom cycle, annotated"')
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize(
    ("line", "field", "reason"),
    [
        ("descripton: x", "descripton", "unknown field (did you mean 'description'?)"),
        ("duraton: 3.0", "duraton", "unknown field (did you mean 'duration'?)"),
        ("bore: 0.1", "bore", "unknown field"),  # a cylinder's field, not a run's
    ],
)
def test_a_misspelt_key_is_matched_against_the_fields_of_its_own_place(
    tmp_path, line, field, reason
):
    """The suggestion comes from the fields valid where the key stands, never the key itself
    and never a field of another section."""
    path = _run_file(tmp_path, line)
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert lines == [f"{path}: {field}: {reason}"], lines
