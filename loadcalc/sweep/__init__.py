"""Load-case sweeps: expansion of a sweep file into cases, execution in parallel."""
