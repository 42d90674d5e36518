"""Command-line interface: ``loadcalc envelope``, the worst case of every governing peak of a
run over its tolerance bands (docs/robustness.md). Bad input ends as one line per problem on
stderr and exit code 2, before anything is run."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import case_progress, fail, out
from loadcalc.core.errors import LoadcalcError

_SCALE = {"N": (1e3, "kN"), "N*m": (1e3, "kN·m"), "Pa": (1e6, "MPa")}


def envelope(
    run_file: Path,
    tolerances: Annotated[
        Path, typer.Option("--tolerances", help="the tolerance file: a band per field")
    ],
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    samples: Annotated[
        int, typer.Option(min=2, max=100_000, help="Latin hypercube samples of the bands")
    ] = 64,
    seed: Annotated[int, typer.Option(help="the hypercube's random seed")] = 1,
    refine: Annotated[
        int, typer.Option(min=0, max=100, help="compass-search batches from the worst samples")
    ] = 10,
    margin: Annotated[
        str, typer.Option(help="a worst case beyond its nominal by more than this is flagged")
    ] = "10%",
    set_: Annotated[
        list[str] | None,
        typer.Option("--set", help="override a field of the resolved run: dotted.path=value"),
    ] = None,
    workers: Annotated[int, typer.Option(min=1, max=256, help="local worker processes")] = 1,
    scheduler: Annotated[
        str | None, typer.Option(help="a Dask scheduler's address (tcp://host:8786)")
    ] = None,
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
):
    """The worst case of every governing peak of a run over the bands of a tolerance file: a
    Latin hypercube of runs, a compass search from the worst ones, the worst points re-run with
    their full histories; each peak's worst value, where it occurs, what drives it and what
    governs it there; peaks beyond their nominal by more than the margin are flagged."""
    from loadcalc.config.loader import load_run
    from loadcalc.gate.tolerances import parse_tolerance

    try:
        sets = tuple(set_ or ())
        loaded = load_run(run_file, sets)
        limit = parse_tolerance(margin)
        result = study(
            loaded,
            run_file,
            sets,
            tolerances,
            output,
            samples=samples,
            seed=seed,
            refine=refine,
            margin=limit,
            workers=workers,
            scheduler=scheduler,
            overwrite=overwrite,
        )
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write results: {exc.strerror or exc}")
    _print(result, output)


def study(
    loaded,
    run_file: Path,
    sets: tuple[str, ...],
    tolerances: Path,
    output: Path,
    *,
    samples: int = 64,
    seed: int = 1,
    refine: int = 10,
    margin: float = 0.10,
    workers: int = 1,
    scheduler: str | None = None,
    overwrite: bool = False,
):
    """The search over the bands into ``output`` (loadcalc.sweep.envelope.search), its tables
    and figures, with a progress bar of the runs: what ``envelope`` and ``run --tolerances``
    do. Raises LoadcalcError on bad input."""
    from loadcalc.config.loader import load_tolerances
    from loadcalc.store import envelope_store as store
    from loadcalc.store.output_dir import claim, complete
    from loadcalc.sweep.envelope import search
    from loadcalc.sweep.runner import run_sweep

    bands = load_tolerances(tolerances)
    own = [store.CSV, store.EVALUATIONS, store.VERDICT, "envelope.png", "convergence.png"]
    work = claim(output, "envelope", own, overwrite=overwrite, fresh=True, field="--output")
    with case_progress("runs", last=False) as bar:
        task = bar.add_task("envelope", total=None)
        count = [0]

        def on_case(outcome, done, total):
            count[0] += 1
            bar.update(task, completed=count[0])

        result = search(
            loaded,
            run_file,
            sets,
            bands,
            str(tolerances),
            work,
            run_sweep,
            samples=samples,
            seed=seed,
            margin=margin,
            refine=refine,
            workers=workers,
            scheduler=scheduler,
            on_case=on_case,
        )
    about = {
        "run_file": str(run_file.resolve()),
        "tolerances": str(tolerances.resolve()),
        "samples": samples,
        "seed": seed,
        "refine": refine,
    }
    names = store.write_tables(work, result, about)
    figures = _figures(work, result)
    complete(output, "envelope", names + figures, work)
    return result


def print_flags(result) -> None:
    """One line per governing peak beyond its nominal by more than the margin."""
    for w in result.worst:
        if w.excess > result.margin:
            o = w.objective
            driver = f", driven by {w.drivers[0][0]}" if w.drivers else ""
            out.print(
                f"not robust: {o.channel} {o.kind} {_scaled(o.nominal, o.unit)} → "
                f"{_scaled(w.worst, o.unit)} ({w.excess:+.1%}) over the bands{driver}; "
                f"at the worst: {w.mechanism}",
                markup=False,
                soft_wrap=True,
            )


def _figures(work: Path, result) -> list[str]:
    from loadcalc.report.plotting import convergence_figure, envelope_bars_figure
    from loadcalc.store.envelope_store import write_figure

    pins = [w for w in result.worst if w.objective.channel.startswith("joint.")]
    names = [w.objective.channel.removeprefix("joint.").removesuffix(".resultant") for w in pins]
    bars = envelope_bars_figure(
        names,
        [w.objective.nominal for w in pins],
        [w.worst for w in pins],
        [w.excess for w in pins],
        result.margin,
    )
    write_figure(work / "envelope.png", bars)
    labels = [f"{w.objective.channel} {w.objective.kind}" for w in result.worst]
    running = [w.relative_running() for w in result.worst]
    excess = [w.excess for w in result.worst]
    write_figure(
        work / "convergence.png", convergence_figure(labels, running, excess, result.margin)
    )
    return ["envelope.png", "convergence.png"]


def _scaled(value: float, unit: str) -> str:
    scale, label = _SCALE.get(unit, (1.0, unit))
    return f"{value / scale:.4g} {label}"


def _print(result, output: Path) -> None:
    table = Table(title=f"worst cases over the bands ({len(result.case_names)} runs)")
    for name in ("peak", "nominal", "worst", "excess", "driven by", "mechanism at the worst"):
        table.add_column(escape(name))
    for w in result.worst:
        o = w.objective
        flag = " ⚑" if w.excess > result.margin else ""
        table.add_row(
            escape(f"{o.channel} {o.kind}"),
            _scaled(o.nominal, o.unit),
            _scaled(w.worst, o.unit),
            f"{w.excess:+.1%}{flag}",
            escape(f"{w.drivers[0][0]} (ρ {w.drivers[0][1]:+.2f})" if w.drivers else "–"),
            escape(w.mechanism),
        )
    out.print(table)
    flagged = [w for w in result.worst if w.excess > result.margin]
    out.print(
        f"{len(flagged)} of {len(result.worst)} governing peaks beyond their nominal by more "
        f"than {result.margin:.0%}; wrote {output / 'worst_cases.csv'} and the worst cases' "
        f"histories in {output / 'stages' / 'worst'}"
    )
