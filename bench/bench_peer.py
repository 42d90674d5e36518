"""Speed and memory of loadcalc against a peer multibody engine (Exudyn) on the boom cycle.

Both solve the same linkage, built from ``configs/runs/boom_cycle.yaml`` (the peer model and
its differences are described in ``bench/peer_exudyn.py``). Measured in one invocation:

- loadcalc's solve: ``run_case`` after one warm-up, best of 3; the integration time
  (``solution.wall_time``) [s] with its right-hand-side calls, and "histories + reactions",
  the rest of ``run_case`` (time histories, pin reactions, channels, peak table) [s];
- the peer's solve (the solver call alone, model building excluded) at its converged step
  ``CONVERGED_STEP`` and at twice that step (its fastest: the largest step whose pin peaks are
  still within a few per cent), best of 3 each [s];
- the whole process, median of 7 paired runs, each in a fresh subprocess, alternating:
  ``loadcalc run configs/runs/boom_cycle.yaml -o <tmpdir>`` (import, model load, solve,
  results.h5 and peaks.csv written) against ``python bench/peer_exudyn.py`` (import, model
  build, solve at the converged step, peak pin forces printed) [s];
- the peak memory of those processes: the largest resident set (max RSS) [MB], read by a small
  wrapper interpreter that spawns each (``getrusage(RUSAGE_CHILDREN)``);
- the Table 1 dig cycle's solve (best of 3) [s]; the 1,000-case soil sweep on 2 workers,
  projected from ``bench_sweep``'s 57-case sweep [s], its speed-up from 1 to 2 workers and the
  peak memory of a worker [MB];
- the accuracy of every peak of the shipped boom and dig runs against LSODA at rtol 1e-10
  (``bench/accuracy.py``; target 0.1 MPa / 0.5 %);
- the peaks of both, side by side: the largest pin force [kN] and the lift cylinder's chamber
  pressures [MPa] (``peaks.csv`` of the last ``loadcalc run`` against the peer's solve).

Each figure is printed beside its target, the peer's number and the ratio peer/loadcalc.
Targets: loadcalc's boom-cycle solve ≤ 0.08 s and ≥ 5× faster than the peer's converged solve,
≥ 2.5× faster than its fastest; histories + reactions ≤ 0.05 s; the whole ``loadcalc run``
process no slower than the peer's whole process; peak memory ≤ 150 MB per run process and
per sweep worker; the dig cycle ≤ 0.08 s; the 1,000-case sweep ≤ 1 min, linear in workers.

    .venv/bin/python bench/bench_peer.py

Prints a table, asserts nothing. Needs the optional package ``exudyn``
(``pip install exudyn==1.13.6``); without it the script says so and exits 0.
"""

from __future__ import annotations

import csv
import importlib.util
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RUN_FILE = ROOT / "configs" / "runs" / "boom_cycle.yaml"
PEER_SCRIPT = ROOT / "bench" / "peer_exudyn.py"
os.environ.setdefault("LOADCALC_CACHE_DIR", str(ROOT / ".venv" / "loadcalc-cache"))

SOLVE_TARGET = 0.08  # loadcalc's boom-cycle integration [s]
SPEEDUP_CONVERGED = 5.0  # peer's converged solve / loadcalc's solve [-]
SPEEDUP_FASTEST = 2.5  # peer's fastest solve / loadcalc's solve [-]
HISTORIES_TARGET = 0.05  # histories + reactions [s]
MEMORY_TARGET = 150.0  # max RSS of one run process, and of a sweep worker [MB]
DIG_TARGET = 0.08  # Table 1 dig-cycle solve [s]
SWEEP_TARGET = 60.0  # a 1,000-case soil sweep on 2 workers [s]
DIG_FILE = ROOT / "configs" / "runs" / "dig_table1.yaml"
REPEAT = 3  # in-process timings: best of
PAIRS = 7  # whole-process timings: median of


def _loadcalc_executable() -> str:
    """The ``loadcalc`` console script beside this interpreter (the project's venv)."""
    beside = Path(sys.executable).parent / "loadcalc"
    return str(beside if beside.exists() else ROOT / ".venv" / "bin" / "loadcalc")


# A small interpreter that runs the command and reports on it: a child forked from this
# (large) process would inherit its resident set in ru_maxrss, one forked from the wrapper not.
_WRAPPER = r"""
import json, resource, subprocess, sys, time
t0 = time.perf_counter()
done = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
wall = time.perf_counter() - t0
rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
tail = done.stderr.decode(errors="replace").strip().splitlines()[-5:]
print(json.dumps({"wall": wall, "rss": rss, "code": done.returncode, "tail": tail}))
"""


def measure_process(cmd: list[str], cwd: Path) -> tuple[float, float]:
    """(wall time [s], max RSS [MB]) of ``cmd`` run to completion in a fresh process."""
    out = subprocess.run(
        [sys.executable, "-c", _WRAPPER, *cmd], cwd=cwd, capture_output=True, text=True
    )
    report = json.loads(out.stdout.strip().splitlines()[-1])
    if report["code"] != 0:
        raise RuntimeError(
            f"{' '.join(cmd)} exited {report['code']}: " + " | ".join(report["tail"])
        )
    return report["wall"], report["rss"]  # Linux reports ru_maxrss in kB


