"""The standard load cases as a catalogue (loadcalc.statics.stall, support, static_cases,
sweep.catalogue and `loadcalc loadcases`): every stall state is an equilibrium of the engine's own
statics within the reliefs and the machine's support, the extremes over the convex set of states are
at its vertices, the grid is fine enough (refining it moves no pin's envelope by 1 %), the
support balances about a second point, a design factor scales a case and keeps every free body
closed, and the catalogue's result store is read by pandas, h5py, compare, export and report.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest

from loadcalc.analysis.reactions import body_mass_properties
from loadcalc.statics.breakout import breakout
from loadcalc.statics.equilibrium import pressed_stops, static_histories, static_state
from loadcalc.statics.stall import _force_range, edge_vertices, stall_states, stop_pose
from loadcalc.statics.support import axle_reactions
from loadcalc.statics.tipping import tipping_load, tipping_pose
from tests.conftest import LOADERS, ROOT, numeric_model, random_poses

CATALOGUES = {name: ROOT / "configs" / "loadcases" / f"{name}_loader.yaml" for name in LOADERS}
EXE = str(Path(sys.executable).parent / "loadcalc")


@pytest.fixture(scope="session")
def catalogue_runs(tmp_path_factory):
    """Both shipped catalogues run once: {loader: (output directory, summary)}."""
    from loadcalc.sweep.catalogue import run_catalogue

    out = {}
    for name, path in CATALOGUES.items():
        where = tmp_path_factory.mktemp(f"loadcases_{name}")
        out[name] = (where, run_catalogue(path, where))
    return out


def _clear_poses(model, n=12):
    return [q for q in random_poses(model, n, seed=3) if not pressed_stops(model, q)]


@pytest.mark.parametrize("name", LOADERS)
def test_every_edge_vertex_is_an_equilibrium_within_relief_and_support(name):
    """At each vertex, the engine's static solve under the vertex's edge force gives the
    vertex's cylinder forces (1e-9); every cylinder force lies within its reliefs and the
    machine stands (both axle reactions ≥ 0, traction within μ·N), to 1e-6 of their scale;
    and at each vertex two of those conditions hold with equality (it is a vertex)."""
    model = numeric_model(name)
    seen = 0
    for q in _clear_poses(model):
        zero = np.zeros(q.size)
        kin = model.body_kinematics(q, zero, zero)
        for forces, edge, what in edge_vertices(model, q):
            st = static_state(model, q, {"Fx_edge": edge[0], "Fy_edge": edge[1]})
            scale = np.max(np.abs(forces))
            assert np.allclose(st.force, forces, rtol=0.0, atol=1e-9 * scale), what
            active = 0
            for k, c in enumerate(model.topology.cylinders):
                lo, hi = _force_range(model, c)
                assert lo - 1e-6 * scale <= forces[k] <= hi + 1e-6 * scale
                active += np.isclose(forces[k], lo, rtol=1e-9) + np.isclose(
                    forces[k], hi, rtol=1e-9
                )
            sup = axle_reactions(model, kin.cm_pos, kin.tool_pos[0], edge[0], edge[1])
            n = float(sup.front + sup.rear)
            conds = [float(sup.rear), float(sup.front), sup.friction * n - abs(float(sup.traction))]
            w = model.machine.gravity * model.machine.vehicle.operating_mass
            assert min(conds) >= -1e-6 * w, what
            active += sum(abs(c) <= 1e-6 * w for c in conds)
            assert active >= 2, what
            seen += 1
    assert seen > 10


@pytest.mark.parametrize("name", LOADERS)
def test_no_state_inside_the_set_loads_a_pin_more_than_its_vertices(name):
    """Convexity: random convex combinations of a pose's vertex states (each an admissible
    state) never exceed the largest pin force over the vertices, at any pin (1e-9)."""
    model = numeric_model(name)
    rng = np.random.default_rng(11)
    names = list(model.load_names)
    checked = 0
    for q in _clear_poses(model, 6):
        verts = edge_vertices(model, q)
        if len(verts) < 3:
            continue
        checked += 1
        lam = np.zeros((len(verts), len(names)))
        lam[:, 0] = model.machine.gravity
        for i, (forces, edge, _) in enumerate(verts):
            lam[i, 1 : 1 + model.n_ind] = forces
            lam[i, names.index("Fx_edge")], lam[i, names.index("Fy_edge")] = edge
        w = rng.dirichlet(np.ones(len(verts)), size=200)
        inner = w @ lam
        both = np.vstack([lam, inner])
        th = static_histories(model, q[None], np.zeros(len(both), int), both)
        mag = np.hypot(th.reactions.force[..., 0], th.reactions.force[..., 1])
        assert np.all(mag[len(verts) :].max(axis=0) <= mag[: len(verts)].max(axis=0) * (1 + 1e-9))
    assert checked >= 3


@pytest.mark.parametrize("name", LOADERS)
def test_the_support_balances_about_the_rear_axle_too(name):
    """axle_reactions is written about the front contact; the moment balance of the whole
    machine about the rear contact, and the vertical and horizontal balances, close (1e-9)."""
    model = numeric_model(name)
    v = model.machine.vehicle
    mass, _ = body_mass_properties(model)
    g = model.machine.gravity
    q = model.design_pose()
    zero = np.zeros(q.size)
    kin = model.body_kinematics(q, zero, zero)
    p, fx, fy = kin.tool_pos[0], 31e3, -57e3
    s = axle_reactions(model, kin.cm_pos, p, fx, fy)
    x_f, x_r, y_g = v.front_axle[0], v.rear_axle[0], v.front_axle[1]
    weights = np.concatenate([mass, [v.mass]]) * g
    xs = np.concatenate([kin.cm_pos[:, 0], [v.mass_centre[0]]])
    moment = float(s.front) * (x_f - x_r) - float(weights @ (xs - x_r))
    moment += fy * (p[0] - x_r) - fx * (p[1] - y_g)
    assert abs(moment) <= 1e-9 * float(weights.sum()) * (x_f - x_r)
    assert float(s.front + s.rear) + fy == pytest.approx(float(weights.sum()), rel=1e-12)
    assert float(s.traction) + fx == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("name", LOADERS)
def test_stop_states_press_the_block_at_its_contact_and_balance(name):
    """Each stop state's pose has the block just touching (clear, and pressed 1e-7 m of tilt
    further), its pad force is ≥ 0, the lift within its relief, and the Newton–Euler
    reactions close on the Kane statics (residual ≤ 1e-9 of the largest force)."""
    model = numeric_model(name)
    s = stall_states(model, "stops", grid=9, refine=0)
    names = list(model.load_names)
    lo, hi = _force_range(model, model.machine.tool.lift_cylinder)
    i_lift = names.index(f"F_{model.machine.tool.lift_cylinder}")
    assert np.all(s.lam[:, i_lift] >= lo * (1 + 1e-9)) and np.all(
        s.lam[:, i_lift] <= hi * (1 + 1e-9)
    )
    pads = [k for k, n in enumerate(names) if n.startswith("Fn_")]
    assert np.all(s.lam[:, pads] >= 0.0) and np.any(s.lam[:, pads] > 0.0)
    th = static_histories(model, s.poses, s.pose, s.lam)
    assert np.max(th.reactions.residual / th.reactions.scale) < 1e-9
    cyl = model.topology.cylinders
    i_t = cyl.index(model.machine.tool.tilt_cylinder)
    for q in s.poses:
        assert not pressed_stops(model, q)
        pressed = []
        for step in (1e-7, -1e-7):
            lengths = q[: model.n_ind].copy()
            lengths[i_t] += step
            pressed.append(bool(pressed_stops(model, model.assemble(lengths, q[model.n_ind :]))))
        assert any(pressed)
        lift = q[cyl.index(model.machine.tool.lift_cylinder)]
        found = [stop_pose(model, st, lift) for st in model.machine.stops]
        assert any(p is not None and np.allclose(p, q, atol=1e-9) for p in found)


@pytest.mark.parametrize("against", ["edge", "stops"])
@pytest.mark.parametrize("name", LOADERS)
def test_refining_the_stall_grid_moves_no_pins_envelope_by_1_percent(name, against):
    """The shipped grid (41 lengths per stroke, refined twice around the governing poses)
    against twice as fine (81): every pin's largest force moves by less than 1 %."""
    model = numeric_model(name)
    peaks = []
    for grid in (41, 81):
        s = stall_states(model, against, grid=grid, refine=2)
        th = static_histories(model, s.poses, s.pose, s.lam)
        peaks.append(np.hypot(th.reactions.force[..., 0], th.reactions.force[..., 1]).max(axis=0))
    change = np.abs(peaks[1] / peaks[0] - 1.0)
    assert change.max() < 0.01, dict(zip(th.reactions.joint_names, change, strict=True))


