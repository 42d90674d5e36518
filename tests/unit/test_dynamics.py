"""Kane's equations against an independent formulation, statics by virtual work, and energy
conservation of free motion."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from loadcalc.analysis.assembly import assemble_path
from loadcalc.analysis.reactions import body_mass_properties, solve_reactions
from loadcalc.mechanics.stop_geometry import stop_geometry
from loadcalc.simulation.initial import holding_forces
from tests.conftest import MACHINES, random_poses
from tests.reference import lagrange_dae as ref


def _ref(model):
    path = next(p for p in MACHINES.values() if ref.load_machine(p).name == model.machine.name)
    return ref.load_machine(path)


def _random_loads(model, rng):
    """Cylinder forces of ±200 kN and tool loads of ±50 kN / ±20 kN·m (a dig-like state)."""
    channels = {f"F_{c}": rng.uniform(-2e5, 2e5) for c in model.topology.cylinders}
    for ext in model.topology.external_loads:
        channels[ext.name] = rng.uniform(-2e4, 2e4) if ext.kind == "mz" else rng.uniform(-5e4, 5e4)
    return channels


def _ref_inputs(model, channels, rm, qr):
    cyl = {
        c: channels[f"F_{c}"] / model.machine.cylinders[c].count for c in model.topology.cylinders
    }
    point_forces, moments = {}, {}
    tool = model.machine.tool
    if tool is not None:
        for label, pt in (("edge", tool.cutting_edge), ("payload", tool.payload_centre)):
            point_forces[label] = (tool.body, pt, channels[f"Fx_{label}"], channels[f"Fy_{label}"])
        moments[tool.body] = channels["Mz_tool"]
    for ext in model.topology.external_loads:
        if ext.kind == "pad":  # F·n at the pad on the body, −F·n at the same place on the carrier
            k = rm.body_index(ext.other)
            th = qr[3 * k + 2]
            rot = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
            f = channels[ext.name] * (rot @ stop_geometry(model.machine, ext.name[3:]).normal)
            p = ref.point_position(rm, qr, ext.body, ext.point)
            on_carrier = rot.T @ (p - qr[3 * k : 3 * k + 2])
            point_forces[ext.name] = (ext.body, ext.point, f[0], f[1])
            point_forces[ext.name + "_carrier"] = (ext.other, on_carrier, -f[0], -f[1])
    return cyl, point_forces, moments


def test_kane_matches_lagrange_multiplier_formulation(model):
    """Cylinder accelerations and every pin reaction agree with a maximal-coordinate DAE model
    (tests/reference, no shared code) to 1e-8 relative, at random poses, speeds and loads."""
    rm = _ref(model)
    rng = np.random.default_rng(11)
    for q in random_poses(model, 4):
        rates = rng.normal(size=model.n_ind) * 0.2
        channels = _random_loads(model, rng)
        lam = model.loads(**channels)
        du, u = model.accelerations(q, rates, lam)
        kin = model.body_kinematics(q, u, du)
        reac = solve_reactions(model, [kin], lam[None])

        names = list(model.machine.cylinders)
        qr = ref.assemble(rm, dict(zip(names, q[: model.n_ind], strict=True)))
        qdr = ref.velocities(rm, qr, dict(zip(names, rates, strict=True)))
        cyl, pf, mz = _ref_inputs(model, channels, rm, qr)
        res = ref.accelerations(rm, qr, qdr, cyl, point_forces=pf, body_moments=mz)

        l_acc = np.array([res.length_acc[c] for c in names])
        assert np.allclose(du[: model.n_ind], l_acc, rtol=1e-8, atol=1e-8 * np.max(np.abs(l_acc)))
        forces = np.array([res.reactions[j] for j in reac.joint_names])
        scale = np.max(np.abs(forces))
        assert np.max(np.abs(reac.force[0] - forces)) < 1e-8 * scale


def test_newton_euler_closes_with_pin_forces(model):
    """The 3·n_body Newton–Euler equations close with the recovered reactions (residual
    < 1e-9 of the largest load): the Kane accelerations satisfy every body's balance."""
    rng = np.random.default_rng(5)
    poses = random_poses(model, 6, seed=2)
    kins, lams = [], []
    for q in poses:
        lam = model.loads(**_random_loads(model, rng))
        du, u = model.accelerations(q, rng.normal(size=model.n_ind) * 0.3, lam)
        kins.append(model.body_kinematics(q, u, du))
        lams.append(lam)
    reac = solve_reactions(model, kins, np.array(lams))
    assert np.all(reac.residual < 1e-9 * reac.scale)


def _cylinder_columns(model, q):
    """Generalised force on the independent coordinates per unit of each cylinder force."""
    gen = model.generalised_forces(q)
    return np.column_stack([gen[f"F_{c}"] for c in model.topology.cylinders])


