"""Benchmark of `loadcalc run`: wall time of the shipped boom and bucket cycles, right-hand-side
evaluations, HDF5 write time, and the accuracy of the default tolerance against rtol 1e-9.

Run with ``make bench``; prints figures, asserts nothing. The derived model is cached first.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))

from loadcalc.config.loader import load_run  # noqa: E402
from loadcalc.numeric.model import NumericModel  # noqa: E402
from loadcalc.pipeline.case import run_case  # noqa: E402
from loadcalc.store.run_store import write_run  # noqa: E402

RUNS = ["boom_cycle", "bucket_cycle"]


def _best(fn, repeat: int = 3):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main() -> None:
    model = None
    for name in RUNS:
        loaded = load_run(ROOT / "configs" / "runs" / f"{name}.yaml")
        model = model or NumericModel(loaded.run.machine)
        run_case(loaded.run, model)  # warm-up: compile and load every kernel
        wall, res = _best(lambda run=loaded.run, m=model: run_case(run, m))
        sol = res.solution
        print(
            f"{name}: {loaded.run.duration:.1f} s simulated, case {wall:.3f} s wall "
            f"(integration {sol.wall_time:.3f} s, {sol.n_rhs} RHS calls, "
            f"{sol.wall_time / sol.n_rhs * 1e6:.1f} µs per call incl. solver overhead; "
            f"time histories + reactions {wall - sol.wall_time:.3f} s)"
        )
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            timing = write_run(Path(tmp), res, "{}")
            t_all = time.perf_counter() - t0
        print(
            f"  HDF5 write {timing['hdf5']:.3f} s, all files {t_all:.3f} s "
            f"({100 * t_all / (wall + t_all):.1f} % of the run)"
        )
        ref = run_case(
            load_run(ROOT / "configs" / "runs" / f"{name}.yaml", ("solver.rtol=1e-9",)).run, model
        )
        for label, a, b in (
            ("piston", res.histories.pressure_piston, ref.histories.pressure_piston),
            ("rod", res.histories.pressure_rod, ref.histories.pressure_rod),
        ):
            d_peak = np.max(np.abs(a.max(axis=0) - b.max(axis=0)))
            print(
                f"  default rtol {loaded.run.solver.rtol:g} vs 1e-9: max {label}-side peak "
                f"difference {d_peak / 1e6:.4f} MPa"
            )


if __name__ == "__main__":
    main()
