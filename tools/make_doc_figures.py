"""Regenerate the figures of docs/dig_cycle.md from the shipped configurations:
the Table 1 dig cycles of both loaders and the soil-library trigger figure ([W] Fig. 12).

    .venv/bin/python tools/make_doc_figures.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml

from loadcalc.config.loader import load_run
from loadcalc.core.atomic import atomic_write
from loadcalc.numeric.model import NumericModel
from loadcalc.pipeline.case import run_case
from loadcalc.report.plotting import dig_cycle_figure, trigger_figure

ROOT = Path(__file__).resolve().parents[1]
FIGURES = ROOT / "docs" / "figures"


def _save(fig, name: str) -> None:
    atomic_write(FIGURES / name, lambda tmp: fig.savefig(tmp, dpi=120, format="png"))
    print(f"wrote docs/figures/{name}")


def main() -> None:
    runs = ROOT / "configs" / "runs"
    for run_name, png in (
        ("dig_table1", "dig_table1.png"),
        ("dig_zbar_table1", "dig_zbar_table1.png"),
    ):
        run = load_run(runs / f"{run_name}.yaml").run
        model = NumericModel(run.machine)
        _save(dig_cycle_figure(model, run_case(run, model).histories), png)
    base = runs / "dig_table1.yaml"
    doc = yaml.safe_load(base.read_text())
    run = load_run(base).run
    model = NumericModel(run.machine)
    lift = list(model.topology.cylinders).index(run.machine.tool.lift_cylinder)
    rows = []
    for soil in sorted((ROOT / "configs" / "soils").glob("*.yaml")):
        refs = {"soil": str(soil)}
        res = run_case(load_run(base, references=refs).run, model)
        th = res.histories
        t1 = th.soil.transitions[0].time
        i = np.flatnonzero(th.soil.values["phase"] == 1)[-1]
        window = (th.t > t1 - 0.3) & (th.t < t1 + 0.4)
        rows.append(
            {
                "name": soil.stem,
                "trigger": th.soil.transitions[0].reason,
                "depth": th.soil.values["depth"][i],
                "speed": th.soil.values["vehicle_speed"][i],
                "t": th.t[window] - t1,
                "p": th.pressure_piston[window, lift],
            }
        )
    bucket = run.machine.tool.bucket
    _save(trigger_figure(rows, doc["dig"]["critical_speed"], bucket.floor_length), "triggers.png")


if __name__ == "__main__":
    main()
