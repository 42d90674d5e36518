"""The kernels as a model calls them: every function of the kernel modules
(:data:`loadcalc.numeric.kernels.SOURCES`) with the model's generated part bound as its first
argument where it takes one (``g``), and the generated functions themselves.

A model compiled with numba binds the kernel modules; a model run as plain Python (numba
absent, ``LOADCALC_JIT=0``, or ``NumericModel(jit=False)`` beside compiled ones) binds
plain-Python copies of them, made once per process from the same source files (their
decorators the identity), so that the same text runs either way.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import re
import sys
import types
import warnings
from importlib.resources import files

import numpy as np

from loadcalc.core.jit import JIT
from loadcalc.numeric.kernel_args import GENERATED_FUNCTIONS, Generated
from loadcalc.numeric.kernels import SOURCES

PACKAGE = "loadcalc.numeric.kernels"
_PYTHON = "loadcalc_python_kernels"  # where the plain-Python copies are registered
# numba marks the typing of a function passed as a value (what ``g`` carries) experimental,
# with a warning where it unifies such types; the feature is what makes kernels compile once
# (docs/solver.md), and its use here is covered by the tests
warnings.filterwarnings("ignore", message="First-class function type feature is experimental")

_DECORATORS = re.compile(r"^from loadcalc\.core\.jit import .*$", re.MULTILINE)


def _python_modules() -> list[types.ModuleType]:
    """The kernel modules as plain Python (made once per process)."""
    if _PYTHON not in sys.modules:
        parent = types.ModuleType(_PYTHON)
        parent.__path__ = []
        sys.modules[_PYTHON] = parent
        for name in SOURCES:
            text = files(PACKAGE).joinpath(f"{name}.py").read_text(encoding="utf-8")
            text = _DECORATORS.sub("kernel = inline_kernel = lambda f: f", text)
            text = text.replace(f"from {PACKAGE}.", f"from {_PYTHON}.")
            module = types.ModuleType(f"{_PYTHON}.{name}")
            module.__file__ = f"<python copy of {PACKAGE}.{name}>"
            sys.modules[module.__name__] = module
            exec(compile(text, module.__file__, "exec"), module.__dict__)
            setattr(parent, name, module)
    return [sys.modules[f"{_PYTHON}.{name}"] for name in SOURCES]


def _register_typeof() -> None:
    """numba types a kernel's arguments at every call from Python; for ``g`` that means its 18
    fields, six of them functions (0.4 ms a call in a first version, more than a position
    solve).
    The type of each :class:`Generated` (one per model module, :func:`generated`) is kept
    instead, the same type numba works out (numba's documented extension point, typeof_impl).
    """
    from numba.core.typing.typeof import typeof_impl

    known: dict[int, tuple[Generated, object]] = {}

    @typeof_impl.register(Generated)
    def _typeof_generated(val, c):
        entry = known.get(id(val))
        if entry is None or entry[0] is not val:
            from numba.core import types as nb

            fields = [typeof_impl(v, c) for v in val]
            entry = known[id(val)] = (val, nb.BaseTuple.from_types(fields, Generated))
        return entry[1]


if JIT:
    _register_typeof()


def _modules(jit: bool) -> list[types.ModuleType]:
    if not jit:
        return _python_modules()
    return [importlib.import_module(f"{PACKAGE}.{name}") for name in SOURCES]


def _takes_model(func) -> bool:
    python = getattr(func, "py_func", func)
    params = list(inspect.signature(python).parameters)
    return bool(params) and params[0] == "g"


def _first_class():
    from numba.core.types.function_type import WrapperAddressProtocol

    class FirstClass(WrapperAddressProtocol):
        """A generated function as a first-class function of its one signature: numba's
        wrapper address protocol, its address looked up once (numba would look a compiled
        function's up at every call from Python that passes it). Called from Python it is
        the compiled function."""

        def __init__(self, dispatcher):
            (self._sig,) = dispatcher.nopython_signatures
            cres = dispatcher.get_compile_result(self._sig)
            self._address = cres.library.get_pointer_to_function(
                cres.fndesc.llvm_cfunc_wrapper_name
            )
            self.dispatcher = dispatcher  # keeps the compiled code alive

        def __wrapper_address__(self) -> int:
            return self._address

        def signature(self):
            return self._sig

        def __call__(self, *args):
            return self.dispatcher(*args)

    return FirstClass


FirstClass = _first_class() if JIT else None


@functools.cache
def generated(module: types.ModuleType) -> Generated:
    """The generated part of a model module, as the kernels take it (one per module, so that
    its numba type is worked out once: :func:`_register_typeof`)."""
    wrap = FirstClass if module._LOADCALC_JIT else (lambda f: f)
    values = {name: wrap(getattr(module, name)) for name in GENERATED_FUNCTIONS}
    for name in Generated._fields[len(GENERATED_FUNCTIONS) : -1]:
        values[name] = getattr(module, name.upper())
    columns = ("FLEX_THETA", "FLEX_ETA", "FLEX_NQ", "FLEX_PRM", "FLEX_NPART")
    flex = np.array([getattr(module, c) for c in columns], dtype=np.int64).reshape(5, -1)
    return Generated(**values, flex=np.ascontiguousarray(flex.T))


def bind(g: Generated, jit: bool) -> types.SimpleNamespace:
    """Every kernel function by name, ``g`` bound where it is the first parameter, and the
    generated functions of ``g``."""
    out: dict[str, object] = {}
    for module in _modules(jit):
        for name, func in vars(module).items():
            if name.startswith("__") or not callable(func) or isinstance(func, type):
                continue
            if getattr(func, "__module__", None) != module.__name__:
                continue  # imported into the module, bound where it is defined
            out[name] = functools.partial(func, g) if _takes_model(func) else func
    for name in GENERATED_FUNCTIONS:
        out[name] = getattr(g, name)
    return types.SimpleNamespace(**out)