def loadcalc_solve() -> dict[str, float]:
    """loadcalc's in-process figures: best of REPEAT ``run_case`` after a warm-up."""
    from loadcalc.config.loader import load_run
    from loadcalc.numeric.model import NumericModel
    from loadcalc.pipeline.case import run_case

    run = load_run(RUN_FILE).run
    model = NumericModel(run.machine)
    run_case(run, model)  # warm-up: every kernel compiled or loaded
    walls, solves, post, rhs = [], [], [], []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        res = run_case(run, model)
        wall = time.perf_counter() - t0
        walls.append(wall)
        solves.append(res.solution.wall_time)
        post.append(wall - res.solution.wall_time)
        rhs.append(res.solution.n_rhs)
    best = min(range(REPEAT), key=lambda i: solves[i])
    return {
        "case": min(walls),
        "solve": solves[best],
        "rhs": rhs[best],
        "histories": min(post),
    }


def dig_and_accuracy() -> tuple[float, list[str]]:
    """The Table 1 dig cycle's best-of-REPEAT solve [s], and the peak accuracy of the shipped
    boom and dig runs against LSODA at rtol 1e-10 (bench/accuracy.py)."""
    from accuracy import describe

    from loadcalc.config.loader import load_run
    from loadcalc.numeric.model import NumericModel
    from loadcalc.pipeline.case import run_case

    dig_solve, lines, models = float("inf"), [], {}
    for path in (RUN_FILE, DIG_FILE):
        run = load_run(path).run
        model = models.setdefault(run.machine.name, NumericModel(run.machine))
        res = run_case(run, model)
        if path == DIG_FILE:
            for _ in range(REPEAT):
                dig_solve = min(dig_solve, run_case(run, model).solution.wall_time)
        ref_run = load_run(path, ("solver={method: LSODA, rtol: 1.0e-10}",)).run
        ref = run_case(ref_run, model)
        lines.append(f"  {path.stem} (rtol {run.solver.rtol:g}): {describe(res.peaks, ref.peaks)}")
    return dig_solve, lines


def sweep_figures() -> tuple[float, float, float]:
    """(cases/s on 1 worker, on 2 workers, peak worker memory [MB]) of bench_sweep's 57-case
    soil sweep."""
    import bench_sweep

    wall1, n, _, peak1 = bench_sweep._run(1)
    wall2, _, _, peak2 = bench_sweep._run(2)
    return n / wall1, n / wall2, max(peak1, peak2)


def peer_solve(peer, step: float):
    """The peer's best-of-REPEAT solve at ``step`` [s] (a fresh model each time)."""
    best = None
    for _ in range(REPEAT):
        res = peer.solve(step)
        if best is None or res.wall_time < best.wall_time:
            best = res
    return best


def whole_processes(tmp: Path) -> dict[str, list[tuple[float, float]]]:
    """PAIRS alternating fresh runs of ``loadcalc run`` and of the peer script."""
    runs: dict[str, list[tuple[float, float]]] = {"loadcalc": [], "peer": []}
    ours = [_loadcalc_executable(), "run", str(RUN_FILE), "-o", str(tmp / "loadcalc")]
    peer = [sys.executable, str(PEER_SCRIPT)]
    for _ in range(PAIRS):
        runs["loadcalc"].append(measure_process(ours, ROOT))
        runs["peer"].append(measure_process(peer, ROOT))
    return runs


def read_peaks(path: Path) -> dict[tuple[str, str], float]:
    """peaks.csv as {(channel, kind): value}."""
    with path.open(newline="") as f:
        return {(r["channel"], r["kind"]): float(r["value"]) for r in csv.DictReader(f)}


def _row(label: str, ours: str, target: str, peer: str, ratio: str, met: str) -> str:
    return f"{label:<38} {ours:>11} {target:>16} {peer:>11} {ratio:>8}  {met}"


def _met(ok: bool) -> str:
    return "met" if ok else "MISSED"


