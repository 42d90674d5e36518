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


def _version(value: bool) -> None:
    if value:
        from loadcalc import __version__

        out.print(f"loadcalc {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="print the version and exit"
    ),
) -> None:
    """loadcalc: peak structural design loads of loader and backhoe linkages."""


def status(message: str):
    """A spinner on stderr while a slow step runs, on a terminal only (elsewhere it would
    leave a blank line in the log)."""
    import contextlib

    return err.status(message) if err.is_terminal else contextlib.nullcontext()


def fail(message: str) -> None:
    """Print each line of ``message`` on stderr and exit with code 2."""
    for line in message.splitlines():
        err.print(line, markup=False, highlight=False, soft_wrap=True)
    raise typer.Exit(2)


def plausibility(issues, strict: bool) -> None:
    """Say every value outside its plausible range (loadcalc.config.plausible) on stderr, as
    a warning; with ``strict`` they are errors (exit 2)."""
    if strict and issues:
        fail("\n".join(f"{i} (--strict)" for i in issues))
    for issue in issues:
        err.print(f"warning: {issue}", markup=False, highlight=False, soft_wrap=True)
