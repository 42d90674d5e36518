"""Result files: a run's results.h5 and peaks.csv, a sweep's case files, manifest and tables,
sensitivity files, output directories, and reading them back (also as pandas DataFrames).

Role: everything loadcalc writes or reads as results (atomic writes).
May import: pipeline, loads, statics, simulation, analysis, numeric, mechanics, config, physics,
core.
"""
