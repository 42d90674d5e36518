"""What goes into a report: its header (machines, inputs, versions, dates, cases), the tables
and figures of a run or a sweep, and the time histories of the governing cases.

A governing case's history is its full ``results.h5``: kept by the sweep (``histories: true``)
in ``cases/<case>/``, or re-run from the case's own resolved run (the attr ``config`` of
``cases/<case>.h5``: machine, operator and soil inlined, so neither the sweep file nor its
inputs need to exist) into ``governing/<case>/``. A history is used only when its inputs hash
(the attr ``inputs_sha256`` of results.h5, :func:`loadcalc.store.run_store.run_inputs_sha256` of
its resolved run) is the case's own: a history from an earlier sweep into the same folder, with
other inputs, is run again.

Rendering (Markdown, HTML) is :mod:`loadcalc.report.writer`.
"""

from __future__ import annotations

import csv
import datetime as dt
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import h5py
import numpy as np
import yaml

from loadcalc import __version__
from loadcalc.core.atomic import atomic_write
from loadcalc.core.errors import ConfigError, Issue
from loadcalc.loads.channels import channel_unit
from loadcalc.loads.stall_margin import stall_margins
from loadcalc.numeric.water_layout import WATER_COMPONENTS as WATER_PARTS
from loadcalc.report.plotting import (
    envelope_figure,
    history_figure,
    member_figure,
    seabed_figure,
    stall_set_figure,
    swing_figure,
    water_figure,
    workspace_peaks_figure,
)
from loadcalc.store.output_dir import read_marker
from loadcalc.store.read import (
    TableRows,
    pose_peaks,
    read_histories,
    read_table,
    stall_hulls,
)
from loadcalc.store.run_store import RESULTS, run_inputs_sha256
from loadcalc.store.sweep_store import read_manifest

GOVERNING = "governing"  # RESULTS/governing/<case>/results.h5: re-run governing cases
UNCLASSIFIED = "not classified"  # rows of files written before the mechanism columns


@dataclass(frozen=True)
class Table:
    header: tuple[str, ...]
    rows: list[tuple[str, ...]]
    caption: str = ""


@dataclass(frozen=True)
class Figure:
    path: Path
    alt: str  # what the figure shows, for a reader who cannot see it


@dataclass(frozen=True)
class Facts:
    """The report's header: (label, value) pairs."""

    items: list[tuple[str, str]]


Block = tuple[str, object]  # ("h1"|"h2"|"h3"|"p"|"facts"|"table"|"img", content)


def _scaled(value: float, unit: str) -> tuple[str, str]:
    if unit == "N":
        return f"{value / 1e3:.1f}", "kN"
    if unit == "N*m":
        return f"{value / 1e3:.1f}", "kN·m"
    if unit == "Pa":
        return f"{value / 1e6:.2f}", "MPa"
    return f"{value:.4g}", unit


# --- the inputs of each case and its history ------------------------------------------------


@dataclass(frozen=True)
class Inputs:
    """What a results file was made from."""

    config: str  # the resolved run (YAML: machine, operator and soil inlined)
    sha256: str  # its inputs hash (loadcalc.store.run_store.run_inputs_sha256)
    machine: str  # the machine's name


def file_inputs(path: Path) -> Inputs | None:
    """The inputs of a results.h5 or a cases/<case>.h5: its attrs ``config``, ``inputs_sha256``
    (computed from the config for files written before the attr) and ``machine``. None: no such
    file, or one without its config."""
    try:
        with h5py.File(path, "r") as f:
            if "config" not in f.attrs:
                return None
            config = str(f.attrs["config"])
            sha = f.attrs.get("inputs_sha256")
            machine = f.attrs.get("machine")
    except OSError:
        return None
    sha = str(sha) if isinstance(sha, str) and sha else run_inputs_sha256(config)
    machine = machine if isinstance(machine, str) and machine else _machine_name(config)
    return Inputs(config, sha, machine)


def case_inputs(results: Path, case: str) -> Inputs:
    """The inputs of a finished sweep case (its cases/<case>.h5)."""
    inputs = file_inputs(results / "cases" / f"{case}.h5")
    if inputs is None:
        raise ConfigError([Issue(str(results), f"cases/{case}.h5", "no config: rerun the sweep")])
    return inputs


def current_history(results: Path, case: str) -> Path | None:
    """The case's results.h5 made from the case's own inputs (the same inputs hash): kept by
    the sweep, or re-run earlier into governing/; None when there is none (or only one of
    other inputs)."""
    want = case_inputs(results, case).sha256
    for path in (results / "cases" / case / RESULTS, results / GOVERNING / case / RESULTS):
        found = file_inputs(path)
        if found is not None and found.sha256 == want:
            return path
    return None


# --- tables ---------------------------------------------------------------------------------


def governing_cases(results: Path, limit: int = 3) -> list[str]:
    """The cases governing most extreme rows of a sweep (most first)."""
    table = read_table(results)
    counts = Counter(
        c for c, ch in zip(table.case, table.channel, strict=True) if ch.startswith("joint.")
    )
    return [c for c, _ in counts.most_common(limit)]


