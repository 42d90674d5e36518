"""Machine-readable results of the compare gate, for CI systems: JUnit XML and JSON.

JUnit (the testsuites/testsuite/testcase/failure/skipped structure Jenkins, GitLab and GitHub's
test-report actions read): one ``<testsuite>`` per compared file, one ``<testcase>`` per row,
named by its key (``joint.J12.resultant max``). A row that grew beyond its tolerance, or a
baseline row missing from the current results, is a ``<failure>`` whose message gives the
baseline, the current value, the change and the tolerance, with units; a row the tolerances
file skips is ``<skipped>``; a row only the current results have passes, with a note in its
``<system-out>``. The counts (tests, failures, errors, skipped) of every suite and of the root
are those of the children.

JSON: every row with file, key, unit, baseline, current, relative change, tolerance applied,
the rule that set it and status; values in the row's unit, ``relative`` and ``tolerance`` as
fractions (0.05 = 5 %), null where there is no value (a missing or new row, a skipped row's
tolerance).
"""

from __future__ import annotations

import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

from loadcalc import __version__
from loadcalc.core.atomic import atomic_text
from loadcalc.gate.compare import FAILING, Change
from loadcalc.gate.tolerances import DEFAULT

SCHEMA = "loadcalc-compare/1"


def _num(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else value


def _with_unit(value: float, unit: str) -> str:
    return f"{value:.6g} {unit}".rstrip() if math.isfinite(value) else "none"


def _tolerance_text(c: Change) -> str:
    if c.tolerance is None:
        return f"not gated: '{c.rule}' skips it"
    source = "" if c.rule == DEFAULT else f" from '{c.rule}'"
    return f"tolerance {c.tolerance:.1%}{source}"


WORDS = {
    "grew": "grew",
    "shrank": "shrank",
    "same": "within tolerance",
    "skipped": "skipped",
    "moved": "moved (a motion, not a load: passes)",
}


def _message(c: Change) -> str:
    """One line on a row: what happened, the two values with units, the change, the tolerance."""
    base, cur = _with_unit(c.baseline, c.unit), _with_unit(c.current, c.unit)
    if not math.isfinite(c.current):
        what = "skipped" if c.status == "skipped" else "missing from the current results"
        return f"{what}: baseline {base} ({_tolerance_text(c)})"
    if not math.isfinite(c.baseline):
        what = "skipped" if c.status == "skipped" else "new row, not in the baseline: passes"
        return f"{what}: current {cur} ({_tolerance_text(c)})"
    change = f"{c.current - c.baseline:+.6g} {c.unit}".rstrip()
    return (
        f"{WORDS[c.status]}: baseline {base}, current {cur}, change {change} "
        f"({c.relative:+.1%}; {_tolerance_text(c)})"
    )


def junit_xml(changes: list[Change], baseline: Path, current: Path, tolerances: str = "") -> str:
    """The JUnit XML of a comparison: one testsuite per file, one testcase per row."""
    root = ET.Element("testsuites", name="loadcalc compare")
    files = list(dict.fromkeys(c.file for c in changes))
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    for name in files:
        rows = [c for c in changes if c.file == name]
        counts = {
            "tests": len(rows),
            "failures": sum(c.status in FAILING for c in rows),
            "errors": 0,
            "skipped": sum(c.status == "skipped" for c in rows),
        }
        suite = ET.SubElement(
            root, "testsuite", name=name, time="0", **{k: str(v) for k, v in counts.items()}
        )
        props = ET.SubElement(suite, "properties")
        for key, value in (
            ("baseline", str(baseline / name)),
            ("current", str(current / name)),
            ("tolerances", tolerances or "(none: --tolerance for every row)"),
            ("loadcalc", __version__),
        ):
            ET.SubElement(props, "property", name=key, value=value)
        classname = f"loadcalc.compare.{Path(name).stem}"
        for c in rows:
            case = ET.SubElement(suite, "testcase", name=c.key, classname=classname, time="0")
            message = f"{c.key}: {_message(c)}"
            if c.status in FAILING:
                kind = "load grew" if c.status == "grew" else "row missing"
                failure = ET.SubElement(case, "failure", message=message, type=kind)
                failure.text = message
            elif c.status == "skipped":
                ET.SubElement(case, "skipped", message=message)
            else:
                ET.SubElement(case, "system-out").text = message
        for k, v in counts.items():
            totals[k] += v
    for k, v in totals.items():
        root.set(k, str(v))
    root.set("time", "0")
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def json_text(
    changes: list[Change],
    baseline: Path,
    current: Path,
    default: float,
    tolerances: str = "",
    robustness: dict | None = None,
) -> str:
    """The JSON document of a comparison: the verdict, counts and every row; with the current
    results' robustness verdict (an envelope's robustness.json), its flagged peaks too."""
    statuses = ("grew", "missing", "shrank", "same", "new", "skipped", "moved")
    doc = {
        "schema": SCHEMA,
        "loadcalc": __version__,
        "baseline": str(baseline),
        "current": str(current),
        "default_tolerance": default,
        "tolerances_file": tolerances or None,
        "passed": not any(c.status in FAILING for c in changes),
        "robustness": robustness,
        "counts": {s: sum(c.status == s for c in changes) for s in statuses},
        "rows": [
            {
                "file": c.file,
                "key": c.key,
                "unit": c.unit,
                "baseline": _num(c.baseline),
                "current": _num(c.current),
                "change": _num(c.current - c.baseline),
                "relative": _num(c.relative),
                "tolerance": c.tolerance,
                "rule": c.rule,
                "status": c.status,
                "fails": c.status in FAILING,
            }
            for c in changes
        ],
    }
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"


def write_junit(path: Path, *args, **kwargs) -> None:
    """Write :func:`junit_xml` to ``path`` atomically."""
    atomic_text(path, junit_xml(*args, **kwargs))


def write_json(path: Path, *args, **kwargs) -> None:
    """Write :func:`json_text` to ``path`` atomically."""
    atomic_text(path, json_text(*args, **kwargs))
