"""Nastran bulk-data cards in large-field fixed format (MSC/NX Quick Reference Guide, "Bulk
Data Entry Format"): an 8-character name field ending in ``*``, four 16-character data fields
per line, and continuation lines that start with ``*`` in the first 8 columns. Every card has
2·n lines (8 data fields per pair), so no solver has to guess a continuation. Reals carry the
most significant digits that fit 16 characters (at least 9), so a load case keeps its balance
to about 1e-9 of its largest force. Pure: values in, text out.
"""

from __future__ import annotations

import math
import textwrap

WIDTH = 16
DIGITS = WIDTH - 1  # a real leaves one blank, so adjacent fields stay readable


def comment(text: str) -> list[str]:
    """A ``$`` comment wrapped to 80 columns (the width every reader of fixed format takes)."""
    return ["$ " + line for line in textwrap.wrap(text, 78, break_on_hyphens=False)] or ["$"]


def real16(x: float) -> str:
    """A real in at most 15 characters with the most digits that fit: fixed point or
    ``mantissaE±exponent``; always with a decimal point (an integer field otherwise)."""
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"not a finite number: {x}")
    if x == 0.0:
        return "0."
    shortest = repr(x).replace("e", "E")  # the shortest text that reads back exactly
    if "." not in shortest:
        mant, e, exp = shortest.partition("E")
        shortest = f"{mant}.{e}{exp}"
    if len(shortest) <= DIGITS:
        return shortest
    candidates = []
    for digits in range(15, 0, -1):  # scientific: d.dddE±e
        mant, _, exp = f"{x:.{digits}e}".partition("e")
        text = f"{mant}E{int(exp)}"
        if len(text) <= DIGITS:
            candidates.append(text)
            break
    whole = len(f"{abs(x):.0f}") + (x < 0)
    for decimals in range(DIGITS - whole - 1, -1, -1):  # fixed: the '.' always written
        text = f"{x:.{decimals}f}"
        if "." not in text:
            text += "."
        if len(text) <= DIGITS and float(text) != 0.0:
            candidates.append(text)
            break
    return min(candidates, key=lambda t: (abs(float(t) - x), "E" in t, len(t)))


def field16(value: int | float | str | None) -> str:
    """One right-justified 16-character field: blank, integer, real or text."""
    if value is None:
        text = ""
    elif isinstance(value, bool):
        raise TypeError("a Nastran field is not a bool")
    elif isinstance(value, int):
        text = str(value)
    elif isinstance(value, float):
        text = real16(value)
    else:
        text = str(value)
    if len(text) > WIDTH:
        raise ValueError(f"field '{text}' is wider than {WIDTH} characters")
    return text.rjust(WIDTH)


def card16(name: str, *fields: int | float | str | None) -> str:
    """A large-field card: ``NAME*`` and its data fields 1…n, four per line, continued on lines
    beginning ``*``; padded to an even number of lines. Returns the lines without a newline at
    the end."""
    if len(name) > 7:
        raise ValueError(f"card name '{name}' is longer than 7 characters")
    values = list(fields)
    values += [None] * (-len(values) % 8 or (8 if not values else 0))
    lines = []
    for i in range(0, len(values), 4):
        head = f"{name}*" if i == 0 else "*"
        lines.append((head.ljust(8) + "".join(field16(v) for v in values[i : i + 4])).rstrip())
    return "\n".join(line if line.strip() != "" else "*" for line in lines)
