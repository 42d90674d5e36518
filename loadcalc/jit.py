"""The one switch between compiled and pure-Python kernels, and where compiled code is kept.

``kernel`` is ``numba.njit(cache=True)`` when numba is installed and ``LOADCALC_JIT`` is not
``0``; otherwise it returns the function unchanged, so the same physics code runs either way.
Physics functions decorated with it take and return scalars (floats) or arrays.

numba keys a cached function by its own source file only: a kernel compiled with a callee
inlined keeps the callee's old code when only the callee's file changes. So the compiled code
of loadcalc is kept under the loadcalc cache directory (:func:`cache_dir`), in a folder named
by a hash of the sources compiled code can reach (``NUMBA_CACHE_DIR``, unless the user has set
it): any change of them compiles afresh, and nothing stale can run. The workflow layers
(:data:`NEVER_COMPILED`: result stores, sweeps, CLI, plots) hold no kernel and are imported by no
module that does (a test checks both), so editing them keeps the compiled code.
"""

from __future__ import annotations

import hashlib
import importlib.util
import os
from pathlib import Path

JIT = os.environ.get("LOADCALC_JIT", "1") != "0" and importlib.util.find_spec("numba") is not None


def cache_dir() -> Path:
    """``$LOADCALC_CACHE_DIR``, else ``$XDG_CACHE_HOME/loadcalc``, else ``~/.cache/loadcalc``."""
    env = os.environ.get("LOADCALC_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "loadcalc"


NEVER_COMPILED = ("results", "sweep", "cli.py", "cli_common.py", "cli_workflow.py",
                  "cli_sensitivity.py", "cli_schema.py", "plotting.py", "pipeline.py",
                  "__main__.py", "cli_list.py", "cli_statics.py", "statics.py",
                  "breakout.py", "tipping.py", "stall.py", "support.py", "static_cases.py",
                  "config/catalogue.py")  # fmt: skip
"""Paths (packages or modules, relative to the package) of loadcalc outside the compiled code's
reach."""


def compiled_sources() -> list[Path]:
    """Every source file of loadcalc that compiled code can reach (all but NEVER_COMPILED)."""
    root = Path(__file__).resolve().parent

    def excluded(rel: Path) -> bool:
        return any(rel.parts[: len(Path(n).parts)] == Path(n).parts for n in NEVER_COMPILED)

    return [p for p in sorted(root.rglob("*.py")) if not excluded(p.relative_to(root))]


def source_digest() -> str:
    """Hash of the source files compiled code can reach (a few milliseconds)."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for path in compiled_sources():
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


if JIT:
    if "NUMBA_CACHE_DIR" not in os.environ:
        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir() / f"numba-{source_digest()}")
    from numba import njit

    def kernel(func):
        return njit(cache=True)(func)
else:

    def kernel(func):
        return func