def _instant(t: TableRows, i: int, static: bool) -> tuple[str, ...]:
    """Row i's instant: its time [s], or for a static case the state's index and its pose (every
    cylinder's length)."""
    if not static:
        return (f"{t.time[i]:.3f}",)
    col = {n: k for k, n in enumerate(t.names)}
    lengths = [
        (n.split(".")[1], t.concurrent[i, k])
        for n, k in col.items()
        if n.startswith("cylinder.") and n.endswith(".length")
    ]
    return (f"{int(t.time[i])}", ", ".join(f"{c} {v:.4f}" for c, v in lengths))


def _row_cells(t: TableRows, i: int, static: bool) -> tuple[str, ...]:
    """Row i of an extreme table as a report shows it: channel, kind, value and unit scaled,
    case, its instant (time, or state and pose), phase."""
    value, unit = _scaled(t.value[i], channel_unit(t.channel[i]))
    return (t.channel[i], t.kind[i], value, unit, t.case[i], *_instant(t, i, static), t.phase[i])


def _instant_header(static: bool) -> tuple[str, ...]:
    return ("state", "pose: cylinder lengths [m]") if static else ("time [s]",)


def _by_mechanism(t: TableRows, top: int, static: bool = False) -> list[Block]:
    """The largest ``top`` pin and cylinder rows (each as a share of the largest row of its
    unit), one table per mechanism (the group of the largest row first), after a summary of
    every row's mechanism; ``static``: rows of static load cases (their state and pose)."""
    units = [channel_unit(c) for c in t.channel]
    largest: dict[str, float] = {}
    for v, u in zip(t.value, units, strict=True):
        largest[u] = max(largest.get(u, 0.0), abs(v))
    share = [abs(v) / (largest[u] or 1.0) for v, u in zip(t.value, units, strict=True)]
    order = [
        i
        for i in np.argsort(-np.array(share), kind="stable")
        if t.channel[i].startswith(("joint.", "cylinder."))
    ]
    groups: dict[str, list[int]] = {}
    for i in order[:top]:
        groups.setdefault(t.mechanism[i] or UNCLASSIFIED, []).append(i)
    header = ("channel", "kind", "value", "unit", "case", *_instant_header(static), "phase")
    blocks: list[Block] = [("table", _mechanism_summary(t))]
    for mechanism, rows in groups.items():
        cells = [_row_cells(t, i, static) for i in rows]
        caption = f"The largest pin and cylinder rows governed by {mechanism}"
        blocks += [("h3", f"Governed by: {mechanism}"), ("table", Table(header, cells, caption))]
    return blocks


def _mechanism_summary(t: TableRows) -> Table:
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
        pin = (
            ("–", "–", "–")
            if i is None
            else (f"{t.channel[i]} {t.kind[i]}", _scaled(t.value[i], "N")[0], t.case[i])
        )
        phases = ", ".join(sorted({t.phase[j] for j in rows[m]} - {""}))
        cells.append((m, str(len(rows[m])), *pin, phases))
    header = ("mechanism", "rows", "largest pin force", "kN", "case", "phases")
    return Table(header, cells, "Every row's governing mechanism, largest pin force first")


def _every_row(t: TableRows, source: str, static: bool = False) -> Table:
    """One line per row of the extreme (or peak) table, in its order."""
    header = (
        "channel",
        "kind",
        "value",
        "unit",
        "case",
        *_instant_header(static),
        "phase",
        "mechanism",
    )
    cells = [
        (*_row_cells(t, i, static), t.mechanism[i] or UNCLASSIFIED) for i in range(len(t.channel))
    ]
    return Table(header, cells, f"Every row of {source} ({len(cells)} rows), in its order")


def _csv(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _save(fig, path: Path) -> None:
    import matplotlib.pyplot as plt

    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=100, format="png"))
    plt.close(fig)


def _text(value) -> str:
    """An HDF5 string (bytes in fixed-length fields and older files) as str."""
    return value.decode("utf-8") if isinstance(value, bytes) else str(value)


def _utc(timestamp: float) -> str:
    return dt.datetime.fromtimestamp(timestamp, dt.UTC).isoformat(timespec="seconds")


def _now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def _machine_name(config: str) -> str:
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    doc = yaml.load(config, Loader=loader)  # noqa: S506 - a safe loader
    machine = doc.get("machine") if isinstance(doc, dict) else None
    return str(machine.get("name", "unnamed")) if isinstance(machine, dict) else "unnamed"


def _machines(machines: dict[str, str]) -> str:
    """'name (n cases); …' of case → machine name, most cases first."""
    counts = Counter(machines.values())
    return "; ".join(f"{m} ({n} case{'s' * (n != 1)})" for m, n in counts.most_common())


def _machine_title(machines: dict[str, str]) -> str:
    names = sorted(set(machines.values()))
    return ", ".join(names) if len(names) <= 3 else f"{len(names)} machines"


# --- a sweep --------------------------------------------------------------------------------


