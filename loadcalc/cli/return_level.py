"""Command-line interface: ``loadcalc return-level``, the load exceeded with a given
probability over a service life, fitted to a sweep's per-case maxima (docs/robustness.md).
Bad input ends as one line per problem on stderr and exit code 2."""

from __future__ import annotations

import fnmatch
from pathlib import Path
from typing import Annotated

import numpy as np
import typer
from rich.markup import escape
from rich.table import Table

from loadcalc.cli.common import fail, out, status
from loadcalc.core.errors import ConfigError, Issue, LoadcalcError

_SCALE = {"N": (1e3, "kN"), "N*m": (1e3, "kN·m"), "Pa": (1e6, "MPa")}


def return_level(
    results: Path,
    output: Annotated[Path, typer.Option("-o", "--output", help="output directory")],
    cycles: Annotated[float, typer.Option(help="work cycles of the service life [-]")] = 1e6,
    exceedance: Annotated[
        float, typer.Option(help="probability that the load is exceeded in those cycles [-]")
    ] = 0.01,
    channel: Annotated[
        list[str] | None,
        typer.Option("--channel", help="channels to fit ('*' allowed); default every pin's"),
    ] = None,
    level: Annotated[float, typer.Option(help="confidence level of the interval [-]")] = 0.90,
    family: Annotated[
        str | None,
        typer.Option(
            "--family",
            help="fit each family apart: the cases sharing the value at this dotted path of "
            "their run (e.g. soil.name)",
        ),
    ] = None,
    overwrite: Annotated[
        bool,
        typer.Option(
            "--overwrite", help="write into a non-empty directory that loadcalc did not create"
        ),
    ] = False,
):
    """The return level of each pin load over a service life: a GEV fitted to the sweep's
    per-case maxima (its cases' probability weights), the load exceeded with probability
    EXCEEDANCE in CYCLES cycles with its profile-likelihood interval, the fit's checks, and
    whether the extrapolation is to be trusted; against the sweep's plain largest value."""
    from loadcalc.loads import extreme_value as ev
    from loadcalc.loads.channels import channel_unit
    from loadcalc.report.plotting import probability_figure
    from loadcalc.store import return_level_store as store
    from loadcalc.store.output_dir import claim, complete
    from loadcalc.store.sweep_store import load_outcome, read_manifest

    try:
        if not 0.0 < exceedance < 1.0:
            raise ConfigError([Issue("--exceedance", "", f"{exceedance:g} is not in (0, 1)")])
        if not cycles >= 1.0:
            raise ConfigError([Issue("--cycles", "", f"{cycles:g} is below one cycle")])
        manifest = read_manifest(results)
        if manifest is None:
            raise ConfigError([Issue(str(results), "", "no manifest.json: not a sweep's results")])
        first = next((n for n, e in manifest["cases"].items() if e.get("status") == "done"), None)
        if first is None:
            raise ConfigError([Issue(str(results), "", "no finished case")])
        table = load_outcome(results, first).extremes
        patterns = channel or ["joint.*.resultant"]
        rows = [
            (c, k)
            for c, k in zip(table.channel, table.kind, strict=True)
            if k == "max" and any(fnmatch.fnmatchcase(c, p) for p in patterns)
        ]
        if not rows:
            raise ConfigError([Issue("--channel", ", ".join(patterns), "matches no max row")])
        with status(f"reading the per-case maxima of {len(manifest['cases'])} cases"):
            maxima = store.case_maxima(results, rows, family)
        weights, values, families = maxima.weights, maxima.values, maxima.families
        work = claim(
            output,
            "return-level",
            [store.CSV, store.FIGURE],
            overwrite=overwrite,
            fresh=True,
            field="--output",
        )
        header = [
            "family",
            "channel",
            "kind",
            "unit",
            "cases",
            "effective_cases",
            "xi",
            "mu",
            "sigma",
            "xi_se",
            "mu_se",
            "sigma_se",
            "sweep_max",
            "cycles",
            "exceedance",
            "return_level",
            "low",
            "high",
            "level",
            "ppcc",
            "ks",
            "not_trusted",
        ]
        lines, fits = [], []
        groups = sorted(set(families))
        with status(f"fitting {len(rows)} channels in {len(groups)} families"):
            for group in groups:
                member = np.array([f == group for f in families])
                for j, (c, k) in enumerate(rows):
                    label = f"{group}: {c}" if group else c
                    r = ev.channel_return_level(
                        label, values[member, j], weights[member], exceedance, cycles, level
                    )
                    fits.append(r)
                    se = r.fit.standard_errors()
                    lines.append(
                        [
                            group,
                            c,
                            k,
                            channel_unit(c),
                            r.values.size,
                            repr(r.fit.n_eff),
                            repr(r.fit.xi),
                            repr(r.fit.mu),
                            repr(r.fit.sigma),
                            *map(repr, se),
                            repr(float(np.max(r.values))),
                            repr(cycles),
                            repr(exceedance),
                            repr(r.level),
                            repr(r.low),
                            repr(r.high),
                            repr(level),
                            repr(r.check.ppcc),
                            repr(r.check.ks),
                            r.why,
                        ]
                    )
        store.write_table(work, header, lines)
        fig = probability_figure(fits, exceedance, cycles)
        store.write_figure(work / store.FIGURE, fig)
        complete(output, "return-level", [store.CSV, store.FIGURE], work)
    except LoadcalcError as exc:
        fail(str(exc))
    except OSError as exc:
        fail(f"{exc.filename or output}: cannot write results: {exc.strerror or exc}")
    _print(fits, exceedance, cycles, output)


def _scaled(value: float, unit: str) -> str:
    scale, label = _SCALE.get(unit, (1.0, unit))
    return f"{value / scale:.4g} {label}"


def _print(fits, exceedance: float, cycles: float, output: Path) -> None:
    from loadcalc.loads.channels import channel_unit

    t = Table(title=f"load exceeded with probability {exceedance:g} in {cycles:g} cycles")
    for name in ("channel", "sweep max", "return level", "interval", "ξ", "trust"):
        t.add_column(escape(name))
    for r in fits:
        unit = channel_unit(r.channel.rsplit(": ", 1)[-1])
        t.add_row(
            escape(r.channel),
            _scaled(float(np.max(r.values)), unit),
            _scaled(r.level, unit),
            f"{_scaled(r.low, unit)} … {_scaled(r.high, unit)}",
            f"{r.fit.xi:+.3f}",
            escape(r.why or "ok"),
        )
    out.print(t)
    out.print(f"wrote {output / 'return_levels.csv'} and {output / 'probability.png'}")
