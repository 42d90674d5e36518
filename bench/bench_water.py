"""What the water, the seabed and the swing cost on the backhoe dredge: the solve and the
histories of [H] case 3 in water against the same run dry (``water=null``), of the crowd
stroke in clay, and of case 4 on the turntable beside case 3b braked and swinging (the same
run: the swing's own cost) (docs/water.md,
docs/cutting.md, docs/swing.md). Best of three warm calls each, after one to compile; the
first call's time includes the topology's derivation and compilation when its cache is cold.

    python bench/bench_water.py
"""

from __future__ import annotations

import time
from pathlib import Path

from loadcalc import api
from loadcalc.simulation.histories import time_histories
from loadcalc.simulation.integrate import simulate
from loadcalc.simulation.prepare import prepare, run_model

RUNS = Path(__file__).resolve().parents[1] / "configs" / "runs"
CASES = (
    ("case 3 in water", "backhoe_case3_water.yaml", ()),
    ("case 3 dry", "backhoe_case3_water.yaml", ("water=null",)),
    ("crowd stroke in clay", "backhoe_dig_clay.yaml", ()),
    ("case 4, swinging", "backhoe_case4_swing.yaml", ()),
    ("case 3b, braked", "backhoe_case3_hydraulic.yaml", ()),
    ("case 3b, swinging", "backhoe_case3_hydraulic.yaml", ("swing=true",)),
)


def measure(path: Path, sets: tuple[str, ...]) -> tuple[float, float, float, float]:
    """(first call [s], best solve [s], best histories [s], simulated time [s])."""
    start = time.perf_counter()
    run = api.load(path, sets).run
    prepared = prepare(run, run_model(run))
    time_histories(prepared, simulate(prepared))
    first = time.perf_counter() - start
    solve = histories = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        sol = simulate(prepared)
        solve = min(solve, time.perf_counter() - t0)
        t0 = time.perf_counter()
        time_histories(prepared, sol)
        histories = min(histories, time.perf_counter() - t0)
    return first, solve, histories, run.duration


def main() -> None:
    print("dredge                first call [s]  solve [s]  histories [s]  simulated [s]")
    for label, name, sets in CASES:
        first, solve, hist, duration = measure(RUNS / name, sets)
        print(f"{label:22s} {first:12.2f} {solve:10.3f} {hist:14.3f} {duration:14.1f}")


if __name__ == "__main__":
    main()
