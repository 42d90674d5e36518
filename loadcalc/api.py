"""The Python API of loadcalc: what the command line does, for scripts and notebooks
(docs/api.md). The commands of :mod:`loadcalc.cli` are a thin layer over these functions: they
add the console, the progress bars and the one-line errors.

    import loadcalc.api as lc

    sim = lc.simulate("configs/runs/dig_table1.yaml", set=["soil.cohesion=5000"])
    sim.peaks                      # the peak table (pandas), concurrent values in its columns
    sim.histories("joints")        # pin forces over time, indexed by time [s]
    sim.save("out/dig")            # results.h5 and peaks.csv, as `loadcalc run` writes them
    sweep = lc.sweep("configs/sweeps/ci_small.yaml", "out/sweep", workers=2)
    sweep.extremes                 # the extreme rows over every case

Every frame follows the conventions of :mod:`loadcalc.store.frames` (``df.attrs["units"]``
maps each column to its SI unit). Errors are :class:`loadcalc.core.errors.LoadcalcError`
subclasses naming the file and the field.

Role: the public entry for scripts, notebooks and the command line.
May import: report, sweep, gate, export, store, pipeline, loads, statics, simulation,
analysis, numeric, mechanics, config, physics, core.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import yaml

from loadcalc.config.loader import LoadedRun, load_run, load_sweep
from loadcalc.core.errors import ConfigError, Issue, LoadcalcError
from loadcalc.loads.extremes import case_extremes
from loadcalc.loads.suspect import Suspect, suspects
from loadcalc.numeric.model import NumericModel
from loadcalc.pipeline.case import CaseResult, run_case
from loadcalc.simulation.prepare import run_model
from loadcalc.store import frames
from loadcalc.store.output_dir import claim, complete, release
from loadcalc.store.run_store import PEAKS, RESULTS, results_in_memory, table_in_memory, write_run

if TYPE_CHECKING:
    import pandas as pd

    from loadcalc.sweep.catalogue import CatalogueSummary
    from loadcalc.sweep.runner import SweepSummary

__all__ = [
    "Catalogue",
    "Simulation",
    "Sweep",
    "catalogue",
    "check_assembly",
    "governing_histories",
    "load",
    "simulate",
    "sweep",
]


def load(run_file: str | Path, set: Iterable[str] = ()) -> LoadedRun:  # noqa: A002
    """Read a run file with its machine, operator and soil files, apply ``set`` overrides
    (``"dotted.path=value"``, as ``--set``) and validate it all; raises ConfigError listing
    every problem."""
    return load_run(Path(run_file), tuple(set))


def check_assembly(
    where: str | Path, model: NumericModel, grid: int = 9, machine_file: str = ""
) -> None:
    """The machine assembles, well conditioned, over its stroke grid (as ``validate`` checks a
    machine file); raises ConfigError naming ``where`` and, when given, the machine file it
    includes (``run.yaml → machine x.yaml: cylinders: …``)."""
    from loadcalc.analysis.workspace import check_workspace

    problems = check_workspace(model, n=grid)
    place, field = (
        (f"{where} → machine {machine_file}", "cylinders")
        if machine_file
        else (
            str(where),
            "machine.cylinders",
        )
    )
    if problems:
        raise ConfigError([Issue(place, field, p) for p in problems])


@dataclass(frozen=True)
class Simulation:
    """A simulated run: its inputs, the case result, and its tables as pandas frames."""

    loaded: LoadedRun
    result: CaseResult

    @functools.cached_property
    def config_yaml(self) -> str:
        """The resolved run as YAML (what results.h5 records as ``config``)."""
        return yaml.safe_dump(self.loaded.resolved, sort_keys=False)

    @functools.cached_property
    def _file(self):
        return results_in_memory(self.result, self.config_yaml)

    @property
    def peaks(self) -> pd.DataFrame:
        """The peak table: one row per channel's max and min, with its time, phase, mechanism
        and every channel's concurrent value (``/peaks`` of results.h5)."""
        return frames.read_peaks(self._file)

    @functools.cached_property
    def suspects(self) -> list[Suspect]:
        """The channels whose extreme no relief setting or stall force allows (results.h5's
        ``suspect``): not design loads (:mod:`loadcalc.loads.suspect`)."""
        return suspects(self.result.model.machine, self.result.channels)

    @property
    def extremes(self) -> pd.DataFrame:
        """The run's extreme rows as a sweep reduces a case (:func:`loads.extremes`)."""
        rows = case_extremes(self.result.channels, self.result.labels)
        with table_in_memory("extremes", rows, self.result.channels) as f:
            return frames.read_records(f, "extremes")

    def histories(self, group: str | None = None) -> pd.DataFrame:
        """Time histories indexed by time [s] (``"joints"``, ``"cylinders/lift"``, ``"soil"``
        …; default every one), as :func:`loadcalc.store.frames.read_histories`."""
        return frames.read_histories(self._file, group)

    def save(self, out_dir: str | Path, *, overwrite: bool = False) -> Path:
        """Write results.h5 and peaks.csv into ``out_dir`` (new, empty or loadcalc's;
        ``overwrite``: any directory, loadcalc replacing only its own files); returns it."""
        out_dir = Path(out_dir)
        work = claim(out_dir, "run", [RESULTS, PEAKS], overwrite=overwrite, field="output_dir")
        try:
            write_run(work, self.result, self.config_yaml)
        except BaseException:
            release(out_dir)
            raise
        complete(out_dir, "run", [RESULTS, PEAKS], work)
        return out_dir


