"""Read YAML input files into validated config objects; the only module that opens config files.

Every problem is gathered and raised at once as :class:`loadcalc.core.errors.ConfigError`, each as
one line naming the file, the dotted field and the reason.
"""

from __future__ import annotations

import copy
import functools
import re
from dataclasses import dataclass, field
from difflib import get_close_matches
from pathlib import Path
from typing import Any, TypeVar, get_args

import yaml
from pydantic import BaseModel, ValidationError

from loadcalc.config.checks import check_machine, check_run
from loadcalc.config.machine import Machine, too_large
from loadcalc.config.operator import Operator
from loadcalc.config.run import Run
from loadcalc.config.soil import Soil
from loadcalc.config.strict import PLACED
from loadcalc.core.bounded import read_bounded
from loadcalc.core.errors import ConfigError, Issue

M = TypeVar("M", bound=BaseModel)
MAX_NODES = 1_000_000  # values in one parsed document, aliases counted each time they are used


class _Loader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml when available
    """The safe loader (no tag constructs anything but plain data), with duplicated keys an
    error and the YAML 1.2 float syntax (``2.0e9``, ``1e-3``) read as numbers, not text."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            try:
                duplicate = key in seen
            except TypeError:  # an unhashable key: the base class reports it
                break
            if duplicate:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicated key '{key}'", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)[eE][-+]?[0-9]+$"),
    list("-+0123456789."),
)


def _count(value: Any, budget: list[int]) -> None:
    """Walk the parsed document, aliases included, until MAX_NODES values (ValueError)."""
    budget[0] -= 1
    if budget[0] < 0:
        raise ValueError(f"the document expands to more than {MAX_NODES:,} values")
    if isinstance(value, dict):
        for k, v in value.items():
            _count(k, budget)
            _count(v, budget)
    elif isinstance(value, list):
        for v in value:
            _count(v, budget)


def parse_yaml(text: str) -> Any:
    """Parse YAML text with the loader above; raises yaml.YAMLError or ValueError (too big)."""
    data = yaml.load(text, Loader=_Loader)  # noqa: S506 - a safe loader
    _count(data, [MAX_NODES])
    return data


@functools.lru_cache(maxsize=64)
def _parse(text: str) -> Any:
    """Parsed YAML of a text; cached, so a sweep parses its shared files once per process
    (callers get a deep copy)."""
    return parse_yaml(text)


def _yaml_problem(exc: yaml.YAMLError) -> tuple[str, str]:
    """(where, what) of a YAML error: line and column, and the problem in a few words."""
    mark = getattr(exc, "problem_mark", None)
    where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
    problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
    return where, problem


def read_yaml(path: str | Path) -> Any:
    """Parse a YAML file, turning a missing or unreadable file, text that is not UTF-8, a
    syntax error, a duplicated key or an oversized document into a ConfigError; a device, a
    FIFO or a file over 1 MiB is refused before it is read (loadcalc.core.bounded)."""
    path = Path(path)
    raw = read_bounded(path)  # a regular file of at most 1 MiB, checked before it is read
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(
            [Issue(str(path), f"byte {exc.start}", "not UTF-8 text (a binary or mis-encoded file)")]
        ) from None
    if "\x00" in text:
        raise ConfigError([Issue(str(path), "", "not a text file (it contains NUL bytes)")])
    try:
        return copy.deepcopy(_parse(text))
    except yaml.YAMLError as exc:
        where, problem = _yaml_problem(exc)
        raise ConfigError([Issue(str(path), where, f"malformed YAML: {problem}")]) from None
    except (ValueError, RecursionError) as exc:
        raise ConfigError([Issue(str(path), "", f"too large: {exc} (YAML aliases?)")]) from None


def _dotted(loc: tuple[Any, ...]) -> str:
    parts: list[str] = []
    for item in loc:
        if isinstance(item, int):
            parts.append(f"[{item}]")
        else:
            parts.append(("." if parts else "") + str(item))
    return "".join(parts)


def _nested_models(annotation: Any) -> list[type[BaseModel]]:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in get_args(annotation) for m in _nested_models(arg)]


def _fields_at(model: type[BaseModel], loc: tuple[Any, ...]) -> list[str]:
    """The field names valid where ``loc`` points: those of the model (or models) reached by
    following ``loc`` from ``model``; a dict key or list index on the way leaves the models as
    they are."""
    current = [model]
    for part in loc:
        nested = [
            m
            for c in current
            if str(part) in c.model_fields
            for m in _nested_models(c.model_fields[str(part)].annotation)
        ]
        if nested:
            current = nested
    return sorted({name for m in current for name in m.model_fields})


def pydantic_issues(file: str, error: ValidationError, model=None) -> list[Issue]:
    """One Issue per pydantic error, with the dotted field path and a short reason; a misspelt
    key gets a close-match suggestion from the field names valid at its place."""
    issues = []
    for err in error.errors(include_url=False):
        loc = tuple(x for x in err["loc"] if not str(x).startswith("function-after"))
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == PLACED:  # one issue per field, at its own place
            for below, why in err["ctx"]["problems"]:
                issues.append(Issue(file, _dotted(loc + tuple(below)), why))
            continue
        if err["type"] == "extra_forbidden":
            known = _fields_at(model, loc[:-1]) if model is not None else []
            candidates = [k for k in known if k != str(loc[-1])]
            close = get_close_matches(str(loc[-1]), candidates, n=1, cutoff=0.6)
            msg = "unknown field" + (f" (did you mean '{close[0]}'?)" if close else "")
        issues.append(Issue(file, _dotted(loc), msg))
    return issues


def parse_model(model: type[M], data: Any, file: str) -> M:
    """Validate ``data`` against ``model``; raise ConfigError with every problem."""
    if not isinstance(data, dict):
        raise ConfigError([Issue(file, "", "expected a mapping at the top level")])
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(pydantic_issues(file, exc, model)) from None


def load_machine(path: str | Path) -> Machine:
    """Load and check a machine file: schema, names, mobility (assembly is checked later)."""
    return machine_from_data(read_yaml(path), str(path))


def machine_from_data(data: Any, file: str) -> Machine:
    """Validate machine-file data (schema and cross-references), naming ``file`` in errors."""
    if not isinstance(data, dict):
        raise ConfigError([Issue(file, "", "expected a mapping at the top level")])
    why = too_large(data)
    if why:  # before its connectivity is walked
        field, reason = why.split(": ", 1)
        raise ConfigError([Issue(file, field, reason)])
    issues = []
    try:
        machine = Machine.model_validate(data)
    except ValidationError as exc:
        issues += pydantic_issues(file, exc, Machine)
    issues += check_machine(data, file)
    if issues:
        raise ConfigError(issues)
    return machine


RIGID_ONLY = (
    "the load-case catalogue's static solves take the members as rigid (docs/flexible.md); "
    "use the machine without its flexible sections, or simulate it with `loadcalc run`"
)


def rigid_only(machine: Machine, file: str) -> list[Issue]:
    """A problem for each flexible body of a machine that is to be solved statically (the
    load-case catalogue; ``validate`` of a machine file reports the members instead)."""
    return [
        Issue(file, f"bodies.{name}.flexible", RIGID_ONLY)
        for name, body in machine.bodies.items()
        if body.flexible is not None
    ]


def flexible_limits(machine: Machine, file: str) -> list[Issue]:
    """What a simulation cannot do with flexible bodies yet (docs/flexible.md): a flexible
    tool body (its payload is added to the rigid body's inertia)."""
    flexible = {name for name, body in machine.bodies.items() if body.flexible is not None}
    if machine.tool is not None and machine.tool.body in flexible:
        return [
            Issue(
                file,
                f"bodies.{machine.tool.body}.flexible",
                "the tool's body carries the payload and must be rigid",
            )
        ]
    return []


def load_sweep(path: str | Path):
    """Load and check a sweep file (schema; its cases are expanded by loadcalc.sweep)."""
    from loadcalc.config.sweep import Sweep

    return parse_model(Sweep, read_yaml(path), str(path))


def load_tolerances(path: str | Path):
    """Load and check a tolerance file (docs/robustness.md): schema only; its paths are
    checked against a run by loadcalc.sweep.envelope."""
    from loadcalc.config.tolerances import ToleranceFile

    return parse_model(ToleranceFile, read_yaml(path), str(path))


def load_soil(path: str | Path) -> Soil:
    """Load and check a soil file."""
    return parse_model(Soil, read_yaml(path), str(path))


def file_kind(data: Any) -> str:
    """Which input file this is: machine, soil, operator, run, sweep, load-case catalogue or
    tolerance file (by its keys)."""
    if isinstance(data, dict):
        if "bodies" in data:
            return "machine"
        if "cases" in data and "machine" in data:
            return "catalogue"
        if "bekker_n" in data or "phi_deg" in data:
            return "soil"
        if "base" in data and "parameters" in data:
            return "sweep"
        if "bands" in data:
            return "tolerances"
        if "machine" in data:
            return "run"
        if "levers" in data or "dig" in data or "servo" in data:
            return "operator"
    return "unknown"


@dataclass(frozen=True)
class LoadedRun:
    """A run with its referenced files inlined, and where it came from."""

    run: Run
    resolved: dict  # the fully resolved document (after overrides), for provenance
    run_file: Path
    output_dir: Path  # absolute
    files: dict[str, str] = field(default_factory=dict)  # run, machine, operator, soil paths

    def plausibility(self) -> list[Issue]:
        """Values of the run, its machine, operator and soil outside their plausible ranges."""
        from loadcalc.config import plausible

        out = plausible.run_warnings(self.resolved, str(self.run_file))
        out += plausible.machine_warnings(self.resolved["machine"], self.files.get("machine", ""))
        out += plausible.operator_warnings(
            self.resolved["operator"], self.files.get("operator", "")
        )
        if self.resolved.get("soil") is not None:
            out += plausible.soil_warnings(self.resolved["soil"], self.files.get("soil", ""))
        return out


def parse_override(text: str) -> tuple[list[str], Any]:
    """``a.b.c=value`` → (["a", "b", "c"], value parsed as YAML); raises ValueError."""
    if "=" not in text:
        raise ValueError(f"override '{text}' is not of the form path=value")
    path, value = text.split("=", 1)
    keys = path.strip().split(".")
    if not all(keys):
        raise ValueError(f"override '{text}' has an empty path element")
    try:
        return keys, parse_yaml(value)
    except yaml.YAMLError as exc:
        raise ValueError(f"override '{text}': malformed value: {_yaml_problem(exc)[1]}") from None


def _apply_override(doc: dict, keys: list[str], value: Any, text: str) -> None:
    node = doc
    for depth, key in enumerate(keys[:-1]):
        if isinstance(node, dict) and node.get(key) is None:
            node[key] = {}  # a section the file leaves to its defaults
        child = node.get(key) if isinstance(node, dict) else None
        if not isinstance(child, dict):
            where = ".".join(keys[: depth + 1])
            raise ValueError(f"override '{text}': '{where}' is not a section")
        node = child
    node[keys[-1]] = value


def _via(run_file: Path, key: str, issues: list[Issue]) -> list[Issue]:
    """Issues of a file the run file's ``key`` points to, named through the chain:
    ``run.yaml → machine ../machines/x.yaml: field: reason``."""
    return [Issue(f"{run_file} → {key} {i.file}", i.field, i.reason) for i in issues]


FILE_KEYS = ("machine", "operator", "soil")  # the run file's references to other files


def _blamed(issues: list[Issue], run_file: Path, files: dict[str, str], blame: dict[str, str]):
    """Issues re-attributed to the override that caused them: an issue at (or inside) a path
    that ``--set`` or a sweep case assigned names that source and the whole dotted path
    (``--set: machine.bodies.boom.mass: …``) instead of the file the value replaced."""
    prefixes = {str(run_file): ""} | {
        f"{run_file} → {k} {f}": f"{k}." for k, f in files.items() if k != "run"
    }
    out = []
    for issue in issues:
        full = prefixes.get(issue.file, None)
        path = None if full is None else (full + issue.field).rstrip(".")
        source = next(
            (
                src
                for p, src in blame.items()
                if path is not None and (path == p or path.startswith((p + ".", p + "[")))
            ),
            None,
        )
        out.append(issue if source is None else Issue(source, path, issue.reason))
    return out


def _validated_run(doc: dict, run_file: Path, files: dict[str, str], blame: dict[str, str]):
    """The Run of a resolved document: every schema and cross-reference problem of the run, its
    machine, operator and soil (each named through the file chain, or by the override that
    caused it), raised together as one ConfigError."""
    issues: list[Issue] = []
    try:
        machine_from_data(doc["machine"], files["machine"])
    except ConfigError as exc:
        issues += _via(run_file, "machine", exc.issues)
    try:
        parse_model(Operator, doc["operator"], files["operator"])
    except ConfigError as exc:
        issues += _via(run_file, "operator", exc.issues)
    if "soil" in files:
        try:
            parse_model(Soil, doc["soil"], files["soil"])
        except ConfigError as exc:
            issues += _via(run_file, "soil", exc.issues)
    if issues:
        raise ConfigError(_blamed(issues, run_file, files, blame))
    try:
        run = Run.model_validate(doc)
    except ValidationError as exc:
        found = pydantic_issues(str(run_file), exc, Run)
        raise ConfigError(_blamed(found, run_file, files, blame)) from None
    issues += check_run(run, files)
    issues += _via(run_file, "machine", flexible_limits(run.machine, files["machine"]))
    if issues:
        raise ConfigError(_blamed(issues, run_file, files, blame))
    return run


def load_run(
    path: str | Path,
    overrides: tuple[str, ...] = (),
    *,
    references: dict[str, str] | None = None,
    assignments: dict[str, Any] | None = None,
    source: str | dict[str, str] = "--set",
) -> LoadedRun:
    """Read a run file, inline its machine, operator and soil files, apply ``--set`` overrides
    (dotted paths into the resolved document) and validate everything, reporting all problems.

    ``references`` replace the run file's machine/operator/soil paths (a sweep's soil list);
    ``assignments`` are overrides given as {dotted path: value}, reported under ``source`` (or
    ``source[path]``, as a sweep names the parameter block each comes from). A problem at a path
    that an override set names the override, not the file whose value it replaced.
    """
    run_file = Path(path)
    data = read_yaml(run_file)
    if not isinstance(data, dict):
        raise ConfigError([Issue(str(run_file), "", "expected a mapping at the top level")])
    issues: list[Issue] = []
    parsed: list[tuple[list[str], Any, str]] = []
    for text in overrides:
        try:
            keys, value = parse_override(text)
            parsed.append((keys, value, text))
        except ValueError as exc:
            issues.append(Issue("--set", text.split("=", 1)[0], str(exc)))
    # --set machine=PATH (or operator, soil) replaces the run file's reference, relative to it
    swapped = {k[0]: v for k, v, _ in parsed if len(k) == 1 and k[0] in FILE_KEYS}
    data = {**data, **(references or {}), **swapped}
    sources = source if isinstance(source, dict) else dict.fromkeys(assignments or {}, source)
    blame = {".".join(k): "--set" for k, _, _ in parsed if ".".join(k) not in swapped} | {
        k: sources.get(k, "--set") for k in assignments or {} if k not in FILE_KEYS
    }
    files = {"run": str(run_file)}
    doc = dict(data)
    for key in FILE_KEYS:
        ref = data.get(key)
        if key == "soil" and ref is None:
            continue
        where = "--set" if key in swapped else str(run_file)
        if not isinstance(ref, str):
            issues.append(Issue(where, key, "must be the path of a file"))
            continue
        sub = (run_file.parent / ref).resolve()
        if not sub.exists():
            issues.append(Issue(where, key, f"file not found: {ref}"))
            continue
        try:
            doc[key] = read_yaml(sub)
        except ConfigError as exc:
            issues += _via(run_file, key, exc.issues)
            continue
        files[key] = str(sub)
    if issues:
        raise ConfigError(issues)
    for keys, value, text in parsed:
        if not (len(keys) == 1 and keys[0] in FILE_KEYS):
            try:
                _apply_override(doc, keys, value, text)
            except ValueError as exc:
                issues.append(Issue("--set", text.split("=", 1)[0], str(exc)))
    for dotted, value in (assignments or {}).items():
        try:
            _apply_override(doc, dotted.split("."), value, dotted)
        except ValueError as exc:
            issues.append(Issue(blame[dotted], dotted, str(exc)))
    if issues:
        raise ConfigError(issues)
    run = _validated_run(doc, run_file, files, blame)
    out_dir = (run_file.parent / run.output_dir).resolve()
    return LoadedRun(run, doc, run_file, out_dir, files)
