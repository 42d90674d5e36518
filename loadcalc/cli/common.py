"""What the command modules share: the typer app, the two consoles, the verbosity set by the
global ``-q/--quiet`` and ``-v/--verbose`` options, and the one-line failure.

Verbosity is applied here, once, so every command obeys it without code of its own:

- ``out`` (stdout) prints a *result* (a ``str``: ``ok``, ``wrote …``, a summary line; a table
  given ``level="result"``) at every verbosity, and *info* (any other renderable, i.e. the
  tables, or text given ``level="info"``) unless quiet;
- ``err`` (stderr) carries errors and warnings at every verbosity; when quiet it reports
  itself as no terminal, so spinners and progress bars (which every command shows on a
  terminal only) stay off;
- :func:`detail` prints on stderr with ``-v`` only (files read, directories, timings), so
  stdout stays the same and can be redirected.
"""

from __future__ import annotations

import contextlib
import sys
import time
from typing import Any, Literal

import typer
from rich.console import Console
from typer.core import TyperGroup

try:  # typer >= 0.20 carries its own copy of click
    from typer._click import exceptions as _cx
except ImportError:  # pragma: no cover - older typer on click
    from click import exceptions as _cx

QUIET, NORMAL, VERBOSE = -1, 0, 1
Level = Literal["result", "info"]


class _Settings:
    verbosity = NORMAL


settings = _Settings()


def quiet() -> bool:
    return settings.verbosity <= QUIET


def verbose() -> bool:
    return settings.verbosity >= VERBOSE


class _Out(Console):
    """stdout: results always, info unless quiet (see the module docstring)."""

    def print(self, *objects: Any, level: Level | None = None, **kwargs: Any) -> None:
        if level is None:
            level = "result" if all(isinstance(o, str) for o in objects) else "info"
        if level == "info" and quiet():
            return
        super().print(*objects, **kwargs)


class _Err(Console):
    """stderr: never a terminal when quiet (no spinner, no progress bar)."""

    @property
    def is_terminal(self) -> bool:
        return False if quiet() else super().is_terminal


class _OneLineErrors(TyperGroup):
    """A usage error (a missing option, a value not among the choices, an unknown command) as
    one line on stderr, naming the command, with exit code 2, like every other bad input;
    typer's own rendering is a box of several lines."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            code = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except _cx.NoArgsIsHelpError as exc:
            exc.show()  # the help text
            sys.exit(exc.exit_code)
        except _cx.UsageError as exc:
            where = exc.ctx.command_path if exc.ctx is not None else "loadcalc"
            sys.stderr.write(f"{where}: {exc.format_message()} (see '{where} --help')\n")
            sys.exit(exc.exit_code)
        except _cx.ClickException as exc:
            exc.show()
            sys.exit(exc.exit_code)
        except typer.Abort:  # typer >= 0.20: its own Abort (its click copy has none)
            sys.stderr.write("aborted\n")
            sys.exit(1)
        sys.exit(code if isinstance(code, int) else 0)


app = typer.Typer(
    cls=_OneLineErrors,
    add_completion=True,
    no_args_is_help=True,
    help="loadcalc: peak structural design loads of loader and backhoe linkages.",
)
out = _Out()
err = _Err(stderr=True)


def detail(message: str) -> None:
    """One line of detail on stderr, with ``-v`` only."""
    if verbose():
        err.print(message, markup=False, highlight=False, soft_wrap=True, style="dim")


def _version(value: bool) -> None:
    if value:
        from loadcalc import __version__

        out.print(f"loadcalc {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(
    ctx: typer.Context,
    quiet_: bool = typer.Option(
        False, "-q", "--quiet", help="errors, warnings and the result line only: no tables"
    ),
    verbose_: bool = typer.Option(
        False, "-v", "--verbose", help="also files read, directories and timings (on stderr)"
    ),
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="print the version and exit"
    ),
) -> None:
    """loadcalc: peak structural design loads of loader and backhoe linkages."""
    settings.verbosity = NORMAL if quiet_ == verbose_ else QUIET if quiet_ else VERBOSE
    if quiet_ and verbose_:
        raise typer.BadParameter("give -q/--quiet or -v/--verbose, not both")
    if verbose_:
        from loadcalc import __version__
        from loadcalc.core.jit import JIT, cache_dir

        detail(f"loadcalc {__version__}, Python {sys.version.split()[0]}")
        detail(f"cache directory: {cache_dir()}")
        detail(f"compiled kernels: {'numba' if JIT else 'off (plain Python)'}")
        start = time.perf_counter()
        ctx.call_on_close(lambda: detail(f"{ctx.invoked_subcommand}: {_since(start)}"))


def _since(start: float) -> str:
    return f"{time.perf_counter() - start:.2f} s"


@contextlib.contextmanager
def status(message: str):
    """A spinner on stderr while a slow step runs, on a terminal only (elsewhere it would
    leave a blank line in the log); with ``-v`` the step's time afterwards."""
    start = time.perf_counter()
    with err.status(message) if err.is_terminal else contextlib.nullcontext():
        yield
    detail(f"{message}: {_since(start)}")