def sweep_blocks(
    results: Path, figures: Path, histories: dict[str, Path], top: int, stall: Path | None = None
) -> list[Block]:
    """Report blocks of a sweep directory (or of a load-case catalogue's results, which have
    no histories and no fatigue); with ``stall``, a catalogue's results, the pins against its
    relief-stall envelope (:func:`stall_blocks`)."""
    table = read_table(results)
    manifest = read_manifest(results) or {}
    catalogue = manifest.get("kind") == "loadcases"
    checked = stall_rows(table, stall) if stall is not None else None  # before any figure
    cases = _csv(results / "cases.csv")
    failed = [c for c in cases if c["status"] == "failed"]
    inputs = {c["case"]: case_inputs(results, c["case"]) for c in cases if c["status"] == "done"}
    machines = {c: i.machine for c, i in inputs.items()}
    name = manifest.get("sweep", results.name)
    sweep_file = Path(manifest["sweep_file"]).name if manifest.get("sweep_file") else ""
    with h5py.File(results / "extremes.h5", "r") as f:
        attrs = {
            k: _text(f.attrs[k])
            for k in ("inputs_sha256", "loadcalc_version", "created_utc")
            if k in f.attrs
        }
        joints = tuple(_text(j) for j in f["envelope"].attrs["joints"])
        env = f["envelope"][()]
    version = attrs.get("loadcalc_version") or (read_marker(results) or {}).get("version", "")
    written = attrs.get("created_utc") or _utc((results / "extremes.h5").stat().st_mtime)
    source = "catalogue" if catalogue else "sweep"
    facts = Facts(
        [
            ("Machine" if len(set(machines.values())) == 1 else "Machines", _machines(machines)),
            (f"{source.capitalize()} file", sweep_file or "not recorded"),
            (
                f"Inputs hash (SHA-256 of the {source} file and every file it names)",
                attrs.get("inputs_sha256") or manifest.get("inputs") or "not recorded",
            ),
            ("Cases", f"{len(cases)} ({len(cases) - len(failed)} done, {len(failed)} failed)"),
            ("loadcalc", f"{__version__} (this report); {version or 'unknown'} (the {source})"),
            ("Results written (UTC)", written),
            ("Report written (UTC)", _now()),
            ("Results folder", results.resolve().name),
        ]
    )
    blocks: list[Block] = [
        (
            "h1",
            f"loadcalc report: {'load cases' if catalogue else 'sweep'} {name}, "
            f"{_machine_title(machines)}",
        ),
        ("facts", facts),
        ("h2", "Governing load cases (largest extremes) by mechanism"),
        (
            "p",
            "Each row is a balanced load case: extremes.csv holds every channel at that "
            "instant (all pin forces, the body accelerations and the applied loads), and the "
            "phase and mechanism governing it (docs/results.md).",
        ),
        *_by_mechanism(table, top, catalogue),
    ]
    if catalogue:
        blocks += _catalogue_blocks(results, figures)
    if failed:
        rows = [(c["case"], c["parameters"], c["error"]) for c in failed]
        header = ("case", "parameters", "error")
        blocks += [("h2", "Failed cases"), ("table", Table(header, rows, "Cases that failed"))]
    _save(envelope_figure(joints, env), figures / "envelopes.png")
    alt = (
        f"Polar plots of the pin-force envelopes of {len(joints)} pins ({', '.join(joints)})"
        f" in their body frames: for each 10° direction sector the largest force in kN over "
        f"all {len(cases) - len(failed)} finished cases. The largest sector force is "
        f"{env.max() / 1e3:.1f} kN at {joints[int(np.argmax(env.max(axis=1)))]}; the numbers "
        "are in envelope.csv."
    )
    blocks += [
        ("h2", "Pin-force envelopes (body frames, all cases)"),
        ("img", Figure(figures / "envelopes.png", alt)),
    ]
    if stall is not None:
        blocks += stall_blocks(table, stall, figures, checked)
    if catalogue:
        every = _every_row(table, "extremes.csv", static=True)
        blocks += [("h2", "Every extreme row"), ("table", every)]
        return blocks
    blocks += _fatigue_blocks(results, top)
    blocks += _history_blocks(results, table, histories, figures, inputs)
    blocks += [("h2", "Every extreme row"), ("table", _every_row(table, "extremes.csv"))]
    blocks += [("h2", "Cases"), ("table", _case_table(cases, machines, inputs))]
    return blocks


def _fatigue_blocks(results: Path, top: int) -> list[Block]:
    """The ``top`` largest damage-equivalent forces of a sweep (fatigue.csv), weighted."""
    fat = _csv(results / "fatigue.csv")
    fat.sort(key=lambda r: -float(r["DEL (weighted)"]))
    rows = []
    for r in [r for r in fat if r["unit"] == "N"][:top]:
        rows.append(
            (
                r["channel"],
                r["m"],
                _scaled(float(r["DEL (weighted)"]), "N")[0],
                _scaled(float(r["DEL (worst case)"]), "N")[0],
                r["case"],
            )
        )
    header = ("channel", "m", "DEL", "worst case DEL", "worst case")
    caption = f"The {len(rows)} largest damage-equivalent forces [kN]"
    return [
        ("h2", "Damage-equivalent loads [kN] (weighted over the sweep)"),
        ("table", Table(header, rows, caption)),
    ]


