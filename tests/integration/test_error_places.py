"""Every error names the place that caused it (docs/errors.md): the dotted field, the whole
file chain of an included file, ``--set`` when an override caused it, the sweep file, case and
parameter block of a bad case (before any case runs); inputs are bounded before they are read;
an allocation sized by the input is checked before it is made; a run that makes no progress
ends with one line within its stated bound."""

from __future__ import annotations

import os
import shutil
import time

import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.cli import app
from tests.conftest import DATA, ROOT

runner = CliRunner()
NAMES = ("pendulum_run.yaml", "pendulum_operator.yaml", "pendulum_hydraulic.yaml")


def _one_line(result, *needles: str) -> str:
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in result.output, result.output
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


@pytest.fixture()
def copied(tmp_path):
    for name in NAMES:
        shutil.copy(DATA / name, tmp_path / name)
    return tmp_path


def _run(copied, *extra):
    out = copied / "out"
    result = runner.invoke(app, ["run", str(copied / "pendulum_run.yaml"), "-o", str(out), *extra])
    return result, out


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "fifo", "directory"])
def test_a_device_fifo_or_directory_is_refused_before_it_is_read(copied, device):
    """machine: /dev/zero (or a FIFO, which would block an open; or a directory): one line
    through the chain, at once (a FIFO with no writer would hang any read)."""
    if device == "fifo":
        device = str(copied / "pipe.yaml")
        os.mkfifo(device)
    elif device == "directory":
        device = str(copied)
    run = copied / "pendulum_run.yaml"
    run.write_text(run.read_text().replace("pendulum_hydraulic.yaml", device))
    start = time.perf_counter()
    result, out = _run(copied)
    what = "a directory" if device == str(copied) else "not a regular file"
    _one_line(result, f"{run} → machine {device}", what)
    assert time.perf_counter() - start < 30.0 and not out.exists()


def test_an_oversized_file_is_refused_by_its_size(copied):
    """A 44 MB operator file is refused from its size, before a byte is parsed."""
    big = copied / "pendulum_operator.yaml"
    with open(big, "a", encoding="utf-8") as fh:
        fh.write(("# " + "x" * 1000 + "\n") * 45_000)
    result, out = _run(copied)
    _one_line(result, "pendulum_operator.yaml", "MiB", "at most 1.0 MiB")
    assert not out.exists()


def test_a_field_of_an_included_file_is_named_by_its_dotted_path(copied):
    """bodies.arm.mass: the key is part of the field, not of the reason."""
    machine = copied / "pendulum_hydraulic.yaml"
    machine.write_text(machine.read_text().replace("mass: 1800.0", "mass: heavy"))
    result, _ = _run(copied)
    line = _one_line(result, "pendulum_hydraulic.yaml: bodies.arm.mass: expected a number")
    assert line.startswith(f"{copied / 'pendulum_run.yaml'} → machine ")


@pytest.mark.parametrize(
    ("override", "line"),
    [
        ("solver.nosuch=1", "--set: solver.nosuch: unknown field"),
        ("machine.bodies.arm.mass=heavy", "--set: machine.bodies.arm.mass: expected a number"),
        ("machine.bodies.arm.mass=-3", "--set: machine.bodies.arm.mass: Input should be greater"),
        ("machine=nowhere.yaml", "--set: machine: file not found: nowhere.yaml"),
    ],
)
def test_a_problem_an_override_caused_names_the_override(copied, override, line):
    result, out = _run(copied, "--set", override)
    assert _one_line(result).startswith(line)
    assert not out.exists()


def test_an_override_may_swap_the_machine_file(copied):
    """--set machine=PATH replaces the run file's reference (relative to the run file, as its
    own): a problem of the new file is named through the chain with the new file."""
    other = copied / "other.yaml"
    other.write_text((copied / "pendulum_hydraulic.yaml").read_text().replace("1800.0", "-1"))
    result, _ = _run(copied, "--set", "machine=other.yaml")
    _one_line(result, f"→ machine {other}: bodies.arm.mass")
    assert "pendulum_hydraulic" not in result.output


def test_a_bad_case_names_the_sweep_file_its_case_and_block_before_any_case_runs(tmp_path):
    doc = {
        "name": "bad",
        "base": str(ROOT / "configs" / "runs" / "dig_table1.yaml"),
        "parameters": [
            {"zip": {"operator.dig.band_gain.lift": [2.0, 4.0]}},
            {"cases": [{"operator.dig.nosuch": 1}]},
        ],
    }
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump(doc))
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(sweep), "-o", str(out)])
    assert result.exit_code == 2 and not out.exists(), result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 2  # both cases of the bad block, each with its name
    for line in lines:
        assert line.startswith(f"{sweep}: case c000")
        assert ": parameters[1].cases: operator.dig.nosuch: unknown field" in line


