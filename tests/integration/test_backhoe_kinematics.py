"""The backhoe dredge (configs/machines/backhoe_dredge.yaml) and the N-cylinder kinematics:
validation, the workspace table over the three-cylinder stroke grid, the loaders' table kept,
named poses, the reach envelope, the closed-valve stiffness and the clamped linkage's modes
against the ringing of a simulated release."""

from __future__ import annotations

import copy
import itertools

import numpy as np
import pytest
from matplotlib.path import Path as PolyPath
from typer.testing import CliRunner

from loadcalc.analysis import assembly, reach, stiffness, workspace
from loadcalc.cli import app
from loadcalc.config.loader import load_machine, load_run, machine_from_data, read_yaml
from loadcalc.core.errors import ConfigError
from loadcalc.numeric.model import NumericModel
from loadcalc.pipeline.case import run_case
from tests.conftest import DATA, ROOT, numeric_model

runner = CliRunner()
WIDE = {"COLUMNS": "400"}  # one table row per console line
BACKHOE = ROOT / "configs" / "machines" / "backhoe_dredge.yaml"


@pytest.fixture(scope="module")
def backhoe():
    return NumericModel(load_machine(BACKHOE))


def test_backhoe_validates_strictly():
    """Assembly over the 9³ stroke grid, mobility, conditioning, toggles and every plausible
    range: `loadcalc validate --strict` says ok."""
    result = runner.invoke(app, ["validate", "--strict", str(BACKHOE)])
    assert result.exit_code == 0, result.output
    assert result.output.strip().endswith("ok")


def test_three_cylinder_table_holds_every_stroke_combination(backhoe):
    """The rows are exactly the Cartesian product of the three stroke axes, each once, and
    each row's tip is the engine's tip at the lengths the row states (assembled on its own,
    1e-9 m): no dimension is collapsed."""
    n = 4
    ws = workspace.workspace_table(backhoe, n)
    axes = workspace.stroke_grid(backhoe, n)
    assert ws.cylinders == ("boom_cyl", "stick_cyl", "bucket_cyl")
    rows = [tuple(r) for r in ws.lengths]
    assert len(rows) == n**3 == len(set(rows))
    assert set(rows) == set(itertools.product(*(tuple(a) for a in axes)))
    for r in (0, 5, 21, 38, 63):
        q = assembly.assemble_pose(backhoe, ws.lengths[r])
        tip = backhoe.body_kinematics(q, np.zeros_like(q), np.zeros_like(q)).tool_pos[0]
        assert np.max(np.abs(tip - ws.tip[r])) < 1e-9
    assert set(ws.advantages) == {f"{c} tip MA" for c in ws.cylinders}
    assert np.all(ws.condition < workspace.COND_LIMIT)
    assert ws.grid(ws.tip).shape == (n, n, n, 2)


# The old two-cylinder table's numbers (lift, tilt length [m], hinge height [m], bucket angle
# [deg], lift MA, tilt MA, cond [-]) at rows 0, 4, 8 of the 3 × 3 grid, written down before the
# generalisation.
OLD_ROWS = {
    "powerllel": [
        (
            1.6768,
            0.9632,
            0.5475621111308133,
            -101.19366965944815,
            0.4622078005979191,
            0.7285511127481215,
            30.850816497922754,
        ),
        (
            2.3488,
            1.2518,
            2.169601651347312,
            -22.381617653142587,
            0.3768513043661072,
            0.2664998279131795,
            23.256137117263133,
        ),
        (
            3.0208,
            1.5404,
            4.084722251265842,
            38.707445904483265,
            0.33248023630827767,
            0.40854001013642244,
            24.938452475993557,
        ),
    ],
    "zbar": [
        (
            1.158,
            1.4387,
            0.45797020931843413,
            -115.91626400070227,
            0.28406615071788666,
            1.235681553842985,
            21.72775730142998,
        ),
        (
            1.67850,
            1.88495,
            2.241334372943391,
            -12.663131868799937,
            0.28654700539245176,
            0.3633234968171339,
            12.80573538006027,
        ),
        (
            2.199,
            2.3312,
            4.0628072795924375,
            78.87364669125812,
            0.29814662213379967,
            1.605537300542231,
            22.62653315096194,
        ),
    ],
}


