"""Benchmark of a flexible machine against its rigid twin: [H] case 1 of the backhoe dredge
(configs/runs/backhoe_case1_dig.yaml) on configs/machines/backhoe_dredge.yaml and on
configs/machines/backhoe_dredge_flexible.yaml (boom and stick flexible), and the Table 1 dig
cycle of the Powerllel loader (configs/runs/dig_table1.yaml) on configs/machines/
powerllel_loader.yaml and powerllel_loader_flexible.yaml (the boom flexible).

Prints, for each: the cold first run in a fresh cache (deriving the equations, compiling the
kernels, the first solve), the warm solve and its right-hand-side calls and time per call, and
for the flexible one the highest frequency its members add against the integrator's max step.
Run with ``make bench``; asserts nothing. Each cold run is a process of its own, so that no
compiled code is shared; they run one after the other in this one process's run.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "configs" / "runs"
PAIRS = {  # run file, then the rigid and the flexible machine (relative to the run file)
    "dredge, [H] case 1": (
        RUNS / "backhoe_case1_dig.yaml",
        {
            "rigid": "../machines/backhoe_dredge.yaml",
            "flexible": "../machines/backhoe_dredge_flexible.yaml",
        },
    ),
    "loader, Table 1 dig cycle": (
        RUNS / "dig_table1.yaml",
        {
            "rigid": "../machines/powerllel_loader.yaml",
            "flexible": "../machines/powerllel_loader_flexible.yaml",
        },
    ),
}

_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from loadcalc.config.loader import load_run
from loadcalc.numeric.model import NumericModel
from loadcalc.pipeline.case import run_case
run = load_run(sys.argv[1], (f"machine={sys.argv[2]}",)).run
t1 = time.perf_counter()
model = NumericModel(run.machine, loads=run.load_points())
t2 = time.perf_counter()
first = run_case(run, model)
t3 = time.perf_counter()
warm = run_case(run, model)
t4 = time.perf_counter()
freq = 0.0
for member in model.members.values():
    freq = max([freq, *member.bending_frequencies(), *member.axial_frequencies()])
print(json.dumps({
    "read": t1 - t0, "derive": t2 - t1, "first_run": t3 - t2, "warm_run": t4 - t3,
    "solve": warm.solution.wall_time, "n_rhs": warm.solution.n_rhs,
    "n_el": model.n_el, "highest_hz": freq, "max_step": run.solver.max_step,
}))
"""


def _cold(run: Path, machine: str) -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, LOADCALC_CACHE_DIR=cache)
        env.pop("NUMBA_CACHE_DIR", None)
        start = time.perf_counter()
        out = subprocess.run(
            [sys.executable, "-c", _CHILD, str(run), machine],
            env=env,
            capture_output=True,
            text=True,
            check=True,
        )
        figures = json.loads(out.stdout.strip().splitlines()[-1])
        figures["process"] = time.perf_counter() - start
        return figures


def main() -> None:
    for title, (run, machines) in PAIRS.items():
        print(f"{title}:")
        results = {name: _cold(run, machine) for name, machine in machines.items()}
        for name, r in results.items():
            print(
                f"  {name}: {r['n_el']} elastic coordinates; cold process {r['process']:.1f} s "
                f"(derive {r['derive']:.1f} s, compile + first solve {r['first_run']:.1f} s); "
                f"warm run {r['warm_run']:.2f} s, solve {r['solve']:.2f} s, {r['n_rhs']} RHS "
                f"calls, {1e6 * r['solve'] / r['n_rhs']:.0f} µs per call"
            )
        rig, flex = results["rigid"], results["flexible"]
        print(
            f"  flexible / rigid: cold {flex['process'] / rig['process']:.1f}×, derive "
            f"{flex['derive'] / rig['derive']:.1f}×, "
            f"warm solve {flex['solve'] / rig['solve']:.1f}×, "
            f"RHS calls {flex['n_rhs'] / rig['n_rhs']:.1f}×, per call "
            f"{(flex['solve'] / flex['n_rhs']) / (rig['solve'] / rig['n_rhs']):.1f}×"
        )
        period = 1.0 / flex["highest_hz"]
        print(
            f"  highest member frequency {flex['highest_hz']:.0f} Hz (period "
            f"{1e3 * period:.2f} ms) against max_step {1e3 * flex['max_step']:.1f} ms: the "
            "implicit NDF steps over it"
        )


if __name__ == "__main__":
    main()
