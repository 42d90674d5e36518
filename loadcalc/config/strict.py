"""The one base of every config schema: unknown keys are errors, models are immutable, every
float is finite and within ±1e15 (beyond it no SI input is physical, and arithmetic on it
overflows), and a number is a number (a YAML ``true`` or ``"12"`` where a number belongs is an
error, not 1.0 or 12.0)."""

from __future__ import annotations

import math
import types
import typing
from typing import Any

from pydantic import BaseModel, ConfigDict, model_validator
from pydantic_core import PydanticCustomError

_NUMBERS = (int, float)
LARGEST = 1.0e15  # no input quantity in SI units comes near it (stiffnesses reach ~1e12 N/m)


def _wants_number(annotation: Any) -> bool:
    """True when ``annotation`` accepts numbers and neither bool nor str."""
    args = typing.get_args(annotation)
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType):
        kinds = [a for a in args if a is not type(None)]
        return bool(kinds) and all(_wants_number(a) for a in kinds)
    if origin is typing.Annotated:
        return _wants_number(args[0])
    return annotation in _NUMBERS


Problem = tuple[tuple[Any, ...], str]  # (where below the field: list index, dict key; reason)


def not_a_number(annotation: Any, value: Any) -> Problem | None:
    """Why ``value`` is not acceptable as a number for ``annotation``, with the place below the
    field where it is (None: it is, or the field does not take numbers). Looks into lists,
    tuples and the values of dicts."""
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is typing.Annotated:
        return not_a_number(args[0], value)
    if origin in (typing.Union, types.UnionType):
        kinds = [a for a in args if a is not type(None)]
        if value is None:
            return None
        if len(kinds) == 1:
            return not_a_number(kinds[0], value)
    if _wants_number(annotation):
        why = _number_problem(value)
        return ((), why) if why else None
    if origin in (list, tuple) and isinstance(value, (list, tuple)):
        for i, item in enumerate(value):
            arg = args[0] if origin is list or (len(args) == 2 and args[1] is Ellipsis) else None
            if arg is None and i < len(args):
                arg = args[i]
            if arg is not None:
                found = not_a_number(arg, item)
                if found:
                    return (i, *found[0]), found[1]
    if origin is dict and isinstance(value, dict) and len(args) == 2:
        for key, item in value.items():
            found = not_a_number(args[1], item)
            if found:
                return (key, *found[0]), found[1]
    return None


def _number_problem(value: Any) -> str | None:
    if isinstance(value, bool):
        return f"expected a number, got {str(value).lower()}"
    if isinstance(value, str):
        return f"expected a number, got the text {value!r}"
    if isinstance(value, float) and not math.isfinite(value):
        return f"expected a finite number, got {value}"
    if isinstance(value, (int, float)) and abs(value) > LARGEST:
        return f"{value:g} is beyond ±{LARGEST:g}: not a physical value in SI units"
    return None


PLACED = "placed_problems"  # the pydantic error type; ctx["problems"]: [(loc, reason)]


def field_problems(problems: list[str]) -> PydanticCustomError:
    """A section's cross-field problems, each ``"dotted.field: reason"``, as one error whose
    context places each at its field (the loader names ``output_interval``, or ``--set`` when
    an override set it, instead of the section)."""
    located = []
    for text in problems:
        field, _, reason = text.partition(": ")
        located.append((tuple(field.split(".")), reason) if reason else ((), text))
    return PydanticCustomError(PLACED, "; ".join(problems), {"problems": located})


class Strict(BaseModel):
    """A config section: extra keys rejected (with a close-match suggestion from the loader),
    frozen after validation, floats finite, no bool or text where a number belongs (a
    ``placed_problems`` error whose context lists each field's place below the section and why,
    so the loader names ``bodies.boom.mass``, not ``bodies.boom``)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @model_validator(mode="before")
    @classmethod
    def _numbers_are_numbers(cls, data: Any) -> Any:
        if isinstance(data, dict):
            problems = []
            for name, info in cls.model_fields.items():
                if name in data:
                    found = not_a_number(info.annotation, data[name])
                    if found:
                        problems.append(((name, *found[0]), found[1]))
            if problems:
                text = "; ".join(f"{'.'.join(map(str, loc))}: {why}" for loc, why in problems)
                raise PydanticCustomError(PLACED, text, {"problems": problems})
        return data


def table_problem(keys, values, key_name: str, value_name: str) -> str | None:
    """Why a table of ``values`` over increasing ``keys`` is malformed (None: it is not): the
    counts differ or the keys do not increase (a current over depth, a seabed profile)."""
    if len(values) != len(keys):
        return f"{value_name}: {len(values)} values for {len(keys)} {key_name} entries"
    if any(b <= a for a, b in zip(keys, keys[1:], strict=False)):
        return f"{key_name} must increase"
    return None