@pytest.mark.parametrize("name", ["powerllel", "zbar"])
def test_loader_table_is_unchanged(name):
    """The loaders' rows hold what the two-cylinder table held (1e-9), and the same numbers
    follow from the engine directly: hinge height and angle from the assembled pose, the MAs
    by central differences of assembled poses (h = 1e-5 m, 1e-6 relative), cond from ∂Φ/∂q_dep."""
    model = numeric_model(name)
    ws = workspace.workspace_table(model, 3)
    old = workspace.workspace(model, 3)
    topo = model.topology
    hinge = topo.joints.index(topo.joint(model.machine.tool.hinge_joint))
    for r, row in zip((0, 4, 8), OLD_ROWS[name], strict=True):
        got = (*ws.lengths[r], ws.hinge[r, 1], ws.tool_angle_deg[r])
        got += (ws.advantages["lift MA"][r], ws.advantages["tilt MA"][r], ws.condition[r])
        assert np.allclose(got, row, rtol=1e-9, atol=1e-12)
        i, j = ws.index[r]
        assert old.hinge_height[i, j] == ws.hinge[r, 1]
        assert old.tilt_advantage[i, j] == ws.advantages["tilt MA"][r]
        # from the engine, not from the workspace code
        lengths = ws.lengths[r]
        q = assembly.assemble_pose(model, lengths)
        k = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
        d = k.tool_pos[0] - k.joint_pos[hinge]
        assert abs(k.joint_pos[hinge, 1] - row[2]) < 1e-9
        assert abs(np.degrees(np.arctan2(d[1], d[0])) - row[3]) < 1e-9
        assert abs(np.linalg.cond(model.closure(q)[1]) - row[6]) < 1e-6 * row[6]
        h = 1e-5
        for c, pick, ma in ((0, 0, row[4]), (1, 1, row[5])):
            e = np.zeros(2)
            top = list(model.machine.cylinders.values())[c].length_max
            e[c] = h if lengths[c] + h <= top else -h
            ka, kb = (
                model.body_kinematics(p, np.zeros_like(p), np.zeros_like(p))
                for p in (
                    assembly.assemble_pose(model, lengths + e),
                    assembly.assemble_pose(model, lengths - e),
                )
            )
            ya = (ka.joint_pos[hinge] if pick == 0 else ka.tool_pos[0])[1]
            yb = (kb.joint_pos[hinge] if pick == 0 else kb.tool_pos[0])[1]
            assert abs(1.0 / abs((ya - yb) / (2 * e[c])) - ma) < 1e-6 * ma


def test_loader_kinematics_command_keeps_its_columns():
    result = runner.invoke(
        app,
        ["kinematics", str(ROOT / "configs/machines/powerllel_loader.yaml"), "--grid", "2"],
        env=WIDE,
    )
    assert result.exit_code == 0, result.output
    for col in (
        "lift L [m]",
        "tilt L [m]",
        "hinge height [m]",
        "bucket angle [deg]",
        "lift MA [-]",
        "tilt MA [-]",
        "cond [-]",
    ):
        assert col in result.output
    assert "4 rows: every combination of 2 × 2" in result.output


def test_named_poses(backhoe):
    """The backhoe names reach, digging ([H] case 3, the default) and curled; a loader without
    poses has them from its strokes; a pose is checked against the strokes and the cylinders."""
    poses = assembly.named_poses(backhoe.machine)
    assert list(poses) == ["reach", "digging", "curled"]
    assert assembly.resolve_pose(backhoe)[0] == "digging"
    assert np.allclose(assembly.resolve_pose(backhoe)[1], backhoe.design_pose()[:3], atol=6e-4)
    name, lengths = assembly.resolve_pose(backhoe, "stick_cyl=5.0")
    assert lengths[1] == 5.0 and lengths[0] == backhoe.design_pose()[0]
    with pytest.raises(ValueError, match="reach, digging, curled, design"):
        assembly.resolve_pose(backhoe, "dig")
    with pytest.raises(ValueError, match="outside its stroke"):
        assembly.resolve_pose(backhoe, "boom_cyl=9.0")
    loader = numeric_model("zbar")
    assert list(assembly.named_poses(loader.machine)) == ["retracted", "mid_stroke", "extended"]
    assert assembly.resolve_pose(loader)[0] == "design"
    data = read_yaml(BACKHOE)
    bad = copy.deepcopy(data)
    bad["poses"]["digging"] = {"boom_cyl": 9.0, "stick_cyl": 7.0}
    with pytest.raises(ConfigError) as exc:
        machine_from_data(bad, "bad.yaml")
    text = str(exc.value)
    assert "poses.digging: no length for cylinder(s) bucket_cyl" in text
    assert "poses.digging.boom_cyl: 9.0 m is outside the stroke" in text


