"""FEA hand-off: a part's free-body load cases from extreme rows, as APDL, Abaqus, Nastran and CSV
text.

Role: the load cases FEA reads.
May import: store, pipeline, loads, statics, simulation, analysis, numeric, mechanics, config,
physics, core.
"""
