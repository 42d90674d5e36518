"""Command-line interface (typer): the only place that prints or writes user files. This
module holds validate, kinematics and run; :mod:`loadcalc.cli.workflow` the workflow commands,
:mod:`loadcalc.cli.schema` and :mod:`loadcalc.cli.listing` schema and list,
:mod:`loadcalc.cli.statics` breakout (docs/cli.md).

Every user error (bad file, linkage that does not assemble) ends as one line per problem on
stderr and exit code 2, never a traceback.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import (
    case_progress,
    detail,
    err,
    fail,
    model_status,
    out,
    plausibility,
    status,
)
from loadcalc.core.atomic import atomic_write
from loadcalc.core.errors import AssemblyError, ConfigError, Issue, LoadcalcError


def _model(path: Path):
    from loadcalc.config.loader import load_machine

    return _model_of(load_machine(path))


def _model_of(machine):
    from loadcalc.mechanics.topology import build_topology
    from loadcalc.numeric.model import NumericModel

    with model_status(build_topology(machine)):
        return NumericModel(machine)


def _as_rigid(machine):
    """The machine with its flexible members taken as rigid (for its assembly check)."""
    bodies = {n: b.model_copy(update={"flexible": None}) for n, b in machine.bodies.items()}
    return machine.model_copy(update={"bodies": bodies})


def _print_members(machine, names) -> None:
    """One line per flexible member: its elastic coordinates, its clamped-root frequencies, its
    damping and its tip's static compliance."""
    import numpy as np

    from loadcalc.mechanics.flexible_member import machine_member

    for name in names:
        m = machine_member(machine, name)
        tip = m.point_shapes[machine.bodies[name].flexible.tip]
        across = np.array([-m.axis[1], m.axis[0]]) @ tip
        compliance = float(across @ np.linalg.solve(m.reduced.stiffness, across))
        bend = ", ".join(f"{f:.3g}" for f in m.bending_frequencies())
        axial = ", ".join(f"{f:.3g}" for f in m.axial_frequencies())
        out.print(
            f"bodies.{name}: flexible member, {m.reduced.n_q} elastic coordinates; bending "
            f"{bend} Hz, axial {axial} Hz (root clamped); damping β = {m.damping:.3g} s; tip "
            f"compliance across the chord {compliance:.3g} m/N",
            markup=False,
            highlight=False,
            soft_wrap=True,
        )


def validate(
    machine_file: Path,
    grid: Annotated[int, typer.Option(min=2, max=101, help="grid points per stroke (2–101)")] = 9,
    strict: Annotated[
        bool, typer.Option("--strict", help="values outside their plausible ranges are errors")
    ] = False,
):
    """Check an input file. Machine: schema, names, mobility, assembly and conditioning over the
    strokes; soil, operator, run, sweep and load-case catalogue files: their schema and
    cross-references."""
    from loadcalc.analysis.workspace import check_workspace
    from loadcalc.config import loader, plausible

    try:
        with status(f"reading {machine_file}"):
            data = loader.read_yaml(machine_file)
        kind = loader.file_kind(data)
        detail(f"{machine_file}: a {kind} file")
        if kind == "soil":
            loader.load_soil(machine_file)
            plausibility(plausible.soil_warnings(data, str(machine_file)), strict)
        elif kind == "operator":
            loader.parse_model(loader.Operator, data, str(machine_file))
            plausibility(plausible.operator_warnings(data, str(machine_file)), strict)
        elif kind == "run":  # what `run` checks before it integrates: also the assembly
            plausibility(_check_run_file(machine_file, grid), strict)
        elif kind == "sweep":
            plausibility(_check_sweep_file(machine_file, grid), strict)
        elif kind == "catalogue":  # schema, its machine, poses and bucket points
            from loadcalc.config.catalogue import load_catalogue

            load_catalogue(machine_file)
        elif kind == "tolerances":  # schema only: its paths are checked against a run
            loader.load_tolerances(machine_file)
        if kind in ("soil", "operator", "run", "sweep", "catalogue", "tolerances"):
            out.print("ok")
            return
        machine = loader.load_machine(machine_file)
        flexible = [n for n, b in machine.bodies.items() if b.flexible is not None]
        if flexible:  # the member models; the linkage's assembly as rigid
            _print_members(machine, flexible)
            machine = _as_rigid(machine)
        model = _model_of(machine)
        with status(f"checking the assembly over a {grid}-point grid of every stroke"):
            problems = check_workspace(model, n=grid)
        plausibility(plausible.machine_warnings(data, str(machine_file)), strict)
    except AssemblyError as exc:
        fail(f"{machine_file}: {exc}")
    except LoadcalcError as exc:
        fail(str(exc))
    if problems:
        fail("\n".join(f"{machine_file}: cylinders: {p}" for p in problems))
    out.print("ok")