def test_an_allocation_beyond_memory_is_refused_before_it_is_made(copied):
    """max_samples raised on purpose to 1e14 still cannot make the run allocate 131 TiB: the
    samples' memory is checked against the machine's before anything is allocated."""
    result, out = _run(
        copied, "--set", "limits.max_samples=100000000000000", "--set", "output_interval=1e-12"
    )
    _one_line(result, "output_interval", "GiB", "more than half of this machine's")
    assert not out.exists()


def test_a_run_that_spends_its_work_bound_ends_as_no_progress(copied):
    """The compiled integrator counts its right-hand-side calls: past limits.max_rhs_calls the
    run ends with one line naming the limit and the time reached; nothing is written."""
    result, out = _run(copied, "--set", "limits.max_rhs_calls=500")
    _one_line(result, "solver", "no progress", "limits.max_rhs_calls")
    assert not out.exists()


def test_a_scipy_run_past_its_wall_clock_bound_ends_as_no_progress(copied):
    result, out = _run(copied, "--set", "solver.method=RK45", "--set", "limits.max_wall_time=1e-6")
    _one_line(result, "solver: no progress", "limits.max_wall_time")
    assert not out.exists()


def test_overlapping_stop_blocks_are_refused_by_validate():
    """Blocks that leave the hinge no free range: validate says so, with both stops."""
    machine = yaml.safe_load((ROOT / "configs" / "machines" / "powerllel_loader.yaml").read_text())
    machine["stops"]["dump"]["contact_angle_deg"] = 70.0  # past the roll-back block's 62.7°
    path = DATA.parent / ".overlap.yaml"
    try:
        path.write_text(yaml.safe_dump(machine))
        result = runner.invoke(app, ["validate", str(path)])
    finally:
        path.unlink(missing_ok=True)
    _one_line(result, "stops.dump.contact_angle_deg", "'rollback'", "overlap")


def test_a_pressure_no_relief_allows_is_flagged_suspect(tmp_path):
    """A 1 m² valve on the boom cycle drives the lift chamber to 11.7× the relief setting and
    the pins to 8 MN: the run says so (stderr, one line per channel, and on its result line),
    results.h5 records it; the shipped cycle has none (loadcalc.loads.suspect)."""
    import h5py

    run = str(ROOT / "configs" / "runs" / "boom_cycle.yaml")
    big = "machine.hydraulics.functions.lift.valve_area=[0.0, 1.0, 1.0, 1.0]"
    result = runner.invoke(app, ["run", run, "--set", big, "-o", str(tmp_path / "big")])
    assert result.exit_code == 0, result.output
    lines = [x for x in result.output.splitlines() if x.startswith("suspect: ")]
    pressure = next(x for x in lines if "cylinder.lift.pressure_piston" in x)
    assert "× the highest relief setting (28 MPa)" in pressure
    assert any("joint.J3.resultant" in x for x in lines)
    assert "suspect: beyond every" in result.output
    with h5py.File(tmp_path / "big" / "results.h5", "r") as f:
        recorded = [s.decode() if isinstance(s, bytes) else s for s in f.attrs["suspect"]]
    assert [f"suspect: {s}" for s in recorded] == lines
    result = runner.invoke(app, ["run", run, "-o", str(tmp_path / "nominal")])
    assert result.exit_code == 0 and "suspect" not in result.output
    with h5py.File(tmp_path / "nominal" / "results.h5", "r") as f:
        assert len(f.attrs["suspect"]) == 0


def test_the_suspect_bounds_against_the_circuit():
    """The bounds come from the circuit: the highest relief setting (pump or port), the stall
    force count·p·πD²/4 and the annulus intensification D²/(D² − d²), here against hand
    values of the Powerllel loader's file."""
    import math

    from loadcalc.config.loader import load_machine, read_yaml
    from loadcalc.loads.suspect import highest_relief, intensification, stall_forces

    m = load_machine(ROOT / "configs" / "machines" / "powerllel_loader.yaml")
    doc = read_yaml(ROOT / "configs" / "machines" / "powerllel_loader.yaml")  # YAML 1.2 floats
    h = doc["hydraulics"]
    settings = [h["pump"]["relief_pressure"]] + [
        f["port_relief_pressure"] for f in h["functions"].values() if "port_relief_pressure" in f
    ]
    assert highest_relief(m) == max(settings)
    for name, c in doc["cylinders"].items():
        area = math.pi * c["bore"] ** 2 / 4.0
        assert math.isclose(stall_forces(m)[name], c["count"] * max(settings) * area)
        ratio = c["bore"] ** 2 / (c["bore"] ** 2 - c["rod_diameter"] ** 2)
        assert math.isclose(intensification(m, name), ratio)


