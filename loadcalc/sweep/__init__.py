"""Many cases: a sweep file expanded into cases, run on a local pool or Dask, each reduced as it
finishes; load-case catalogues; sensitivity studies.

Role: running and reducing many cases.
May import: gate, export, store, pipeline, loads, statics, simulation, analysis, numeric,
mechanics, config, physics, core.
"""
