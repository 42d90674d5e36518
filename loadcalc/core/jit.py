"""The one switch between compiled and pure-Python kernels, and where compiled code is kept.

``kernel`` is ``numba.njit(cache=True)`` when numba is installed and ``LOADCALC_JIT`` is not
``0``; otherwise it returns the function unchanged, so the same physics code runs either way.
``inline_kernel`` also inlines the function into its callers (numba's ``inline="always"``),
for the small accessors of the hot loops, where a call would cost more than the body.
Physics functions decorated with it take and return scalars (floats) or arrays.

numba keys a cached function by its own source file only: a kernel compiled with a callee
inlined keeps the callee's old code when only the callee's file changes. So the compiled code
of loadcalc is kept under the loadcalc cache directory (:func:`cache_dir`), in a folder named
by a hash of the sources compiled code can reach (``NUMBA_CACHE_DIR``, unless the user has set
it): any change of them compiles afresh, and nothing stale can run. Which sources those are
follows the packages (:data:`COMPILED_PACKAGES`): a package is in or out, and the layers
contract keeps the packages in from importing those out.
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


COMPILED_PACKAGES = ("core", "physics", "numeric")
"""The packages of loadcalc whose source compiled code is made from: every kernel lives in
them (the physics laws, the dense solves, the kernels of numeric.kernels, the reactions'
solve) and a module of theirs that defines kernels imports from them alone (a test checks
both), so no compiled function can call or read a module outside them; editing any other
package keeps the compiled code. The generated modules of the topologies are compiled apart,
into their own folders (numeric.cache)."""


def package_sources(packages: tuple[str, ...]) -> list[Path]:
    """The source files of the given loadcalc packages (and the package's own ``__init__``,
    which holds the version), in a fixed order."""
    root = Path(__file__).resolve().parents[1]
    files = [root / "__init__.py"]
    for name in packages:
        files += sorted((root / name).rglob("*.py"))
    return files


def compiled_sources() -> list[Path]:
    """Every source file of loadcalc that compiled code can reach (:data:`COMPILED_PACKAGES`)."""
    return package_sources(COMPILED_PACKAGES)


def source_digest() -> str:
    """Hash of the source files compiled code can reach (a few milliseconds)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in compiled_sources():
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def kernel_cache() -> Path:
    """Where numba keeps loadcalc's compiled kernels (``NUMBA_CACHE_DIR``)."""
    return Path(os.environ.get("NUMBA_CACHE_DIR") or cache_dir() / f"numba-{source_digest()}")


if JIT:
    if "NUMBA_CACHE_DIR" not in os.environ:
        os.environ["NUMBA_CACHE_DIR"] = str(cache_dir() / f"numba-{source_digest()}")
    from numba import njit

    def kernel(func):
        return njit(cache=True)(func)

    def inline_kernel(func):
        return njit(cache=True, inline="always")(func)
else:

    def kernel(func):
        return func

    def inline_kernel(func):
        return func
