"""What the robustness search costs (docs/robustness.md): a small envelope of the Table 1 dig
cycle over its build tolerances (configs/tolerances/table1_build.yaml; 16 hypercube samples,
2 compass batches), once on 1 worker and once on 2, the runs it took, the runs per second and
the speed-up from 1 to 2 workers (one pool, or one Dask client, serves every stage of the
search), and on a Dask LocalCluster of 2 workers against the local pool. The shipped
study (64 samples, 8 batches: 2,070 runs) scales from these figures.

    python bench/bench_envelope.py

Prints figures, asserts nothing.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))

from loadcalc.config.loader import load_run, load_tolerances  # noqa: E402
from loadcalc.sweep.envelope import search  # noqa: E402
from loadcalc.sweep.runner import run_sweep  # noqa: E402

RUN = ROOT / "configs" / "runs" / "dig_table1.yaml"
BANDS = ROOT / "configs" / "tolerances" / "table1_build.yaml"


def measure(workers: int, scheduler: str | None = None) -> tuple[int, float]:
    loaded = load_run(RUN)
    bands = load_tolerances(BANDS)
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        result = search(
            loaded,
            RUN,
            (),
            bands,
            str(BANDS),
            Path(tmp),
            run_sweep,
            samples=16,
            refine=2,
            workers=workers,
            scheduler=scheduler,
        )
        wall = time.perf_counter() - start
    return len(result.case_names), wall


def main() -> None:
    print("envelope of Table 1 (16 samples, 2 batches)   runs   wall [s]   runs/s")
    rates = {}
    for workers in (1, 2):
        runs, wall = measure(workers)
        rates[workers] = runs / wall
        label = f"{workers} worker{'s' if workers > 1 else ''}"
        print(f"{label:45s} {runs:5d} {wall:10.1f} {rates[workers]:8.2f}")
    print(f"speed-up 1 → 2 workers: {rates[2] / rates[1]:.2f}×")
    try:
        from distributed import LocalCluster
    except ImportError:  # the cluster extra is not installed
        return
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as c:
        runs, wall = measure(1, c.scheduler_address)
    print(f"{'Dask LocalCluster, 2 workers':45s} {runs:5d} {wall:10.1f} {runs / wall:8.2f}")
    print(f"Dask against the local pool of 2: {runs / wall / rates[2]:.2f}×")


if __name__ == "__main__":
    main()
