"""Are two versions of loadcalc's numbers bit-identical? Produce every shipped output with one
version, then compare two such trees.

    .venv/bin/python tools/compare_numbers.py produce DIR [--source TREE] [--workers 2]
    .venv/bin/python tools/compare_numbers.py diff A B
    .venv/bin/python tools/compare_numbers.py ref REV DIR     # produce with a git revision

``produce`` runs, with the loadcalc found in ``TREE`` (default: this checkout), every shipped
run file (``configs/runs/*.yaml`` → ``DIR/runs/<name>/``), the CI sweep
(``configs/sweeps/ci_small.yaml`` → ``DIR/ci_small/``) and every shipped load-case catalogue
(``configs/loadcases/*.yaml`` → ``DIR/loadcases_<name>/``): the outputs of ``make run`` and of
the CI gate. ``ref`` does the same from a temporary git worktree of revision ``REV`` (the
inputs are that revision's shipped files). ``diff`` then compares the two trees file by file:

- HDF5 (``*.h5``): the same groups and datasets, each with the same dtype, shape and bytes
  (``np.array_equal`` with NaN equal to NaN, and for text the same strings), and the same
  attributes except the time stamp ``created_utc``;
- JSON manifests: the same document, apart from each case's measured ``wall`` time and
  ``peak_rss_mb`` (they measure this machine, not the numbers);
- CSV tables: the same rows, apart from the measured ``wall [s]`` column;
- every other file: the same bytes.

Both versions run on copies of the inputs at one fixed place (``STAGE``), so that the hashes of
inputs that name their files' paths (a sweep's, a catalogue's) are comparable.

It prints one line per difference and a summary, and exits 1 when anything differs.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
IGNORED_ATTRS = {"created_utc", "wall_time", "peak_rss_mb"}
"""Attributes that change from one write to the next: its time stamp, its measured time and
memory."""
MEASURED = {"wall", "peak_rss_mb", "wall [s]"}
"""Manifest keys and table columns that measure the run (time, memory), not its numbers."""
STAGE = Path(tempfile.gettempdir()) / "loadcalc-compare-numbers"
"""Where ``produce`` lays the inputs it runs (the same place for every version)."""


def _commands(configs: Path, out: Path, workers: int) -> list[list[str]]:
    cmds = [
        ["run", str(p), "-o", str(out / "runs" / p.stem)]
        for p in sorted((configs / "runs").glob("*.yaml"))
    ]
    cmds.append(
        [
            "sweep",
            str(configs / "sweeps" / "ci_small.yaml"),
            "-o",
            str(out / "ci_small"),
            "--workers",
            str(workers),
        ]
    )
    for p in sorted((configs / "loadcases").glob("*.yaml")):
        name = p.stem.removesuffix("_loader")
        cmds.append(["loadcases", str(p), "-o", str(out / f"loadcases_{name}")])
    return cmds


def produce(out: Path, source: Path, workers: int) -> None:
    """Every shipped output of the loadcalc in ``source`` (its own configs, copied to
    :data:`STAGE`) into ``out``."""
    shutil.rmtree(STAGE, ignore_errors=True)
    shutil.copytree(source / "configs", STAGE / "configs")
    env = dict(os.environ, PYTHONPATH=str(source))
    check = [sys.executable, "-c", "import loadcalc; print(loadcalc.__file__)"]
    where = subprocess.run(check, env=env, cwd=source, capture_output=True, text=True, check=True)
    where = where.stdout
    if not where.strip().startswith(str(source.resolve())):
        raise SystemExit(f"loadcalc imported from {where.strip()}, not from {source}")
    for cmd in _commands(STAGE / "configs", out, workers):
        print("loadcalc", " ".join(cmd), flush=True)
        full = [sys.executable, "-m", "loadcalc", "-q", *cmd]
        subprocess.run(full, env=env, cwd=STAGE, check=True, stdout=subprocess.DEVNULL)


def produce_ref(rev: str, out: Path, workers: int) -> None:
    """``produce`` with revision ``rev`` of this repository, from a temporary worktree."""
    with tempfile.TemporaryDirectory(prefix="loadcalc-ref-") as tmp:
        tree = Path(tmp) / "tree"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree), rev],
            check=True,
            capture_output=True,
        )
        try:
            produce(out, tree, workers)
        finally:
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(tree)],
                check=False,
                capture_output=True,
            )


def _equal(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    if a.shape != b.shape or a.dtype != b.dtype:
        return False
    if a.dtype.kind == "f":
        return np.array_equal(a, b, equal_nan=True) and np.array_equal(np.signbit(a), np.signbit(b))
    if a.dtype.names:
        return all(_equal(a[n], b[n]) for n in a.dtype.names)
    return bool(np.array_equal(a, b))


def _attrs(obj) -> dict:
    return {k: obj.attrs[k] for k in obj.attrs if k not in IGNORED_ATTRS}


def diff_h5(a: Path, b: Path, name: str) -> list[str]:
    """Differences between two HDF5 files: structure, dtypes, bytes and attributes."""
    problems: list[str] = []
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        items_a, items_b = {}, {}
        fa.visititems(lambda k, v: items_a.__setitem__(k, v))
        fb.visititems(lambda k, v: items_b.__setitem__(k, v))
        for key in sorted(set(items_a) ^ set(items_b)):
            problems.append(f"{name}: /{key} only in {'A' if key in items_a else 'B'}")
        for key in sorted(set(items_a) & set(items_b)):
            va, vb = items_a[key], items_b[key]
            if isinstance(va, h5py.Dataset) and not _equal(va[()], vb[()]):
                problems.append(f"{name}: /{key} differs")
            for attr in _attrs_differing(_attrs(va), _attrs(vb)):
                problems.append(f"{name}: /{key} attribute {attr} differs")
        for attr in _attrs_differing(_attrs(fa), _attrs(fb)):
            problems.append(f"{name}: root attribute {attr} differs")
    return problems


def _attrs_differing(a: dict, b: dict) -> list[str]:
    keys = a.keys() | b.keys()
    return sorted(k for k in keys if k not in a or k not in b or not _equal(a[k], b[k]))


def _unmeasured(doc):
    """A JSON document without its measured values (:data:`MEASURED`)."""
    if isinstance(doc, dict):
        return {k: _unmeasured(v) for k, v in doc.items() if k not in MEASURED}
    if isinstance(doc, list):
        return [_unmeasured(v) for v in doc]
    return doc


def _rows(path: Path) -> list[list[str]]:
    """A CSV table without its measured columns (:data:`MEASURED`)."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    keep = [i for i, name in enumerate(rows[0] if rows else []) if name not in MEASURED]
    return [[row[i] for i in keep if i < len(row)] for row in rows]