def _case_table(cases: list[dict], machines: dict, inputs: dict) -> Table:
    """Every case of a sweep: its machine, weight, parameters, status, time and inputs hash."""
    return Table(
        ("case", "machine", "weight", "parameters", "status", "wall [s]", "inputs SHA-256"),
        [
            (
                c["case"],
                machines.get(c["case"], "–"),
                c["weight"],
                c["parameters"],
                c["status"],
                c["wall [s]"],
                inputs[c["case"]].sha256[:12] if c["case"] in inputs else "–",
            )
            for c in cases
        ],
        f"Every case of the sweep ({len(cases)}); inputs SHA-256: the first 12 digits of the "
        "hash of the case's resolved run",
    )


def _catalogue_blocks(results: Path, figures: Path) -> list[Block]:
    """The catalogue's cases: kind, standard, design factor, headline result; for each case
    over many poses, where in the workspace each pin is loaded most (a figure)."""
    rows = []
    for r in _csv(results / "loadcases.csv"):
        value = float(r["result"])
        shown = (
            "–"
            if value != value
            else (_scaled(value, r["unit"])[0] + " " + _scaled(value, r["unit"])[1])
        )
        rows.append((r["case"], r["kind"], r["standard"], r["design factor"], shown, r["note"]))
    header = ("case", "kind", "standard", "design factor", "result", "what sets it")
    caption = (
        "Every load case of the catalogue; results before the design factor, which "
        "multiplies every load of its case (self-weight included) in the tables"
    )
    blocks: list[Block] = [("h2", "Load cases"), ("table", Table(header, rows, caption))]

    for r in _csv(results / "loadcases.csv"):
        done = (results / "cases" / f"{r['case']}.h5").is_file()
        found = pose_peaks(results, r["case"]) if done else None
        if found is None:
            continue
        cylinders, lengths, joints, peaks = (
            found.cylinders,
            found.lengths,
            found.joints,
            found.peaks,
        )
        png = figures / f"workspace_{r['case']}.png"
        _save(workspace_peaks_figure(cylinders, lengths, joints, peaks, r["case"]), png)
        k = int(np.argmax(peaks.max(axis=0)))
        alt = (
            f"Case {r['case']}: for each of {len(joints)} pins, its largest force in kN at "
            f"each of {len(lengths)} poses, coloured over the {cylinders[0]} and "
            f"{cylinders[1]} lengths, the pose of its largest ringed; the largest of all is "
            f"{peaks[:, k].max() / 1e3:.0f} kN at {joints[k]}."
        )
        blocks += [("h3", f"Where in the workspace: {r['case']}"), ("img", Figure(png, alt))]
    return blocks


class StallRows(NamedTuple):
    """The extreme rows' pin forces against a catalogue's relief-stall sets."""

    joints: tuple[str, ...]
    forces: np.ndarray  # (n_row, n_joint, 2) [N], each joint's 'on' body frame
    hulls: list  # each joint's stall set (loadcalc.loads.stall_margin.force_hull)
    cases: object  # the stall cases of the catalogue
    margins: object  # loadcalc.loads.stall_margin.stall_margins


def stall_rows(table: TableRows, stall: Path) -> StallRows:
    """The extreme rows' pin forces against the relief-stall sets of the catalogue results
    ``stall`` (loadcalc.loads.stall_margin); ConfigError naming ``--stall`` when they do not
    fit."""
    stall_joints, hulls, cases = stall_hulls(stall)
    col = {n: i for i, n in enumerate(table.names)}
    joints = tuple(
        n.split(".")[1] for n in table.names if n.startswith("joint.") and n.endswith(".fx_local")
    )
    pick = [[col[f"joint.{j}.fx_local"], col[f"joint.{j}.fy_local"]] for j in joints]
    forces = np.stack([table.concurrent[:, p] for p in pick], axis=1)
    where = zip(table.channel, table.kind, table.case, strict=True)
    rows = tuple(f"{c} {k} ({case})" for c, k, case in where)
    try:
        margins = stall_margins(joints, forces, rows, stall_joints, hulls)
    except ValueError as exc:
        raise ConfigError([Issue(str(stall), "--stall", str(exc))]) from None
    ordered = [hulls[stall_joints.index(j)] for j in joints]
    return StallRows(joints, forces, ordered, cases, margins)


