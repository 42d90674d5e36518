"""Command-line interface: ``loadcalc sensitivity`` (registered on the app of
:mod:`loadcalc.cli.commands` through :mod:`loadcalc.cli.workflow`). Bad input ends as one line per
problem on stderr and exit code 2, before anything is written."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import case_progress, err, fail, out
from loadcalc.core.errors import ConfigError, Issue, LoadcalcError

_SCALE = {"N": (1e3, "kN"), "N*m": (1e3, "kN·m"), "Pa": (1e6, "MPa")}


def sensitivity(
    run_file: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    param: Annotated[
        list[str] | None,
        typer.Option("--param", help="a dotted path to vary ('*' allowed); replaces the defaults"),
    ] = None,
    factor: Annotated[str, typer.Option(help="factors applied to each parameter")] = "0.5,2",
    threshold: Annotated[
        str, typer.Option(help="|relative change| from which a peak is sensitive, e.g. 5%")
    ] = "5%",
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override a field of the resolved run: dotted.path=value"),
    ] = None,
    workers: Annotated[int, typer.Option(min=1, max=256, help="local worker processes")] = 1,
    resume: Annotated[bool, typer.Option(help="continue an interrupted run in OUTPUT")] = False,
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
):
    """Which governing peaks of a run rest on model parameters without a physical source: each
    parameter is multiplied by each factor (the others at base) and every peak's relative
    change is tabulated, plotted as a tornado per peak and judged robust or sensitive."""
    from loadcalc.config.loader import load_run, load_sweep, parse_override
    from loadcalc.store import sensitivity_store as store
    from loadcalc.store.output_dir import claim, complete, working_dir
    from loadcalc.sweep import sensitivity as sens
    from loadcalc.sweep.runner import run_sweep

    try:
        loaded = load_run(run_file, tuple(set_ or ()))
        fixed = {".".join(k): v for k, v in map(parse_override, set_ or ())}
        params, factors, limit = _inputs(loaded, run_file, param, factor, threshold)
        cases = sens.variation_cases(params, factors, fixed)
        about = f"loadcalc sensitivity of {run_file}: factors {', '.join(map(str, factors))}"
        doc = sens.sweep_document(
            f"sensitivity-{run_file.stem}", str(run_file.resolve()), [c[2] for c in cases], about
        )
        _check_sweep_dir((working_dir(output) if resume else output) / store.SWEEP, doc, resume)
        own = [store.CSV, store.HDF5]
        work = claim(
            output, "sensitivity", own, overwrite=overwrite, fresh=not resume, field="--output"
        )
        claim(work / store.SWEEP.parent, "sweep", [], overwrite=True, fresh=not resume)
        sweep_file = store.write_sweep_file(work, doc)
        spec = load_sweep(sweep_file)
        summary = _run(run_sweep, spec, sweep_file, workers, resume)
        base, variations = _outcomes(spec, sweep_file, cases)
        table = sens.sensitivity_table(base, variations)
        verdicts = sens.verdicts(table, limit)
        figures = _write(work, table, params, verdicts, limit, factors, run_file)
        complete(output, "sensitivity", own + figures, work)
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write results: {exc.strerror or exc}")
    _print(params, factors, verdicts, limit)
    missing = sens.untabulated(base)
    if missing:
        rows = ", ".join(f"{c} {k}" for c, k in missing)
        err.print(
            f"not in the sweep's extreme rows, so not tabulated: {rows}",
            markup=False,
            soft_wrap=True,
        )
    for v in variations:
        if v.peaks is None:
            err.print(
                f"{v.parameter.path} ×{v.factor:g} failed: {v.error}", markup=False, soft_wrap=True
            )
    out.print(
        f"{summary.cases} cases ({summary.ran} run now); wrote {output / store.CSV}, "
        f"{output / store.HDF5} and {len(verdicts)} tornado charts in {output / 'tornado'}"
    )


def _inputs(loaded, run_file: Path, param, factor: str, threshold: str):
    """The parameters, factors and threshold, or one ConfigError with every problem."""
    from loadcalc.gate.tolerances import parse_tolerance
    from loadcalc.sweep import sensitivity as sens

    issues: list[Issue] = []
    params = factors = limit = None
    doc, defaults = loaded.resolved, loaded.run.model_dump()
    try:
        params = (
            sens.chosen_parameters(doc, defaults, param, str(run_file))
            if param
            else sens.default_parameters(doc, defaults)
        )
        if not params:
            issues.append(Issue(str(run_file), "", "none of the default parameters is in it"))
    except ConfigError as exc:
        issues += exc.issues
    try:
        factors = sens.parse_factors(factor)
    except ConfigError as exc:
        issues += exc.issues
    try:
        limit = parse_tolerance(threshold)
    except ConfigError as exc:
        issues += [Issue("--threshold", i.field, i.reason) for i in exc.issues]
    if issues:
        raise ConfigError(issues)
    return params, factors, limit


def _check_sweep_dir(sweep_file: Path, document: dict, resume: bool) -> None:
    """OUTPUT/sweep is rewritten by the sweep: refuse one this command did not write, and on
    ``--resume`` one that holds other cases (parameters, factors or overrides changed)."""
    import json

    import yaml

    from loadcalc.config.loader import read_yaml
    from loadcalc.store.sweep_store import MANIFEST

    sweep_dir = sweep_file.parent
    if not sweep_dir.exists() or not any(sweep_dir.iterdir()):
        return
    names, previous = [], None
    try:
        names.append(json.loads((sweep_dir / MANIFEST).read_text(encoding="utf-8"))["sweep"])
    except (OSError, ValueError, KeyError, TypeError):
        pass
    try:
        previous = read_yaml(sweep_file)
        names.append(previous["name"])
    except (LoadcalcError, KeyError, TypeError):
        pass
    if not any(str(n).startswith("sensitivity-") for n in names):
        raise ConfigError(
            [Issue(str(sweep_dir), "", "exists and was not written by loadcalc sensitivity")]
        )
    if resume and yaml.safe_load(yaml.safe_dump(document)) != previous:
        reason = "holds other cases (parameters, factors or --set changed): run without --resume"
        raise ConfigError([Issue(str(sweep_dir), "--resume", reason)])


def _run(run_sweep, spec, sweep_file: Path, workers: int, resume: bool):
    with case_progress("cases", last=False) as bar:
        task = bar.add_task("sensitivity", total=None)
        return run_sweep(
            spec,
            sweep_file,
            sweep_file.parent,
            workers=workers,
            resume=resume,
            check_first=False,  # a variation the schema refuses is that variation's result
            on_case=lambda outcome, done, total: bar.update(task, completed=done, total=total),
        )


def _outcomes(spec, sweep_file: Path, cases):
    """The base case's extreme rows and every variation, from the sweep's store."""
    from loadcalc.store.sweep_store import load_outcome, read_manifest
    from loadcalc.sweep.expand import expand
    from loadcalc.sweep.sensitivity import Variation

    sweep_dir = sweep_file.parent
    names = [c.name for c in expand(spec, sweep_file)]
    entries = read_manifest(sweep_dir)["cases"]

    def peaks(name: str):
        return load_outcome(sweep_dir, name).extremes if entries[name]["status"] == "done" else None

    base = peaks(names[0])
    if base is None:
        raise ConfigError([Issue(str(spec.base), "", f"base case: {entries[names[0]]['error']}")])
    variations = [
        Variation(p, f, peaks(name), entries[name]["error"])
        for name, (p, f, _) in zip(names[1:], cases[1:], strict=True)
    ]
    return base, variations


def _write(
    output: Path, table, params, verdicts, limit: float, factors, run_file: Path
) -> list[str]:
    """The tornado charts and the tables; returns the charts' names relative to ``output``."""
    from loadcalc.report.plotting import tornado_figure
    from loadcalc.store import sensitivity_store as store
    from loadcalc.sweep.sensitivity import tornado_data

    figures = []
    for v in verdicts:
        names, fs, changes = tornado_data(table, v.channel, v.kind)
        title = f"{v.channel} {v.kind}: base {_scaled(v.base_value, v.unit)}, {run_file.name}"
        fig = tornado_figure(title, names, fs, changes, limit)
        path = store.tornado_path(output, v.channel, v.kind)
        store.write_figure(path, fig)
        figures.append(str(path.relative_to(output)))
    about = {"run_file": str(run_file.resolve()), "threshold": limit, "factors": list(factors)}
    store.write_tables(output, table, params, verdicts, about)
    return figures


def _scaled(value: float, unit: str) -> str:
    scale, label = _SCALE.get(unit, (1.0, unit))
    return f"{value / scale:.4g} {label}"


def _print(params, factors, verdicts, limit: float) -> None:
    table = Table(title=f"parameters varied (×{', ×'.join(f'{f:g}' for f in factors)})")
    table.add_column(escape("parameter"), no_wrap=True)
    table.add_column(escape("base value"), justify="right")
    table.add_column(escape("from"))
    table.add_column(escape("what it is"))
    for p in params:
        table.add_row(p.path, f"{p.value:.4g}", p.source, escape(p.description))
    out.print(table)
    out.print(f"governing peaks: robust when every |change| < {limit:.1%}, else the parameters")
    out.print("that move them (change at the low / high factor), largest first:")
    for v in verdicts:
        out.print(
            f"  {v.channel} {v.kind} {_scaled(v.base_value, v.unit)} "
            f"(largest {v.largest:.1%}): {escape(v.text)}",
            soft_wrap=True,
        )