def test_reach_envelope_bounds_the_reach_and_is_not_a_hull(backhoe):
    """Every tip of the stroke grid lies inside the outline (or within 2 raster cells of it);
    the farthest, deepest and highest face points lie on it (2 cells); the outline encloses
    clearly less than its convex hull (the reach is not convex: a hull would claim ground
    behind the boom's knee the tip cannot reach)."""
    from scipy.spatial import ConvexHull

    env = reach.reach_envelope(backhoe, m=21)
    h = env.resolution
    outline = PolyPath(env.outline)
    tips = workspace.workspace_table(backhoe, 5).tip
    inside = outline.contains_points(tips) | outline.contains_points(tips, radius=4 * h)
    assert np.all(inside)
    pts = np.concatenate([f.reshape(-1, 2) for f in env.faces])
    for extreme in (
        pts[np.argmax(pts[:, 0])],
        pts[np.argmin(pts[:, 1])],
        pts[np.argmax(pts[:, 1])],
    ):
        assert np.min(np.hypot(*(env.outline - extreme).T)) < 2 * h
    x, y = env.outline.T
    area = 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))
    assert area < 0.93 * ConvexHull(env.outline).volume
    assert 12.0 < pts[:, 1].max() and pts[:, 1].min() < -14.0 and 23.0 < pts[:, 0].max()


def test_hydraulic_stiffness_is_beta_area_squared_over_volume(backhoe):
    """K = β·(A_p²/V_p + A_r²/V_r) from the file's numbers by hand, V = stroke × area + dead
    volume (hoses included), at the digging pose (1e-12 relative); of the order of [H] Table 1:
    boom 1e8, stick 5e7 within 15 %, bucket 2.4× [H]'s 5e6 (as the file states)."""
    m = backhoe.machine
    _, lengths = assembly.resolve_pose(backhoe, "digging")
    springs = stiffness.hydraulic_stiffness(backhoe, lengths)
    beta = m.hydraulics.bulk_modulus
    for s, length, fn in zip(springs, lengths, m.hydraulics.functions.values(), strict=True):
        cyl = m.cylinders[s.cylinder]
        a_p = cyl.count * np.pi * cyl.bore**2 / 4
        a_r = cyl.count * np.pi * (cyl.bore**2 - cyl.rod_diameter**2) / 4
        v_p = a_p * (length - cyl.length_min) + fn.dead_volume_piston
        v_r = a_r * (cyl.length_max - length) + fn.dead_volume_rod
        expected = beta * (a_p**2 / v_p + a_r**2 / v_r)
        assert abs(s.k - expected) < 1e-12 * expected
    k = {s.cylinder: s.k for s in springs}
    assert abs(k["boom_cyl"] / 1e8 - 1) < 0.15 and abs(k["stick_cyl"] / 5e7 - 1) < 0.15
    assert 2.0 < k["bucket_cyl"] / 5e6 < 2.8


def test_reduced_mass_matrix_is_the_kinetic_energy(backhoe):
    """½·L'ᵀ·M·L' equals Σ ½·m·v² + ½·I·ω² over every body (masses from the file, cylinder
    parts × count) at random poses and rates (1e-10 relative)."""
    from loadcalc.analysis.reactions import body_mass_properties

    m = backhoe.machine
    masses, inertias = body_mass_properties(backhoe)  # from the file, cylinder parts × count
    rng = np.random.default_rng(5)
    cyl = list(m.cylinders.values())
    lo = np.array([c.length_min for c in cyl])
    hi = np.array([c.length_max for c in cyl])
    for lengths in lo + (hi - lo) * rng.random((5, 3)):
        q = assembly.assemble_pose(backhoe, lengths)
        mm = stiffness.reduced_mass_matrix(backhoe, q)
        rate = rng.normal(size=3)
        u = backhoe.speeds(q, rate)
        k = backhoe.body_kinematics(q, u, np.zeros_like(u))
        energy = 0.5 * np.sum(masses * np.sum(k.cm_vel**2, axis=1)) + 0.5 * np.sum(
            inertias * k.omega**2
        )
        assert abs(0.5 * rate @ mm @ rate - energy) < 1e-10 * energy


