"""Error types that carry one-line, user-facing messages (file, field, reason)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Issue:
    """One problem found in an input file."""

    file: str
    field: str
    reason: str

    def __str__(self) -> str:
        where = f"{self.file}: {self.field}" if self.field else self.file
        return f"{where}: {self.reason}"


class LoadcalcError(Exception):
    """Base class of errors reported to the user without a traceback (exit code 2)."""


class ConfigError(LoadcalcError):
    """One or more problems in input files; ``issues`` holds them all."""

    def __init__(self, issues: list[Issue]):
        self.issues = list(issues)
        super().__init__("\n".join(str(i) for i in self.issues))


class AssemblyError(LoadcalcError):
    """The loop-closure equations have no solution reachable from the given start."""
