"""Input files: schemas (pydantic, SI units per field), the YAML loader and cross-reference
checks.

Role: reading and checking what the user wrote (below the CLI, the one stage that reads input
files).
May import: core.
"""
