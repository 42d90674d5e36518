"""Benchmark of sweeps: throughput (cases per second) on a 57-case soil sweep (every library
soil × three pile distances, the Table 1 dig cycle) in-process and on a local pool of 1 and 2
workers, the speed-up from 1 to 2 workers (same pool mechanism, start-up included), the
projected time of a 1,000-case sweep, and the peak memory of a worker process.

Run with ``make bench``; prints figures, asserts nothing.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))

from loadcalc.config.sweep import Sweep  # noqa: E402
from loadcalc.sweep.runner import run_sweep  # noqa: E402

SWEEP = {
    "name": "bench_soils",
    "base": str(ROOT / "configs" / "runs" / "dig_table1.yaml"),
    "parameters": [
        {"grid": {"soil": [str(ROOT / "configs" / "soils" / "*.yaml")]}},
        {"grid": {"dig.pile_distance": [0.2, 0.3, 0.5]}},
    ],
}


def _run(workers: int, pool: bool = True) -> tuple[float, int, int, float]:
    spec = Sweep.model_validate(SWEEP)
    peak = [0.0]

    def on_case(outcome, done, total):
        peak[0] = max(peak[0], outcome.peak_rss_mb)

    with tempfile.TemporaryDirectory() as tmp:
        sweep_file = Path(tmp) / "bench_sweep.yaml"
        sweep_file.write_text("# bench\n")
        start = time.perf_counter()
        summary = run_sweep(
            spec, sweep_file, Path(tmp) / "out", workers=workers, on_case=on_case, pool=pool
        )
        wall = time.perf_counter() - start
    return wall, summary.cases, len(summary.failed), peak[0]


def large(n: int) -> None:
    """A real n-case sweep on 2 workers (`python bench/bench_sweep.py --cases 1000`): every
    library soil × Latin-hypercube samples of pile distance and operator gains."""
    per_soil = -(-n // 19)
    spec = Sweep.model_validate(
        {
            "name": "bench_large",
            "base": SWEEP["base"],
            "parameters": [
                SWEEP["parameters"][0],
                {
                    "latin_hypercube": {
                        "samples": per_soil,
                        "seed": 1,
                        "ranges": {
                            "dig.pile_distance": [0.1, 0.6],
                            "operator.dig.band_gain.lift": [1.0, 6.0],
                            "operator.dig.band_gain.tilt": [0.5, 3.0],
                        },
                    }
                },
            ],
        }
    )
    with tempfile.TemporaryDirectory() as tmp:
        sweep_file = Path(tmp) / "bench_large.yaml"
        sweep_file.write_text("# bench\n")
        start = time.perf_counter()
        summary = run_sweep(spec, sweep_file, Path(tmp) / "out", workers=2)
        wall = time.perf_counter() - start
    print(
        f"{summary.cases} cases on 2 workers: {wall / 60:.2f} min ({summary.cases / wall:.2f} "
        f"cases/s), {len(summary.failed)} failed"
    )


def main() -> None:
    run_sweep(  # warm the model cache (derive/compile once) outside the timing
        Sweep.model_validate({**SWEEP, "parameters": [{"cases": [{}]}]}),
        ROOT / "bench" / "bench_sweep.py",
        Path(tempfile.mkdtemp()),
    )
    wall0, n, _, peak0 = _run(1, pool=False)
    wall1, _, failed1, peak1 = _run(1)
    wall2, _, failed2, peak2 = _run(2)
    r1, r2 = n / wall1, n / wall2
    print(f"sweep of {n} dig cycles (library soils × 3 pile distances):")
    print(f"  in-process (--workers 1): {wall0:6.1f} s, {n / wall0:5.2f} cases/s")
    print(f"  pool of 1 worker : {wall1:6.1f} s, {r1:5.2f} cases/s ({failed1} failed)")
    print(
        f"  pool of 2 workers: {wall2:6.1f} s, {r2:5.2f} cases/s ({failed2} failed), "
        f"speed-up {r2 / r1:.2f}×"
    )
    print(f"  1,000 cases at 2 workers: {1000 / r2 / 60:.1f} min projected")
    print(
        f"  peak memory per worker process: {max(peak1, peak2):.0f} MB (in-process: {peak0:.0f} MB)"
    )


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "--cases":
        large(int(sys.argv[2]))
    else:
        main()
