"""Output directories that loadcalc owns: a marker says so, and says whether the last write
completed.

Every directory a run, sweep or sensitivity study writes into holds ``.loadcalc`` (JSON:
``{"written_by": "loadcalc", "kind": "run", "complete": true, "files": [...]}``). loadcalc
writes into a directory only if it is new, empty, or already holds its marker (``overwrite``
claims any other directory, and still replaces only loadcalc's own file names); it deletes
only the files the marker lists and its own temporary files (``.results-*.h5.tmp`` and the
like, left by a killed run). A write sets ``complete`` to false first and to true after its
last rename, so a reader can tell a finished directory from one whose writer was killed: the
readers (``compare``, ``report``, ``export``) refuse a directory whose marker is incomplete.
A directory without a marker (a baseline committed to a repository, say) is read as it is.
"""

from __future__ import annotations

import json
from pathlib import Path

from loadcalc import __version__
from loadcalc.core.atomic import atomic_text
from loadcalc.core.errors import ConfigError, Issue

MARKER = ".loadcalc"
TEMP_PATTERNS = (".results-*.h5.tmp", ".peaks-*.csv.tmp")  # write_run's temporaries


def _temporaries(name: str) -> str:
    """The pattern of atomic_write's temporary files for ``name`` (loadcalc.core.atomic)."""
    path = Path(name)
    return str(path.parent / f".{path.name}-*.tmp")


def read_marker(out_dir: Path) -> dict | None:
    """The directory's marker, or None when it has none (or an unreadable one)."""
    path = Path(out_dir) / MARKER
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) and data.get("written_by") == "loadcalc" else None


def _write_marker(out_dir: Path, kind: str, complete: bool, files: list[str]) -> None:
    doc = {
        "written_by": "loadcalc",
        "version": __version__,
        "kind": kind,
        "complete": complete,
        "files": sorted(set(files)),
    }
    atomic_text(Path(out_dir) / MARKER, json.dumps(doc, indent=1) + "\n")


def claim(
    out_dir: Path,
    kind: str,
    files: list[str],
    *,
    overwrite: bool = False,
    fresh: bool = True,
    field: str = "",
) -> None:
    """Make ``out_dir`` loadcalc's for a write of ``kind`` (run, sweep, sensitivity) that will
    produce ``files``: create it, or accept it when empty or marked; refuse anything else unless
    ``overwrite``. A ``fresh`` write deletes the files of the previous one (those its marker
    lists, and ``files``); every write deletes loadcalc's stale temporaries of those names and
    marks the directory incomplete until :func:`complete`.

    Raises ConfigError naming the directory when it is not loadcalc's.
    """
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError([Issue(str(out_dir), field, "exists and is not a directory")])
    marker = read_marker(out_dir) if out_dir.exists() else None
    if marker is None and out_dir.exists() and _run_before_markers(out_dir):
        overwrite = True  # a run directory of a loadcalc without markers: its own files
    if out_dir.exists() and marker is None and any(out_dir.iterdir()) and not overwrite:
        raise ConfigError(
            [
                Issue(
                    str(out_dir),
                    field,
                    "is not empty and was not written by loadcalc (no .loadcalc marker): "
                    "choose another output directory, or pass --overwrite to write into it",
                )
            ]
        )
    out_dir.mkdir(parents=True, exist_ok=True)
    old = [str(f) for f in marker.get("files", [])] if marker else []
    if fresh:
        remove_own(out_dir, old + files)
    else:
        remove_own(out_dir, [])
    for name in old + files + [MARKER]:
        for tmp in out_dir.glob(_temporaries(name)):
            if tmp.is_file():
                tmp.unlink()
    _write_marker(out_dir, kind, False, old + files)


def _run_before_markers(out_dir: Path) -> bool:
    """True when the directory holds only results.h5 (written by loadcalc: its root carries
    ``loadcalc_version``) and peaks.csv, as runs wrote before the marker existed."""
    names = {p.name for p in out_dir.iterdir()}
    if "results.h5" not in names or not names <= {"results.h5", "peaks.csv"}:
        return False
    import h5py

    try:
        with h5py.File(out_dir / "results.h5", "r") as f:
            return "loadcalc_version" in f.attrs
    except OSError:
        return False


def remove_own(out_dir: Path, files: list[str]) -> None:
    """Delete the listed files (names relative to ``out_dir``, never outside it) and the
    temporary files of write_run in ``out_dir``."""
    root = Path(out_dir).resolve()
    for name in files:
        path = (root / name).resolve()
        if root in path.parents and path.is_file():
            path.unlink()
    for pattern in TEMP_PATTERNS:
        for tmp in root.glob(pattern):
            if tmp.is_file():
                tmp.unlink()


def release(out_dir: Path) -> None:
    """After a failed write: remove the marker when it is all the directory holds, so a
    directory that was new or empty is left empty."""
    out_dir = Path(out_dir)
    try:
        left = [p.name for p in out_dir.iterdir()]
    except OSError:
        return
    if left == [MARKER]:
        (out_dir / MARKER).unlink(missing_ok=True)


def complete(out_dir: Path, kind: str, files: list[str]) -> None:
    """Mark the write of ``files`` finished (after its last rename)."""
    _write_marker(out_dir, kind, True, files)


def check_complete(out_dir: Path, field: str = "") -> None:
    """Refuse a loadcalc directory whose last write did not finish (ConfigError)."""
    marker = read_marker(out_dir)
    if marker is not None and not marker.get("complete", False):
        raise ConfigError(
            [
                Issue(
                    str(out_dir),
                    field,
                    f"holds an unfinished {marker.get('kind', 'write')} (its writer stopped "
                    "before the end): run it again",
                )
            ]
        )