def test_statics_by_virtual_work(model):
    """Holding forces equal dV/dL (V the potential energy of gravity; the load on the cylinder,
    −F, equals −dV/dL). dV/dL by central differences of assembled poses, h = 1e-5 m: error
    ~1e-9 relative; tolerance 1e-6. Also: a cylinder force's generalised force is itself."""
    mass, _ = body_mass_properties(model)
    g = model.machine.gravity

    def potential(q):
        kin = model.body_kinematics(q, np.zeros_like(q), np.zeros_like(q))
        return float(np.sum(mass * g * kin.cm_pos[:, 1]))

    h = 1e-5
    for q in random_poses(model, 3, seed=4):
        force, b_cyl = holding_forces(model, q), _cylinder_columns(model, q)
        assert np.allclose(b_cyl, np.eye(model.n_ind), atol=1e-12)
        for k in range(model.n_ind):
            dl = np.zeros(model.n_ind)
            dl[k] = h
            qp = assemble_path(model, q[: model.n_ind] + dl, q_start=q)[0]
            qm = assemble_path(model, q[: model.n_ind] - dl, q_start=q)[0]
            dvdl = (potential(qp) - potential(qm)) / (2 * h)
            assert abs(force[k] - dvdl) < 1e-6 * max(abs(dvdl), 1.0)


def test_ground_reactions_carry_the_weight_at_rest(model):
    """Held at rest, the forces on the machine frame (minus the ground reactions) sum to the
    total weight, with no horizontal resultant (1e-9 relative)."""
    mass, _ = body_mass_properties(model)
    weight = mass.sum() * model.machine.gravity
    for q in random_poses(model, 3, seed=9):
        force = holding_forces(model, q)
        lam = model.loads(
            **{f"F_{c}": f for c, f in zip(model.topology.cylinders, force, strict=True)}
        )
        du, u = model.accelerations(q, np.zeros(model.n_ind), lam)
        assert np.max(np.abs(du)) < 1e-9
        reac = solve_reactions(model, [model.body_kinematics(q, u, du)], lam[None])
        on_ground = [k for k, j in enumerate(model.topology.joints) if j.by == "ground"]
        total = reac.force[0, on_ground].sum(axis=0)
        assert abs(total[0]) < 1e-9 * weight
        assert abs(total[1] - weight) < 1e-9 * weight


def spring_energy_drift(model, duration: float = 5.0, rtol: float = 1e-10):
    """(max |ΔE| [J], kinetic-energy peak [J]) of free motion with every cylinder replaced by a
    linear spring about mid-stroke, released 5 % of the stroke off mid-stroke."""
    cyl = list(model.machine.cylinders.values())
    mid = np.array([0.5 * (c.length_min + c.length_max) for c in cyl])
    stroke = np.array([c.length_max - c.length_min for c in cyl])
    q_mid = assemble_path(model, mid)[0]
    hold = holding_forces(model, q_mid)
    k_spring = 8.0 * np.abs(hold) / stroke + 1e5  # N/m: sags < 1/8 stroke under the weight
    mass, inertia = body_mass_properties(model)
    g = model.machine.gravity
    state = {"qd": q_mid[model.n_ind :]}

    def pose(lengths):
        q = model.assemble(lengths, guess=state["qd"])
        state["qd"] = q[model.n_ind :]
        return q

    def rhs(_t, y):
        lengths, rates = y[: model.n_ind], y[model.n_ind :]
        q = pose(lengths)
        f = -k_spring * (lengths - mid)
        lam = model.loads(**{f"F_{c}": v for c, v in zip(model.topology.cylinders, f, strict=True)})
        du, _ = model.accelerations(q, rates, lam)
        return np.concatenate([rates, du[: model.n_ind]])

    def energy(y):
        lengths, rates = y[: model.n_ind], y[model.n_ind :]
        q = pose(lengths)
        u = model.speeds(q, rates)
        kin = model.body_kinematics(q, u, np.zeros_like(u))
        t = 0.5 * np.sum(mass * np.sum(kin.cm_vel**2, axis=1)) + 0.5 * np.sum(
            inertia * kin.omega**2
        )
        v = np.sum(mass * g * kin.cm_pos[:, 1]) + 0.5 * np.sum(k_spring * (lengths - mid) ** 2)
        return t, v

    y0 = np.concatenate([mid + 0.05 * stroke, np.zeros(model.n_ind)])
    sol = solve_ivp(
        rhs, (0.0, duration), y0, method="DOP853", rtol=rtol, atol=rtol * 1e-2, dense_output=True
    )
    assert sol.success
    samples = [energy(sol.sol(t)) for t in np.linspace(0.0, duration, 101)]
    kinetic = np.array([s[0] for s in samples])
    total = np.array([s[0] + s[1] for s in samples])
    return float(np.max(np.abs(total - total[0]))), float(kinetic.max())


def test_energy_conserved_with_cylinders_as_springs(model):
    """Free motion under gravity, each cylinder a linear spring about mid-stroke, no friction:
    T + V_gravity + V_spring is constant. Over 5 s (DOP853, rtol 1e-10) the drift is below
    1e-7 of the kinetic-energy peak (measured figures in docs/validation.md)."""
    drift, kinetic_peak = spring_energy_drift(model)
    assert kinetic_peak > 1.0  # it really moves [J]
    assert drift < 1e-7 * kinetic_peak
