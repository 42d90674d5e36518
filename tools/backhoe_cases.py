"""[H]'s cases on the backhoe dredge: simulate the shipped case runs (configs/runs/backhoe_case*),
print the table of docs/backhoe.md ("The cases of [H]") and draw its figures
(docs/figures/backhoe_case1.png, backhoe_case2.png, backhoe_case3.png).

    .venv/bin/python tools/backhoe_cases.py [--no-figures]

Read-only post-processing: the runs are simulated in memory (loadcalc.pipeline.case.run_case), the
figures are the only files written. Every number of the section is printed here; the hand
checks use loadcalc.analysis.chain's Jacobian ([H] eq 10 with the chain rule) and the servos' K.
SI units throughout; the table prints cm, kN, MPa and Hz.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from loadcalc.analysis import assembly, stiffness
from loadcalc.analysis import chain as hchain
from loadcalc.analysis.tool_motion import tool_pose
from loadcalc.config.loader import load_run
from loadcalc.config.run import Run
from loadcalc.numeric.model import NumericModel
from loadcalc.pipeline.case import CaseResult, run_case
from loadcalc.simulation.initial import holding_forces
from loadcalc.simulation.load_arrays import prescribed_arrays

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "configs" / "runs"
FIGURES = ROOT / "docs" / "figures"
CASES = {
    "case1": RUNS / "backhoe_case1_dig.yaml",
    "case2": RUNS / "backhoe_case2_scoop.yaml",
    "case3_servo": RUNS / "backhoe_case3_servo.yaml",
    "case3_hydraulic": RUNS / "backhoe_case3_hydraulic.yaml",
}
STEADY = 1.0  # [s] the steady state: the mean over the run's last second (held at rest)


# ---- running ----------------------------------------------------------------------------------


_models: dict[tuple, NumericModel] = {}


def simulate(path: Path, overrides: tuple[str, ...] = ()) -> tuple[Run, CaseResult]:
    """A shipped run (with ``--set``-style overrides), simulated in memory; one numeric model
    per machine and set of load points, shared between the runs."""
    run = load_run(path, overrides).run
    key = (run.machine.name, run.load_points())
    if key not in _models:
        _models[key] = NumericModel(run.machine, loads=run.load_points())
    return run, run_case(run, _models[key])


def scaled_loads(run: Run, factor: float) -> tuple[str, ...]:
    """Overrides multiplying every prescribed load of ``run`` by ``factor`` (0: unloaded; the
    model keeps its load points, so it is the same compiled model)."""
    out = []
    for name, load in run.loads.items():
        for comp in ("fx", "fy", "mz"):
            if getattr(load, comp) is not None:
                values = [float(factor * v) for v in load.table(comp)]
                out.append(f"loads.{name}.{comp}=[{', '.join(repr(v) for v in values)}]")
    return tuple(out)


def servo_kc(run: Run, model: NumericModel) -> tuple[np.ndarray, np.ndarray]:
    """The servo's K [N/m] and c [N·s/m] in the model's cylinder order."""
    cyl = run.operator.servo.cylinders
    names = model.topology.cylinders
    return (np.array([cyl[c].stiffness for c in names]), np.array([cyl[c].damping for c in names]))


def external(model: NumericModel, run: Run, t: float, q: np.ndarray) -> np.ndarray:
    """The external-load vector of the run's prescribed loads at time t, pose q [N, N·m]."""
    ext = np.zeros(len(model.load_names) - 1 - model.n_ind)
    return model.k.prescribed_loads(t, q, prescribed_arrays(model, run.loads), ext)


def tip_force(run: Run, t: float) -> np.ndarray:
    """The prescribed force at the tip (ground frame) at time t [N]."""
    f = np.zeros(2)
    for load in run.loads.values():
        f += [np.interp(t, load.time, load.table(c)) for c in ("fx", "fy")]
    return f


# ---- hand checks --------------------------------------------------------------------------------


def chain_jacobian(model: NumericModel, q: np.ndarray) -> np.ndarray:
    """∂(tip x, y)/∂L (2×n) of [H] eq 10 with the chain rule θ' = L'/(dL/dθ),
    loadcalc.analysis.chain."""
    chain = hchain.build_chain(model.machine)
    theta = hchain.engine_joint_angles(chain, model, q)
    return hchain.tip_jacobian_lengths(chain, theta)[:2]