def _same_file(a: Path, b: Path) -> bool:
    if a.read_bytes() == b.read_bytes():
        return True
    if a.suffix == ".json":
        return _unmeasured(json.loads(a.read_text())) == _unmeasured(json.loads(b.read_text()))
    if a.suffix == ".csv":
        return _rows(a) == _rows(b)
    return False


def diff_trees(a: Path, b: Path) -> list[str]:
    """Every difference between the output trees ``a`` and ``b``."""
    files_a = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    files_b = {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    problems = [
        f"{rel}: only in {'A' if rel in files_a else 'B'}" for rel in sorted(files_a ^ files_b)
    ]
    for rel in sorted(files_a & files_b):
        pa, pb = a / rel, b / rel
        if rel.suffix == ".h5":
            problems += diff_h5(pa, pb, str(rel))
        elif rel.suffix == ".png":
            continue  # figures: drawn from the compared numbers, their bytes carry matplotlib's
        elif not _same_file(pa, pb):
            problems.append(f"{rel}: differs")
    return problems


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("produce")
    p.add_argument("out", type=Path)
    p.add_argument("--source", type=Path, default=ROOT)
    p.add_argument("--workers", type=int, default=2)
    r = sub.add_parser("ref")
    r.add_argument("rev")
    r.add_argument("out", type=Path)
    r.add_argument("--workers", type=int, default=2)
    d = sub.add_parser("diff")
    d.add_argument("a", type=Path)
    d.add_argument("b", type=Path)
    args = parser.parse_args(argv)
    if args.cmd == "produce":
        produce(args.out.resolve(), args.source.resolve(), args.workers)
        return 0
    if args.cmd == "ref":
        produce_ref(args.rev, args.out.resolve(), args.workers)
        return 0
    problems = diff_trees(args.a, args.b)
    for line in problems:
        print(line)
    n_files = sum(1 for p in args.a.rglob("*") if p.is_file())
    n_h5 = sum(1 for p in args.a.rglob("*.h5"))
    verdict = "bit-identical" if not problems else f"{len(problems)} differences"
    print(f"{n_files} files ({n_h5} HDF5) compared: {verdict}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
