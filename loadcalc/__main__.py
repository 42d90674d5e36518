"""``python -m loadcalc``: the command-line interface."""

from loadcalc.cli import app

app()
