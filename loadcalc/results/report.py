"""The report writer: a run's or a sweep's results as Markdown or HTML with PNG figures.

Content: what was run; for a sweep the cases (and failures), the governing load cases (extreme
table) grouped by the mechanism that governs them, the pin envelopes and the damage-equivalent
loads; for a run its phases and peaks, grouped the same way; the time histories of the
governing cases. Figures go to ``<report>_files/`` beside the report.
"""

from __future__ import annotations

import csv
import html
import os
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import h5py
import numpy as np

from loadcalc import __version__
from loadcalc.atomic import atomic_text, atomic_write
from loadcalc.errors import ConfigError, Issue
from loadcalc.plotting import envelope_figure, history_figure
from loadcalc.results.channels import channel_unit
from loadcalc.results.store_read import read_histories, read_table


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: list[tuple[str, ...]]


Block = tuple[str, object]  # ("h1"|"h2"|"h3"|"p"|"table"|"img", content)
UNCLASSIFIED = "not classified"  # rows of files written before the mechanism columns


def _scaled(value: float, unit: str) -> tuple[str, str]:
    if unit == "N":
        return f"{value / 1e3:.1f}", "kN"
    if unit == "N*m":
        return f"{value / 1e3:.1f}", "kN·m"
    if unit == "Pa":
        return f"{value / 1e6:.2f}", "MPa"
    return f"{value:.4g}", unit


def governing_cases(results: Path, limit: int = 3) -> list[str]:
    """The cases governing most extreme rows of a sweep (most first)."""
    table = read_table(results)
    counts = Counter(
        c for c, ch in zip(table.case, table.channel, strict=True) if ch.startswith("joint.")
    )
    return [c for c, _ in counts.most_common(limit)]


def _by_mechanism(results: Path, top: int) -> list[Block]:
    """The largest ``top`` pin and cylinder rows (each as a share of the largest row of its
    unit), one table per mechanism (the group of the largest row first), after a summary of
    every row's mechanism."""
    t = read_table(results)
    units = [channel_unit(c) for c in t.channel]
    largest: dict[str, float] = {}
    for v, u in zip(t.value, units, strict=True):
        largest[u] = max(largest.get(u, 0.0), abs(v))
    share = [abs(v) / (largest[u] or 1.0) for v, u in zip(t.value, units, strict=True)]
    order = [
        i for i in np.argsort(-np.array(share), kind="stable")
        if t.channel[i].startswith(("joint.", "cylinder."))
    ]  # fmt: skip
    groups: dict[str, list[int]] = {}
    for i in order[:top]:
        groups.setdefault(t.mechanism[i] or UNCLASSIFIED, []).append(i)
    header = ("channel", "kind", "value", "unit", "case", "time [s]", "phase")
    blocks: list[Block] = [("table", _mechanism_summary(t))]
    for mechanism, rows in groups.items():
        cells = []
        for i in rows:
            value, unit = _scaled(t.value[i], channel_unit(t.channel[i]))
            cells.append((t.channel[i], t.kind[i], value, unit, t.case[i], f"{t.time[i]:.3f}",
                          t.phase[i]))  # fmt: skip
        blocks += [("h3", f"Governed by: {mechanism}"), ("table", Table(header, cells))]
    return blocks


def _mechanism_summary(t) -> Table:
    """Per mechanism: how many rows it governs and its largest pin-force maximum (largest
    first)."""
    rows: dict[str, list[int]] = {}
    for i, m in enumerate(t.mechanism):
        rows.setdefault(m or UNCLASSIFIED, []).append(i)

    def largest(idx: list[int]) -> int | None:
        pins = [i for i in idx if t.channel[i].endswith(".resultant") and t.kind[i] == "max"]
        return max(pins, key=lambda i: abs(t.value[i])) if pins else None

    peak = {m: largest(idx) for m, idx in rows.items()}
    ordered = sorted(rows, key=lambda m: -abs(t.value[peak[m]]) if peak[m] is not None else 0.0)
    cells = []
    for m in ordered:
        i = peak[m]
        pin = ("–", "–", "–") if i is None else (
            f"{t.channel[i]} {t.kind[i]}", _scaled(t.value[i], "N")[0], t.case[i])  # fmt: skip
        phases = ", ".join(sorted({t.phase[j] for j in rows[m]} - {""}))
        cells.append((m, str(len(rows[m])), *pin, phases))
    header = ("mechanism", "rows", "largest pin force", "kN", "case", "phases")
    return Table(header, cells)


