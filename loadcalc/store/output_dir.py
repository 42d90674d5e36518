"""Output directories that loadcalc owns: a marker says so, says whether the last write
completed, and journals the replacement of a finished write by a new one.

Every directory a run, sweep or sensitivity study writes into holds ``.loadcalc`` (JSON:
``{"written_by": "loadcalc", "kind": "run", "complete": true, "files": [...]}``). loadcalc
writes into a directory only if it is new, empty, or already holds its marker (``overwrite``
claims any other directory, and still replaces only loadcalc's own file names); it deletes
only the files the marker lists and its own temporary files (``.results-*.h5.tmp`` and the
like, left by a killed run).

**Replacing a finished write.** When the directory holds a complete write, a new one is made
in the hidden folder ``.next/`` inside it, and the previous files stay where they are, readable
and complete, until the new set is. Then :func:`complete` commits it: the marker is rewritten
with a ``committing`` journal (the set being moved), every staged file is renamed into place,
the previous write's files that the new one does not have are deleted, the marker is rewritten
complete, and ``.next/`` is removed. A kill before the journal leaves the previous set whole (the
next write clears ``.next/``, or ``--resume`` continues in it); a kill during the renames (a few
milliseconds) leaves the journal, and the next loadcalc command on the directory finishes the
renames before it reads or writes anything (:func:`recover`). A directory that is new, empty or
holds an unfinished write is written in place, its marker incomplete until :func:`complete`.

The readers (``compare``, ``report``, ``export``) refuse a directory whose marker is
incomplete. A directory without a marker (a baseline committed to a repository, say) is read as
it is.
"""

from __future__ import annotations

import json
from pathlib import Path

from loadcalc import __version__
from loadcalc.core.atomic import atomic_text, files_under, move_files, remove_empty_dirs
from loadcalc.core.errors import ConfigError, Issue

MARKER = ".loadcalc"
STAGING = ".next"  # where a write that replaces a finished one is made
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


def _write_marker(
    out_dir: Path,
    kind: str,
    complete: bool,
    files: list[str],
    committing: dict | None = None,
    created: bool = False,
) -> None:
    doc = {
        "written_by": "loadcalc",
        "version": __version__,
        "kind": kind,
        "complete": complete,
        "files": sorted(set(files)),
    }
    if committing is not None:
        doc["committing"] = committing
    if created:
        doc["created"] = True  # loadcalc made the directory: a failed first write removes it
    atomic_text(Path(out_dir) / MARKER, json.dumps(doc, indent=1) + "\n")


def staging(out_dir: Path) -> Path:
    """The hidden folder in which a write replacing a finished one is made."""
    return Path(out_dir) / STAGING


def working_dir(out_dir: Path) -> Path:
    """Where an interrupted write of ``out_dir`` left its files: its staging folder when that
    holds a marker (a replacement was under way), else the directory itself."""
    return staging(out_dir) if read_marker(staging(out_dir)) is not None else Path(out_dir)


def claim(
    out_dir: Path,
    kind: str,
    files: list[str],
    *,
    overwrite: bool = False,
    fresh: bool = True,
    field: str = "",
) -> Path:
    """Make ``out_dir`` loadcalc's for a write of ``kind`` (run, sweep, sensitivity) that will
    produce ``files``, and return the directory to write them into: ``out_dir`` itself when it
    is new, empty or holds an unfinished write, its staging folder when it holds a finished one
    (kept whole until :func:`complete`). Refuses a directory that is not loadcalc's unless
    ``overwrite``. A ``fresh`` write starts from nothing (an unfinished previous write's files and
    a previous staging folder are deleted); otherwise (``--resume``) the write goes on where the
    previous one stopped. loadcalc's stale temporaries of those names are deleted.

    Raises ConfigError naming the directory when it is not loadcalc's.
    """
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError([Issue(str(out_dir), field, "exists and is not a directory")])
    recover(out_dir)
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
    created = not out_dir.exists() or bool(marker and marker.get("created"))
    out_dir.mkdir(parents=True, exist_ok=True)
    old = [str(f) for f in marker.get("files", [])] if marker else []
    _remove_temporaries(out_dir, old + files)
    if fresh:
        clear_staging(out_dir)
    elif read_marker(staging(out_dir)) is not None:
        return staging(out_dir)  # a replacement that was interrupted: go on in it
    finished = marker is not None and marker.get("complete", False) and old
    if finished and fresh:
        work = staging(out_dir)
        work.mkdir(exist_ok=True)
        _write_marker(work, kind, False, files)
        return work
    if fresh:
        remove_own(out_dir, old + files)
    if not finished:
        _write_marker(out_dir, kind, False, old + files, created=created)
    return out_dir