def kinematics(
    machine_file: Path,
    grid: Annotated[int, typer.Option(min=2, max=101, help="grid points per stroke (2–101)")] = 5,
    png: Annotated[
        Path | None, typer.Option(help="save a PNG of the linkage at the machine's poses")
    ] = None,
    envelope: Annotated[
        Path | None,
        typer.Option(help="save a PNG of the tool tip's reach envelope, the linkage at its poses"),
    ] = None,
    stiffness: Annotated[
        bool,
        typer.Option(
            "--stiffness",
            help="print each cylinder's closed-valve stiffness and the clamped linkage's modes "
            "at --pose",
        ),
    ] = False,
    chain: Annotated[
        bool,
        typer.Option("--chain", help="print the boom–stick–bucket chain of [H] at --pose"),
    ] = False,
    pose: Annotated[
        str | None,
        typer.Option(
            help="pose of --stiffness and --chain: a named pose, 'design', or cyl=L,cyl=L [m] "
            "(default: 'digging' if the machine names it, else 'design')"
        ),
    ] = None,
):
    """Workspace table over the stroke grid (every cylinder's length, hinge and tip position,
    tool angle, mechanical advantages, conditioning); optionally the reach envelope, the
    closed-valve stiffness and modes, and the [H] chain."""
    from loadcalc.analysis import assembly, reach, stiffness, workspace

    try:
        model = _model(machine_file)
        ws = workspace.workspace_table(model, n=grid)
        name, lengths = assembly.resolve_pose(model, pose)
        q_pose = assembly.assemble_pose(model, lengths) if (stiffness or chain) else None
    except (LoadcalcError, ValueError) as exc:
        fail(f"{machine_file}: {exc}" if not isinstance(exc, ConfigError) else str(exc))
    _print_workspace(model, ws)
    if chain:
        _print_chain(machine_file, model, name, q_pose)
    if stiffness:
        _print_stiffness(machine_file, model, name, q_pose)
    poses = assembly.named_poses(model.machine)
    if png is not None or envelope is not None:
        try:
            qs = [assembly.assemble_pose(model, x) for x in poses.values()]
        except AssemblyError as exc:
            fail(f"{machine_file}: poses: {exc}")
    if png is not None:
        from loadcalc.report.plotting import draw_poses

        _save_figure(draw_poses(model, qs, list(poses)), png)
        out.print(f"wrote {png}")
    if envelope is not None:
        from loadcalc.report.plotting import reach_envelope_figure

        try:
            env = reach.reach_envelope(model)
        except AssemblyError as exc:
            fail(f"{machine_file}: {exc}")
        _save_figure(reach_envelope_figure(model, env, ws.tip, qs, list(poses)), envelope)
        out.print(f"wrote {envelope}")


def _print_workspace(model, ws) -> None:
    table = Table(title=f"{model.machine.name}: workspace over the stroke grid")
    columns = [f"{c} L [m]" for c in ws.cylinders]
    columns += ["hinge x [m]", "hinge height [m]", "tip x [m]", "tip y [m]", "bucket angle [deg]"]
    columns += [f"{label} [-]" for label in ws.advantages] + ["cond [-]"]
    for col in columns:
        table.add_column(escape(col), justify="right")
    for r in range(len(ws.index)):
        table.add_row(
            *(f"{x:.3f}" for x in ws.lengths[r]),
            f"{ws.hinge[r, 0]:.3f}",
            f"{ws.hinge[r, 1]:.3f}",
            f"{ws.tip[r, 0]:.3f}",
            f"{ws.tip[r, 1]:.3f}",
            f"{ws.tool_angle_deg[r]:.1f}",
            *(f"{v[r]:.3f}" for v in ws.advantages.values()),
            f"{ws.condition[r]:.1f}",
        )
    out.print(table, level="result")
    out.print(
        f"{len(ws.index)} rows: every combination of {' × '.join(str(len(a)) for a in ws.axes)} "
        "stroke points. MA (virtual work, the other cylinders held): lift: vertical force at "
        "the hinge pin, tilt: vertical force at the cutting edge, tip: force at the cutting "
        "edge along its path, per unit cylinder force.",
        level="info",
    )