def stall_blocks(table: TableRows, stall: Path, figures: Path, found=None) -> list[Block]:
    """Per pin: whether the extreme rows' pin forces lie inside the relief-stall set of the
    catalogue results ``stall`` (``found``: :func:`stall_rows`, computed if not given), and by
    what margin; a figure of each pin's set and forces."""
    found = found or stall_rows(table, stall)
    joints, forces, hulls, margins = found.joints, found.forces, found.hulls, found.margins
    cases = found.cases

    def pct(x: float) -> str:
        return f"{100 * x:.1f}" if np.isfinite(x) else "a direction no stall state loads"

    rows = [
        (
            m.joint,
            f"{m.sweep_max / 1e3:.1f}",
            f"{m.stall_max / 1e3:.1f}",
            f"{m.ratio:.3f}" if np.isfinite(m.ratio) else "∞",
            pct(m.margin),
            m.row,
            pct(m.resultant_margin),
            "yes" if m.inside else "no",
        )
        for m in margins
    ]
    outside = [m.joint for m in margins if not m.inside]
    verdict = (
        "Every pin's forces here lie inside its relief-stall set: the stall cases cover them."
        if not outside
        else f"Outside the relief-stall set: {', '.join(outside)}; those pins need the load "
        "cases here beside the stall cases."
    )
    header = (
        "pin",
        "largest here [kN]",
        "largest in stall [kN]",
        "load ratio",
        "margin [%]",
        "set by the row",
        "resultant margin [%]",
        "inside",
    )
    caption = (
        "Per pin: load ratio r = the smallest scale of the stall set (the convex hull of the "
        "pin's relief-stall forces and zero, joint's body frame) that holds the pin's force of "
        "every extreme row here; margin 1 − r; resultant margin 1 − largest here / largest in "
        "stall; "
        f"stall cases {', '.join(cases)} of {stall.resolve().name}"
    )
    text = (
        f"The pin forces here against the relief-stall set of {stall.resolve().name} "
        f"({', '.join(cases)}). {verdict}"
    )

    png = figures / "stall_sets.png"
    ratios, setting = [m.ratio for m in margins], [m.index for m in margins]
    _save(stall_set_figure(joints, hulls, forces, ratios, setting), png)
    worst = max(margins, key=lambda m: m.ratio)
    alt = (
        f"Per pin ({', '.join(joints)}), in its body frame in kN: the relief-stall set as a "
        f"filled polygon and the force of each of the {len(table.channel)} extreme rows here as "
        "dots, "
        f"the row that sets the load ratio ringed. The largest ratio is {worst.ratio:.3f} at "
        f"{worst.joint}; the numbers are in the table above."
    )
    return [
        ("h2", "Against the relief-stall envelope"),
        ("p", text),
        ("table", Table(header, rows, caption)),
        ("img", Figure(png, alt)),
    ]


# --- a run ----------------------------------------------------------------------------------


