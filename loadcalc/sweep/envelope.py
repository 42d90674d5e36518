"""The worst case of every governing peak of a run over its tolerance bands (docs/robustness.md):
the bands mapped onto the unit cube, a Latin hypercube of runs, a compass search from the
worst samples (loadcalc.sweep.worst_case), each stage a sweep of explicit cases through the
sweep engine (local pool or Dask), and the worst points run once more with their full
histories. The governing peaks are the nominal run's peak-table rows (sweep.sensitivity
.governing_rows); a ``min`` row's worst is its lowest value.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from loadcalc.config.loader import LoadedRun, load_sweep
from loadcalc.config.tolerances import Band, ToleranceFile
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.loads.channels import channel_unit
from loadcalc.loads.peaks import PeakTable
from loadcalc.sweep import worst_case as wc
from loadcalc.sweep.executor import Executor, open_executor
from loadcalc.sweep.sensitivity import governing_rows, value_at

NOMINAL = "nominal"


@dataclass(frozen=True)
class Parameter:
    """One band about its nominal value, in the field's unit."""

    path: str
    nominal: float
    low: float
    high: float
    band: Band

    def value(self, u: float) -> float:
        """The field's value at u ∈ [0, 1] of the band."""
        return self.low + float(u) * (self.high - self.low)

    def unit_of(self, value: float) -> float:
        return (value - self.low) / (self.high - self.low)


def parameters(loaded: LoadedRun, tolerances: ToleranceFile, file: str) -> list[Parameter]:
    """Each band resolved against the run's value of its field; a path the run has no number
    at, or a band that does not hold the nominal value, is refused (one line each)."""
    doc, validated = loaded.resolved, loaded.run.model_dump()
    out, issues = [], []
    for path, band in tolerances.bands.items():
        found = value_at(doc, validated, path)
        value = found[0] if found else None
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            issues.append(Issue(file, f"bands.{path}", "the run has no number at this path"))
            continue
        low, high = band.limits(float(value))
        if not low <= value <= high:
            issues.append(
                Issue(
                    file,
                    f"bands.{path}",
                    f"the band {low:g}…{high:g} does not hold the run's value {value:g}",
                )
            )
            continue
        if low == high:
            issues.append(Issue(file, f"bands.{path}", "the band is empty at the run's value"))
            continue
        out.append(Parameter(path, float(value), low, high, band))
    if issues:
        raise ConfigError(issues)
    return out


@dataclass(frozen=True)
class Objective:
    """A governing peak of the nominal run: maximised as ``sign·value`` (−1 for a min row)."""

    channel: str
    kind: str
    unit: str
    nominal: float

    @property
    def sign(self) -> float:
        return 1.0 if self.kind == "max" else -1.0


def objectives(base: PeakTable) -> list[Objective]:
    """The nominal run's governing peaks (its peak-table rows among its extreme rows)."""
    return [
        Objective(base.channel[r], base.kind[r], channel_unit(base.channel[r]), base.value[r])
        for r in governing_rows(base)
    ]


@dataclass
class Stage:
    """The cases of one stage: their names (in the order of the points), the sweep folder."""

    name: str
    folder: Path
    cases: list[str]


