"""The CI gate: two result sets compared row by row with per-row tolerances, its verdict as JUnit
XML and JSON.

Role: whether a change moved the design loads.
May import: store, pipeline, loads, statics, simulation, analysis, numeric, mechanics, config,
physics, core.
"""
