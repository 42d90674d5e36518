"""Per-row tolerances of the compare gate, from a YAML file of row patterns.

The file is one mapping, pattern → tolerance, read in its order::

    "joint.*.resultant max": 3%     # the pin design loads, held tighter
    "soil.*": 10%
    "stop.*.deflection *": skip     # not gated

A pattern is an fnmatch-style glob (``*``, ``?``, ``[...]``, case-sensitive) matched against the
whole row key: ``<channel> <kind>`` in ``extremes.csv`` and ``peaks.csv``, ``<channel> DEL m=<m>``
in ``fatigue.csv``. **The first pattern that matches a row sets its tolerance**; a row no pattern
matches takes the default (``--tolerance``). A tolerance is ``3%`` or a fraction ``0.03`` (a bare
``3`` is refused as ambiguous, as for ``--tolerance``), or ``skip``: the row is listed but not
gated, and its disappearance does not fail the gate either.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fnmatch import fnmatchcase
from pathlib import Path

from loadcalc.core.errors import ConfigError, Issue

SKIP = "skip"
DEFAULT = "--tolerance"  # the rule name of rows no pattern matches


@dataclass(frozen=True)
class Tolerances:
    """The default tolerance and the ordered (pattern, tolerance or None for skip) rules."""

    default: float
    rules: tuple[tuple[str, float | None], ...] = ()
    source: str = ""  # the file the rules came from, "" when none

    def lookup(self, key: str) -> tuple[float | None, str]:
        """(tolerance or None when skipped, the pattern that set it or DEFAULT) of a row key."""
        for pattern, tol in self.rules:
            if fnmatchcase(key, pattern):
                return tol, pattern
        return self.default, DEFAULT

    def unused(self, keys) -> list[str]:
        """The patterns that are the first match of none of ``keys`` (a typo, or shadowed by an
        earlier, wider pattern)."""
        used = {self.lookup(k)[1] for k in keys}
        return [p for p, _ in self.rules if p not in used]


@dataclass
class _Problems:
    file: str
    issues: list[Issue] = field(default_factory=list)

    def add(self, key: str, reason: str) -> None:
        self.issues.append(Issue(self.file, key, reason))


def _shown(value) -> str:
    """A YAML value as the file spells it, for a message."""
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return str(value).lower()
    return {dict: "a mapping", list: "a list"}.get(type(value), repr(value))


def load_tolerances(path: str | Path, default: float) -> Tolerances:
    """Read a tolerances file (YAML through loadcalc's strict loader); every problem is
    gathered into one ConfigError naming the file and the pattern."""
    from loadcalc.config.loader import read_yaml

    file = str(path)
    data = read_yaml(path)
    if not isinstance(data, dict):
        what = _shown(data)
        raise ConfigError(
            [
                Issue(
                    file,
                    "",
                    f"expected a mapping of row patterns to tolerances "
                    f"(e.g. 'joint.*.resultant max: 3%'), got {what}",
                )
            ]
        )
    problems = _Problems(file)
    rules: list[tuple[str, float | None]] = []
    for pattern, value in data.items():
        if not isinstance(pattern, str):
            problems.add(str(pattern), "a pattern must be text (quote it)")
            continue
        if not pattern.strip():
            problems.add(repr(pattern), "an empty pattern")
            continue
        if isinstance(value, str) and value.strip().lower() == SKIP:
            rules.append((pattern, None))
        elif isinstance(value, bool) or not isinstance(value, (str, int, float)):
            problems.add(
                pattern, f"expected a tolerance (3% or 0.03) or '{SKIP}', got {_shown(value)}"
            )
        else:
            try:
                rules.append((pattern, parse_tolerance(str(value), file=file, field=pattern)))
            except ConfigError as exc:
                problems.issues += exc.issues
    if problems.issues:
        raise ConfigError(problems.issues)
    return Tolerances(default, tuple(rules), file)


def parse_tolerance(text: str, *, file: str = "--tolerance", field: str | None = None) -> float:
    """'5%' → 0.05, '0.05' → 0.05; a bare number ≥ 1 ('5') is refused as ambiguous. Problems
    name ``file`` and ``field`` (default: the --tolerance option and the text)."""
    t = text.strip()
    where = t if field is None else field
    said = "" if field is None else f"'{t}': "
    try:
        value = float(t[:-1]) / 100.0 if t.endswith("%") else float(t)
    except ValueError:
        raise ConfigError(
            [Issue(file, where, f"{said}expected a number or a percentage")]
        ) from None
    if not math.isfinite(value) or value < 0:
        raise ConfigError([Issue(file, where, f"{said}must be a finite number ≥ 0")])
    if not t.endswith("%") and value >= 1.0:  # '5' could mean 5 % or 500 %
        raise ConfigError(
            [Issue(file, where, f"{said}ambiguous: write {t}% for a percentage, or a fraction < 1")]
        )
    return value