class Evaluator:
    """Runs batches of unit-cube points as sweeps of explicit cases, one folder a stage, and
    reads back each case's governing values (objective order, signed to be maximised; nan
    where a case failed), mechanisms and names."""

    def __init__(
        self,
        run_file: Path,
        sets: tuple[str, ...],
        params: list[Parameter],
        out_dir: Path,
        run_sweep: Callable,
        *,
        executor: Executor | None = None,
        on_case: Callable | None = None,
    ):
        self.run_file, self.sets, self.params = run_file.resolve(), sets, params
        self.out_dir, self.run_sweep = out_dir, run_sweep
        self.executor, self.on_case = executor, on_case
        self.objectives: list[Objective] = []
        self.stages: list[Stage] = []
        self.mechanism: dict[str, tuple[str, ...]] = {}
        self.raw: dict[str, np.ndarray] = {}  # each case's extreme values (not its whole table)
        self.case_names: list[str] = []  # every evaluated case, in the order of the search

    def assignments(self, u: np.ndarray | None) -> dict:
        """The case's overrides: the run's ``--set`` values, then the point's band values."""
        from loadcalc.config.loader import parse_override

        out: dict = {}
        for text in self.sets:
            keys, value = parse_override(text)
            out[".".join(keys)] = value
        if u is not None:
            for p, x in zip(self.params, u, strict=True):
                out[p.path] = p.value(x)
        return out

    def run(self, name: str, points: list[np.ndarray | None], histories: bool = False):
        """One stage: a sweep of the points' cases in ``out_dir/stages/<name>``."""
        from loadcalc.store.envelope_store import STAGES, write_stage_sweep

        folder = self.out_dir / STAGES / name
        doc = {
            "name": f"envelope-{name}",
            "description": f"loadcalc envelope, stage {name}",
            "base": str(self.run_file),
            "parameters": [{"cases": [self.assignments(u) for u in points]}],
            "histories": histories,
        }
        sweep_file = write_stage_sweep(folder, doc)
        spec = load_sweep(sweep_file)
        self.run_sweep(
            spec,
            sweep_file,
            folder / "results",
            executor=self.executor,
            check_first=False,
            on_case=self.on_case,
        )
        from loadcalc.store.sweep_store import load_outcome, read_manifest
        from loadcalc.sweep.expand import expand

        names = [c.name for c in expand(spec, sweep_file)]
        entries = read_manifest(folder / "results")["cases"]
        tables = [
            load_outcome(folder / "results", n).extremes if entries[n]["status"] == "done" else None
            for n in names
        ]
        self.stages.append(Stage(name, folder, names))
        return names, tables, [entries[n]["error"] for n in names]

    def values(self, name: str, table: PeakTable | None) -> np.ndarray:
        if table is None:
            return np.full(len(self.objectives), np.nan)
        index = {(c, k): i for i, (c, k) in enumerate(zip(table.channel, table.kind, strict=True))}
        row = [index.get((o.channel, o.kind)) for o in self.objectives]
        self.mechanism[name] = tuple(table.mechanism[i] if i is not None else "" for i in row)
        self.raw[name] = np.array(table.value, float)
        return np.array(
            [
                o.sign * table.value[i] if i is not None else np.nan
                for o, i in zip(self.objectives, row, strict=True)
            ]
        )

    def batch(self, name: str) -> Callable[[np.ndarray], np.ndarray]:
        """``evaluate`` for the search: a stage per batch, named ``name`` + a counter."""
        counter = [0]

        def evaluate(points: np.ndarray) -> np.ndarray:
            counter[0] += 1
            stage = f"{name}_{counter[0]:02d}"
            names, tables, _ = self.run(stage, list(points))
            self.case_names.extend(names)
            return np.array([self.values(n, t) for n, t in zip(names, tables, strict=True)])

        return evaluate


@dataclass(frozen=True)
class WorstCase:
    """One governing peak's result over the bands."""

    objective: Objective
    worst: float  # [unit] at the worst point
    case: str  # the sweep case of the worst point (its stage's folder holds it)
    stage: str
    point: tuple[float, ...]  # each parameter's value there [its unit]
    mechanism: str  # what governs the peak at the worst point
    drivers: tuple[tuple[str, float], ...]  # (path, Spearman ρ over the hypercube)
    at_bound: tuple[str, ...]  # parameters at an end of their band at the worst point
    running: tuple[float, ...]  # the worst value after each evaluation [unit]
    lhs_worst: float  # the worst of the hypercube alone [unit]

    def relative_running(self) -> np.ndarray:
        """The worst value so far after each run, beyond nominal in the bad direction [-]."""
        o = self.objective
        return o.sign * (np.asarray(self.running) - o.nominal) / max(abs(o.nominal), 1e-300)

    @property
    def excess(self) -> float:
        """(worst − nominal)/|nominal| in the peak's bad direction [-]."""
        nominal = self.objective.nominal
        return self.objective.sign * (self.worst - nominal) / max(abs(nominal), 1e-300)


@dataclass
class EnvelopeResult:
    params: list[Parameter]
    objectives: list[Objective]
    evaluations: wc.Evaluations
    case_names: list[str]
    worst: list[WorstCase]
    stages: list[Stage]
    margin: float
    reproduced: dict[str, bool]  # per worst case: its re-run gave the same peaks exactly
    histories: dict[str, Path]  # worst case name → its results folder


