"""``loadcalc schema KIND``: the JSON Schema (draft 2020-12) of an input file as written, for
editors and other tools (registered on the app by :mod:`loadcalc.cli`).

The schema is pydantic's of the file's model, so what it requires is what ``validate``
refuses: types, required and unknown keys, and the hard limits of the fields (``gt=0`` as
``exclusiveMinimum`` …). A run file names its machine, operator and soil files by path, so
its schema says paths there, not the inlined models of a resolved run. Checks across fields
(``length_min`` below ``length_max``, names that must exist, assembly) are beyond a schema:
``loadcalc validate`` makes them. The plausible ranges of :mod:`loadcalc.config.plausible` are
warnings, not limits: they are notes (``x-plausible`` and a sentence of the description),
never ``minimum``/``maximum``.
"""

from __future__ import annotations

import json
from enum import StrEnum
from typing import Annotated, Any

import typer
from pydantic import BaseModel, Field

from loadcalc.config.run import Run

DRAFT = "https://json-schema.org/draft/2020-12/schema"


class FileKind(StrEnum):
    machine = "machine"
    run = "run"
    operator = "operator"
    soil = "soil"
    sweep = "sweep"
    catalogue = "catalogue"


class RunFile(Run):
    """A run file: what to simulate and how. The machine, operator and soil are paths of
    their files, relative to the run file; the other fields are those of the resolved run."""

    machine: str = Field(description="the machine file: a path relative to this run file")
    operator: str = Field(description="the operator file: a path relative to this run file")
    soil: str | None = Field(
        default=None,
        description="the soil file of a dig cycle: a path relative to this run file",
    )


def _models() -> dict[FileKind, type[BaseModel]]:
    from loadcalc.config.catalogue import Catalogue
    from loadcalc.config.machine import Machine
    from loadcalc.config.operator import Operator
    from loadcalc.config.soil import Soil
    from loadcalc.config.sweep import Sweep

    return {
        FileKind.catalogue: Catalogue,
        FileKind.machine: Machine,
        FileKind.run: RunFile,
        FileKind.operator: Operator,
        FileKind.soil: Soil,
        FileKind.sweep: Sweep,
    }


def _ranges(kind: FileKind) -> tuple:
    from loadcalc.config import plausible

    return {FileKind.machine: plausible.MACHINE, FileKind.soil: plausible.SOIL}.get(kind, ())


def _walk(node: Any):
    """Every mapping of a schema, depth first."""
    if isinstance(node, dict):
        yield node
        for v in node.values():
            yield from _walk(v)
    elif isinstance(node, list):
        for v in node:
            yield from _walk(v)


def _target(schema: dict, node: dict) -> dict:
    """The object or array schema a field's schema stands for: through ``$ref`` and the
    non-null branch of an optional field's ``anyOf``."""
    while True:
        if "$ref" in node:
            node = schema["$defs"][node["$ref"].rsplit("/", 1)[-1]]
        elif "anyOf" in node:
            branches = [b for b in node["anyOf"] if b.get("type") != "null"]
            if len(branches) != 1:
                return node
            node = branches[0]
        else:
            return node


def _child(schema: dict, node: dict, key: str) -> dict:
    """The schema of ``key`` below ``node``; ``*`` is any name of a mapping or any item."""
    node = _target(schema, node)
    if key != "*":
        return node["properties"][key]
    if "patternProperties" in node:
        (value,) = node["patternProperties"].values()
        return value
    if isinstance(node.get("additionalProperties"), dict):
        return node["additionalProperties"]
    return node["items"]


def _note_plausible(schema: dict, ranges: tuple) -> None:
    """Each plausible range on its field (``x-plausible``, one entry per path; the shared
    schema of a barrel and a rod holds both) and in its description, and all at the root."""
    notes: dict[int, tuple[dict, list]] = {}
    for r in ranges:
        node = schema
        for key in r.pattern.split("."):
            node = _child(schema, node, key)
        entry = {"path": r.pattern, "low": r.low, "high": r.high, "unit": r.unit, "for": r.what}
        notes.setdefault(id(node), (node, []))[1].append(entry)
    for node, entries in notes.values():
        node["x-plausible"] = entries
        if len(entries) == 1:
            e = entries[0]
            text = f"plausible {e['low']:g}–{e['high']:g} {e['unit']} for {e['for']}"
        else:
            text = "plausible " + "; ".join(
                f"{e['low']:g}–{e['high']:g} {e['unit']} for {e['for']} ({e['path']})"
                for e in entries
            )
        text += " (outside: a warning; with --strict an error)"
        node["description"] = f"{node['description']}; {text}" if "description" in node else text
    if ranges:
        schema["x-plausible"] = [e for _, entries in notes.values() for e in entries]


def file_schema(kind: FileKind) -> dict:
    """The JSON Schema of a ``kind`` file as written."""
    schema = _models()[kind].model_json_schema()
    for node in _walk(schema):
        # a mapping keyed by names: a key that is not a name is refused by the validator too
        if "patternProperties" in node and "additionalProperties" not in node:
            node["additionalProperties"] = False
    _note_plausible(schema, _ranges(kind))
    about = (
        f"loadcalc {kind.value} file. SI units, given in brackets in each description "
        "(angles in degrees only in names ending _deg); every number finite and within "
        "±1e15. Checks across fields and files are made by `loadcalc validate`."
    )
    if _ranges(kind):
        about += (
            " x-plausible: the plausible ranges of loadcalc.config.plausible; a value outside "
            "one is a warning (an error with --strict), not invalid."
        )
    described = schema.get("description", "")
    return {
        "$schema": DRAFT,
        "title": f"loadcalc {kind.value} file",
        **{k: v for k, v in schema.items() if k != "title"},
        "description": f"{about}\n\n{described}".strip(),
    }


def schema(
    kind: Annotated[FileKind, typer.Argument(help="which input file", metavar="KIND")],
):
    """Print the JSON Schema (draft 2020-12) of a machine, run, operator, soil or sweep file:
    units and hard limits of every field, the plausible ranges as notes. For editors:
    `loadcalc schema machine > machine.schema.json` (docs/cli.md)."""
    typer.echo(json.dumps(file_schema(kind), indent=2, ensure_ascii=False))
