"""A flexible member inside the equations of motion (docs/flexible.md), checked against what
nobody here wrote: beam theory for the statics through the whole linkage, the conservation of
kinetic + potential + elastic energy, the work of the structural damping, the free-body
balance of the pin reactions with the elastic inertia, and the rigid limit.

All use tests/data/pendulum_flexible.yaml with its tip-load channel (one topology, compiled
once): a 3 m member pinned at J1 and held level by a vertical cylinder at J5."""

from __future__ import annotations

import h5py
import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

from loadcalc.config.loader import load_machine
from loadcalc.numeric.model import NumericModel
from loadcalc.simulation.initial import elastic_equilibrium
from tests.conftest import ROOT

DATA = ROOT / "tests" / "data"
MACHINE = DATA / "pendulum_flexible.yaml"
LOADS = (("tip_force", "arm", "tip"),)
EI, L, A = 2.0e6, 3.0, 1.2  # [N·m²], member length and support station [m]


def _model(**flexible) -> NumericModel:
    machine = load_machine(MACHINE)
    if flexible:
        arm = machine.bodies["arm"]
        f = arm.flexible.model_copy(update=flexible)
        bodies = dict(machine.bodies)
        bodies["arm"] = arm.model_copy(update={"flexible": f})
        machine = machine.model_copy(update={"bodies": bodies})
    return NumericModel(machine, loads=LOADS)


@pytest.fixture(scope="module")
def model() -> NumericModel:
    return _model()


def test_a_tip_load_deflects_the_linkage_as_an_overhanging_beam(model):
    """At elastic equilibrium with the cylinder held, a tip load P deflects the tip by
    P·c²·L/(3·EI) (pinned at the root, supported at a, overhang c = L − a; Roark's Formulas,
    Table 8.1 case 1e): within 1 % (Hermite elements are exact for point loads at nodes; the rest
    is the cylinder's rotation and second-order geometry). The gravity sag is subtracted: the
    response is linear."""
    lengths = [1.0]
    p = 1000.0
    ext = np.zeros(model.n_ext)
    base = elastic_equilibrium(model, lengths, ext)
    ext[model.topology.load_names.index("Fy_tip_force") - (1 + model.n_cyl)] = -p
    loaded = elastic_equilibrium(model, lengths, ext)
    tip = model.topology.load_names.index("Fx_tip_force")
    assert tip > 0
    kin0 = model.body_kinematics(base, np.zeros_like(base), np.zeros_like(base))
    kin1 = model.body_kinematics(loaded, np.zeros_like(base), np.zeros_like(base))
    drop = kin0.tool_pos[0][1] - kin1.tool_pos[0][1]
    c = L - A
    assert drop == pytest.approx(p * c * c * L / (3.0 * EI), rel=0.01)
    # and the cylinder held its length: the support did not move
    assert loaded[0] == base[0] == 1.0
    # over the support the member carries the overhang: ΔM = −P·c (hogging), ΔV = dM/dx = +P
    member = model.members["arm"]
    el = slice(model.n_cyl, model.n_ind)
    d = member.section_forces(A, loaded[None, el]) - member.section_forces(A, base[None, el])
    assert d[0, 2] == pytest.approx(-p * c, rel=0.01)
    assert d[0, 1] == pytest.approx(p, rel=0.01)


def _energy_terms(model: NumericModel, q, u):
    """(kinetic, gravity potential, elastic) energy [J] at (q, u), the kinetic energy from the
    members' particles and the bodies' mass centres (not from Kane's mass matrix)."""
    from loadcalc.analysis.reactions import body_mass_properties

    kin = model.body_kinematics(q, u, np.zeros_like(u))
    mass, inertia = body_mass_properties(model)
    names = [b.name for b in model.topology.bodies]
    g = model.machine.gravity
    ke = elastic = 0.0
    for i, name in enumerate(names):
        if name in model.members:
            continue
        v = kin.cm_vel[i]
        ke += 0.5 * mass[i] * float(v @ v) + 0.5 * inertia[i] * kin.omega[i] ** 2
    start = model.n_cyl
    for info in model.topology.flexible:
        i = names.index(info.body)
        mi = model.member_inertia[info.body]
        eta, deta = q[start : start + info.n_q], u[start : start + info.n_q]
        start += info.n_q
        th, w = kin.angle[i], kin.omega[i]
        rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
        p = np.einsum("kaj,j->ka", mi.particles, np.concatenate([[1.0], eta]))
        pdot = np.einsum("kaj,j->ka", mi.particles, np.concatenate([[0.0], deta]))
        pts = np.vstack([p, mi.rest_centre])
        vel = np.vstack([pdot, np.zeros(2)])
        m = np.concatenate([np.full(len(p), mi.particle_mass), [mi.rest_mass]])
        c = m @ pts / m.sum()
        cdot = m @ vel / m.sum()
        # the frame origin's velocity from the composite mass centre's
        quarter = np.array([[0.0, -1.0], [1.0, 0.0]])
        v_o = kin.cm_vel[i] - rot @ (w * quarter @ c + cdot)
        v = v_o + (rot @ (w * (quarter @ pts.T) + vel.T)).T
        ke += 0.5 * float(m @ np.sum(v * v, axis=1)) + 0.5 * mi.rest_inertia * w * w
        k = model.members[info.body].reduced.stiffness
        elastic += 0.5 * float(eta @ k @ eta)
    pe = g * float(mass @ kin.cm_pos[:, 1])
    return ke, pe, elastic


