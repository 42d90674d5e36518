"""Hand-written kernels, compiled once for every machine.

Ordinary modules compiled by numba once per version of their sources (loadcalc.core.jit) and
cached, for every machine: a kernel that needs the model of a topology takes its generated
part as its first argument ``g`` (loadcalc.numeric.kernel_args.Generated: the generated
functions as first-class functions, and the sizes), so a new topology compiles only its own
six generated functions. ``SOURCES`` lists the modules; each may use the ones before it.
:mod:`loadcalc.numeric.kernel_set` binds them to a model (and gives their plain-Python copies
for a model run without numba).

Role: the compiled right-hand side, integrator and sample loops.
May import: numeric, physics, core.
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
