"""The one switch between compiled and pure-Python kernels.

``kernel`` is ``numba.njit(cache=True)`` when numba is installed and ``LOADCALC_JIT`` is not
``0``; otherwise it returns the function unchanged, so the same physics code runs either way.
Physics functions decorated with it take and return scalars (floats).
"""

from __future__ import annotations

import importlib.util
import os

JIT = os.environ.get("LOADCALC_JIT", "1") != "0" and importlib.util.find_spec("numba") is not None

if JIT:
    from numba import njit

    def kernel(func):
        return njit(cache=True)(func)
else:

    def kernel(func):
        return func