def _robustness_blocks(folder: Path) -> list[Block]:
    """A run made with ``--tolerances`` (its ``robustness/`` folder, docs/robustness.md): the
    verdict and every governing peak beyond its nominal by more than the margin, with its
    driver and the mechanism at its worst; nothing for a run without."""
    import json

    try:
        verdict = json.loads((folder / "robustness.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    margin = float(verdict["margin"])
    rows = [
        (
            f"{f['channel']} {f['kind']}",
            *(_scaled(float(f[k]), f["unit"])[0] for k in ("nominal", "worst")),
            _scaled(float(f["nominal"]), f["unit"])[1],
            f"{float(f['excess']):+.1%}",
            ", ".join(d["path"] for d in f["drivers"]) or "no parameter significant",
            f["mechanism"],
        )
        for f in verdict["flagged"]
    ]
    text = (
        f"Over the bands of {verdict.get('tolerances', 'the tolerance file')} "
        f"({verdict['runs']} runs), "
        + (
            f"no governing peak exceeds its nominal by more than {margin:.0%}."
            if not rows
            else f"{len(rows)} of {verdict['governing_peaks']} governing peaks exceed their "
            f"nominal by more than {margin:.0%}: they are not robust design loads; the worst "
            "cases are in robustness/ (worst_cases.csv, stages/worst)."
        )
    )
    blocks: list[Block] = [("h2", "Robustness over the tolerance bands"), ("p", text)]
    if rows:
        header = ("peak", "nominal", "worst", "unit", "excess", "driven by", "mechanism")
        blocks.append(("table", Table(header, rows, "Governing peaks that are not robust")))
    return blocks


def envelope_blocks(results: Path, figures: Path) -> list[Block]:
    """The report of ``loadcalc envelope``'s results (docs/robustness.md): its inputs and
    verdict, the bands, per governing peak its nominal and worst value with the excess, the
    flag, the drivers and the mechanism at the worst point, and the figures (worst against
    nominal per pin; the convergence of the search)."""
    import json

    from loadcalc.report.plotting import convergence_figure, envelope_bars_figure

    verdict = json.loads((results / "robustness.json").read_text(encoding="utf-8"))
    with (results / "worst_cases.csv").open(encoding="utf-8", newline="") as fh:
        rows = list(csv.DictReader(fh))
    with (results / "evaluations.csv").open(encoding="utf-8", newline="") as fh:
        runs = list(csv.DictReader(fh))
    margin = float(verdict["margin"])
    flagged = verdict["flagged"]
    facts = Facts(
        [
            ("Run file", str(verdict.get("run_file", ""))),
            ("Tolerance file", str(verdict.get("tolerances", ""))),
            (
                "Runs",
                f"{verdict['runs']} ({verdict.get('samples')} hypercube samples, "
                f"seed {verdict.get('seed')}, then the compass search)",
            ),
            ("Margin", f"{margin:.0%}"),
            (
                "Verdict",
                "robust: no governing peak beyond its nominal by more than the margin"
                if not flagged
                else f"{len(flagged)} governing peaks beyond the margin",
            ),
            ("Report written (UTC)", _now()),
        ]
    )
    bands = Table(
        ("field", "kind", "nominal", "low", "high", "source"),
        [
            (
                b["path"],
                b["kind"],
                f"{b['nominal']:.6g}",
                f"{b['low']:.6g}",
                f"{b['high']:.6g}",
                b["source"],
            )
            for b in verdict["bands"]
        ],
        "The tolerance bands searched",
    )
    table = Table(
        (
            "peak",
            "nominal",
            "worst",
            "unit",
            "excess",
            "flag",
            "driven by",
            "mechanism at the worst",
        ),
        [
            (
                f"{r['channel']} {r['kind']}",
                *(_scaled(float(r[k]), r["unit"])[0] for k in ("nominal", "value")),
                _scaled(float(r["nominal"]), r["unit"])[1],
                f"{float(r['excess']):+.1%}",
                "beyond the margin" if int(r["flagged"]) else "",
                r["drivers"] or "no parameter significant",
                r["mechanism"],
            )
            for r in rows
        ],
        f"Worst case of each governing peak over the bands (flagged beyond +{margin:.0%})",
    )
    pins = [r for r in rows if r["channel"].startswith("joint.") and r["kind"] == "max"]
    names = [r["channel"].removeprefix("joint.").removesuffix(".resultant") for r in pins]
    bars = figures / "envelope.png"
    _save(
        envelope_bars_figure(
            names,
            [float(r["nominal"]) for r in pins],
            [float(r["value"]) for r in pins],
            [float(r["excess"]) for r in pins],
            margin,
        ),
        bars,
    )
    curves = figures / "convergence.png"
    labels, running, excess = [], [], []
    for r in rows:
        col = f"{r['channel']} {r['kind']} [{r['unit']}]"
        sign = 1.0 if r["kind"] == "max" else -1.0
        values = np.array([float(x[col]) if x[col] else np.nan for x in runs])
        best = sign * np.fmax.accumulate(np.nan_to_num(sign * values, nan=-np.inf))
        nominal = float(r["nominal"])
        labels.append(f"{r['channel']} {r['kind']}")
        running.append(sign * (best - nominal) / max(abs(nominal), 1e-300))
        excess.append(float(r["excess"]))
    _save(convergence_figure(labels, running, excess, margin), curves)
    return [
        ("h1", f"loadcalc robustness report: {results.resolve().name}"),
        ("facts", facts),
        ("h2", "Worst cases over the tolerance bands"),
        ("table", table),
        (
            "img",
            Figure(
                bars,
                "Per pin, the nominal and the worst-case resultant in kN, red where "
                "the worst exceeds the nominal by more than the margin.",
            ),
        ),
        (
            "img",
            Figure(
                curves,
                "Per governing peak, the worst value found so far against the "
                "number of runs, in per cent beyond its nominal: flat at the end where "
                "the search has converged.",
            ),
        ),
        ("h2", "Bands"),
        ("table", bands),
    ]


def run_blocks(results: Path, figures: Path, top: int) -> list[Block]:
    """Report blocks of a run directory."""
    table = read_table(results)
    inputs = file_inputs(results / RESULTS)
    if inputs is None:
        raise ConfigError([Issue(str(results / RESULTS), "", "no config: run it again")])
    with h5py.File(results / RESULTS, "r") as f:
        attrs = {k: _text(f.attrs[k]) for k in ("loadcalc_version", "created_utc") if k in f.attrs}
        transitions = f["soil/transitions"][()] if "soil" in f else None
    machine = inputs.machine
    facts = Facts(
        [
            ("Machine", machine),
            ("Run file", "not recorded (results.h5 holds the resolved run, not its file name)"),
            ("Inputs hash (SHA-256 of the resolved run)", inputs.sha256),
            ("Cases", "1 (a single run)"),
            (
                "loadcalc",
                f"{__version__} (this report); {attrs.get('loadcalc_version', 'unknown')} "
                "(the run)",
            ),
            ("Results written (UTC)", attrs.get("created_utc", "not recorded")),
            ("Report written (UTC)", _now()),
            ("Results folder", results.resolve().name),
        ]
    )
    blocks: list[Block] = [
        ("h1", f"loadcalc report: run {results.resolve().name}, {machine}"),
        ("facts", facts),
    ]
    if transitions is not None:
        rows = [
            (_text(r["from_phase"]), _text(r["to_phase"]), f"{r['time']:.3f}", _text(r["reason"]))
            for r in transitions
        ]
        header = ("from", "to", "time [s]", "ended by")
        blocks += [
            ("h2", "Dig phases"),
            ("table", Table(header, rows, "The dig cycle's phase changes")),
        ]
    blocks += [("h2", "Peak loads by mechanism"), *_by_mechanism(table, top)]
    histories = {"run": results / RESULTS}
    blocks += _history_blocks(results, table, histories, figures, {"run": inputs})
    blocks += _member_blocks(results / RESULTS, figures)
    blocks += _water_blocks(results / RESULTS, figures)
    blocks += _seabed_blocks(results / RESULTS, figures)
    blocks += _swing_blocks(results / RESULTS, figures)
    blocks += _robustness_blocks(results / "robustness")
    blocks += [("h2", "Every peak row"), ("table", _every_row(table, "peaks.csv"))]
    return blocks


def _member_blocks(path: Path, figures: Path) -> list[Block]:
    """A run's flexible members (results.h5 ``/members``): the moment and deflection across
    the chord at each member point over time, and a table of each point's extremes; nothing
    for a rigid machine."""
    with h5py.File(path, "r") as f:
        if "members" not in f:
            return []
        t = f["time"][()]
        members = {
            body: {
                p: np.column_stack([g[p]["moment"][()], g[p]["deflection"][()][:, 1]])
                for p in g
                if isinstance(g[p], h5py.Group)
            }
            for body, g in f["members"].items()
        }
    png = figures / "members.png"
    _save(member_figure(t, members, title="flexible members"), png)
    rows = [
        (
            body,
            point,
            f"{v[:, 0].max() / 1e3:.1f}",
            f"{v[:, 0].min() / 1e3:.1f}",
            f"{np.abs(v[:, 1]).max() * 1e3:.2f}",
        )
        for body, points in members.items()
        for point, v in points.items()
    ]
    header = ("member", "point", "moment max [kN·m]", "moment min [kN·m]", "|deflection| max [mm]")
    names = ", ".join(members)
    alt = (
        f"Bending moment in kN·m and deflection across the chord in mm over time at every point "
        f"of the flexible members ({names})."
    )
    return [
        ("h2", "Flexible members"),
        ("table", Table(header, rows, "Section moment and deflection at each member point")),
        ("img", Figure(png, alt)),
    ]


def _water_blocks(path: Path, figures: Path) -> list[Block]:
    """A run in water (results.h5 ``/water``): each hydrodynamic member's drag, inertia and
    buoyancy over time, and a table of their peaks; nothing for a dry run."""
    with h5py.File(path, "r") as f:
        if "water" not in f:
            return []
        t = f["time"][()]
        level, density = f["water"].attrs["level"], f["water"].attrs["density"]
        members = {m: {p: g[p][()] for p in g} for m, g in f["water"].items()}
    png = figures / "water.png"
    _save(water_figure(t, members, title="water loads"), png)
    rows = [
        (
            member,
            *(f"{np.hypot(v[p][:, 0], v[p][:, 1]).max() / 1e3:.1f}" for p in WATER_PARTS),
            f"{np.abs(v['total'][:, 2]).max() / 1e3:.1f}",
        )
        for member, v in members.items()
    ]
    header = ("member", *(f"{p} max [kN]" for p in WATER_PARTS), "|moment| max [kN·m]")
    alt = (
        f"Drag, inertia (added mass) and buoyancy force magnitudes in kN and the moment of "
        f"their sum about each member's end A in kN·m over time ({', '.join(members)})."
    )
    caption = f"Water loads per member (level {level:g} m, density {density:g} kg/m³)"
    return [
        ("h2", "Water loads"),
        ("table", Table(header, rows, caption)),
        ("img", Figure(png, alt)),
    ]


def _seabed_blocks(path: Path, figures: Path) -> list[Block]:
    """A run with a seabed (results.h5 ``/seabed``): the cut's forces, depth and volume over
    time and a table of its extremes; nothing without one."""
    with h5py.File(path, "r") as f:
        if "seabed" not in f:
            return []
        t = f["time"][()]
        cut = {k: f["seabed"][k][()] for k in f["seabed"]}
    png = figures / "seabed.png"
    _save(seabed_figure(t, cut, title="seabed cut"), png)
    rows = [
        (
            f"{cut['f_h'].max() / 1e3:.1f}",
            f"{cut['f_v'].min() / 1e3:.1f} … {cut['f_v'].max() / 1e3:.1f}",
            f"{cut['cut_depth'].max():.3f}",
            f"{cut['cut_volume'][-1]:.3f}",
            f"{cut['payload_mass'][-1]:.0f}",
        )
    ]
    header = (
        "F_h max [kN]",
        "F_v [kN]",
        "cut depth max [m]",
        "volume cut [m³]",
        "in the bucket [kg]",
    )
    alt = (
        "The seabed cut's horizontal and vertical forces in kN, its depth in m and the volume "
        "cut in m³ over time."
    )
    return [
        ("h2", "Seabed cut"),
        ("table", Table(header, rows, "The cut (docs/cutting.md)")),
        ("img", Figure(png, alt)),
    ]


def _swing_blocks(path: Path, figures: Path) -> list[Block]:
    """A run that swings (results.h5 ``/swing``): the edge across the plane, the slew, the
    motor's lines and torque over time; a table per chain section of its largest load across
    the plane and the pins that share it; nothing for a run whose swing is braked."""
    with h5py.File(path, "r") as f:
        if "swing" not in f:
            return []
        t = f["time"][()]
        g = f["swing"]
        swing = {k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)}
        sections = {j: (d[()], list(d.attrs["pins"])) for j, d in g["lateral"].items()}
    png = figures / "swing.png"
    _save(swing_figure(t, swing, title="swing"), png)
    rows = [
        (
            joint,
            ", ".join(str(p) for p in pins),
            f"{np.abs(v[:, 0]).max() / 1e3:.1f}",
            f"{np.abs(v[:, 1]).max() / 1e3:.0f}",
            f"{np.abs(v[:, 2]).max() / 1e3:.0f}",
        )
        for joint, (v, pins) in sections.items()
    ]
    header = (
        "section",
        "pins sharing it",
        "|F_s| max [kN]",
        "|M_x| max [kN·m]",
        "|M_y| max [kN·m]",
    )
    largest = np.abs(swing["tool_lateral"]).max() * 1e3
    alt = (
        f"The cutting edge across the working plane in mm (largest {largest:.1f} mm) and the "
        "slew angle in mrad; the swing motor's line pressures in MPa and its torque "
        "in MN·m, over time."
    )
    caption = (
        "Loads across the working plane through each section of the boom–stick–bucket chain "
        "(docs/swing.md eq S9; how they divide among the pins is not determined by a planar model)"
    )
    return [
        ("h2", "Swing"),
        ("table", Table(header, rows, caption)),
        ("img", Figure(png, alt)),
    ]


# --- time histories of the governing cases --------------------------------------------------


def _source(results: Path, path: Path) -> str:
    """Where a history came from, with its path relative to the results folder."""
    try:
        rel = path.resolve().relative_to(results.resolve()).as_posix()
    except ValueError:
        rel = path.name
    if rel.startswith(f"{GOVERNING}/"):
        return f"re-run from the case's resolved run ({rel})"
    if rel.startswith("cases/"):
        return f"kept by the sweep ({rel})"
    return rel


def _disagreements(t: TableRows, case: str, pins: dict[str, np.ndarray]) -> list[str]:
    """The case's pin-resultant extreme rows its history does not reproduce."""
    out = []
    for i in range(len(t.channel)):
        parts = t.channel[i].split(".")
        if t.case[i] != case or len(parts) != 3 or parts[0] != "joint" or parts[2] != "resultant":
            continue
        force = pins.get(parts[1])
        if force is None:
            out.append(f"{t.channel[i]} {t.kind[i]} (no such pin in the history)")
            continue
        got = float(force.max() if t.kind[i] == "max" else force.min())
        if not np.isclose(got, t.value[i], rtol=1e-9, atol=1e-6):
            out.append(
                f"{t.channel[i]} {t.kind[i]}: {got / 1e3:.1f} kN, not {t.value[i] / 1e3:.1f} kN"
            )
    return out


def _history_blocks(
    results: Path,
    t: TableRows,
    histories: dict[str, Path],
    figures: Path,
    inputs: dict[str, Inputs],
) -> list[Block]:
    """A time-history figure per governing case whose history exists and was made from the
    case's own inputs (a history of other inputs is not shown)."""
    blocks: list[Block] = []
    for case, path in histories.items():
        if not path.exists():
            continue
        case_in = inputs[case] if case in inputs else case_inputs(results, case)
        want, machine = case_in.sha256, case_in.machine
        found = file_inputs(path)
        blocks.append(("h2", f"Time histories: {case}"))
        if found is None or found.sha256 != want:
            why = "was made from other inputs than the case's (its inputs hash differs)"
            blocks.append(("p", f"Not shown: the history {_source(results, path)} {why}."))
            continue
        data = read_histories(path)
        png = figures / f"history_{case}.png"
        title = f"case {case}: {machine}, inputs {want[:12]}"
        _save(history_figure(data, title=title), png)
        rows = [i for i, c in enumerate(t.case) if c == case]
        pins = [i for i in rows if t.channel[i].endswith(".resultant")]
        largest = ""
        if pins:
            r = max(pins, key=lambda i: abs(t.value[i]))
            largest = (
                f"{t.channel[r]} {t.kind[r]} {t.value[r] / 1e3:.1f} kN at {t.time[r]:.3f} s"
                f" ({t.phase[r] or '–'})"
            )
        text = f"Case {case} ({machine}) governs {len(rows)} of {len(t.channel)} rows."
        if largest:
            text += f" Its largest pin force: {largest}."
        text += f" History: {_source(results, path)}; inputs SHA-256 {want}."
        blocks.append(("p", text))
        wrong = _disagreements(t, case, data.pins)
        if wrong:
            blocks.append(("p", f"Warning: the history does not reproduce {'; '.join(wrong)}."))
        panels = ["chamber pressures in MPa"]
        if data.soil is not None:
            panels.append("soil loads at the cutting edge in kN")
        panels.append(f"pin-force resultants in kN ({', '.join(data.pins)})")
        if data.soil is not None:
            panels.append("forward speed and payload, with the dig phases shaded")
        alt = f"Time histories of case {case} ({machine}) over {data.t[-1]:.2f} s: "
        alt += ", ".join(panels) + "."
        if largest:
            alt += f" The largest pin force is {largest}."
        blocks.append(("img", Figure(png, alt)))
    return blocks