@contextlib.contextmanager
def model_status(topology):
    """:func:`status` for building a numeric model. It says first, on a terminal (in a log,
    with ``-v``), what the model's first use will cost: compiling the kernels (once per
    version of loadcalc) and deriving and compiling a topology (once per topology). With
    ``-v`` it says afterwards where the model came from."""
    from loadcalc.numeric.cache import compile_state

    state = compile_state(topology)
    say = err.print if err.is_terminal else detail  # a log keeps its one line per error
    if not state.kernels_cached:
        say(
            "compiling loadcalc's kernels (once per version of loadcalc, about 1.5 min on one "
            "core; every later run and machine reuses them)"
        )
    if not state.topology_cached:
        say("deriving and compiling the equations of this machine's topology (once, 5–15 s)")
    with status("loading equations of motion"):
        yield
    source = "from the cache" if state.topology_cached else "derived and compiled now"
    kernels = "from the cache" if state.kernels_cached else "compiled now"
    detail(f"equations of motion: {source}; kernels: {kernels}")


class Interrupts:
    """SIGINT and SIGTERM during a long command: the first is remembered and acted on at the
    next case boundary (``check()`` raises ``KeyboardInterrupt`` there), a second one at once.
    Raised wherever the signal lands, an interrupt can unwind through a library's C code (an
    HDF5 file being written: the process then dies of a segmentation fault at exit) or be
    dropped by Python (while a finaliser or weak-reference callback runs: "Exception ignored
    in ..."); at a case boundary neither happens, and the cases finished so far are kept."""

    def __init__(self) -> None:
        self.received: int | None = None

    def _handle(self, signum, frame) -> None:
        if self.received is not None:  # a second signal: the user will not wait
            raise KeyboardInterrupt
        self.received = signum

    def check(self) -> None:
        """Raise ``KeyboardInterrupt`` if a signal came since the guard was set."""
        if self.received is not None:
            raise KeyboardInterrupt


@contextlib.contextmanager
def interrupts():
    """Install :class:`Interrupts` for SIGINT and SIGTERM; the previous handlers come back
    after the block. A signal swallowed after the last case boundary lets the command finish:
    its results are complete by then."""
    import signal

    guard = Interrupts()
    previous = {sig: signal.signal(sig, guard._handle) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield guard
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def case_progress(label: str, last: bool = True):
    """A progress bar of cases on stderr, on a terminal only: ``label``, the bar, done/total,
    (with ``last``) the case that finished last, the time elapsed. Its task takes a ``last``
    field."""
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    columns = [TextColumn(label), BarColumn(), MofNCompleteColumn()]
    columns += [TextColumn("{task.fields[last]}")] if last else []
    return Progress(
        *columns, TimeElapsedColumn(), console=err, transient=True, disable=not err.is_terminal
    )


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