def _csv(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    plt.close(fig)


def sweep_blocks(results: Path, figures: Path, histories: dict[str, Path], top: int) -> list[Block]:
    """Report blocks of a sweep directory."""
    cases = _csv(results / "cases.csv")
    failed = [c for c in cases if c["status"] == "failed"]
    blocks: list[Block] = [
        ("h1", f"loadcalc report: sweep {results.name}"),
        ("p", f"loadcalc {__version__}; {len(cases)} cases, {len(failed)} failed."),
        ("h2", "Governing load cases (largest extremes) by mechanism"),
        ("p", "Each row is a balanced load case: extremes.csv holds every channel at that "
              "instant (all pin forces, the body accelerations and the applied loads), and the "
              "phase and mechanism governing it (docs/results.md)."),
        *_by_mechanism(results, top),
    ]  # fmt: skip
    if failed:
        rows = [(c["case"], c["parameters"], c["error"]) for c in failed]
        blocks += [("h2", "Failed cases"), ("table", Table(("case", "parameters", "error"), rows))]
    with h5py.File(results / "extremes.h5", "r") as f:
        joints = tuple(f["envelope"].attrs["joints"])
        env = f["envelope"][()]
    _save(envelope_figure(joints, env), figures / "envelopes.png")
    blocks += [("h2", "Pin-force envelopes (body frames, all cases)"),
               ("img", figures / "envelopes.png")]  # fmt: skip
    fat = _csv(results / "fatigue.csv")
    fat.sort(key=lambda r: -float(r["DEL (weighted)"]))
    rows = []
    for r in [r for r in fat if r["unit"] == "N"][:top]:
        rows.append((r["channel"], r["m"], _scaled(float(r["DEL (weighted)"]), "N")[0],
                     _scaled(float(r["DEL (worst case)"]), "N")[0], r["case"]))  # fmt: skip
    header = ("channel", "m", "DEL", "worst case DEL", "worst case")
    blocks += [("h2", "Damage-equivalent loads [kN] (weighted over the sweep)")]
    blocks += [("table", Table(header, rows))]
    blocks += _history_blocks(histories, figures)
    params = Table(("case", "weight", "parameters", "status", "wall [s]"),
                   [(c["case"], c["weight"], c["parameters"], c["status"], c["wall [s]"])
                    for c in cases])  # fmt: skip
    blocks += [("h2", "Cases"), ("table", params)]
    return blocks


def run_blocks(results: Path, figures: Path, top: int) -> list[Block]:
    """Report blocks of a run directory."""
    blocks: list[Block] = [("h1", f"loadcalc report: run {results.name}"),
                           ("p", f"loadcalc {__version__}.")]  # fmt: skip
    with h5py.File(results / "results.h5", "r") as f:
        if "soil" in f:
            tr = f["soil/transitions"][()]
            rows = [(r["from_phase"].decode(), r["to_phase"].decode(), f"{r['time']:.3f}",
                     r["reason"].decode()) for r in tr]  # fmt: skip
            blocks += [("h2", "Dig phases"),
                       ("table", Table(("from", "to", "time [s]", "ended by"), rows))]  # fmt: skip
    blocks += [("h2", "Peak loads by mechanism"), *_by_mechanism(results, top)]
    blocks += _history_blocks({"run": results / "results.h5"}, figures)
    return blocks


def _history_blocks(histories: dict[str, Path], figures: Path) -> list[Block]:
    blocks: list[Block] = []
    for case, path in histories.items():
        if not path.exists():
            continue
        png = figures / f"history_{case}.png"
        _save(history_figure(read_histories(path), title=f"case {case}"), png)
        blocks += [("h2", f"Time histories: {case}"), ("img", png)]
    return blocks


def render_markdown(blocks: list[Block], base: Path) -> str:
    out = []
    for kind, content in blocks:
        if kind == "h1":
            out.append(f"# {content}\n")
        elif kind == "h2":
            out.append(f"## {content}\n")
        elif kind == "h3":
            out.append(f"### {content}\n")
        elif kind == "p":
            out.append(f"{content}\n")
        elif kind == "img":
            out.append(f"![{Path(content).stem}]({os.path.relpath(content, base)})\n")
        else:
            t: Table = content
            out.append("| " + " | ".join(_md_cell(h) for h in t.header) + " |")
            out.append("|" + "---|" * len(t.header))
            out += ["| " + " | ".join(_md_cell(c) for c in r) + " |" for r in t.rows]
            out.append("")
    return "\n".join(out)


def _md_cell(text: str) -> str:
    """A table cell's text for Markdown: a '|' or a line break from an input string (a machine
    name, a case parameter) cannot end the cell or the row."""
    return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def render_html(blocks: list[Block], base: Path) -> str:
    out = ["<!doctype html><html><head><meta charset='utf-8'><title>loadcalc report</title>",
           "<style>body{font-family:sans-serif;max-width:1000px;margin:auto}"
           "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;"
           "font-size:13px}</style></head><body>"]  # fmt: skip
    for kind, content in blocks:
        if kind in ("h1", "h2", "h3"):
            out.append(f"<{kind}>{html.escape(str(content))}</{kind}>")
        elif kind == "p":
            out.append(f"<p>{html.escape(str(content))}</p>")
        elif kind == "img":
            out.append(f"<img src='{html.escape(os.path.relpath(content, base))}' width='900'>")
        else:
            t: Table = content
            out.append("<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in t.header))
            for r in t.rows:
                out.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>")
            out.append("</table>")
    out.append("</body></html>")
    return "\n".join(out)


def write_report(results: Path, output: Path, histories: dict[str, Path], top: int = 15) -> None:
    """Write the report (Markdown, or HTML if ``output`` ends in .html) and its figures."""
    figures = output.parent / f"{output.stem}_files"
    if not (results / "extremes.h5").exists() and not (results / "results.h5").exists():
        raise ConfigError([Issue(str(results), "", "no extremes.h5 (sweep) or results.h5 (run)")])
    if (results / "extremes.h5").exists():
        blocks = sweep_blocks(results, figures, histories, top)
    else:
        blocks = run_blocks(results, figures, top)
    render = render_html if output.suffix.lower() in (".html", ".htm") else render_markdown
    atomic_text(output, render(blocks, output.parent))
