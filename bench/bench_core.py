"""Benchmark of the solver core: derivation cold and cached, right-hand side and reactions.

Run with ``make bench``. Prints figures; asserts nothing. Cold figures use a fresh, empty cache
directory in a fresh process; cached figures a second fresh process on that cache.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
MACHINE = ROOT / "configs" / "machines" / "powerllel_loader.yaml"

_CHILD = r"""
import json, sys, time
t0 = time.perf_counter()
from loadcalc.config.loader import load_machine
from loadcalc.mechanics.topology import build_topology
from loadcalc.numeric.model import NumericModel
import numpy as np
machine = load_machine(sys.argv[1])
t1 = time.perf_counter()
model = NumericModel(machine)
t2 = time.perf_counter()
q = model.design_pose()
n = model.n_ind
du, qq, u, ok = model.rhs_call(q[:n], np.zeros(n), model.loads(), q[n:])
kin = model.body_kinematics(qq, u, du)
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "bind": t2 - t1, "first_call": t3 - t2,
                  "derived": model.compiled.derived, "jit": model.compiled.jit}))
"""


def _child(cache: str, jit: str = "1") -> dict:
    env = dict(os.environ, LOADCALC_CACHE_DIR=cache, LOADCALC_JIT=jit)
    out = subprocess.run(
        [sys.executable, "-c", _CHILD, str(MACHINE)], env=env, capture_output=True, text=True
    )
    if out.returncode:
        raise SystemExit(out.stderr)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _derivation_split() -> dict:
    """Kane derivation and code generation alone, in this process (no compile)."""
    from loadcalc.config.loader import load_machine
    from loadcalc.mechanics.kane import derive
    from loadcalc.mechanics.topology import build_topology
    from loadcalc.numeric.cache import CODEGEN_VERSION
    from loadcalc.numeric.codegen import module_source

    topo = build_topology(load_machine(MACHINE))
    t0 = time.perf_counter()
    model = derive(topo)
    t1 = time.perf_counter()
    src = module_source(model, "bench", CODEGEN_VERSION)
    t2 = time.perf_counter()
    return {"kane": t1 - t0, "codegen": t2 - t1, "lines": src.count("\n")}


def _per_call(fn, n: int) -> float:
    fn()
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def _time_rhs(model) -> None:
    """Per-call cost of the compiled right-hand side and of the Kane solve alone."""
    k = model.k
    qi = model.design_pose()[: model.n_ind]
    q = model.assemble(qi)
    qd = q[model.n_ind :].copy()
    ui = np.full(model.n_ind, 0.05)
    lam = model.loads()
    prm, tol, it = model.prm, model.newton_tol, model.newton_max_iter
    qi2 = qi + 1e-4  # a moved pose: Newton iterates from the previous one, as in a run
    n = 20000 if model.compiled.jit else 300
    t_rhs = _per_call(lambda: k.mechanics_rhs(qi2, ui, qd, prm, lam, tol, it), n)
    t_eom = _per_call(lambda: k.accelerations(q, ui, prm, lam), n)
    label = "numba" if model.compiled.jit else "pure Python"
    print(
        f"RHS called from Python ({label}): positions + speeds + Kane {t_rhs * 1e6:8.1f} µs;"
        f" Kane solve alone {t_eom * 1e6:8.1f} µs (each call includes handing the model's"
        " generated part to the kernel; inside the integrator a right-hand side costs what"
        " bench_run.py prints per call)"
    )


def main() -> None:
    print(f"machine: {MACHINE.relative_to(ROOT)}")
    split = _derivation_split()
    print(f"Kane derivation (sympy):           {split['kane']:7.2f} s")
    print(f"cse + code generation:              {split['codegen']:7.2f} s ({split['lines']} lines)")
    with tempfile.TemporaryDirectory() as cache:
        cold = _child(cache)
        warm = _child(cache)
        cold_total = cold["import"] + cold["bind"] + cold["first_call"]
        warm_total = warm["import"] + warm["bind"] + warm["first_call"]
        print(
            f"cold: derive + generate + compile:  {cold_total:7.2f} s "
            f"(bind {cold['bind']:.2f} s, first call with compile {cold['first_call']:.2f} s)"
        )
        print(
            f"cached, fresh process:              {warm_total:7.2f} s "
            f"(imports {warm['import']:.2f} s, bind {warm['bind']:.2f} s, "
            f"first call {warm['first_call']:.2f} s)"
        )
        py = _child(cache, jit="0")
        py_total = py["import"] + py["bind"] + py["first_call"]
        print(f"cached, pure-Python fallback:       {py_total:7.2f} s")

    os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))
    from loadcalc.analysis.reactions import solve_reactions
    from loadcalc.config.loader import load_machine
    from loadcalc.numeric.model import NumericModel

    machine = load_machine(MACHINE)
    for jit in (True, False):
        _time_rhs(NumericModel(machine, jit=jit))
    model = NumericModel(machine)
    q = model.assemble(model.design_pose()[: model.n_ind])
    lam = model.loads()
    rng = np.random.default_rng(0)
    n = 2000
    kins, lams = [], []
    for _ in range(n):
        du, u = model.accelerations(q, rng.normal(size=model.n_ind) * 0.1, lam)
        kins.append(model.body_kinematics(q, u, du))
        lams.append(lam)
    lams = np.array(lams)
    t0 = time.perf_counter()
    reac = solve_reactions(model, kins, lams)
    t1 = time.perf_counter()
    print(
        f"reactions per sample (batched, {n} samples): {(t1 - t0) / n * 1e6:8.1f} µs; "
        f"max Newton–Euler residual {np.max(reac.residual / reac.scale):.1e} (relative)"
    )


if __name__ == "__main__":
    main()
