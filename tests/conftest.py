"""Shared fixtures: machines bound to numeric models, derived once per test session."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
MACHINES = {
    "pendulum": DATA / "pendulum_cylinder.yaml",
    "powerllel": ROOT / "configs" / "machines" / "powerllel_loader.yaml",
    "zbar": ROOT / "configs" / "machines" / "zbar_loader.yaml",
    "backhoe": ROOT / "configs" / "machines" / "backhoe_dredge.yaml",
}
LOADERS = ["powerllel", "zbar"]

# keep generated models out of the user's cache, but reuse them between local test runs
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))
# the console's width is read when loadcalc's consoles are made (at import): one wide table row
# per line in every process, with a terminal or without (pytest-xdist's workers have none)
os.environ.setdefault("COLUMNS", "400")

_models: dict[str, object] = {}


def numeric_model(name: str):
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel

    if name not in _models:
        _models[name] = NumericModel(load_machine(MACHINES[name]))
    return _models[name]


@pytest.fixture(params=list(MACHINES))
def model(request):
    """Every test machine, one at a time."""
    return numeric_model(request.param)


@pytest.fixture(params=LOADERS)
def loader(request):
    """The shipped loaders, one at a time."""
    return numeric_model(request.param)


def random_poses(model, n: int, seed: int = 7) -> np.ndarray:
    """n assembled poses at random lengths inside the strokes (10 % margin), reproducible."""
    from loadcalc.analysis.assembly import assemble_path

    rng = np.random.default_rng(seed)
    cyl = list(model.machine.cylinders.values())
    lo = np.array([c.length_min for c in cyl])
    hi = np.array([c.length_max for c in cyl])
    lengths = lo + (hi - lo) * (0.1 + 0.8 * rng.random((n, len(cyl))))
    return assemble_path(model, lengths)


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory):
    """tests/data/sweep_small.yaml swept once per session: (output directory, summary). Tests
    may add files beside the tables (a report's governing/) but must not change the tables."""
    from loadcalc.config.loader import load_sweep
    from loadcalc.sweep.runner import run_sweep

    out = tmp_path_factory.mktemp("small_sweep")
    summary = run_sweep(load_sweep(DATA / "sweep_small.yaml"), DATA / "sweep_small.yaml", out)
    return out, summary