def main() -> int:
    if importlib.util.find_spec("exudyn") is None:
        print("bench_peer: the peer is not installed; run .venv/bin/pip install exudyn==1.13.6")
        return 0
    sys.path.insert(0, str(PEER_SCRIPT.parent))
    import peer_exudyn as peer

    ours = loadcalc_solve()
    h = peer.CONVERGED_STEP
    converged = peer_solve(peer, h)
    fastest = peer_solve(peer, 2 * h)
    with tempfile.TemporaryDirectory() as tmp:
        runs = whole_processes(Path(tmp))
        peaks = read_peaks(Path(tmp) / "loadcalc" / "peaks.csv")

    wall = {k: statistics.median(w for w, _ in v) for k, v in runs.items()}
    rss = {k: max(m for _, m in v) for k, v in runs.items()}
    s = ours["solve"]
    print(
        f"boom cycle, {peer.setup().duration:g} s simulated; loadcalc: {ours['rhs']} RHS calls, "
        f"whole run_case {ours['case']:.3f} s; peer: exudyn {peer.exu.__version__}, "
        f"generalised-α at h = {h * 1e3:g} ms ({converged.n_steps} steps, "
        f"{converged.newton_iterations} Newton iterations) and {2 * h * 1e3:g} ms "
        f"({fastest.n_steps} steps)"
    )
    print(_row("figure", "loadcalc", "target", "peer", "peer/lc", ""))
    r1, r2 = converged.wall_time / s, fastest.wall_time / s
    print(
        _row(
            "boom-cycle solve [s]",
            f"{s:.3f}",
            f"≤ {SOLVE_TARGET:g}",
            "",
            "",
            _met(s <= SOLVE_TARGET),
        )
    )
    print(
        _row(
            f"  vs peer at h = {h * 1e3:g} ms, converged [s]",
            f"{s:.3f}",
            f"≥ {SPEEDUP_CONVERGED:g}× faster",
            f"{converged.wall_time:.3f}",
            f"{r1:.1f}×",
            _met(r1 >= SPEEDUP_CONVERGED),
        )
    )
    print(
        _row(
            f"  vs peer at h = {2 * h * 1e3:g} ms, fastest [s]",
            f"{s:.3f}",
            f"≥ {SPEEDUP_FASTEST:g}× faster",
            f"{fastest.wall_time:.3f}",
            f"{r2:.1f}×",
            _met(r2 >= SPEEDUP_FASTEST),
        )
    )
    print(
        _row(
            "histories + reactions [s]",
            f"{ours['histories']:.3f}",
            f"≤ {HISTORIES_TARGET:g}",
            "in solve",
            "–",
            _met(ours["histories"] <= HISTORIES_TARGET),
        )
    )
    rw = wall["peer"] / wall["loadcalc"]
    print(
        _row(
            f"whole process, median of {PAIRS} [s]",
            f"{wall['loadcalc']:.2f}",
            "≤ peer",
            f"{wall['peer']:.2f}",
            f"{rw:.2f}×",
            _met(wall["loadcalc"] <= wall["peer"]),
        )
    )
    rm = rss["peer"] / rss["loadcalc"]
    print(
        _row(
            "peak memory, max RSS [MB]",
            f"{rss['loadcalc']:.0f}",
            f"≤ {MEMORY_TARGET:g}",
            f"{rss['peer']:.0f}",
            f"{rm:.2f}×",
            _met(rss["loadcalc"] <= MEMORY_TARGET),
        )
    )
    dig_solve, accuracy = dig_and_accuracy()
    print(
        _row(
            "Table 1 dig-cycle solve [s]",
            f"{dig_solve:.3f}",
            f"≤ {DIG_TARGET:g}",
            "",
            "",
            _met(dig_solve <= DIG_TARGET),
        )
    )
    r1w, r2w, worker_mb = sweep_figures()
    projected = 1000 / r2w
    print(
        _row(
            "1,000-case soil sweep, 2 workers [s]",
            f"{projected:.0f}",
            f"≤ {SWEEP_TARGET:g}",
            "",
            "",
            _met(projected <= SWEEP_TARGET),
        )
    )
    print(
        _row(
            "  speed-up 1 → 2 workers",
            f"{r2w / r1w:.2f}×",
            "linear (2×)",
            "",
            "",
            _met(r2w / r1w >= 1.9),
        )
    )
    print(
        _row(
            "peak memory per sweep worker [MB]",
            f"{worker_mb:.0f}",
            f"≤ {MEMORY_TARGET:g}",
            "",
            "",
            _met(worker_mb <= MEMORY_TARGET),
        )
    )
    print("accuracy of every peak (target 0.1 MPa / 0.5 %):")
    for line in accuracy:
        print(line)
    # peaks side by side (the circuits differ: same order expected, not agreement)
    pins = {k[0]: v for k, v in peaks.items() if k[0].startswith("joint.") and k[1] == "max"}
    ours_pin = max(pins, key=pins.get)
    peer_pins = converged.peak_pin_forces()
    peer_pin = max(peer_pins, key=peer_pins.get)
    peer_p = converged.peak_pressures()
    print("peaks (loadcalc run | peer at the converged step):")
    print(
        f"  largest pin force [kN]        {ours_pin.split('.')[1]:>4} {pins[ours_pin] / 1e3:7.1f} "
        f"| {peer_pin:>4} {peer_pins[peer_pin] / 1e3:7.1f}"
    )
    for side in ("piston", "rod"):
        mine = peaks[(f"cylinder.lift.pressure_{side}", "max")]
        print(
            f"  lift {side + ' pressure [MPa]':<25}      {mine / 1e6:7.2f} "
            f"|      {peer_p[f'lift.{side}'] / 1e6:7.2f}"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