def static_servo_pose(model, k, l_ref, f0, ext, q_guess, tol=1e-10) -> np.ndarray:
    """The pose where the servos F₀ + K·(L_ref − L) hold the linkage at rest against gravity and
    the external loads ``ext`` (every nonlinearity kept): Newton on the lengths, the Jacobian by
    central differences of the residual over assembled poses."""

    def residual(lengths, q_start):
        q = assembly.assemble_path(model, lengths[None, :], q_start=q_start)[0]
        return f0 + k * (l_ref - lengths) - holding_forces(model, q, ext), q

    lengths, q = np.array(l_ref, float), q_guess
    for _ in range(60):
        r, q = residual(lengths, q)
        jac = np.empty((lengths.size, lengths.size))
        for j in range(lengths.size):
            h = np.zeros(lengths.size)
            h[j] = 1e-6
            jac[:, j] = (residual(lengths + h, q)[0] - residual(lengths - h, q)[0]) / 2e-6
        step = np.linalg.solve(jac, -r)
        step *= min(1.0, 0.05 / max(np.max(np.abs(step)), 1e-300))  # at most 5 cm a step
        lengths = lengths + step
        if np.max(np.abs(step)) < tol:
            break
    return assembly.assemble_path(model, lengths[None, :], q_start=q)[0]