def _remove_temporaries(out_dir: Path, names: list[str]) -> None:
    for name in names + [MARKER]:
        for tmp in out_dir.glob(_temporaries(name)):
            if tmp.is_file():
                tmp.unlink()
    remove_own(out_dir, [])


def clear_staging(out_dir: Path) -> None:
    """Delete a staging folder left by an interrupted replacement: the files its marker lists,
    loadcalc's temporaries in it, its marker, and the folders left empty."""
    work = staging(out_dir)
    if not work.is_dir():
        return
    marker = read_marker(work) or {}  # none: killed between making the folder and its marker
    remove_own(work, [str(f) for f in marker.get("files", [])])
    for name in [*marker.get("files", []), MARKER]:
        for tmp in work.glob(_temporaries(str(name))):
            if tmp.is_file():
                tmp.unlink()
    _remove_staged_markers(work)
    (work / MARKER).unlink(missing_ok=True)
    remove_empty_dirs(work)


def _remove_staged_markers(work: Path) -> None:
    """Markers of nested writes inside a staging folder (a sensitivity study's sweep)."""
    for path in sorted(work.rglob(MARKER), reverse=True):
        if path.parent != work and read_marker(path.parent) is not None:
            nested = read_marker(path.parent)
            remove_own(path.parent, [str(f) for f in nested.get("files", [])])
            path.unlink()


def recover(out_dir: Path) -> None:
    """Finish a commit that was killed during its renames (the marker's ``committing``
    journal): the staged files still in the staging folder are renamed into place."""
    marker = read_marker(out_dir)
    if marker is not None and isinstance(marker.get("committing"), dict):
        _roll_forward(Path(out_dir), marker)


def _roll_forward(out_dir: Path, marker: dict) -> None:
    journal = marker["committing"]
    work = out_dir / STAGING
    new = [str(f) for f in journal.get("files", [])]
    move_files(work, out_dir, [str(m) for m in journal.get("moves", [])])
    stale = [str(f) for f in marker.get("files", []) if str(f) not in new]
    remove_own(out_dir, stale)
    _write_marker(out_dir, str(journal.get("kind", marker.get("kind", ""))), True, new)
    (work / MARKER).unlink(missing_ok=True)
    remove_empty_dirs(work)


def complete(out_dir: Path, kind: str, files: list[str], work: Path | None = None) -> None:
    """Mark the write of ``files`` finished (after its last rename); a write made in the
    staging folder ``work`` (see :func:`claim`) is committed into ``out_dir`` first."""
    out_dir = Path(out_dir)
    if work is None or Path(work) == out_dir:
        _write_marker(out_dir, kind, True, files)
        return
    marker = read_marker(out_dir) or {}
    old = [str(f) for f in marker.get("files", [])]
    journal = {"kind": kind, "files": sorted(set(files)), "moves": files_under(work, (MARKER,))}
    _write_marker(out_dir, kind, False, old + files, committing=journal)
    _roll_forward(out_dir, {**marker, "files": old, "committing": journal})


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
    """After a failed write: delete its staging folder, and remove the marker when it is all
    the directory holds, so a directory that was empty is left empty and one that loadcalc
    made for the write is removed (and one holding a finished write is left holding it)."""
    out_dir = Path(out_dir)
    clear_staging(out_dir)
    marker = read_marker(out_dir)
    try:
        left = [p.name for p in out_dir.iterdir()]
    except OSError:
        return
    if left == [MARKER]:
        (out_dir / MARKER).unlink(missing_ok=True)
        if marker is not None and marker.get("created"):
            out_dir.rmdir()  # loadcalc made it for this write


def check_complete(out_dir: Path, field: str = "") -> None:
    """Refuse a loadcalc directory whose last write did not finish (ConfigError)."""
    recover(out_dir)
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