def _free_swing(model: NumericModel, t_end: float, rtol: float = 1e-10):
    """The arm released from rest, level, bent as a 20 kN tip load bends it (so it both falls
    and rings), the cylinder force zero; integrated by DOP853 on Kane's accelerations. The last
    state holds the damping's work ∫η'ᵀ·β·K·η' dt."""
    n, ni = model.n_cyl, model.n_ind
    k = model.members["arm"].reduced.stiffness
    beta = model.members["arm"].damping
    lam = model.loads()
    guess = [model.assemble([1.0])[ni:]]

    def pose(y):
        q = model.assemble(y[:ni], guess=guess[0])
        guess[0] = q[ni:]
        return q

    def rhs(t, y):
        q = pose(y)
        du, u = model.accelerations(q, y[ni : 2 * ni], lam)
        deta = y[ni + n : 2 * ni]
        return np.concatenate([y[ni : 2 * ni], du[:ni], [beta * deta @ k @ deta]])

    ext = np.zeros(model.n_ext)
    ext[model.topology.load_names.index("Fy_tip_force") - (1 + n)] = -20e3
    y0 = np.zeros(2 * ni + 1)
    y0[:ni] = elastic_equilibrium(model, [1.0], ext)[:ni]
    sol = solve_ivp(
        rhs, (0.0, t_end), y0, method="DOP853", rtol=rtol, atol=1e-12, dense_output=True
    )
    assert sol.success
    return sol, pose


def _total(model, sol, pose, t):
    y = sol.sol(t)
    q = pose(y)
    u = model.speeds(q, y[model.n_ind : 2 * model.n_ind])
    return sum(_energy_terms(model, q, u)), y[-1]


def test_a_free_flexible_pendulum_keeps_its_energy(model):
    """Released from rest, bent, with no damping: kinetic + gravity + elastic energy stays at
    its initial value to 1e-7 of the energy exchanged (the kinetic energy reached), while the
    member rings (its elastic energy a tenth of that at least)."""
    sol, pose = _free_swing(model, 0.35)
    e0, _ = _total(model, sol, pose, 0.0)
    ts = np.linspace(0.0, 0.35, 36)
    totals = [_total(model, sol, pose, t)[0] for t in ts]
    y = sol.sol(0.35)
    q = pose(y)
    ke, _, el = _energy_terms(model, q, model.speeds(q, y[model.n_ind : 2 * model.n_ind]))
    assert ke > 10.0
    peak_elastic = max(_energy_terms(model, pose(sol.sol(t)), np.zeros(q.size))[2] for t in ts)
    assert peak_elastic > 0.1 * ke  # the member does ring
    drift = max(abs(e - e0) for e in totals)
    print(f"energy drift {drift:.3g} J of {ke:.4g} J kinetic")
    assert drift < 1e-7 * ke


def test_structural_damping_dissipates_what_its_term_says():
    """With ζ = 5 % (β = 2ζ/ω₁) the energy lost equals the work of β·K·η' integrated along the
    motion, to 1e-6 of it; and it is not nothing."""
    damped = _model(damping_ratio=0.05)
    sol, pose = _free_swing(damped, 0.35)
    e0, _ = _total(damped, sol, pose, 0.0)
    e1, work = _total(damped, sol, pose, 0.35)
    assert work > 1e-3
    assert e0 - e1 == pytest.approx(work, rel=1e-6)