def simulate(
    run: LoadedRun | str | Path,
    set: Iterable[str] = (),  # noqa: A002
    *,
    model: NumericModel | None = None,
    progress: Callable[[float], None] | None = None,
    check: bool = True,
) -> Simulation:
    """Simulate a run (a run file, with ``set`` overrides, or a :func:`load` result): its
    machine checked to assemble over the strokes (unless ``check`` is False: checked already),
    then integrated and reduced to histories, channels and peaks. ``progress(t)`` is called
    with the simulated time [s]; ``model`` reuses a numeric model of the run's machine."""
    loaded = run if isinstance(run, LoadedRun) else load(run, set)
    model = model or run_model(loaded.run)
    if check:
        check_assembly(loaded.run_file, model, machine_file=loaded.files.get("machine", ""))
    return Simulation(loaded, run_case(loaded.run, model, progress=progress))


@dataclass(frozen=True)
class _ResultStore:
    """A sweep's result store (a load-case catalogue writes one too), read as frames."""

    out_dir: Path

    @property
    def extremes(self) -> pd.DataFrame:
        """The extreme rows over every case, with the governing ``case`` (extremes.h5)."""
        return frames.read_extremes(self.out_dir)

    @property
    def envelopes(self) -> pd.DataFrame:
        """Each pin's largest force per 10° sector of its direction over every case [N]."""
        return frames.read_envelopes(self.out_dir)


@dataclass(frozen=True)
class Sweep(_ResultStore):
    """A sweep's result store and what its run reported (cases, failures)."""

    summary: SweepSummary


def sweep(
    sweep_file: str | Path,
    out_dir: str | Path,
    *,
    workers: int = 1,
    scheduler: str | None = None,
    resume: bool = False,
    histories: bool = False,
    overwrite: bool = False,
    on_case=None,
) -> Sweep:
    """Run a sweep file's cases (``workers`` local processes, or a Dask ``scheduler``) into
    ``out_dir``; ``histories`` keeps every case's results.h5. ``on_case(outcome, done, total)``
    is called as each case finishes."""
    from loadcalc.sweep.runner import run_sweep

    spec = load_sweep(sweep_file)
    if histories:
        spec = spec.model_copy(update={"histories": True})
    summary = run_sweep(
        spec,
        sweep_file,
        Path(out_dir),
        workers=workers,
        scheduler=scheduler,
        resume=resume,
        on_case=on_case,
        overwrite=overwrite,
    )
    return Sweep(Path(out_dir), summary)


@dataclass(frozen=True)
class Catalogue(_ResultStore):
    """A load-case catalogue's result store and each case's headline result."""

    summary: CatalogueSummary


def catalogue(
    catalogue_file: str | Path, out_dir: str | Path, *, overwrite: bool = False, on_case=None
) -> Catalogue:
    """Run a load-case catalogue (breakout, tipping, lift capacity, relief stall, static poses)
    into ``out_dir``. ``on_case(name, ok, done, total)`` is called as each case finishes."""
    from loadcalc.sweep.catalogue import run_catalogue

    out_dir = Path(out_dir)
    summary = run_catalogue(catalogue_file, out_dir, overwrite=overwrite, on_case=on_case)
    return Catalogue(out_dir, summary)


def governing_histories(results: str | Path, cases: Iterable[str]) -> dict[str, Path]:
    """results.h5 of each of a sweep's ``cases`` made from the case's own inputs (its hash):
    kept by the sweep or re-run earlier into ``governing/``, or re-run now from the case's
    resolved run (deterministic: the same numbers as in the sweep)."""
    from loadcalc.config.loader import parse_model, parse_yaml
    from loadcalc.config.run import Run
    from loadcalc.report.data import GOVERNING, case_inputs, current_history

    results = Path(results)
    found: dict[str, Path] = {}
    for case in cases:
        path = current_history(results, case)
        if path is None:
            config = case_inputs(results, case).config
            where = str(results / "cases" / f"{case}.h5")
            try:
                run = parse_model(Run, parse_yaml(config), f"{where} (config)")
                result = run_case(run)
            except LoadcalcError as exc:
                why = str(exc).replace("\n", "; ")
                raise ConfigError(
                    [Issue(where, "", f"governing case {case} failed again: {why}")]
                ) from None
            out = results / GOVERNING / case
            write_run(out, result, config)
            path = out / RESULTS
        found[case] = path
    return found
