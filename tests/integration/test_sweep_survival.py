"""Sweeps that survive: a killed worker costs only a retry of its case, and no worker outlives
a killed sweep process (loadcalc.sweep.runner, loadcalc.sweep.worker.watch_parent)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import psutil
import yaml

from loadcalc.config.loader import load_sweep, read_yaml
from loadcalc.config.sweep import Sweep
from loadcalc.store.sweep_store import read_manifest
from loadcalc.sweep.runner import run_sweep
from tests.conftest import DATA, ROOT


def _workers() -> list[psutil.Process]:
    """This process's pool workers: the children of its forkserver."""
    out = []
    for child in psutil.Process().children(recursive=True):
        try:
            if "forkserver" in " ".join(child.cmdline()):
                out += child.children()
        except psutil.Error:
            pass
    return out


def test_a_killed_worker_fails_nothing_its_case_is_retried(tmp_path):
    """SIGKILL one of two workers after the first case: the sweep goes on in a new pool, every
    case finishes, none is recorded as failed, the tables are written."""
    spec = load_sweep(DATA / "sweep_small.yaml")
    killed = []

    def on_case(outcome, done, total):
        if not killed:
            workers = _workers()
            if workers:
                workers[0].send_signal(signal.SIGKILL)
                killed.append(workers[0].pid)

    summary = run_sweep(
        spec, DATA / "sweep_small.yaml", tmp_path / "out", workers=2, on_case=on_case
    )
    assert killed, "no worker was found to kill"
    assert summary.cases == 4 and not summary.failed and summary.extremes is not None
    assert (tmp_path / "out" / "extremes.csv").exists()


def test_no_worker_outlives_a_killed_sweep(tmp_path):
    """SIGKILL the sweep's own process while its workers run: within a few seconds no worker,
    and no forkserver, is left."""
    doc = read_yaml(DATA / "sweep_small.yaml")
    doc["base"] = str(ROOT / "configs" / "runs" / "dig_table1.yaml")
    doc["parameters"] = [{"grid": {"dig.pile_distance": [0.2 + 0.01 * i for i in range(40)]}}]
    Sweep.model_validate(doc)
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(doc))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "loadcalc",
            "sweep",
            str(path),
            "-o",
            str(tmp_path / "o"),
            "--workers",
            "2",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    parent = psutil.Process(proc.pid)
    deadline = time.time() + 120
    family: list[psutil.Process] = []
    while time.time() < deadline and len(family) < 3:
        time.sleep(0.5)
        family = parent.children(recursive=True)
    assert len(family) >= 3, "the sweep never started its workers"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.time() + 15
    while time.time() < deadline and any(p.is_running() and p.status() != "zombie" for p in family):
        time.sleep(0.5)
    alive = [p for p in family if p.is_running() and p.status() != "zombie"]
    assert not alive, [p.cmdline() for p in alive]


def test_sigterm_stops_a_sweep_cleanly_and_resume_completes_it(tmp_path):
    """SIGTERM after the first finished case: exit 130 within seconds, one line saying how to
    go on, the manifest readable; --resume finishes the rest."""
    doc = read_yaml(DATA / "sweep_small.yaml")
    doc["base"] = str(ROOT / "configs" / "runs" / "dig_table1.yaml")
    doc["parameters"] = [{"grid": {"dig.pile_distance": [0.2 + 0.01 * i for i in range(12)]}}]
    path = tmp_path / "long.yaml"
    path.write_text(yaml.safe_dump(doc))
    out = tmp_path / "o"
    cmd = [sys.executable, "-m", "loadcalc", "sweep", str(path), "-o", str(out), "--workers", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline:
        time.sleep(0.3)
        manifest = read_manifest(out)  # the manifest with its journal of finished cases
        if manifest is not None and any(e["status"] == "done" for e in manifest["cases"].values()):
            break
    proc.send_signal(signal.SIGTERM)
    start = time.time()
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130 and time.time() - start < 20
    assert "use --resume" in stderr and "Traceback" not in stderr
    entries = read_manifest(out)["cases"]
    assert 0 < sum(e["status"] == "done" for e in entries.values()) < 12
    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    entries = json.loads((out / "manifest.json").read_text())["cases"]  # rewritten at the end
    assert not (out / "manifest.journal").exists()
    assert all(e["status"] == "done" for e in entries.values())