def _print_chain(machine_file: Path, model, pose_name: str, q) -> None:
    from loadcalc.analysis import chain as ch

    try:
        c = ch.build_chain(model.machine)
        theta = ch.engine_joint_angles(c, model, q)
        tip, phi = ch.forward(c, theta)
        jac = ch.jacobian(c, theta)
        rates = ch.length_rates(c, theta)
        lengths = ch.cylinder_lengths(c, theta)
    except ch.ChainError as exc:
        fail(f"{machine_file}: --chain: {exc}")
    table = Table(title=escape(f"{model.machine.name}: [H] chain at pose '{pose_name}'"))
    cols = (
        "joint",
        "link",
        "a [m]",
        "offset [deg]",
        "θ [deg]",
        "cylinder",
        "L [m]",
        "dL/dθ [m/rad]",
        "∂x/∂θ [m/rad]",
        "∂y/∂θ [m/rad]",
    )
    for col in cols:
        table.add_column(
            escape(col), justify="left" if col in ("joint", "link", "cylinder") else "right"
        )
    for i, joint in enumerate(c.joints):
        table.add_row(
            joint,
            c.bodies[i],
            f"{c.a[i]:.4f}",
            f"{np.degrees(c.offset[i]):.3f}",
            f"{np.degrees(theta[i]):.3f}",
            c.cylinders[i] or "",
            f"{lengths[i]:.4f}",
            f"{rates[i]:.4f}",
            f"{jac[0, i]:.4f}",
            f"{jac[1, i]:.4f}",
        )
    out.print(table)
    out.print(
        f"tip ({tip[0]:.4f}, {tip[1]:.4f}) m, orientation φ = θ1 + θ2 + θ3 = "
        f"{np.degrees(phi):.3f}°; inverse kinematics on the elbow branch "
        f"{'θ2 < 0' if c.elbow < 0 else 'θ2 > 0'} ([H] eqs 1–10, docs/backhoe.md).",
        level="info",
    )


def _print_stiffness(machine_file: Path, model, pose_name: str, q) -> None:
    from loadcalc.analysis import stiffness

    try:
        springs = stiffness.hydraulic_stiffness(model, q[: model.n_ind])
        modes = stiffness.clamped_modes(model, q, [s.k for s in springs])
        bare = stiffness.clamped_modes(model, q, [s.k for s in springs], gravity=False)
    except ValueError as exc:
        fail(f"{machine_file}: --stiffness: {exc}")
    beta = model.machine.hydraulics.bulk_modulus
    table = Table(
        title=escape(
            f"{model.machine.name}: closed-valve stiffness at pose '{pose_name}' "
            f"(β = {beta / 1e9:g} GPa)"
        )
    )
    cols = (
        "cylinder",
        "L [m]",
        "A_p [m²]",
        "A_r [m²]",
        "V_p [m³]",
        "V_r [m³]",
        "β·A_p²/V_p [N/m]",
        "β·A_r²/V_r [N/m]",
        "K [N/m]",
    )
    for col in cols:
        table.add_column(escape(col), justify="left" if col == "cylinder" else "right")
    for s, length in zip(springs, q[: model.n_ind], strict=True):
        table.add_row(
            s.cylinder,
            f"{length:.3f}",
            f"{s.area_piston:.4g}",
            f"{s.area_rod:.4g}",
            f"{s.volume_piston:.4g}",
            f"{s.volume_rod:.4g}",
            f"{s.k_piston:.3g}",
            f"{s.k_rod:.3g}",
            f"{s.k:.3g}",
        )
    out.print(table)
    names = [s.cylinder for s in springs]
    table = Table(title=escape(f"{model.machine.name}: modes of the clamped linkage"))
    cols = ["mode", "f [Hz]", "f, oil only [Hz]"]
    cols += [f"{c} [-]" for c in names] + ["tip dx [m/m]", "tip dy [m/m]"]
    for col in cols:
        table.add_column(escape(col), justify="right")
    for k in range(len(names)):
        table.add_row(
            str(k + 1),
            f"{modes.frequency_hz[k]:.4f}",
            f"{bare.frequency_hz[k]:.4f}",
            *(f"{x:+.3f}" for x in modes.shapes[:, k]),
            f"{modes.tip[0, k]:+.3f}",
            f"{modes.tip[1, k]:+.3f}",
        )
    out.print(table)
    out.print(
        "Mode shapes: cylinder-length ratios, the largest 1; tip: its motion per unit of that "
        "shape. M: the mass matrix in the cylinder lengths; K: the oil columns' diagonal plus "
        "gravity's ∂²V/∂L² ('oil only': without it, [H]'s springs alone).",
        level="info",
    )