def test_a_design_factor_scales_every_load_and_the_free_bodies_close(catalogue_runs):
    """static_histories with factor f: pin forces, cylinder forces and pressures of the
    factored state are f times (pressures: the loaded chamber's) those at f = 1 (1e-12), and
    every exported load case and every row of the shipped carry case (f = 2: each body
    accelerates at g upwards) gives free bodies of every part that close (1e-7 of the largest
    pin force)."""
    from loadcalc.export.free_bodies import part_cases, part_load_case, residual
    from loadcalc.store.read import read_table
    from loadcalc.store.sweep_store import load_outcome

    model = numeric_model("powerllel")
    q = tipping_pose(model)
    tip = tipping_load(model, q)
    from loadcalc.statics.equilibrium import point_load

    st = static_state(model, q, point_load(model, q, tip.payload, 0.0, -0.5 * tip.force))
    one = static_histories(model, q[None], np.zeros(1, int), st.lam[None], 1.0)
    two = static_histories(model, q[None], np.zeros(1, int), st.lam[None], 2.0)
    assert np.allclose(two.reactions.force, 2.0 * one.reactions.force, rtol=1e-12, atol=1e-6)
    assert np.allclose(two.force, 2.0 * one.force, rtol=1e-12)
    assert np.allclose(two.cm_acc[..., 1], model.machine.gravity, rtol=1e-12)
    out, _ = catalogue_runs["powerllel"]
    table = read_table(out)
    for part in ("bucket", "boom"):
        for lc in part_cases(table, part):
            force, moment = residual(lc)
            big = max(np.hypot(*p.force) for p in lc.loads)
            assert np.hypot(*force) <= 1e-7 * big and abs(moment) <= 1e-7 * big * 5.0, lc.title
    # the carry case's own rows (it need not govern the catalogue's): every part's free body
    carry = load_outcome(out, "carry_rated_load").extremes
    machine = table.machines[next(iter(table.machines))]
    for part in machine.bodies:
        for r in range(len(carry.channel)):
            lc = part_load_case(
                machine,
                part,
                carry.names,
                carry.concurrent[r],
                "row",
                "carry",
                float(carry.time[r]),
            )
            force, moment = residual(lc)
            big = max(np.hypot(*p.force) for p in lc.loads)
            assert np.hypot(*force) <= 1e-7 * big and abs(moment) <= 1e-7 * big * 5.0
            assert lc.accel_cm[1] != 0.0 or lc.accel_cm[0] != 0.0  # the factor's inertia share
            assert np.hypot(*lc.accel_cm) == pytest.approx(model.machine.gravity, rel=1e-9)


