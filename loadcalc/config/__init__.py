"""Input files: schemas (pydantic), the YAML loader and cross-reference checks."""