def run(
    run_file: Path,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="output directory")] = None,
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override a field of the resolved run: dotted.path=value"),
    ] = None,
    top: Annotated[int, typer.Option(min=0, help="peaks shown on the console")] = 12,
    plot: Annotated[
        Path | None,
        typer.Option("--plot", help="also draw the dig cycle (pressures, soil, pins) to a PNG"),
    ] = None,
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
    strict: Annotated[
        bool, typer.Option("--strict", help="values outside their plausible ranges are errors")
    ] = False,
    tolerances: Annotated[
        Path | None,
        typer.Option(
            "--tolerances",
            help="also search a tolerance file's bands for each peak's worst case "
            "(OUTPUT/robustness, as `loadcalc envelope`) and flag the peaks that are not robust",
        ),
    ] = None,
    samples: Annotated[
        int, typer.Option(min=2, max=100_000, help="with --tolerances: hypercube samples")
    ] = 64,
    workers: Annotated[
        int, typer.Option(min=1, max=256, help="with --tolerances: local worker processes")
    ] = 1,
):
    """Simulate a run file; write results.h5 and peaks.csv. With --tolerances, also the worst
    case of every governing peak over the bands (docs/robustness.md)."""
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from loadcalc import api
    from loadcalc.analysis.tool_motion import UnreachableError
    from loadcalc.simulation.integrate import SimulationError
    from loadcalc.simulation.prepare import InitialStateError, run_model, run_topology
    from loadcalc.store.output_dir import claim
    from loadcalc.store.run_store import PEAKS, RESULTS

    out_dir, loaded = None, None
    try:
        with status(f"reading {run_file} and the files it names"):
            loaded = api.load(run_file, set_ or ())
        if plot is not None and loaded.run.soil is None:  # before anything runs
            fail(f"{run_file}: --plot draws dig cycles; this run has no soil")
        plausibility(loaded.plausibility(), strict)
        if tolerances is not None:  # its bands checked against the run before anything runs
            from loadcalc.config.loader import load_tolerances
            from loadcalc.sweep.envelope import parameters

            parameters(loaded, load_tolerances(tolerances), str(tolerances))
        out_dir = output if output is not None else loaded.output_dir
        for key, file in loaded.files.items():
            detail(f"{key} file: {file}")
        detail(f"output directory: {Path(out_dir).resolve()}")
        with model_status(run_topology(loaded.run)):
            model = run_model(loaded.run)
        machine = loaded.files.get("machine", "")
        api.check_assembly(run_file, model, machine_file=machine)
        # claimed before the run: a directory that is not loadcalc's fails before any work
        claim(out_dir, "run", [RESULTS, PEAKS], overwrite=overwrite, field="output_dir")
        duration = loaded.run.duration
        with Progress(
            TextColumn("simulating"),
            BarColumn(),
            TextColumn("{task.completed:.2f}/{task.total:.2f} s"),
            TimeElapsedColumn(),
            console=err,
            transient=True,
            disable=not err.is_terminal,
        ) as bar:
            task = bar.add_task("run", total=duration)
            start = time.perf_counter()
            sim = api.simulate(
                loaded, model=model, check=False, progress=lambda t: bar.update(task, completed=t)
            )
        detail(f"simulated {duration:g} s in {time.perf_counter() - start:.2f} s")
        start = time.perf_counter()
        sim.save(out_dir, overwrite=True)  # claimed above
        result = sim.result
        detail(f"wrote the results in {time.perf_counter() - start:.2f} s")
    except InitialStateError as exc:
        _failed_run(out_dir, f"{run_file}: {exc}{_of_machine(loaded)}")
    except UnreachableError as exc:  # the servo's tool path, before anything is integrated
        _failed_run(out_dir, f"{loaded.files.get('operator', run_file)}: {exc}")
    except SimulationError as exc:
        _failed_run(out_dir, f"{run_file}: solver: {exc}")
    except AssemblyError as exc:
        _failed_run(out_dir, f"{run_file}: initial_pose: {exc}{_of_machine(loaded)}")
    except LoadcalcError as exc:
        _failed_run(out_dir, str(exc))
    except OSError as exc:
        _failed_run(
            out_dir, f"{exc.filename or out_dir}: cannot write results: {exc.strerror or exc}"
        )
    _print_phases(result)
    _print_peaks(result, top)
    flagged = sim.suspects
    for s in flagged:
        err.print(f"suspect: {s}", markup=False, highlight=False, soft_wrap=True)
    note = (
        f" ({len(flagged)} suspect: beyond every relief or stall force, not design loads)"
        if flagged
        else ""
    )
    out.print(f"wrote {out_dir / 'results.h5'} and {out_dir / 'peaks.csv'}{note}")
    if tolerances is not None:
        from loadcalc.cli.envelope import print_flags, study

        try:
            robust = study(
                loaded,
                run_file,
                tuple(set_ or ()),
                tolerances,
                Path(out_dir) / "robustness",
                samples=samples,
                workers=workers,
            )
        except LoadcalcError as exc:
            fail(str(exc))
        print_flags(robust)
        flagged = sum(w.excess > robust.margin for w in robust.worst)
        out.print(
            f"robustness: {flagged} of {len(robust.worst)} governing peaks beyond "
            f"{robust.margin:.0%} over the bands ({len(robust.case_names)} runs); wrote "
            f"{Path(out_dir) / 'robustness'}"
        )
    if plot is not None:
        from loadcalc.report.plotting import dig_cycle_figure

        _save_figure(dig_cycle_figure(model, result.histories), plot)
        out.print(f"wrote {plot}")