def test_a_machine_too_large_to_derive_is_refused_at_once(tmp_path):
    """206 bodies: refused by its size before its connectivity is walked or its equations
    derived (which would take hours), naming the file and the field."""
    machine = yaml.safe_load((ROOT / "configs" / "machines" / "powerllel_loader.yaml").read_text())
    for i in range(200):
        machine["bodies"][f"extra{i}"] = {
            "mass": 10.0,
            "inertia": 1.0,
            "mass_centre": [0.0, 0.0],
            "points": {"a": [0.0, 0.0]},
        }
    path = tmp_path / "big.yaml"
    path.write_text(yaml.safe_dump(machine))
    start = time.perf_counter()
    result = runner.invoke(app, ["validate", str(path)])
    _one_line(result, f"{path}: bodies: 206 bodies, more than the 24")
    assert time.perf_counter() - start < 10.0


def test_a_latin_hypercube_beyond_max_cases_is_refused_before_it_is_drawn(tmp_path):
    """10^12 samples would allocate terabytes before the case count is checked: refused from
    the sample count, at once, naming the block."""
    doc = {
        "name": "huge",
        "base": str(ROOT / "configs" / "runs" / "dig_table1.yaml"),
        "parameters": [
            {
                "latin_hypercube": {
                    "samples": 10**12,
                    "seed": 1,
                    "ranges": {"dig.pile_distance": [0.1, 0.3]},
                }
            }
        ],
    }
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump(doc))
    start = time.perf_counter()
    result = runner.invoke(app, ["sweep", str(sweep), "-o", str(tmp_path / "out")])
    _one_line(result, str(sweep), "parameters[0].latin_hypercube.samples", "max_cases")
    assert time.perf_counter() - start < 10.0 and not (tmp_path / "out").exists()


def test_a_servo_reference_table_beyond_max_samples_is_refused():
    """A servo's reference tables are sized by duration / sample_interval: bounded by
    limits.max_samples before they are made."""
    run = ROOT / "configs" / "runs" / "backhoe_case3_servo.yaml"
    result = runner.invoke(app, ["validate", str(run)], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    from loadcalc.config.loader import load_run
    from loadcalc.core.errors import ConfigError

    with pytest.raises(ConfigError) as caught:
        load_run(run, ("operator.servo.sample_interval=1e-9",))
    assert "operator.servo.sample_interval" in str(caught.value)
    assert "limits.max_samples" in str(caught.value)


@pytest.mark.parametrize(
    "args",
    [
        ["validate", str(ROOT / "configs" / "machines" / "zbar_loader.yaml"), "--grid", "100000"],
        ["sweep", str(ROOT / "configs" / "sweeps" / "ci_small.yaml"), "-o", "x", "--workers", "0"],
    ],
)
def test_an_option_sized_beyond_its_bound_is_refused(args):
    """A stroke grid of 10^5 points per stroke would allocate 10^10 poses: option bounds."""
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and "Traceback" not in result.output
    assert "Invalid value for '--" in result.output


def test_a_sweep_says_which_cases_are_suspect(tmp_path):
    """A sweep case whose pressure no relief allows (a 1 m² lift valve on the boom cycle) is
    named on stderr and counted on the summary line, and its manifest entry records why; the
    nominal case has none."""
    import json

    doc = {
        "name": "valves",
        "base": str(ROOT / "configs" / "runs" / "boom_cycle.yaml"),
        "parameters": [
            {
                "cases": [
                    {},
                    {"machine.hydraulics.functions.lift.valve_area": [0.0, 1.0, 1.0, 1.0]},
                ]
            }
        ],
    }
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump(doc))
    out = tmp_path / "out"
    result = runner.invoke(app, ["sweep", str(sweep), "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "1 with suspect peaks (not design loads)" in result.output
    entries = json.loads((out / "manifest.json").read_text())["cases"]
    flagged = {n: e.get("suspect", []) for n, e in entries.items()}
    assert sorted(len(v) > 0 for v in flagged.values()) == [False, True]
    name = next(n for n, v in flagged.items() if v)
    assert any("cylinder.lift.pressure_piston reaches" in s for s in flagged[name])
    assert f"case {name} suspect: cylinder.lift.pressure_piston" in result.output
