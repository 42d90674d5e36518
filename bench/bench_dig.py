"""Benchmark of the dig cycle: wall time of the [W] Table 1 cycle, the right-hand-side cost
with soil active (against the same state without soil), and one dig cycle per library soil
with its Phase 1 → 2 trigger (the comparison with [W] Fig. 12 in docs/dig_cycle.md).

Run with ``make bench``; prints figures, asserts nothing. The derived model is cached first.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))

from loadcalc.config.loader import load_run  # noqa: E402
from loadcalc.numeric.kernel_args import Case, no_dig  # noqa: E402
from loadcalc.numeric.model import NumericModel  # noqa: E402
from loadcalc.pipeline.case import run_case  # noqa: E402
from loadcalc.simulation.arrays import circuit_arrays  # noqa: E402
from loadcalc.simulation.dig_arrays import dig_arrays  # noqa: E402
from loadcalc.simulation.prepare import initial_state  # noqa: E402

RUN = ROOT / "configs" / "runs" / "dig_table1.yaml"


def _rhs_cost(model, run, calls: int = 20000) -> tuple[float, float]:
    """µs per right-hand-side call from Python (filling, edge in the pile) and per call of the
    same kernel without soil at the same state (the structures are unboxed on every call;
    inside the compiled integrator they are not)."""
    arrays = circuit_arrays(run.machine, run.operator)
    digs = dig_arrays(model, run)
    n = model.n_ind
    y = np.concatenate([initial_state(model, run), [0.9, 0.0]])  # 0.9 m travelled: in the pile
    qd = model.assemble(y[:n])[n:].copy()
    ext = np.zeros(model.n_ext)
    more = (arrays.loads, arrays.servo_args, arrays.water, arrays.seabed)
    filling = Case(
        model.linkage, arrays.circuit, digs.levers(2), ext, digs.phase(2, 0.0, 0.05), *more
    )
    plain = Case(model.linkage, arrays.circuit, digs.levers(2), ext, no_dig(n), *more)
    out = []
    for case, state in ((filling, y), (plain, y[: 4 * n].copy())):
        model.k.case_rhs(0.5, state, qd, case)
        t0 = time.perf_counter()
        for _ in range(calls):
            model.k.case_rhs(0.5, state, qd, case)
        out.append((time.perf_counter() - t0) / calls * 1e6)
    return out[0], out[1]


def main() -> None:
    loaded = load_run(RUN)
    run = loaded.run
    model = NumericModel(run.machine)
    run_case(run, model)  # compile / load
    walls, totals = [], []
    for _ in range(5):
        t0 = time.perf_counter()
        res = run_case(run, model)
        totals.append(time.perf_counter() - t0)
        walls.append(res.solution.wall_time)
    simulated = res.histories.t[-1]
    print(f"dig cycle, [W] Table 1 soil ({simulated:.2f} s simulated, {res.solution.n_rhs} RHS):")
    print(f"  integration {min(walls):.3f} s best, {np.median(walls):.3f} s median of 5")
    print(f"  whole case (integration + histories + reactions) {min(totals):.3f} s best")
    t_dig, t_plain = _rhs_cost(model, run)
    print(f"  RHS with soil active {t_dig:.1f} µs per call; without soil {t_plain:.1f} µs")
    print()
    print("library soils (Powerllel, dig_short_cycle): wall time and Phase 1 → 2 trigger")
    print(
        f"  {'soil':32s} {'wall [s]':>8s} {'1→2 at [s]':>10s}  trigger              end of filling"
    )
    base = yaml.safe_load(RUN.read_text())
    for soil in sorted((ROOT / "configs" / "soils").glob("*.yaml")):
        doc = dict(base)
        for key in ("machine", "operator"):
            doc[key] = str((RUN.parent / base[key]).resolve())
        doc["soil"] = str(soil)
        path = ROOT / ".venv" / "bench_dig_run.yaml"
        path.write_text(yaml.safe_dump(doc))
        r = load_run(path).run
        t0 = time.perf_counter()
        res = run_case(r, model)
        wall = time.perf_counter() - t0
        sh = res.histories.soil
        tr = sh.transitions
        end = tr[1].reason if len(tr) > 1 else sh.end_reason
        i = np.flatnonzero(sh.values["phase"] == 1)[-1]
        d, v = sh.values["depth"][i], sh.values["vehicle_speed"][i]
        print(
            f"  {soil.stem:32s} {wall:8.2f} {tr[0].time:8.2f} {d:6.2f} {v:7.2f}"
            f"  {tr[0].reason:20s} {end}"
        )


if __name__ == "__main__":
    main()