@pytest.mark.parametrize("name", LOADERS)
def test_the_catalogue_tables_hold_the_library_results(name, catalogue_runs):
    """loadcases.csv (pandas) holds breakout(), tipping_load() and the rated capacity as they
    are solved directly; the pin envelope in extremes.h5 (h5py) is the sector maximum over the
    case files'; each pin's per-pose peaks top at its case's largest force."""
    out, summary = catalogue_runs[name]
    model = numeric_model(name)
    assert not summary.failed
    cases = pd.read_csv(out / "loadcases.csv").set_index("case")
    f_tilt = breakout(model, None, "tilt").force
    assert cases.loc["breakout_tilt", "result"] == pytest.approx(f_tilt, rel=1e-8)
    tip = tipping_load(model, tipping_pose(model))
    assert cases.loc["tipping", "result"] == pytest.approx(tip.load, rel=1e-8)
    assert cases.loc["carry_rated_load", "result"] == pytest.approx(0.5 * tip.load, rel=1e-8)
    assert cases.loc["carry_rated_load", "design factor"] == 2.0
    extremes = pd.read_csv(out / "extremes.csv")
    assert set(extremes["case"]) <= set(cases.index)
    envs = []
    for case in cases.index:
        with h5py.File(out / "cases" / f"{case}.h5", "r") as f:
            envs.append(f["envelope"][()])
            assert "force_hull" in f
    with h5py.File(out / "extremes.h5", "r") as f:
        assert np.array_equal(f["envelope"][()], np.max(envs, axis=0))
        assert f.attrs["inputs_sha256"]
    # where in the workspace: each pin's largest per-pose force tops at its case maximum
    with h5py.File(out / "cases" / "stall_edge.h5", "r") as f:
        peaks = f["pose_peaks/peaks"][()]
        joints = [str(j) for j in f["pose_peaks/peaks"].attrs["joints"]]
        g = f["extremes"]
        keys = zip(g["channel"].asstr()[()], g["kind"].asstr()[()], strict=True)
        rows = dict(zip(keys, g["value"][()], strict=True))
        assert f["pose_peaks/lengths"].shape == (len(peaks), model.n_ind)
    for k, j in enumerate(joints):
        assert peaks[:, k].max() == pytest.approx(rows[(f"joint.{j}.resultant", "max")], rel=1e-12)
    # a stall case's headline: its largest pin force, at the pin named
    largest = max(rows[(f"joint.{j}.resultant", "max")] for j in joints)
    assert cases.loc["stall_edge", "unit"] == "N"
    assert cases.loc["stall_edge", "result"] == pytest.approx(largest, rel=1e-8)


