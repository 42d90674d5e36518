"""What governs each peak, end to end: every shipped run's peak rows name a phase and a
mechanism of the documented vocabulary; the Table 1 cycle's largest J10 load is a relief stall
against the roll-back stop in settle, not soil; peaks.csv, results.h5 /peaks, the console
table, the report and the FEA load cases carry them."""

from __future__ import annotations

import io
import re

import h5py
import numpy as np
import pandas as pd
import pytest
import yaml
from rich.console import Console

from loadcalc.config.loader import load_run
from loadcalc.export.formats import WRITERS
from loadcalc.export.free_bodies import part_cases
from loadcalc.loads.mechanism import NO_SOIL_PHASE
from loadcalc.pipeline.case import run_case
from loadcalc.report.writer import write_report
from loadcalc.simulation.dig import PHASE_NAMES
from loadcalc.store.read import read_table
from loadcalc.store.run_store import write_run
from tests.conftest import ROOT

RUNS = sorted((ROOT / "configs" / "runs").glob("*.yaml"))
TABLE1 = ROOT / "configs" / "runs" / "dig_table1.yaml"
_done: dict[str, tuple] = {}


def _result(path):
    """(run, CaseResult) of a shipped run, simulated once per session."""
    if path.name not in _done:
        run = load_run(path).run
        _done[path.name] = (run, run_case(run))
    return _done[path.name]


def _known(part: str, machine) -> bool:
    """Is ``part`` a label of the vocabulary of docs/results.md for this machine?"""
    cyl, stops = set(machine.cylinders), set(machine.stops)
    funcs = set(machine.hydraulics.functions)
    w = part.split(" ")
    fixed = ("soil loading", "payload transfer", "static hold", "motion", "seabed cutting")
    if part in (*fixed, "swing relief", "swing make-up"):
        return True
    if w[0] == "relief":
        return len(w) == 4 and w[1] in cyl and w[2] in ("piston", "rod") and w[3] == "port"
    if w[:2] == ["pump", "relief"]:
        return len(w) == 3 and w[2] in cyl
    if w[0] == "stop":
        return len(w) == 2 and w[1] in stops
    if w[:2] == ["end", "stop"]:
        return len(w) == 4 and w[2] in cyl and w[3] in ("retracted", "extended")
    if w[0] == "cushion":
        return len(w) == 3 and w[1] in cyl and w[2] in ("retracted", "extended")
    if w[:2] == ["valve", "reversal"]:
        return len(w) == 3 and w[2] in funcs
    if w[:2] == ["prescribed", "load"]:  # a load of the run's loads: section
        return len(w) == 3 and w[2].isidentifier()
    if w[0] == "hydrodynamic":  # a hydrodynamic member of the machine
        return len(w) == 2 and w[1] in machine.hydrodynamics
    return False


@pytest.mark.parametrize("path", RUNS, ids=[p.stem for p in RUNS])
def test_every_peak_row_of_a_shipped_run_names_phase_and_mechanism(path):
    run, res = _result(path)
    peaks, labels = res.peaks, res.labels
    assert len(peaks.mechanism) == len(peaks.phase) == len(peaks.channel) > 0
    for r, sample in enumerate(peaks.sample):
        mechanism, phase = peaks.mechanism[r], peaks.phase[r]
        assert mechanism and mechanism == labels.mechanism[sample]
        assert phase == labels.phase[sample]
        parts = mechanism.split(" + ")
        assert all(_known(p, run.machine) for p in parts), mechanism
        assert len(set(parts)) == len(parts)
        if "static hold" in parts or "motion" in parts:
            assert len(parts) == 1, mechanism  # the fallbacks stand alone
        if run.soil is None:
            assert phase == NO_SOIL_PHASE
        else:
            code = int(res.histories.soil.values["phase"][sample])
            assert phase == PHASE_NAMES[code] and phase != "approach"
        if "soil loading" in parts:
            assert phase in ("crowding", "filling")


def test_table1_j10_peak_is_a_relief_stall_on_the_rollback_stop_not_soil():
    """The largest J10 load of the Table 1 cycle comes in settle with the tilt held at the
    pump relief against the roll-back stop: both are named, the soil is not. The peak comes
    30 ms after the lever is back at zero: the valve closed on the piston chamber at relief,
    whose trapped pressure rings at 97–99 % of it, still read as the stall (≥ 90 %)."""
    run, res = _result(TABLE1)
    p, machine = res.peaks, run.machine
    r = list(zip(p.channel, p.kind, strict=True)).index(("joint.J10.resultant", "max"))
    parts = p.mechanism[r].split(" + ")
    rollback = [n for n, s in machine.stops.items() if s.closes == "increasing"]
    assert p.phase[r] == "settle"
    assert "pump relief tilt" in parts, parts
    assert f"stop {rollback[0]}" in parts and "soil loading" not in parts
    k = p.sample[r]  # the state agrees: the block is loaded, the tilt chamber at relief
    assert res.channels.column(f"stop.{rollback[0]}.force")[k] > 0.0
    side = "pressure_rod" if machine.tool.tilt_rollback == "retract" else "pressure_piston"
    held = res.channels.column(f"cylinder.tilt.{side}")[k]
    assert held >= 0.98 * machine.hydraulics.pump.relief_pressure


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """The Table 1 cycle written as `loadcalc run` writes it."""
    run, res = _result(TABLE1)
    out = tmp_path_factory.mktemp("table1")
    config = yaml.safe_dump(load_run(TABLE1).resolved, sort_keys=False)
    write_run(out, res, config)
    return out, res


