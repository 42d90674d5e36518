"""Reading an input file within bounds: only a regular file (never a device such as
``/dev/zero``, a FIFO that would block, a socket or a directory), and only up to a stated size,
checked before a byte is parsed. Used by the config loader and the CI gate's table reader."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from loadcalc.core.errors import ConfigError, Issue

MAX_INPUT_BYTES = 1 << 20  # 1 MiB; the largest shipped input file is under 20 kB


def _size(n: int) -> str:
    return f"{n / (1 << 20):.1f} MiB" if n >= 1 << 20 else f"{n / 1024:.0f} kB"


def check_regular(path: Path, limit: int = MAX_INPUT_BYTES) -> None:
    """Refuse (ConfigError naming ``path``) anything but an existing regular file of at most
    ``limit`` bytes; stat only, nothing is opened (a FIFO would block an open)."""
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise ConfigError([Issue(str(path), "", "file not found")]) from None
    except OSError as exc:
        raise ConfigError([Issue(str(path), "", f"cannot read: {exc.strerror}")]) from None
    if stat.S_ISDIR(info.st_mode):
        raise ConfigError([Issue(str(path), "", "is a directory, not a file")])
    if not stat.S_ISREG(info.st_mode):
        what = "a FIFO" if stat.S_ISFIFO(info.st_mode) else "a device or socket"
        raise ConfigError([Issue(str(path), "", f"is {what}, not a regular file")])
    if info.st_size > limit:
        raise ConfigError([Issue(str(path), "", _too_big(info.st_size, limit))])


def _too_big(size: int | None, limit: int) -> str:
    got = f"is {_size(size)}" if size is not None else "is larger than that"
    return f"{got}; an input file may be at most {_size(limit)}"


def read_bounded(path: str | Path, limit: int = MAX_INPUT_BYTES) -> bytes:
    """The bytes of a regular file of at most ``limit`` bytes (:func:`check_regular`); a file
    that grows past the limit while it is read is refused too."""
    path = Path(path)
    check_regular(path, limit)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(limit + 1)
    except OSError as exc:
        raise ConfigError([Issue(str(path), "", f"cannot read: {exc.strerror}")]) from None
    if len(raw) > limit:
        raise ConfigError([Issue(str(path), "", _too_big(None, limit))])
    return raw