def search(
    loaded: LoadedRun,
    run_file: Path,
    sets: tuple[str, ...],
    tolerances: ToleranceFile,
    tolerance_file: str,
    out_dir: Path,
    run_sweep: Callable,
    *,
    samples: int = 64,
    seed: int = 1,
    margin: float = 0.10,
    refine: int = 10,
    min_step: float = 1.0 / 64.0,
    workers: int = 1,
    scheduler: str | None = None,
    on_case: Callable | None = None,
) -> EnvelopeResult:
    """The nominal run, a Latin hypercube of ``samples`` points, a compass search of at most
    ``refine`` batches from the worst point of every pin resultant and of every peak beyond
    ``margin``/2, then the worst points re-run with histories (docs/robustness.md). One
    executor (a pool of ``workers``, or a client of ``scheduler``) serves every stage."""
    params = parameters(loaded, tolerances, tolerance_file)
    with open_executor(workers, scheduler) as executor:
        return _search(
            params,
            Evaluator(
                run_file, sets, params, out_dir, run_sweep, executor=executor, on_case=on_case
            ),
            run_file,
            samples=samples,
            seed=seed,
            margin=margin,
            refine=refine,
            min_step=min_step,
        )


def _search(
    params: list[Parameter],
    ev: Evaluator,
    run_file: Path,
    *,
    samples: int,
    seed: int,
    margin: float,
    refine: int,
    min_step: float,
) -> EnvelopeResult:
    names, tables, errors = ev.run(NOMINAL, [None])
    if tables[0] is None:
        raise ConfigError([Issue(str(run_file), "", f"the nominal run failed: {errors[0]}")])
    ev.objectives = objectives(tables[0])
    evaluations = wc.Evaluations()
    nominal_u = np.array([p.unit_of(p.nominal) for p in params])
    evaluations.add(nominal_u[None, :], ev.values(names[0], tables[0])[None, :], NOMINAL)
    ev.case_names.extend(names)
    lhs = wc.latin_hypercube(samples, len(params), seed)
    evaluations.add(lhs, ev.batch("lhs")(lhs), "lhs_01")
    y = evaluations.y
    nominal_y = y[0]
    chosen = []
    for k, o in enumerate(ev.objectives):
        best = np.nanmax(y[:, k])
        excess = (best - nominal_y[k]) / max(abs(nominal_y[k]), 1e-300)
        if (o.channel.startswith("joint.") and o.kind == "max") or excess > 0.5 * margin:
            chosen.append(k)
    starts = wc.refinement_starts(evaluations, chosen)
    if starts and refine > 0:
        wc.compass_search(
            ev.batch("refine"), evaluations, starts, min_step=min_step, max_iterations=refine
        )
    worst = _worst_cases(ev, evaluations, samples)
    reproduced, histories = _rerun(ev, evaluations, worst)
    return EnvelopeResult(
        params,
        ev.objectives,
        evaluations,
        ev.case_names,
        worst,
        ev.stages,
        margin,
        reproduced,
        histories,
    )


def _worst_cases(ev: Evaluator, evaluations: wc.Evaluations, samples: int) -> list[WorstCase]:
    x, y = evaluations.x, evaluations.y
    lhs = np.array([s.startswith("lhs_") for s in evaluations.stages])
    names = [p.path for p in ev.params]
    out = []
    for k, o in enumerate(ev.objectives):
        i = evaluations.best(k)
        case = ev.case_names[i]
        u = x[i]
        values = tuple(p.value(ui) for p, ui in zip(ev.params, u, strict=True))
        at_bound = tuple(p.path for p, ui in zip(ev.params, u, strict=True) if ui in (0.0, 1.0))
        drv = wc.drivers(x[lhs], y[lhs, k], names) if lhs.sum() > 3 else ()
        running = o.sign * evaluations.running_max(k)
        lhs_y = y[: 1 + samples, k]
        out.append(
            WorstCase(
                o,
                o.sign * y[i, k],
                case,
                evaluations.stages[i],
                values,
                ev.mechanism.get(case, ("",) * len(ev.objectives))[k],
                tuple(drv),
                at_bound,
                tuple(float(v) for v in running),
                float(o.sign * np.nanmax(lhs_y)),
            )
        )
    return out


def _rerun(ev: Evaluator, evaluations: wc.Evaluations, worst: list[WorstCase]):
    """The distinct worst points run once more with their full histories (stage ``worst``);
    whether each re-run reproduces the search's peaks exactly."""
    distinct: dict[str, np.ndarray] = {}
    for w in worst:
        i = ev.case_names.index(w.case)
        distinct.setdefault(w.case, evaluations.x[i])
    order = list(distinct)
    names, tables, _ = ev.run("worst", [distinct[c] for c in order], histories=True)
    reproduced, histories = {}, {}
    for case, name, table in zip(order, names, tables, strict=True):
        before = ev.raw.get(case)
        same = (
            table is not None
            and before is not None
            and np.array_equal(before, np.asarray(table.value, float))
        )
        reproduced[case] = bool(same)
        histories[case] = ev.stages[-1].folder / "results" / "cases" / name
    return reproduced, histories
