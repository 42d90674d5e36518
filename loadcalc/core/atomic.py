"""Atomic file writes: write under a temporary name in the target's directory, give it the
ordinary permissions (mkstemp makes 0600), rename it into place; nothing is left behind when
the writer fails. Used by the result stores, the report writer and the CLI."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path


def atomic_write(path: Path, write: Callable[[Path], None]) -> None:
    """Call ``write(tmp)`` on a temporary file beside ``path``, then rename it to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-", suffix=".tmp")
    os.close(fd)
    try:
        write(Path(tmp))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def atomic_text(path: Path, text: str) -> None:
    """Write a UTF-8 text file atomically."""
    atomic_write(path, lambda p: p.write_text(text, encoding="utf-8"))


def files_under(root: Path, skip: tuple[str, ...] = ()) -> list[str]:
    """Every file under ``root`` (relative POSIX paths, sorted), except the top-level ``skip``."""
    root = Path(root)
    return sorted(
        p.relative_to(root).as_posix()
        for p in root.rglob("*")
        if p.is_file() and not (p.parent == root and p.name in skip)
    )


def move_files(stage: Path, dest: Path, names: list[str]) -> None:
    """Rename each listed file of ``stage`` to the same place under ``dest`` (folders made);
    one already moved (no longer in ``stage``) is skipped, so a move killed half-way can be
    finished by calling this again with the same names."""
    for name in names:
        src, dst = Path(stage) / name, Path(dest) / name
        if src.is_file():
            dst.parent.mkdir(parents=True, exist_ok=True)
            os.replace(src, dst)


def remove_empty_dirs(root: Path) -> None:
    """``root`` and the folders under it that are empty, deepest first."""
    root = Path(root)
    if not root.is_dir():
        return
    for path in sorted((p for p in root.rglob("*") if p.is_dir()), reverse=True):
        if not any(path.iterdir()):
            path.rmdir()
    if not any(root.iterdir()):
        root.rmdir()
