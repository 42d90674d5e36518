"""The report: what it holds (read from result stores), its figures (matplotlib, returned) and the
Jinja2 templates it writes through.

Role: what a person reads and looks at.
May import: gate, export, store, pipeline, loads, statics, simulation, analysis, numeric,
mechanics, config, physics, core.
"""