def test_the_pin_reactions_balance_every_part_with_the_elastic_inertia(tmp_path):
    """A hydraulic raise-hold-lower of the flexible arm: the per-body Newton–Euler balance of the
    recovered pin reactions closes to 1e-9 of the largest load (the rate of angular momentum of
    the member includes its elastic motion; with I·α alone it does not)."""
    from loadcalc import api
    from loadcalc.analysis.reactions import solve_reactions

    sim = api.simulate(DATA / "pendulum_flexible_run.yaml")
    h, model = sim.result.histories, sim.result.model
    relative = h.reactions.residual / h.reactions.scale
    assert np.max(relative) < 1e-9
    peaks = sim.peaks  # the member's section forces are peak rows with their units
    rows = peaks[peaks["channel"] == "member.arm.J5.moment"]
    assert list(rows["kind"]) == ["max", "min"] and set(rows["unit"]) == {"N*m"}
    out = sim.save(tmp_path / "out")
    with h5py.File(out / "results.h5") as f:  # as a user reads it
        moment = f["members/arm/J5/moment"]
        assert moment.attrs["units"] == "N*m" and moment.shape == h.t.shape
        assert f["members/arm/elastic_coordinates"].shape == (h.t.size, model.n_el)
        assert np.max(moment[()]) == pytest.approx(float(rows["value"].iloc[0]), rel=1e-12)
    # its free body for FEA: the pins, the load point and the member's nodes, whose forces
    # with the frame's inertia relief balance the arm (docs/fea_export.md, "A flexible part")
    import pandas as pd
    from typer.testing import CliRunner

    from loadcalc.cli import app

    target = tmp_path / "arm.csv"
    result = CliRunner().invoke(app, ["export", str(out), "--part", "arm", "-o", str(target)])
    assert result.exit_code == 0, result.output
    table = pd.read_csv(target)
    assert {"J1", "J5", "tip_force", "member_01", "member_05"} <= set(table["point"])
    for _, case in table.groupby("load_case"):
        r = case.iloc[0]
        c = np.array([r["xc [m]"], r["yc [m]"]])
        a_o = np.array([r["ax_origin [m/s^2]"], r["ay_origin [m/s^2]"]])
        a_cm = a_o + r["alpha [rad/s^2]"] * np.array([-c[1], c[0]]) - r["omega [rad/s]"] ** 2 * c
        g = np.array([r["gx [m/s^2]"], r["gy [m/s^2]"]])
        f = case[["fx [N]", "fy [N]"]].to_numpy()
        residual = f.sum(axis=0) + r["mass [kg]"] * (g - a_cm)
        assert np.hypot(*residual) < 1e-9 * np.max(np.hypot(f[:, 0], f[:, 1]))
    # the report shows the members: a table of each point's moment extremes, and a figure
    import html5lib

    page = tmp_path / "report.html"
    result = CliRunner().invoke(app, ["report", str(out), "-o", str(page)])
    assert result.exit_code == 0, result.output
    doc = html5lib.parse(page.read_text(), namespaceHTMLElements=False)
    heads = ["".join(h.itertext()) for h in doc.iter("h2")]
    assert "Flexible members" in heads
    cells = [["".join(td.itertext()) for td in tr.iter("td")] for tr in doc.iter("tr")]
    j5 = next(c for c in cells if c[:2] == ["arm", "J5"])
    assert float(j5[2]) == pytest.approx(float(rows["value"].iloc[0]) / 1e3, abs=0.06)
    alts = [img.get("alt", "") for img in doc.iter("img")]
    assert any(a.startswith("Bending moment") for a in alts)
    assert (tmp_path / "report.html").exists()
    kin = [model.body_kinematics(q, u, du) for q, u, du in zip(h.q, h.u, h.du, strict=True)]
    rigid_moment = solve_reactions(model, kin, h.loads)  # I·α for the member too
    assert np.max(rigid_moment.residual / rigid_moment.scale) > 100 * np.max(relative)


def test_a_stiff_member_gives_the_rigid_results(tmp_path):
    """EI and EA × 1e4 (first bending mode 880 Hz): the start of the raise (1 s) moves the
    cylinder as the rigid arm does (the same file without its flexible section) to 1e-8 m (the
    stiff member's own sag moves its pin by 3e-9 m), and every pin
    and cylinder peak is the rigid one to 2e-4 relative. Both are integrated at rtol 1e-9 with
    tight absolute tolerances: the oil column's stiffness (about 3e8 N/m here) turns a length
    error into a force error, so at the default tolerances the rigid run's own peaks move by
    1.5e-3 between tolerance settings, and the rigid limit can be no closer than the integration
    (docs/flexible.md, "Checks")."""
    from loadcalc import api

    doc = yaml.safe_load(MACHINE.read_text())
    for s in doc["bodies"]["arm"]["flexible"]["sections"]:
        s["bending_stiffness"] *= 1e4
        s["axial_stiffness"] *= 1e4
    stiff = tmp_path / "stiff.yaml"
    stiff.write_text(yaml.safe_dump(doc))
    del doc["bodies"]["arm"]["flexible"]
    rigid = tmp_path / "rigid.yaml"
    rigid.write_text(yaml.safe_dump(doc))
    run = yaml.safe_load((DATA / "pendulum_flexible_run.yaml").read_text())
    run["duration"] = 1.0
    run["solver"] = {
        "rtol": 1e-9,
        "atol_length": 1e-10,
        "atol_velocity": 1e-8,
        "atol_pressure": 1.0,
    }
    peaks, lengths = {}, {}
    for name, machine in (("stiff", stiff), ("rigid", rigid)):
        run["machine"] = str(machine)
        run["operator"] = str(DATA / "pendulum_operator.yaml")
        path = tmp_path / f"{name}_run.yaml"
        path.write_text(yaml.safe_dump(run))
        sim = api.simulate(path)
        table = sim.peaks
        peaks[name] = dict(zip(table["channel"] + " " + table["kind"], table["value"], strict=True))
        lengths[name] = sim.result.histories.q[:, 0]
    assert np.max(np.abs(lengths["stiff"] - lengths["rigid"])) < 1e-8
    assert peaks["rigid"].keys() <= peaks["stiff"].keys()  # the member adds its own rows
    for key, value in peaks["rigid"].items():
        assert peaks["stiff"][key] == pytest.approx(value, rel=2e-4, abs=1e-6), key
