"""The report writer: a run's or a sweep's results as Markdown or HTML with PNG figures.

Content (:mod:`loadcalc.report.data`): a header naming the machines, the run or sweep
file, the inputs hash, the loadcalc versions, the dates and the case count; for a sweep the
governing load cases (extreme table) grouped by the mechanism that governs them, the failures,
the pin envelopes, the damage-equivalent loads, the time histories of the governing cases,
every extreme row and every case; for a run its phases and peaks, grouped the same way, its
time histories and every peak row. Figures go to ``<report>_files/`` beside the report.

Both formats come from templates (``templates/report.html.j2``, ``report.md.j2``) in which every
value is escaped: HTML by Jinja's autoescaping, Markdown by :func:`md_escape`.
"""

from __future__ import annotations

import os
import re
from functools import cache
from pathlib import Path
from urllib.parse import quote

from loadcalc.core.atomic import atomic_text, files_under, move_files, remove_empty_dirs
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.report.data import (
    UNCLASSIFIED,
    Block,
    Facts,
    Figure,
    Table,
    envelope_blocks,
    governing_cases,
    run_blocks,
    sweep_blocks,
)

__all__ = [
    "UNCLASSIFIED",
    "Block",
    "Facts",
    "Figure",
    "Table",
    "governing_cases",
    "md_escape",
    "render_html",
    "render_markdown",
    "write_report",
]

_MD_SPECIAL = re.compile(r"([\\`*_\[\]<>|~&])")


def md_escape(value: object) -> str:
    """Text for Markdown: every character that could start markup (emphasis ``*`` ``_``, a
    table cell's end ``|``, HTML ``<``, links, code, entities) backslash-escaped, line breaks
    as spaces (a value cannot end its cell, its row or its line)."""
    text = " ".join(str(value).splitlines())
    return _MD_SPECIAL.sub(r"\\\1", text)


def _src(path: Path, base: Path):
    """A figure's address relative to the report, percent-encoded (spaces, parentheses)."""
    from markupsafe import Markup

    return Markup(quote(Path(os.path.relpath(path, base)).as_posix()))


@cache
def _environment(markdown: bool):
    import jinja2
    from markupsafe import Markup

    env = jinja2.Environment(
        loader=jinja2.PackageLoader("loadcalc.report", "templates"),
        autoescape=not markdown,
        finalize=(lambda v: v if isinstance(v, Markup) else md_escape(v)) if markdown else None,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
    )
    env.filters["src"] = _src
    return env


def _render(markdown: bool, blocks: list[Block], base: Path) -> str:
    name = "report.md.j2" if markdown else "report.html.j2"
    title = next((str(c) for k, c in blocks if k == "h1"), "loadcalc report")
    return _environment(markdown).get_template(name).render(blocks=blocks, base=base, title=title)


def render_markdown(blocks: list[Block], base: Path) -> str:
    """The report as Markdown; figures addressed relative to ``base`` (the report's folder)."""
    return _render(True, blocks, base)


def render_html(blocks: list[Block], base: Path) -> str:
    """The report as HTML; figures addressed relative to ``base`` (the report's folder)."""
    return _render(False, blocks, base)


def write_report(
    results: Path,
    output: Path,
    histories: dict[str, Path],
    top: int = 15,
    stall: Path | None = None,
) -> None:
    """Write the report (Markdown, or HTML if ``output`` ends in .html) and its figures.

    ``histories``: results.h5 of the governing cases of a sweep (loadcalc report finds or re-runs
    them); one whose inputs hash is not its case's is not plotted. ``stall``: a load-case
    catalogue's results, to set a sweep's pin envelopes against its relief stall."""
    results, output = Path(results), Path(output)
    stage = output.parent / f".{output.name}.next"
    _finish_or_clear(stage, output.parent)
    figures = stage / f"{output.stem}_files"
    if (results / "worst_cases.csv").exists():
        blocks = envelope_blocks(results, figures)
    elif (results / "extremes.h5").exists():
        blocks = sweep_blocks(results, figures, histories, top, stall)
    elif (results / "results.h5").exists():
        blocks = run_blocks(results, figures, top)
    else:
        raise ConfigError([Issue(str(results), "", "no extremes.h5 (sweep) or results.h5 (run)")])
    html = output.suffix.lower() in (".html", ".htm")
    stage.mkdir(parents=True, exist_ok=True)
    atomic_text(
        stage / output.name,
        render_html(blocks, stage) if html else render_markdown(blocks, stage),
    )
    # the figures first, the report last; the journal lets the next report finish a kill
    names = files_under(stage, (_JOURNAL,))
    names.sort(key=lambda n: n == output.name)
    atomic_text(stage / _JOURNAL, "\n".join(names) + "\n")
    _finish_or_clear(stage, output.parent)


_JOURNAL = ".commit"


def _finish_or_clear(stage: Path, dest: Path) -> None:
    """A report is made in a hidden folder beside it (``.<report>.next/``) and its files are
    renamed into place, figures first, once all are written: the previous report and its
    figures stay whole until then. A folder with its journal is moved into place (a previous
    report killed during its renames is finished); one without is deleted (it was killed
    while writing)."""
    if not stage.is_dir():
        return
    journal = stage / _JOURNAL
    if journal.is_file():
        names = [n for n in journal.read_text(encoding="utf-8").splitlines() if n]
        move_files(stage, dest, names)
        journal.unlink()
    for name in files_under(stage):
        (stage / name).unlink()
    remove_empty_dirs(stage)
