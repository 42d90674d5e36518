"""Run one case of a sweep and reduce it to its extreme, envelope and fatigue tables.

Runs in a worker process (local pool or Dask); the compiled model of a topology is loaded once
per process and re-bound to each case's numbers. Failures are returned, not raised, so a sweep
goes on past a bad case.
"""

from __future__ import annotations

import time
import traceback
from dataclasses import dataclass
from pathlib import Path

from loadcalc.config.sweep import Fatigue
from loadcalc.core.errors import LoadcalcError
from loadcalc.loads.outcome import Outcome
from loadcalc.sweep.expand import Case

_COMPILED: dict[str, object] = {}  # topology digest → CompiledModel, per process


@dataclass(frozen=True)
class Task:
    base: str  # absolute path of the base run file
    case: Case
    fatigue: Fatigue
    histories_dir: str | None  # write the full results.h5 here (None: not asked)


def _peak_rss() -> float:
    import resource

    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # Linux: kB


def _model(machine, loads=(), wet=()):
    from loadcalc.mechanics.topology import build_topology
    from loadcalc.numeric.cache import load_or_derive
    from loadcalc.numeric.model import NumericModel

    digest = build_topology(machine, loads, wet).digest()
    if digest not in _COMPILED:
        _COMPILED[digest] = load_or_derive(build_topology(machine, loads, wet))
    return NumericModel(machine, compiled=_COMPILED[digest], loads=loads, wet=wet)


def watch_parent(pid: int, period: float = 1.0) -> None:
    """Worker initializer: a daemon thread ends this worker when the sweep's process ``pid``
    is gone (killed with SIGKILL, say), so no worker outlives the sweep."""
    import os
    import threading

    def watch() -> None:
        while True:
            time.sleep(period)
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                os._exit(3)
            except PermissionError:  # the pid was reused by another user's process
                os._exit(3)

    threading.Thread(target=watch, daemon=True, name="loadcalc-parent-watch").start()


def run_task(task: Task) -> Outcome:
    """Load, simulate and reduce one case; any error becomes a failed Outcome."""
    from loadcalc.config.loader import load_run
    from loadcalc.loads.extremes import case_extremes, pin_envelope
    from loadcalc.loads.fatigue import case_damage
    from loadcalc.loads.suspect import suspects
    from loadcalc.pipeline.case import run_case

    start = time.perf_counter()
    case = task.case
    try:
        loaded = load_run(
            task.base,
            references=case.references,
            assignments=case.assignments,
            source=f"sweep case {case.name}",
        )
        model = _model(loaded.run.machine, loaded.run.load_points(), loaded.run.wet_bodies())
        result = run_case(loaded.run, model)
        ch = result.channels
        joints, env = pin_envelope(ch)
        names, damage = case_damage(ch, task.fatigue.wohler_exponents)
        import yaml

        dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)
        config = yaml.dump(loaded.resolved, Dumper=dumper, sort_keys=False)
        from loadcalc.store.run_store import run_inputs_sha256, write_run

        if task.histories_dir is not None:
            write_run(Path(task.histories_dir) / case.name, result, config)
        return Outcome(
            case.name,
            case.index,
            True,
            "",
            time.perf_counter() - start,
            case_extremes(ch, result.labels),
            joints,
            env,
            names,
            damage,
            config,
            _peak_rss(),
            tuple(str(s) for s in suspects(loaded.run.machine, ch)),
            run_inputs_sha256(config),  # here, in the worker, not in the sweep's process
            str(loaded.resolved["machine"]["name"]),
        )
    except LoadcalcError as exc:
        message = str(exc).replace("\n", "; ")
    except Exception as exc:  # a case must not stop the sweep: record what happened
        last = traceback.extract_tb(exc.__traceback__)[-1]
        message = f"{type(exc).__name__}: {exc} ({Path(last.filename).name}:{last.lineno})"
    return Outcome(
        case.name,
        case.index,
        False,
        message,
        time.perf_counter() - start,
        None,
        (),
        None,
        (),
        None,
        "",
        _peak_rss(),
    )