def _zero_crossing_frequency(t: np.ndarray, y: np.ndarray) -> float:
    s = np.sign(y)
    i = np.flatnonzero(s[:-1] * s[1:] < 0)
    tz = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return (len(tz) - 1) / (2.0 * (tz[-1] - tz[0]))


def test_linearised_modes_match_the_ringing_of_a_release():
    """tests/data/backhoe_ringing.yaml: at the digging pose a short boom-lever pulse, then every
    valve closed from 0.4 s; seal friction set to zero, so the ringing is the free vibration of
    the clamped linkage. The modal velocities η̇_k = φ_kᵀ·M·L' (mass-normalised eigenvectors of
    the linearisation at the final pose) separate the modes, and each rings at its own
    frequency: zero crossings over 0.6–6 s against the linearised frequency, within 1 % (found:
    ≤ 0.1 %). The boom pulse excites modes 1 and 2 strongly and mode 3 (boom component 0.02)
    barely, at 1e-3 of mode 1's amplitude, yet its modal velocity still rings cleanly. Without
    gravity's stiffness ('oil only', [H]'s springs alone) mode 1 is 1.1 % low: the test can
    tell the two linearisations apart."""
    overrides = []
    for c in ("boom_cyl", "stick_cyl", "bucket_cyl"):
        overrides += [
            f"machine.cylinders.{c}.friction.coulomb=0.0",
            f"machine.cylinders.{c}.friction.viscous=0.0",
        ]
    res = run_case(load_run(DATA / "backhoe_ringing.yaml", tuple(overrides)).run)
    th, model = res.histories, res.model
    ringing = th.t > 0.6
    modes = stiffness.clamped_modes(model, th.q[-1])
    bare = stiffness.clamped_modes(model, th.q[-1], gravity=False)
    eta = modes.vectors.T @ modes.mass @ th.u[:, : model.n_ind].T
    measured = [_zero_crossing_frequency(th.t[ringing], eta[k, ringing]) for k in range(3)]
    assert np.max(np.abs(np.array(measured) / modes.frequency_hz - 1.0)) < 0.01
    assert abs(measured[0] / bare.frequency_hz[0] - 1.0) > 0.008
    amplitude = np.max(np.abs(eta[:, ringing]), axis=1)
    assert amplitude[1] > 0.3 * amplitude[0]  # modes 1 and 2 excited
    # small motion: the chambers stay above tank and far below the reliefs
    assert th.pressure_piston[ringing].min() > 2e6 and th.pressure_rod[ringing].min() > 2e6
    assert np.ptp(th.q[ringing, : model.n_ind], axis=0).max() < 5e-3


def test_kinematics_command_prints_stiffness_modes_chain_and_draws_the_envelope(tmp_path):
    png = tmp_path / "envelope.png"
    result = runner.invoke(
        app,
        [
            "kinematics",
            str(BACKHOE),
            "--grid",
            "3",
            "--stiffness",
            "--chain",
            "--envelope",
            str(png),
        ],
        env=WIDE,
    )
    assert result.exit_code == 0, result.output
    text = result.output
    assert "27 rows: every combination of 3 × 3 × 3" in text
    for col in (
        "boom_cyl L [m]",
        "tip x [m]",
        "stick_cyl tip MA [-]",
        "K [N/m]",
        "β·A_p²/V_p [N/m]",
        "V_p [m³]",
        "f [Hz]",
        "tip dx [m/m]",
        "dL/dθ [m/rad]",
        "[H] chain at pose 'digging'",
    ):
        assert col in text, col
    assert png.stat().st_size > 10_000
    bad = runner.invoke(app, ["kinematics", str(BACKHOE), "--stiffness", "--pose", "nowhere"])
    assert bad.exit_code == 2 and "unknown pose 'nowhere'" in bad.output
