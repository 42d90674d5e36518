"""A flexible member in a machine file: its schema and checks, the member model `validate`
reports (against beam theory), and the clear refusal of what it cannot do yet
(docs/flexible.md)."""

from __future__ import annotations

import math

import pytest
import yaml
from typer.testing import CliRunner

from loadcalc.cli import app
from loadcalc.config.loader import RIGID_ONLY
from tests.conftest import ROOT

runner = CliRunner()
DREDGE = ROOT / "configs" / "machines" / "backhoe_dredge.yaml"
EI, EA, MU = 3.7e9, 1.8e10, 1100.0  # a prismatic 12 m boom: [N·m²], [N], [kg/m]


def _flexible_dredge(tmp_path, **member):
    doc = yaml.safe_load(DREDGE.read_text())
    doc["bodies"]["boom"]["flexible"] = {
        "root": "J1",
        "tip": "J2",
        "sections": [
            {"length": 12.0, "bending_stiffness": EI, "axial_stiffness": EA, "mass_per_length": MU}
        ],
        **member,
    }
    path = tmp_path / "dredge.yaml"
    path.write_text(yaml.safe_dump(doc))
    return path


def test_validate_reports_the_member_against_beam_theory(tmp_path):
    """The boom clamped at J1: its first bending frequency is within 1 % of Euler–Bernoulli's
    clamped–free (1.8751)²·√(EI/μL⁴)/2π, and its tip compliance across the chord is L³/3EI
    (a jointed point mid-span, J8, J9, makes no difference to either: it is an interface, not a
    support)."""
    result = runner.invoke(app, ["validate", str(_flexible_dredge(tmp_path))])
    assert result.exit_code == 0, result.output
    line = next(x for x in result.output.splitlines() if x.startswith("bodies.boom: flexible"))
    first = float(line.split("bending ")[1].split(",")[0])
    exact = 1.875104**2 * math.sqrt(EI / (MU * 12.0**4)) / (2 * math.pi)
    assert first == pytest.approx(exact, rel=0.01)
    compliance = float(line.split("across the chord ")[1].split(" m/N")[0])
    assert compliance == pytest.approx(12.0**3 / (3 * EI), rel=0.01)  # printed to 3 digits
    beta = float(line.split("β = ")[1].split(" s")[0])
    assert beta == pytest.approx(2 * 0.01 / (2 * math.pi * exact), rel=0.01)


@pytest.mark.parametrize(
    ("member", "field", "reason"),
    [
        ({"root": "J7"}, "bodies.boom.flexible.root", "is not a point of the body"),
        (
            {
                "sections": [
                    {
                        "length": 11.0,
                        "bending_stiffness": EI,
                        "axial_stiffness": EA,
                        "mass_per_length": MU,
                    }
                ]
            },
            "bodies.boom.flexible.sections",
            "lengths sum to 11 m, the chord from J1 to J2 is 12",
        ),
        (
            {
                "sections": [
                    {
                        "length": 12.0,
                        "bending_stiffness": EI,
                        "axial_stiffness": EA,
                        "mass_per_length": 5000.0,
                    }
                ]
            },
            "bodies.boom.flexible.sections",
            "exceeds the body's mass",
        ),
        (  # 27.6 t of the 28 t boom spread along 12 m: μL³/12 alone is 3.3e5 > 3.0e5 kg·m²
            {
                "sections": [
                    {
                        "length": 12.0,
                        "bending_stiffness": EI,
                        "axial_stiffness": EA,
                        "mass_per_length": 2300.0,
                    }
                ]
            },
            "bodies.boom.inertia",
            "more rotational inertia than the body",
        ),
        ({"modes": 9}, "bodies.boom.flexible.modes", "less than or equal to 6"),
    ],
)
def test_a_bad_member_is_one_line_naming_its_field(tmp_path, member, field, reason):
    result = runner.invoke(app, ["validate", str(_flexible_dredge(tmp_path, **member))])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and reason in lines[0], lines