def _check_run_file(run_file: Path, grid: int) -> list[Issue]:
    """A run file's schema and cross-references, its machine's assembly over the strokes and
    its initial state (raises LoadcalcError naming the run file); returns the plausibility
    warnings of its machine and soil."""
    from loadcalc import api
    from loadcalc.simulation.prepare import (
        InitialStateError,
        initial_state,
        run_model,
        run_topology,
    )

    with status(f"reading {run_file} and the files it names"):
        loaded = api.load(run_file)
    run = loaded.run
    with model_status(run_topology(run)):
        model = run_model(run)
    try:
        initial_state(model, run)
    except AssemblyError as exc:
        reason = f"{exc}{_of_machine(loaded)}"
        raise ConfigError([Issue(str(run_file), "initial_pose", reason)]) from None
    except InitialStateError as exc:
        raise ConfigError([Issue(str(run_file), "", f"{exc}{_of_machine(loaded)}")]) from None
    with status(f"checking the assembly over a {grid}-point grid of every stroke"):
        api.check_assembly(run_file, model, grid, loaded.files.get("machine", ""))
    return loaded.plausibility()


def _check_sweep_file(sweep_file: Path, grid: int = 9) -> list[Issue]:
    """Every case of a sweep as its worker would load it: the base file, the case's files and
    values (types, ranges, cross-references), its machine's assembly over the strokes and its
    initial state; each problem names the sweep file and the case. Raises ConfigError with all
    of them; returns the plausibility warnings (each once)."""
    from loadcalc.config.loader import load_sweep
    from loadcalc.numeric.model import NumericModel
    from loadcalc.sweep.expand import expand

    spec = load_sweep(sweep_file)
    base = (sweep_file.resolve().parent / spec.base).resolve()
    if not base.exists():
        raise ConfigError([Issue(str(sweep_file), "base", f"file not found: {spec.base}")])
    issues: list[Issue] = []
    warnings: dict[str, Issue] = {}
    models: dict[str, NumericModel] = {}
    cases = expand(spec, sweep_file)
    with case_progress("validating") as bar:
        task = bar.add_task("validate", total=len(cases), last="")
        for case in cases:
            _check_case(spec, sweep_file, base, case, grid, models, issues, warnings)
            bar.update(task, advance=1, last=case.name)
            if len(issues) >= 20:
                break
    if issues:
        raise ConfigError(issues)
    return list(warnings.values())