def test_peaks_csv_and_hdf5_hold_phase_and_mechanism_as_text(written):
    out, res = written
    csv = pd.read_csv(out / "peaks.csv")
    head = ["channel", "kind", "time [s]", "value", "unit", "phase", "mechanism"]
    assert list(csv.columns[:7]) == head
    assert csv["phase"].tolist() == list(res.peaks.phase)
    assert csv["mechanism"].tolist() == list(res.peaks.mechanism)
    with h5py.File(out / "results.h5", "r") as f:
        table = f["peaks"]
        for field in ("phase", "mechanism"):
            assert h5py.check_string_dtype(table.dtype[field]).encoding == "utf-8"
        rec = table[()]
    assert [m.decode("utf-8") for m in rec["mechanism"]] == list(res.peaks.mechanism)
    assert [m.decode("utf-8") for m in rec["phase"]] == list(res.peaks.phase)
    rows = read_table(out)  # the reader hands them back as str, and not as channels
    assert rows.mechanism == res.peaks.mechanism and rows.phase == res.peaks.phase
    assert all(type(m) is str for m in rows.mechanism + rows.phase)
    assert rows.names == res.peaks.names
    np.testing.assert_array_equal(rows.concurrent, res.peaks.concurrent)


def test_the_console_peak_table_shows_phase_and_mechanism(written, monkeypatch):
    import loadcalc.cli.commands as cli

    _, res = written
    sink = io.StringIO()
    monkeypatch.setattr(cli, "out", Console(file=sink, width=250, color_system=None))
    cli._print_peaks(res, top=12)
    lines = sink.getvalue().splitlines()
    assert "phase" in lines[2] and "mechanism" in lines[2]
    # the largest pin load's row (J10 with the earlier geometry, the Y-link pins J4/J7 now)
    pins = [k for k, c in enumerate(res.peaks.channel) if c.startswith("joint.")]
    r = max(pins, key=lambda k: abs(res.peaks.value[k]))
    shown = [line for line in lines if line.startswith(f"│ {res.peaks.channel[r]} ")]
    cells = [c.strip() for c in shown[0].split("│")[1:-1]]
    assert cells[-2:] == [res.peaks.phase[r], res.peaks.mechanism[r]]


def test_the_report_groups_the_governing_rows_by_mechanism(written, tmp_path):
    out, res = written
    md = tmp_path / "report.md"
    write_report(out, md, {})
    sections = [  # each section up to the next heading
        s.split("\n#")[0] for s in md.read_text().split("### Governed by: ")[1:]
    ]
    assert sections
    heads = [s.splitlines()[0] for s in sections]
    assert len(set(heads)) == len(heads)  # one section per mechanism
    for head, body in zip(heads, sections, strict=True):
        for line in body.splitlines():
            if line.startswith(("| joint.", "| cylinder.")):
                cells = line.split("|")[1:3]  # Markdown-escaped text: \_ is _
                channel, kind = (re.sub(r"\\(.)", r"\1", c.strip()) for c in cells)
                r = [(c, k) for c, k in zip(res.peaks.channel, res.peaks.kind, strict=True)]
                assert res.peaks.mechanism[r.index((channel, kind))] == head
    pins = [k for k, c in enumerate(res.peaks.channel) if c.startswith("joint.")]
    r = max(pins, key=lambda k: abs(res.peaks.value[k]))
    assert res.peaks.mechanism[r] in heads  # the largest pin load is among them
    summary = md.read_text().split("| mechanism | rows |")[1].split("\n\n")[0]
    counts = {
        cells[0]: int(cells[1])
        for line in summary.splitlines()[2:]
        if (cells := [c.strip() for c in line.split("|")[1:-1]])
    }  # every row of the peak table counted once, under its own mechanism
    assert counts == {m: res.peaks.mechanism.count(m) for m in set(res.peaks.mechanism)}


def test_fea_load_cases_name_their_mechanism(written, tmp_path):
    """Every exported case is titled by the extremes it governs, its phase and its mechanism,
    in each format (Nastran's comments wrapped to 80 columns, read joined)."""
    out, _ = written
    cases = part_cases(read_table(out), "bucket")
    assert cases and all(lc.mechanism for lc in cases)
    for lc in cases:
        assert f"({lc.phase}: {lc.mechanism})" in lc.title
    for fmt in ("ansys", "abaqus", "nastran", "nastran-deck"):
        text = WRITERS[fmt]("bucket", cases)
        if fmt.startswith("nastran"):
            text = " ".join(line[2:] for line in text.splitlines() if line.startswith("$ "))
        for lc in cases:
            assert lc.title in text, (fmt, lc.title)
    path = tmp_path / "bucket.csv"
    path.write_text(WRITERS["csv"]("bucket", cases))
    csv = pd.read_csv(path)
    for k, lc in enumerate(cases, 1):
        rows = csv[csv["load_case"] == k]
        assert set(rows["mechanism"]) == {lc.mechanism} and set(rows["phase"]) == {lc.phase}
        assert set(rows["title"]) == {lc.title}