def test_what_a_flexible_member_cannot_do_yet_is_refused_through_the_file_chain(tmp_path):
    """A flexible tool body (the Powerllel loader's bucket) is refused by `validate` of the
    run file and by `run`, naming the field through the machine file; nothing is written; its
    stop pads are not (a stop turns with the member's hinge section). A load-case catalogue and
    the breakout of a flexible machine are refused too (their solves are static and rigid)."""
    doc = yaml.safe_load((ROOT / "configs" / "machines" / "powerllel_loader.yaml").read_text())
    bucket = doc["bodies"]["bucket"]
    root, tip = "J12", doc["tool"]["cutting_edge"]
    (ax, ay), (bx, by) = bucket["points"][root], bucket["points"][tip]
    bucket["flexible"] = {
        "root": root,
        "tip": tip,
        "sections": [
            {
                "length": round(math.hypot(bx - ax, by - ay), 4),
                "bending_stiffness": 2.0e8,
                "axial_stiffness": 4.0e9,
                "mass_per_length": 100.0,
            }
        ],
    }
    machine = tmp_path / "loader.yaml"
    machine.write_text(yaml.safe_dump(doc))
    run = yaml.safe_load((ROOT / "configs" / "runs" / "dig_table1.yaml").read_text())
    run["machine"] = str(machine)
    for key in ("operator", "soil"):
        run[key] = str(ROOT / "configs" / "runs" / run[key])
    path = tmp_path / "run.yaml"
    path.write_text(yaml.safe_dump(run))
    out = tmp_path / "out"
    for args in (["run", str(path), "-o", str(out)], ["validate", str(path)]):
        result = runner.invoke(app, args)
        assert result.exit_code == 2, result.output
        lines = result.output.strip().splitlines()
        assert all(line.startswith(f"{path} → machine {machine}: ") for line in lines), lines
        assert len(lines) == 1
        assert "bodies.bucket.flexible: the tool's body carries the payload" in lines[0]
    assert not out.exists()
    catalogue = yaml.safe_load(
        (ROOT / "configs" / "loadcases" / "powerllel_loader.yaml").read_text()
    )
    catalogue["machine"] = str(machine)
    cat = tmp_path / "catalogue.yaml"
    cat.write_text(yaml.safe_dump(catalogue))
    result = runner.invoke(app, ["loadcases", str(cat), "-o", str(out)])
    assert result.exit_code == 2, result.output
    assert "bodies.bucket.flexible: the load-case catalogue's static solves" in result.output
    assert not out.exists()
    result = runner.invoke(app, ["breakout", str(machine)])
    assert result.exit_code == 2, result.output
    assert result.output.strip() == f"{machine}: bodies.bucket.flexible: {RIGID_ONLY}"


def test_the_stop_blocks_find_their_bodies_angles_after_the_elastic_coordinates(tmp_path):
    """The contact kernel reads each stop's body and carrier angle from q by index: of a
    flexible machine q = [lengths, elastic coordinates, body angles …], so the indices the
    run's arrays carry are those of th_<body> in the topology's own coordinate list (the
    Powerllel loader with a flexible guide link, its stops on the bucket and the boom)."""
    from loadcalc.config.loader import load_machine
    from loadcalc.mechanics.topology import build_topology
    from loadcalc.simulation.arrays import circuit_arrays

    doc = yaml.safe_load((ROOT / "configs" / "machines" / "powerllel_loader.yaml").read_text())
    link = doc["bodies"]["guide_link"]
    (a, pa), (b, pb) = list(link["points"].items())[:2]
    link["flexible"] = {
        "root": a,
        "tip": b,
        "sections": [
            {
                "length": round(math.hypot(pb[0] - pa[0], pb[1] - pa[1]), 4),
                "bending_stiffness": 5.0e7,
                "axial_stiffness": 2.0e9,
                "mass_per_length": 50.0,
            }
        ],
    }
    path = tmp_path / "loader.yaml"
    path.write_text(yaml.safe_dump(doc))
    machine = load_machine(path)
    topo = build_topology(machine)
    names = list(topo.q_ind + topo.q_dep)
    assert len(topo.q_ind) > len(topo.cylinders)  # the link's elastic coordinates
    arrays = circuit_arrays(machine, None, None, len(topo.q_ind))
    for k, stop in enumerate(machine.stops.values()):
        assert arrays.stop_index[k, 0] == names.index(f"th_{stop.body}")
        assert arrays.stop_index[k, 1] == names.index(f"th_{stop.relative_to}")
