"""Benchmark of the load-case catalogues: per shipped catalogue, the wall time of each case's
states (loadcalc.statics.catalogue_cases) and of their reduction to tables (static_histories,
channels, extreme rows), the states per second of the relief stall, and the whole `run_catalogue`.

Run with ``make bench``; prints figures, asserts nothing. The models are compiled first.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))

from loadcalc.config.catalogue import load_catalogue  # noqa: E402
from loadcalc.loads.channels import channels  # noqa: E402
from loadcalc.loads.extremes import case_extremes  # noqa: E402
from loadcalc.numeric.model import NumericModel  # noqa: E402
from loadcalc.statics.catalogue_cases import case_states  # noqa: E402
from loadcalc.statics.equilibrium import static_histories  # noqa: E402
from loadcalc.sweep.catalogue import run_catalogue  # noqa: E402


def main() -> None:
    for path in sorted((ROOT / "configs" / "loadcases").glob("*.yaml")):
        cat, machine, _ = load_catalogue(path)
        model = NumericModel(machine)
        print(f"{path.name} ({machine.name}):")
        for case in cat.cases:
            t0 = time.perf_counter()
            cs = case_states(model, case)
            t1 = time.perf_counter()
            s = cs.states
            th = static_histories(model, s.poses, s.pose, s.lam, case.design_factor)
            case_extremes(channels(model, th))
            t2 = time.perf_counter()
            rate = f", {len(s) / (t2 - t0):,.0f} states/s" if len(s) > 1 else ""
            print(
                f"  {case.name:18s} {len(s):7d} states in {len(s.poses):5d} poses: "
                f"states {t1 - t0:6.2f} s, tables {t2 - t1:5.2f} s{rate}"
            )
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            run_catalogue(path, Path(tmp) / "out")
            wall = time.perf_counter() - t0
            print(f"  whole catalogue (run_catalogue, files included): {wall:.2f} s")


if __name__ == "__main__":
    main()
