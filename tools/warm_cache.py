"""Compile the kernels, then every model topology the shipped and test run files use, two at a
time.

The kernels compile once for every machine (about 1.5 min on one core, the first time a
version of loadcalc runs: docs/solver.md); a topology then derives its equations and compiles
its own six generated functions (5–10 s). ``make test`` calls this before the suite. The first
topology runs alone, so that it compiles the kernels once rather than once per worker; the
rest then compile in parallel on the machine's cores instead of one after another inside the
tests. Each topology is warmed by its run files, simulated for a few milliseconds (the kernels
a longer run calls are the same: numba compiles per signature, not per duration).

    python tools/warm_cache.py [--workers N]
"""

from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUN_DIRS = (ROOT / "configs" / "runs", ROOT / "tests" / "data")


def _candidates() -> list[list[str]]:
    """Per topology, one run file of each kind it is run with (plain, dig, servo)."""
    from loadcalc.config.loader import file_kind, load_run, read_yaml
    from loadcalc.core.errors import LoadcalcError
    from loadcalc.mechanics.topology import build_topology

    seen: dict[str, str] = {}
    for folder in RUN_DIRS:
        for path in sorted(folder.glob("*.yaml")):
            try:
                if file_kind(read_yaml(path)) != "run":
                    continue
                run = load_run(path).run
            except LoadcalcError:
                continue
            kind = "dig" if run.soil is not None else "servo" if run.operator.servo else "plain"
            digest = build_topology(run.machine, run.load_points()).digest()
            seen.setdefault(digest, {}).setdefault(kind, str(path))
    return [sorted(kinds.values()) for _, kinds in sorted(seen.items())]


def _warm(paths: list[str]) -> tuple[str, float, str]:
    """Run each of one topology's run files briefly, in one process (one compile)."""
    from loadcalc.config.loader import load_run
    from loadcalc.core.errors import LoadcalcError
    from loadcalc.pipeline.case import run_case

    start = time.perf_counter()
    notes = []
    for path in paths:
        try:
            run = load_run(path).run
            if run.soil is None:  # a dig cycle ends by its phases; any other run is cut short
                run = load_run(path, assignments={"duration": 0.02}).run
            run_case(run)
        except LoadcalcError as exc:  # a run that stops early still compiled what it reached
            notes.append(str(exc).splitlines()[0])
    names = ", ".join(str(Path(p).relative_to(ROOT)) for p in paths)
    return names, time.perf_counter() - start, "; ".join(notes)


def _report(result: tuple[str, float, str]) -> None:
    names, wall, note = result
    print(f"warm {names}: {wall:.1f} s" + (f" ({note})" if note else ""), flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    start = time.perf_counter()
    groups = _candidates()
    groups.sort(key=len, reverse=True)  # the topologies run in more ways first
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        _report(pool.submit(_warm, groups[0]).result())  # the kernels, compiled once
        for result in pool.map(_warm, groups[1:]):
            _report(result)
    print(f"{len(groups)} topologies warmed in {time.perf_counter() - start:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
