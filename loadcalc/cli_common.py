"""What the command modules share: the typer app, the two consoles, the one-line failure."""

from __future__ import annotations

import typer
from rich.console import Console

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="loadcalc: peak structural design loads of loader and backhoe linkages.",
)
out = Console()
err = Console(stderr=True)


def fail(message: str) -> None:
    """Print each line of ``message`` on stderr and exit with code 2."""
    for line in message.splitlines():
        err.print(line, markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(2)
