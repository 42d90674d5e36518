"""Hand-written kernels compiled inside every generated model module.

Each is an ordinary module written against the generated names of
:mod:`loadcalc.numeric.kernels.generated`; :func:`loadcalc.numeric.codegen.module_source`
splices them after sympy's functions, in this order, so that numba compiles and caches one
module per topology. ``SOURCES`` lists them; each may use the ones before it.

Role: the compiled right-hand side, integrator and sample loops.
May import: numeric, physics, core (and the generated names).
"""

SOURCES = (
    "linkage",
    "circuit",
    "loads",
    "water",
    "servo",
    "dig",
    "seabed",
    "swing",
    "case",
    "bdf",
)