def _check_case(spec, sweep_file: Path, base: Path, case, grid: int, models, issues, warnings):
    """One sweep case as its worker would load it; its problems added to ``issues`` (named
    through the sweep file and the case), its plausibility warnings to ``warnings``."""
    from loadcalc import api
    from loadcalc.config.loader import load_run
    from loadcalc.simulation.prepare import InitialStateError, initial_state, run_model
    from loadcalc.sweep.runner import case_sources

    loaded = None
    where = f"{sweep_file}: case {case.name}"
    try:
        loaded = load_run(
            base,
            references=case.references,
            assignments=case.assignments,
            source=case_sources(spec, sweep_file, case),
        )
        for w in loaded.plausibility():
            warnings.setdefault(f"{w.file}{w.field}{w.reason}", w)
        run = loaded.run
        digest = run.machine.model_dump_json() + repr(run.load_points())
        model = models.get(digest) or models.setdefault(digest, run_model(run))
        initial_state(model, run)
        api.check_assembly(Path(where), model, grid, loaded.files.get("machine", ""))
    except ConfigError as exc:
        issues += [
            i if i.file.startswith(where) else Issue(f"{where} ({i.file})", i.field, i.reason)
            for i in exc.issues
        ]
    except (AssemblyError, InitialStateError) as exc:
        reason = str(exc).removeprefix("initial_pose: ") + _of_machine(loaded)
        issues.append(Issue(where, "initial_pose", reason))


def _of_machine(loaded) -> str:
    """`` (machine FILE)``: the machine file a pose problem of the run also comes from."""
    machine = loaded.files.get("machine") if loaded is not None else None
    return f" (machine {machine})" if machine else ""


def _failed_run(out_dir: Path | None, message: str) -> None:
    """One-line error, exit 2; a directory the run had claimed is left as it was found."""
    if out_dir is not None:
        from loadcalc.store.output_dir import release

        release(out_dir)
    fail(message)


def _print_phases(result) -> None:
    soil = result.histories.soil
    if soil is None:
        return
    table = Table(title="dig phases")
    for col in ("phase", "from [s]", "to [s]", "ended by", "payload [kg]"):
        table.add_column(escape(col), justify="left" if col in ("phase", "ended by") else "right")
    t = result.histories.t
    starts = [0.0] + [tr.time for tr in soil.transitions]
    ends = [tr.time for tr in soil.transitions] + [float(t[-1])]
    reasons = [tr.reason for tr in soil.transitions] + [soil.end_reason]
    codes = [1] + [tr.to_phase for tr in soil.transitions]
    for code, a, b, why in zip(codes, starts, ends, reasons, strict=True):
        mass = soil.payload_mass[min(np.searchsorted(t, b), t.size - 1)]
        table.add_row(soil.phase_names[code], f"{a:.3f}", f"{b:.3f}", why, f"{mass:.0f}")
    out.print(table)


def _print_peaks(result, top: int) -> None:
    peaks, ch = result.peaks, result.channels
    table = Table(title="peak loads (concurrent values in results.h5 /peaks and peaks.csv)")
    for col in ("channel", "kind", "time [s]", "value", "unit", "phase", "mechanism"):
        table.add_column(
            escape(col),
            justify="right" if col in ("time [s]", "value") else "left",
            no_wrap=col not in ("channel", "mechanism"),
            overflow="fold",  # a narrow console folds the names, never cuts them
        )
    order = np.argsort(
        [
            -abs(v) if ch.unit(c) == "N" else 0
            for c, v in zip(peaks.channel, peaks.value, strict=True)
        ],
        kind="stable",
    )
    soil = [i for i in range(len(peaks.channel)) if peaks.channel[i].startswith("soil.")]
    shown = [i for i in order if ch.unit(peaks.channel[i]) == "N" and i not in soil][:top]
    shown += [i for i in range(len(peaks.channel)) if ch.unit(peaks.channel[i]) == "Pa"]
    shown += soil  # the dig loads at the cutting edge
    units = {"N": (1e3, "kN"), "N*m": (1e3, "kN·m"), "Pa": (1e6, "MPa")}
    for i in shown:
        unit = ch.unit(peaks.channel[i])
        scale, label = units.get(unit, (1.0, unit))
        table.add_row(
            peaks.channel[i],
            peaks.kind[i],
            f"{peaks.time[i]:.3f}",
            f"{peaks.value[i] / scale:.2f}",
            label,
            peaks.phase[i],
            peaks.mechanism[i],
        )
    out.print(table)


def _save_figure(fig, path: Path) -> None:
    """Write a figure atomically; a place that cannot be written is a one-line error."""
    try:
        atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=120, format=path.suffix[1:] or "png"))
    except OSError as exc:
        fail(f"{exc.filename or path}: cannot write: {exc.strerror or exc}")
