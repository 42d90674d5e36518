"""Disk cache of generated model code, keyed by a hash of the topology.

The first use of a topology derives the Kane equations and writes the generated module (and
numba writes its compiled machine code beside it); every later process imports the module and
skips both. The cache directory is ``$LOADCALC_CACHE_DIR``, else ``$XDG_CACHE_HOME/loadcalc``,
else ``~/.cache/loadcalc``. Entries are written atomically (temporary file, then rename).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.metadata
import importlib.util
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from loadcalc import __version__
from loadcalc.core.atomic import atomic_text
from loadcalc.core.jit import JIT, cache_dir, package_sources
from loadcalc.mechanics.topology import Topology

CODEGEN_VERSION = "3"  # bump when generated code changes meaning


def _sympy_version() -> str:
    return importlib.metadata.version("sympy")  # without importing sympy (0.4 s)


@dataclass(frozen=True)
class CompiledModel:
    """A generated module and what its array arguments mean."""

    module: ModuleType
    path: Path
    key: str
    param_keys: tuple[tuple[str, ...], ...]
    jit: bool
    derived: bool  # True when this call derived it (cache miss)


MODEL_PACKAGES = ("mechanics",)
"""The package the generated module's text is derived in (the symbolic model); with the code
generator (:mod:`loadcalc.numeric.codegen`) it is all that the text depends on. The kernels
that call the generated functions are compiled apart, once per version of their sources
(loadcalc.core.jit), so editing them re-derives no topology."""


@functools.cache
def _model_sources() -> str:
    """Text of the sources the generated module is made from (:data:`MODEL_PACKAGES` and the
    code generator): a change of any of them is a new key. Read once per process (a command
    asks for the key twice: compile_state, then load_or_derive)."""
    paths = package_sources(MODEL_PACKAGES) + [Path(__file__).with_name("codegen.py")]
    return "".join(p.read_text(encoding="utf-8") for p in paths)


def cache_key(topo: Topology) -> str:
    """Hash of the topology and of everything that changes the generated code."""
    parts = [topo.digest(), CODEGEN_VERSION, __version__, _sympy_version(), _model_sources()]
    text = "|".join(parts)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def _module_name(key: str, jit: bool) -> str:
    return f"loadcalc_generated_{key}_{'jit' if jit else 'py'}"


def _import(path: Path, key: str, jit: bool) -> ModuleType:
    name = _module_name(key, jit)
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    module.__dict__["_LOADCALC_JIT"] = jit
    # registered before it runs: numba compiles the functions as the module is executed (their
    # signatures are explicit) and its cache records, and later imports, the module by name
    sys.modules[name] = module
    try:
        with _numba_cache_in(path.parent / "numba"):
            spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


@contextlib.contextmanager
def _numba_cache_in(folder: Path):
    """numba's cache folder (its config.CACHE_DIR, set from NUMBA_CACHE_DIR) pointed, while the
    generated module is imported, into the topology's own folder: its compiled functions
    depend on its text alone, and outlive an edit of the kernels (whose compiled code lives
    in the folder keyed by their sources, loadcalc.core.jit)."""
    if not JIT:
        yield
        return
    from numba.core import config

    before = config.CACHE_DIR
    config.CACHE_DIR = str(folder)
    try:
        yield
    finally:
        config.CACHE_DIR = before


@dataclass(frozen=True)
class CompileState:
    """What the first use of a topology in this process will have to do."""

    topology_cached: bool  # its equations derived and its functions compiled before
    kernels_cached: bool  # the kernels compiled for this version of their sources


def compile_state(topo: Topology) -> CompileState:
    """Whether ``topo``'s generated module is in the cache (its text and its compiled
    functions), and whether the kernels are (numba's index of the integrator, whose compile
    takes every kernel with it: loadcalc.numeric.kernels.bdf)."""
    key = cache_key(topo)
    folder = cache_dir() / key
    compiled = folder / "numba"
    loaded = _module_name(key, JIT) in sys.modules  # imported by this process already
    topology = (folder / "meta.json").exists() and (
        not JIT or loaded or (compiled.is_dir() and any(compiled.rglob("*.nbi")))
    )
    from loadcalc.core.jit import kernel_cache

    kernels = not JIT or any(kernel_cache().glob("kernels_*/bdf.integrate_case-*.nbi"))
    return CompileState(topology, kernels)


def jit_default() -> bool:
    """Compile with numba unless LOADCALC_JIT=0 or numba is not installed (the one switch,
    :data:`loadcalc.core.jit.JIT`)."""
    return JIT


def load_or_derive(topo: Topology, jit: bool | None = None) -> CompiledModel:
    """The compiled model of ``topo``: from the cache, or derived now and cached."""
    jit = jit_default() if jit is None else jit
    key = cache_key(topo)
    folder = cache_dir() / key
    source, meta = folder / f"kane_{key}.py", folder / "meta.json"
    derived = False
    if not (source.exists() and meta.exists()):
        from loadcalc.mechanics.kane import derive  # sympy only on a cache miss
        from loadcalc.numeric.codegen import module_source

        model = derive(topo)
        atomic_text(source, module_source(model, key, CODEGEN_VERSION))
        atomic_text(meta, json.dumps({"param_keys": model.param_keys, "key": key}))
        derived = True
    param_keys = tuple(tuple(k) for k in json.loads(meta.read_text())["param_keys"])
    module = _import(source, key, jit)
    return CompiledModel(module, source, key, param_keys, bool(module._LOADCALC_JIT), derived)