def test_loadcases_command_gates_exports_and_reports(tmp_path, catalogue_runs):
    """`loadcalc loadcases` writes what run_catalogue writes (same tables, byte for byte
    except the time stamps); compare of it against the shipped baseline passes; export writes
    a Nastran deck of the boom; report writes HTML that html5lib parses."""
    import html5lib

    out = tmp_path / "lc"
    path = CATALOGUES["powerllel"]
    env = {**os.environ, "COLUMNS": "200"}
    done = subprocess.run(
        [EXE, "loadcases", str(path), "-o", str(out)],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    ref, _ = catalogue_runs["powerllel"]
    assert (out / "extremes.csv").read_text() == (ref / "extremes.csv").read_text()
    base = ROOT / "configs" / "baselines" / "loadcases_powerllel"
    gate = subprocess.run(
        [EXE, "compare", str(base), str(out), "--tolerance", "1%"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert gate.returncode == 0, gate.stdout + gate.stderr
    deck = tmp_path / "boom.bdf"
    args = ["export", str(out), "--part", "boom", "--format", "nastran-deck", "-o", str(deck)]
    exp = subprocess.run([EXE, *args], capture_output=True, text=True, check=False)
    assert exp.returncode == 0 and "SUBCASE" in deck.read_text()
    rep = subprocess.run(
        [EXE, "report", str(out), "-o", str(tmp_path / "r.html")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert rep.returncode == 0, rep.stderr
    doc = html5lib.parse((tmp_path / "r.html").read_text(), namespaceHTMLElements=False)
    titles = [h.text for h in doc.iter("h2")]
    assert "Load cases" in titles
    rows = [tr for t in doc.iter("table") for tr in t.iter("tr")]
    assert any("breakout_tilt" in "".join(tr.itertext()) for tr in rows)


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("cases: [{name: a, kind: breakout, standard: x}]", "cases[0]"),
        (
            "cases: [{name: a, kind: breakout, circuit: tilt, standard: x, design_factor: -1}]",
            "cases[0].design_factor",
        ),
        ("cases: [{name: a, kind: melt, standard: x}]", "cases[0].kind"),
        ("cases: [{name: a, kind: static, pose: {lift: 2.0}, standard: x}]", "cases[0].pose"),
    ],
)
def test_a_bad_catalogue_is_one_line_exit_2_and_writes_nothing(tmp_path, text, field):
    """A catalogue with a missing, negative or unknown field is refused in one line naming the
    file and the field, exit code 2, and the output directory is left without results."""
    bad = tmp_path / "bad.yaml"
    machine = ROOT / "configs" / "machines" / "powerllel_loader.yaml"
    bad.write_text(f"name: bad\nmachine: {machine}\n{text}\n")
    out = tmp_path / "out"
    done = subprocess.run(
        [EXE, "loadcases", str(bad), "-o", str(out)], capture_output=True, text=True, check=False
    )
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert str(bad) in lines[0] and field in lines[0]
    assert not out.exists() or not any(out.glob("*.csv"))


def test_the_report_states_each_pin_against_the_relief_stall(small_sweep, catalogue_runs):
    """report --stall: one row per pin of the machine; a pin said inside has every extreme
    row's force within its stall set scaled by the stated ratio (the ratio checked against
    the stall hull independently: the force / r lies within the widened hull, and / 0.99 r
    does not), read from the HTML with html5lib."""
    import html5lib

    from loadcalc.loads.stall_margin import SLACK, distance
    from loadcalc.store.read import read_table, stall_hulls

    sweep_dir, _ = small_sweep
    stall_dir, _ = catalogue_runs["powerllel"]
    html = sweep_dir.parent / f"{sweep_dir.name}_stall.html"
    done = subprocess.run(
        [
            EXE,
            "report",
            str(sweep_dir),
            "-o",
            str(html),
            "--governing",
            "0",
            "--stall",
            str(stall_dir),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    doc = html5lib.parse(html.read_text(), namespaceHTMLElements=False)
    img = next(i for i in doc.iter("img") if "relief-stall set" in i.get("alt", ""))
    assert (html.parent / img.get("src")).is_file()
    table = next(t for t in doc.iter("table") if "load ratio" in "".join(t.itertext()))
    body = [[("".join(td.itertext())).strip() for td in tr.iter("td")] for tr in table.iter("tr")]
    body = [r for r in body if r]
    joints, hulls, _ = stall_hulls(stall_dir)
    assert sorted(r[0] for r in body) == sorted(joints)
    rows = read_table(sweep_dir)
    col = {n: i for i, n in enumerate(rows.names)}
    for r in body:
        j, ratio = r[0], float(r[3]) if r[3] != "∞" else np.inf
        hull = hulls[joints.index(j)]
        slack = SLACK * np.hypot(hull[:, 0], hull[:, 1]).max()
        forces = rows.concurrent[:, [col[f"joint.{j}.fx_local"], col[f"joint.{j}.fy_local"]]]
        assert (r[-1] == "yes") == (ratio <= 1.0)
        if np.isfinite(ratio):
            assert all(distance(hull, f / (ratio * 1.01)) <= slack for f in forces)
            assert any(distance(hull, f / (0.99 * ratio)) > slack for f in forces)


def test_a_static_case_at_an_edge_position_is_the_pose_that_puts_it_there():
    """A static case given by its edge position solves the lengths by inverse kinematics: the
    same state (pin and cylinder forces, 1e-9) as the case given the breakout pose's lengths,
    with a 100 kN push on the edge; the edge is where asked (1e-9 m)."""
    from loadcalc.analysis.tool_motion import tool_pose
    from loadcalc.config.catalogue import CatalogueCase
    from loadcalc.statics.catalogue_cases import case_states

    model = numeric_model("powerllel")
    b = breakout(model, None, "tilt")
    push = [{"point": model.machine.tool.cutting_edge, "fx": -1e5}]
    by_pose = CatalogueCase(name="a", kind="static", standard="x", pose=b.lengths, loads=push)
    by_edge = CatalogueCase(name="b", kind="static", standard="x", edge=tuple(b.edge), loads=push)
    one, two = case_states(model, by_pose).states, case_states(model, by_edge).states
    assert np.allclose(tool_pose(model, two.poses[0])[0], b.edge, atol=1e-9)
    h1 = static_histories(model, one.poses, one.pose, one.lam)
    h2 = static_histories(model, two.poses, two.pose, two.lam)
    scale = np.abs(h1.reactions.force).max()
    assert np.allclose(h1.reactions.force, h2.reactions.force, rtol=0.0, atol=1e-9 * scale)
    assert np.allclose(h1.force, h2.force, rtol=1e-9)


def test_a_stall_cases_tyre_friction_is_the_machines_with_that_friction():
    """relief_stall's tyre_friction replaces vehicle.tyre_friction: the states equal those of
    the machine file with that μ_d (exactly), and the sliding vertices have |T| = μ_d·N (1e-6:
    the vertex lies on its condition line to the precision of the lines' construction)."""
    from loadcalc.numeric.model import NumericModel

    model = numeric_model("powerllel")
    m = model.machine
    rough = m.model_copy(update={"vehicle": m.vehicle.model_copy(update={"tyre_friction": 0.8})})
    other = NumericModel(rough)
    a = stall_states(model, "edge", grid=9, refine=0, friction=0.8)
    b = stall_states(other, "edge", grid=9, refine=0)
    assert a.mechanism == b.mechanism and np.array_equal(a.lam, b.lam)
    names = list(model.load_names)
    slid = [i for i, w in enumerate(a.mechanism) if "slide" in w]
    assert slid
    for i in slid:
        q = a.poses[a.pose[i]]
        kin = model.body_kinematics(q, np.zeros(q.size), np.zeros(q.size))
        fx, fy = a.lam[i, names.index("Fx_edge")], a.lam[i, names.index("Fy_edge")]
        s = axle_reactions(model, kin.cm_pos, kin.tool_pos[0], fx, fy)
        assert abs(float(s.traction)) == pytest.approx(0.8 * float(s.front + s.rear), rel=1e-6)


@pytest.mark.parametrize("part", ["boom", "bucket"])
def test_the_catalogues_nastran_deck_closes_every_subcase_in_pynastran(
    part, catalogue_runs, tmp_path
):
    """The catalogue's SOL 101 deck as pyNastran reads it: one subcase per governing state,
    and each subcase's FORCE/MOMENT + GRAV closes the part's free body (1e-7 of its largest
    force)."""
    from loadcalc.export.free_bodies import part_cases
    from loadcalc.store.read import read_table
    from tests.integration.test_fea_decks import _closes, _pynastran, _subcase_loads

    out, _ = catalogue_runs["powerllel"]
    cases = part_cases(read_table(out), part)
    path = tmp_path / f"{part}.dat"
    args = ["export", str(out), "--part", part, "--format", "nastran-deck", "-o", str(path)]
    done = subprocess.run([EXE, *args], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    deck = _pynastran(path)
    (conm2,) = deck["masses"].values()
    cm = np.array(deck["grids"][str(conm2["nid"])][:2])
    assert sorted(map(int, deck["subcases"])) == list(range(1, len(cases) + 1))
    for k, lc in enumerate(cases, 1):
        pts, fs, ms, body, omega, alpha = _subcase_loads(deck, k)
        assert omega == 0.0 and alpha == 0.0  # static states: no rotation
        f_res, m_res, scale = _closes(
            pts, fs, ms, body, 0.0, 0.0, conm2["mass"], conm2["I"][-1], cm
        )
        assert f_res < 1e-7 * scale and m_res < 1e-7 * scale, (k, lc.title)


def test_a_stall_of_another_machine_is_one_line_and_writes_no_report(small_sweep, catalogue_runs):
    """report --stall with the Z-bar's catalogue under the Powerllel's sweep: one line naming
    the catalogue results and --stall, exit 2, and neither the report nor its figures."""
    sweep_dir, _ = small_sweep
    stall_dir, _ = catalogue_runs["zbar"]
    html = sweep_dir.parent / f"{sweep_dir.name}_wrong_stall.html"
    done = subprocess.run(
        [
            EXE,
            "report",
            str(sweep_dir),
            "-o",
            str(html),
            "--governing",
            "0",
            "--stall",
            str(stall_dir),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert str(stall_dir) in lines[0] and "--stall" in lines[0] and "different machine" in lines[0]
    assert not html.exists() and not (html.parent / f"{html.stem}_files").exists()