def damped_modes(mass, stiffness, damping) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eigenvalues λ (upper half plane, by frequency), right and left eigenvectors of the
    linearised M·x'' + C·x' + K·x = 0 in the state (x, x')."""
    n = mass.shape[0]
    a = np.block(
        [
            [np.zeros((n, n)), np.eye(n)],
            [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)],
        ]
    )
    lam, right = np.linalg.eig(a)
    left = np.linalg.inv(right)
    keep = np.flatnonzero(lam.imag > 0)
    keep = keep[np.argsort(lam[keep].imag)]
    return lam[keep], right[:, keep], left[keep]


def modal_frequency(t, eta, floor: float = 1e-3) -> tuple[float, float]:
    """Frequency [Hz] and decay rate [1/s] of a complex modal coordinate η(t) = η₀·e^{λt}: the
    slopes of its unwrapped phase and of log|η|, fitted where |η| is above ``floor`` of its
    largest value."""
    mag = np.abs(eta)
    use = mag > floor * mag.max()
    phase = np.unwrap(np.angle(eta[use]))
    freq = np.polyfit(t[use], phase, 1)[0] / (2.0 * np.pi)
    decay = -np.polyfit(t[use], np.log(mag[use]), 1)[0]
    return abs(freq), decay


def zero_crossing_frequency(t: np.ndarray, y: np.ndarray) -> float:
    """Mean frequency [Hz] from the zero crossings of y(t)."""
    s = np.sign(y)
    i = np.flatnonzero(s[:-1] * s[1:] < 0)
    tz = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return (len(tz) - 1) / (2.0 * (tz[-1] - tz[0]))


# ---- cases 1 and 2: a tool path under a digging force -----------------------------------------


@dataclass
class PathCase:
    t: np.ndarray  # [s]
    edge: np.ndarray  # (n, 2) tip [m]
    ref: np.ndarray  # (n, 2) the path's reference [m]
    error: np.ndarray  # (n, 2) tool.ex, tool.ey [m]
    error_unloaded: np.ndarray  # (n, 2) the same run without the digging force [m]
    steady: np.ndarray  # (2,) mean error over the last STEADY s [m]
    steady_unloaded: np.ndarray  # (2,) [m]
    force: np.ndarray  # (2,) the digging force held at the end [N]
    hand: np.ndarray  # (2,) J·K⁻¹·Jᵀ·ΔF at the end of the path [m]
    hand_gravity: np.ndarray  # (2,) J·(K + K_g)⁻¹·Jᵀ·ΔF [m]
    static: np.ndarray  # (2,) nonlinear static equilibrium minus the path's end [m]
    jacobian: np.ndarray  # (2, n) ∂tip/∂L at the path's end
    stiffness: np.ndarray  # (n,) K [N/m]
    end_lengths: np.ndarray  # (n,) reference lengths at the end [m]
    model: NumericModel


def path_case(path: Path, overrides: tuple[str, ...] = ()) -> PathCase:
    """A servo run along its tool path with its digging force, and the same run unloaded; the
    steady deviation due to the force beside J·K⁻¹·Jᵀ·ΔF (bare and with gravity's stiffness
    K_g, at the path's end) and beside the nonlinear static equilibrium."""
    run, res = simulate(path, overrides)
    _, bare = simulate(path, overrides + scaled_loads(run, 0.0))
    model, th = res.model, res.histories
    ref = np.column_stack([np.interp(th.t, res.path.time, res.path.edge[:, k]) for k in (0, 1)])

    def err(r):
        return np.column_stack([r.channels.column("tool.ex"), r.channels.column("tool.ey")])

    last = th.t > th.t[-1] - STEADY
    error, error0 = err(res), err(bare)
    servo = res.arrays.servo
    n = model.n_ind
    l_end = servo.length[np.arange(n), servo.n - 1]
    q_end = assembly.assemble_path(model, l_end[None, :], q_start=th.q[-1])[0]
    k, _ = servo_kc(run, model)
    jac = chain_jacobian(model, q_end)
    force = tip_force(run, th.t[-1])
    k_g = stiffness.gravity_stiffness(model, q_end)
    q_static = static_servo_pose(
        model, k, l_end, servo.f0, external(model, run, th.t[-1], q_end), q_end
    )
    return PathCase(
        t=th.t,
        edge=th.tool_pos[:, 0],
        ref=ref,
        error=error,
        error_unloaded=error0,
        steady=error[last].mean(axis=0),
        steady_unloaded=error0[last].mean(axis=0),
        force=force,
        hand=jac @ np.linalg.solve(np.diag(k), jac.T @ force),
        hand_gravity=jac @ np.linalg.solve(np.diag(k) + k_g, jac.T @ force),
        static=tool_pose(model, q_static)[0] - tool_pose(model, q_end)[0],
        jacobian=jac,
        stiffness=k,
        end_lengths=l_end,
        model=model,
    )


# ---- case 3: a load released in a step --------------------------------------------------------


@dataclass
class ReleaseCase:
    t: np.ndarray  # [s]
    displacement: np.ndarray  # (n, 2) tip from t₀ [m]
    release: float  # [s] when the load is gone
    loaded: np.ndarray  # (2,) tip displacement just before the release [m]
    equilibrium: np.ndarray  # (2,) the new equilibrium: mean displacement over the last STEADY s
    amplitude: np.ndarray  # (2,) largest |displacement − equilibrium| after the release [m]
    frequency: float  # [Hz] measured, mode 1
    linear: float  # [Hz] linearised, mode 1 (servo: damped; valves closed: clamped modes)
    linear_all: np.ndarray  # [Hz] every linearised mode
    damping: np.ndarray  # [-] damping ratios of the linearised modes (servo), else empty
    pressure_piston: np.ndarray  # (n, n_cyl) [Pa]
    pressure_rod: np.ndarray  # (n, n_cyl) [Pa]
    makeup: np.ndarray  # (n_cyl, 2) oil the make-up valves let in, piston and rod side [m³]
    relief: np.ndarray  # (n_cyl, 2) oil the port reliefs let out [m³]
    cylinders: tuple[str, ...]


def release_time(run: Run) -> float:
    """When the (first) prescribed load is gone: the breakpoint after its last nonzero value."""
    load = next(iter(run.loads.values()))
    mag = np.hypot(load.table("fx"), load.table("fy"))
    return float(load.time[np.flatnonzero(mag > 0)[-1] + 1])


def release_case(path: Path, overrides: tuple[str, ...] = ()) -> ReleaseCase:
    """A load ramped on at the tip and removed in a step, no control input: the tip's ringing
    about its new equilibrium, its frequency beside the linearisation, and (valves closed) the
    chamber pressures and the oil the make-up valves and port reliefs pass."""
    run, res = simulate(path, overrides)
    model, th = res.model, res.histories
    n = model.n_ind
    t_r = release_time(run)
    disp = th.tool_pos[:, 0] - th.tool_pos[0, 0]
    after = th.t >= t_r
    servo = run.operator.servo
    if servo is not None:  # the servos hold L₀ with F₀: the pose at t₀ is their rest
        q_eq, eq = th.q[0], np.zeros(2)
    else:  # make-up and relief flows change the oil: a new rest, where the ringing has died out
        q_eq, eq = th.q[-1], disp[th.t > th.t[-1] - STEADY].mean(axis=0)
    if servo is not None:  # the servos: damped modes of M, K + K_g, C; complex modal coordinates
        k, c = servo_kc(run, model)
        modes = stiffness.clamped_modes(model, q_eq, stiffness=k)
        lam, _, left = damped_modes(modes.mass, modes.stiffness, np.diag(c))
        state = np.hstack([th.q[:, :n] - q_eq[:n], th.u[:, :n]])
        eta = state[after] @ left[0]
        freq, _ = modal_frequency(th.t[after], eta)
        linear_all = lam.imag / (2.0 * np.pi)
        damping = -lam.real / np.abs(lam)
    else:  # valves closed: the clamped modes; mode 1's modal velocity after the first swing
        modes = stiffness.clamped_modes(model, q_eq)
        eta = modes.vectors[:, 0] @ modes.mass @ th.u[:, :n].T
        ring = (th.t > t_r + 1.5) & (th.t < t_r + 6.0)
        freq = zero_crossing_frequency(th.t[ring], eta[ring])
        linear_all = modes.frequency_hz
        damping = np.zeros(0)
    hyd = run.machine.hydraulics
    by_cyl = {f.cylinder: f for f in hyd.functions.values()}
    p_t = hyd.tank_pressure
    makeup, relief = np.zeros((n, 2)), np.zeros((n, 2))
    for i, cname in enumerate(model.topology.cylinders):
        f = by_cyl[cname]
        for j, p in enumerate((th.pressure_piston[:, i], th.pressure_rod[:, i])):
            makeup[i, j] = np.trapezoid(f.makeup_conductance * np.maximum(p_t - p, 0.0), th.t)
            over = np.maximum(p - f.port_relief_pressure, 0.0)
            relief[i, j] = np.trapezoid(f.relief_conductance * over, th.t)
    return ReleaseCase(
        t=th.t,
        displacement=disp,
        release=t_r,
        loaded=disp[np.searchsorted(th.t, t_r) - 1],
        equilibrium=eq,
        amplitude=np.abs(disp[after] - eq).max(axis=0),
        frequency=freq,
        linear=float(linear_all[0]),
        linear_all=np.asarray(linear_all),
        damping=damping,
        pressure_piston=th.pressure_piston,
        pressure_rod=th.pressure_rod,
        makeup=makeup,
        relief=relief,
        cylinders=tuple(model.topology.cylinders),
    )


# ---- the table and the figures ----------------------------------------------------------------


def _cm(v, signed: bool = True) -> str:
    return ", ".join(f"{100 * x:{'+' if signed else ''}.1f}" for x in np.atleast_1d(v))


def _mm(v) -> str:
    return ", ".join(f"{1000 * x:+.2f}" for x in np.atleast_1d(v))


def _absmax(a: np.ndarray) -> np.ndarray:
    return np.abs(a).max(axis=0)


def print_path(title: str, pc: PathCase, h_text: str, windows=()) -> None:
    print(f"\n{title}")
    print(f"  force held at the end: {_cm(pc.force / 1e5)} × 100 kN (x, y)")
    print(f"  max |ex|, |ey| over the run: {_cm(_absmax(pc.error), False)} cm   [H]: {h_text}")
    for label, lo, hi in windows:
        w = (pc.t >= lo) & (pc.t <= hi)
        print(f"  max |ex|, |ey| {label} ({lo:g}–{hi:g} s): {_cm(_absmax(pc.error[w]), False)} cm")
    print(f"  steady (held, last {STEADY:g} s) ex, ey: {_cm(pc.steady)} cm")
    print(f"  the same without the digging force: {_cm(pc.steady_unloaded)} cm")
    print(f"  due to the force (loaded − unloaded): {_cm(pc.steady - pc.steady_unloaded)} cm")
    print(f"  J·K⁻¹·Jᵀ·ΔF at the path's end: {_cm(pc.hand)} cm")
    print(f"  J·(K + K_g)⁻¹·Jᵀ·ΔF (gravity's stiffness): {_cm(pc.hand_gravity)} cm")
    print(f"  nonlinear static equilibrium (force and gravity): {_cm(pc.static)} cm")
    print(f"  L_ref at the end: {np.round(pc.end_lengths, 4)} m; J = ∂(x, y)/∂L [m/m]:")
    for row in pc.jacobian:
        print("     ", "  ".join(f"{v:+8.4f}" for v in row))


def print_release(title: str, rc: ReleaseCase) -> None:
    print(f"\n{title}")
    print(f"  loaded tip displacement before the release: {_cm(rc.loaded)} cm")
    print(f"  new equilibrium (from t₀): {_cm(rc.equilibrium)} cm")
    print(f"  amplitude about it, x, y: {_cm(rc.amplitude, False)} cm   [H]: ≈ 10, ≈ 5 cm")
    print(f"  frequency, mode 1: {rc.frequency:.4f} Hz, linearised {rc.linear:.4f} Hz")
    print(f"  linearised modes: {np.round(rc.linear_all, 4)} Hz", end="")
    print(f", damping ratios {np.round(rc.damping, 3)}" if rc.damping.size else "")
    if np.ptp(rc.pressure_piston, axis=0).max() == 0.0:  # servos: no chambers
        return
    for i, c in enumerate(rc.cylinders):
        pp, pr = rc.pressure_piston[:, i], rc.pressure_rod[:, i]
        print(
            f"  {c}: piston {pp.min() / 1e6:+.3f}…{pp.max() / 1e6:.2f} MPa, rod "
            f"{pr.min() / 1e6:+.3f}…{pr.max() / 1e6:.2f} MPa; make-up in "
            f"{1e3 * rc.makeup[i, 0]:.2f}/{1e3 * rc.makeup[i, 1]:.2f} L, relief out "
            f"{1e3 * rc.relief[i, 0]:.2f}/{1e3 * rc.relief[i, 1]:.2f} L (piston/rod)"
        )


def figure_path(pc: PathCase, title: str, name: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
    a.plot(pc.ref[:, 0], pc.ref[:, 1], "k--", lw=1.2, label="path (reference)")
    a.plot(pc.edge[:, 0], pc.edge[:, 1], "C0", lw=1.5, label="tip, 40 t")
    a.plot(
        pc.ref[:, 0] + pc.error_unloaded[:, 0],
        pc.ref[:, 1] + pc.error_unloaded[:, 1],
        "C2",
        lw=1.0,
        label="tip, no digging force",
    )
    a.set(xlabel="x [m]", ylabel="y [m]", title="tooth tip P3")
    a.set_aspect("equal", adjustable="datalim")
    a.legend(fontsize=8)
    a.grid(alpha=0.3)
    b.plot(pc.t, 100 * pc.error[:, 0], "C0", label="tool.ex")
    b.plot(pc.t, 100 * pc.error[:, 1], "C1", label="tool.ey")
    b.plot(pc.t, 100 * pc.error_unloaded[:, 0], "C0:", lw=1.0, label="tool.ex, no force")
    b.plot(pc.t, 100 * pc.error_unloaded[:, 1], "C1:", lw=1.0, label="tool.ey, no force")
    b.axhspan(-1.5, 1.5, color="0.85", label="±1.5 cm")
    b.set(xlabel="t [s]", ylabel="deviation from the path [cm]", title=title)
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    _save(fig, name)


def figure_release(servo: ReleaseCase, hyd: ReleaseCase, name: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(9, 8.5), sharex=True, layout="constrained")
    for rc, style, label in ((servo, "-", "servos (Table 1)"), (hyd, "--", "valves closed")):
        for k in (0, 1):
            axes[k].plot(rc.t, 100 * rc.displacement[:, k], f"C{k}{style}", lw=1.2, label=label)
    for k, comp in enumerate("xy"):
        axes[k].set(ylabel=f"tip d{comp} from t₀ [cm]")
        axes[k].axvline(servo.release, color="0.5", lw=0.8)
        axes[k].legend(fontsize=8, loc="upper right")
        axes[k].grid(alpha=0.3)
    axes[0].set_title("[H] case 3: 40 t at the tip, ramped on, removed in a step at 5 s")
    for i, c in enumerate(hyd.cylinders):
        axes[2].plot(hyd.t, hyd.pressure_piston[:, i] / 1e6, f"C{i}-", lw=1.0, label=f"{c} piston")
        axes[2].plot(hyd.t, hyd.pressure_rod[:, i] / 1e6, f"C{i}:", lw=1.2, label=f"{c} rod")
    axes[2].axhline(0.0, color="k", lw=0.8)
    axes[2].set(
        xlabel="t [s]",
        ylabel="chamber pressure [MPa]",
        ylim=(-2.0, 45.0),
        title="valves closed: chamber pressures (gauge; tank 0)",
    )
    axes[2].legend(fontsize=7, ncol=6, loc="upper center")
    axes[2].grid(alpha=0.3)
    _save(fig, name)


def _save(fig, name: str) -> None:
    from loadcalc.core.atomic import atomic_write

    atomic_write(FIGURES / name, lambda tmp: fig.savefig(tmp, dpi=90, format="png"))
    print(f"wrote docs/figures/{name}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-figures", action="store_true", help="print the table only")
    figures = not parser.parse_args().no_figures

    c1 = path_case(CASES["case1"])
    print_path(
        "case 1, digging horizontally (servos of [H] Table 1)",
        c1,
        "< 1.5 cm vertical, horizontal lag < 2 cm (flexible vs rigid structure)",
        [("while cutting, force held", 2.5, 6.5)],
    )
    for factor in (0.1, 0.02):  # the linear limit of the hand check
        small = path_case(CASES["case1"], scaled_loads(load_run(CASES["case1"]).run, factor))
        due = small.steady - small.steady_unloaded
        print(
            f"  at {factor:g} × the force: due to the force {_mm(due)} mm, "
            f"J·(K + K_g)⁻¹·Jᵀ·ΔF {_mm(small.hand_gravity)} mm, J·K⁻¹·Jᵀ·ΔF "
            f"{_mm(small.hand)} mm"
        )
    run1 = load_run(CASES["case1"]).run  # the machine's closed-valve K at the cut's start
    lengths1 = [run1.initial_pose[c] for c in run1.machine.cylinders]
    oil = stiffness.hydraulic_stiffness(c1.model, lengths1)
    machine_k = tuple(
        f"operator.servo.cylinders.{s.cylinder}.stiffness={float(s.k)!r}" for s in oil
    )
    c1m = path_case(CASES["case1"], machine_k)
    print_path(
        f"case 1 with the machine's closed-valve K ({', '.join(f'{s.k:.3g}' for s in oil)}"
        " N/m, kinematics --stiffness at the start)",
        c1m,
        "-",
    )
    c2 = path_case(CASES["case2"])
    print_path(
        "case 2, scooping (servos of [H] Table 1)",
        c2,
        "entry as case 1, ≈ 3 cm vertical when the bucket turns",
        [("entry", 0.5, 2.736), ("scoop, bucket turning", 2.736, 6.736)],
    )
    c3s = release_case(CASES["case3_servo"])
    print_release("case 3, servos of [H] Table 1 (bucket c = 5e5 N·s/m as printed)", c3s)
    c3r = release_case(CASES["case3_servo"], ("operator.servo.cylinders.bucket_cyl.damping=5.0e4",))
    print_release("case 3, servos, bucket c = 5e4 N·s/m ([H]'s 1 % rule)", c3r)
    factor = 0.1 / c3s.amplitude[0]  # the load that gives [H]'s 10 cm, by linear scaling
    run3 = load_run(CASES["case3_servo"]).run
    c3f = release_case(CASES["case3_servo"], scaled_loads(run3, factor))
    print_release(f"case 3, servos, {factor * 40:.1f} t (scaled to [H]'s 10 cm)", c3f)
    c3h = release_case(CASES["case3_hydraulic"])
    print_release("case 3, valves closed (the machine's oil columns, reliefs, make-up)", c3h)
    if figures:
        figure_path(c1, "case 1: digging horizontally", "backhoe_case1.png")
        figure_path(c2, "case 2: scooping", "backhoe_case2.png")
        figure_release(c3s, c3h, "backhoe_case3.png")


if __name__ == "__main__":
    main()
