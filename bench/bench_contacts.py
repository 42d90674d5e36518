"""How far the governing peaks of the shipped boom, bucket and dig runs move when each model
parameter without a physical source is halved or doubled (`loadcalc sensitivity`, factors
0.5 and 2): prints, per run, the largest |relative change| of every governing pin peak per
parameter group, and lists every (peak, parameter) pair that moves by 5 % or more.

    python bench/bench_contacts.py [--workers 2]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
RUNS = ["boom_cycle", "bucket_cycle", "dig_table1"]
# parameters that no drawing or data sheet states (contact laws and numerical devices) …
CONTACT = (
    "stops.*.restitution",
    "stops.*.stiffness",
    "end_stop.restitution",
    "end_stop.stiffness",
    "end_stop.cushion",
    "laminar_band",
    "relief_conductance",
    "wedge_transfer_time",
)
# … and settings a user reads off the machine (relief valves, pump), or an empirical soil fit
SETTINGS = ("relief_pressure", "pump.displacement", "pump.max_flow", "penetration_width_factor")


def group(parameter: str) -> str:
    for key in CONTACT + SETTINGS:
        head, _, tail = key.partition("*.")
        if (head in parameter and tail in parameter) if tail else key in parameter:
            return key
    return parameter


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    exe = Path(sys.executable).with_name("loadcalc")
    pd.set_option("display.width", 160)
    for run in RUNS:
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            subprocess.run(
                [
                    str(exe),
                    "sensitivity",
                    str(ROOT / "configs" / "runs" / f"{run}.yaml"),
                    "-o",
                    tmp,
                    "--workers",
                    str(args.workers),
                ],
                check=True,
                capture_output=True,
                text=True,
            )
            wall = time.perf_counter() - start
            table = pd.read_csv(Path(tmp) / "sensitivity.csv")
        table = table[table["channel"].str.match(r"(joint\..*\.resultant|stop\..*\.force)")]
        table = table[table["kind"] == "max"]
        table["group"] = table["parameter"].map(group)
        table["change"] = table["relative_change"].abs()
        worst = table.pivot_table(index="channel", columns="group", values="change", aggfunc="max")
        print(f"\n== {run}: {len(table['parameter'].unique())} parameters, {wall:.0f} s ==")
        print("largest |relative change| of each governing max, factor 0.5 or 2 [%]:")
        print((100 * worst[[c for c in CONTACT + SETTINGS if c in worst]]).round(1).to_string())
        moved = table[(table["change"] >= 0.05) & table["group"].isin(CONTACT)]
        print("contact / numerical parameters moving a governing peak by ≥ 5 %:")
        if moved.empty:
            print("  none")
        for _, r in moved.sort_values("change", ascending=False).iterrows():
            print(
                f"  {r['channel']}: {r['parameter']} ×{r['factor']:g} → "
                f"{100 * r['relative_change']:+.1f} %"
            )


if __name__ == "__main__":
    main()
