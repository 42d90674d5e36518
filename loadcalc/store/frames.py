"""loadcalc's result files as pandas DataFrames, one call per table (pandas is imported when a
reader is called).

    read_peaks(path)               a run's peak table             results.h5 /peaks
    read_extremes(path)            a sweep's extreme table        extremes.h5 /extremes
    read_envelopes(path)           the pin-force envelopes        extremes.h5 or cases/<case>.h5
    read_histories(path, group)    time histories, indexed by time   results.h5
    read_records(path, dataset)    any other table, e.g. ``soil/transitions`` of results.h5 or
                                   ``verdicts`` of sensitivity.h5

``path`` is the file (or an open ``h5py.File``), or the directory loadcalc wrote it into (a
run's, a sweep's, a sweep case's ``cases/<case>`` with histories, a sensitivity study's); a
directory whose writer did not finish is refused, as by every reader of loadcalc.

Every frame follows the same conventions (docs/results.md):

- column names are the file's names, without units: channel names (``joint.J12.fx``) in the
  tables, dataset paths in the histories (below);
- ``df.attrs["units"]`` maps a column to its unit (``s``, ``N``, ``Pa``, ``N*m``, ``m/s^2``,
  ``rad``, ``1`` …; the histories' ``time`` index included); a table's ``value`` maps to
  ``per row: unit``: each row's unit is in its ``unit`` column;
- ``df.attrs["file"]`` holds the file's root attributes (``loadcalc_version``, ``created_utc``,
  ``inputs_sha256``, ``machine``, ``config`` or ``sweep`` and ``cases`` …) as Python values;
- text columns hold ``str`` (pandas' string dtype), never bytes.

This module is a reader for users, scripts and :mod:`loadcalc.api` (whose results are these
frames); nothing in a run or a sweep calls it.
"""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import TYPE_CHECKING

import h5py
import numpy as np

from loadcalc.store.output_dir import check_complete

if TYPE_CHECKING:  # pandas is optional: imported inside the readers
    import pandas as pd

__all__ = ["read_envelopes", "read_extremes", "read_histories", "read_peaks", "read_records"]

_FILES = ("results.h5", "extremes.h5", "sensitivity.h5")  # what a loadcalc directory holds
_PAIRS = {  # an n×2 dataset's columns: its components in the dataset's frame
    "position": ("x", "y"),
    "velocity": ("vx", "vy"),
    "acceleration": ("ax", "ay"),
    "force": ("fx", "fy"),
}


def _pandas():
    try:
        import pandas
    except ImportError:
        raise ImportError("loadcalc.store.frames needs pandas: pip install pandas") from None
    return pandas


def _open(source: str | Path | h5py.File, names: tuple[str, ...]):
    """An open HDF5 file: ``source`` itself when it is one (a file in memory, from
    :mod:`loadcalc.api`), else the file :func:`_file` finds, opened for reading."""
    if isinstance(source, h5py.File):
        return contextlib.nullcontext(source)
    return h5py.File(_file(source, names), "r")


def _file(path: str | Path, names: tuple[str, ...]) -> Path:
    """The HDF5 file at ``path``, or the first of ``names`` in the directory ``path``."""
    path = Path(path)
    if path.is_dir():
        check_complete(path)
        found = [path / n for n in names if (path / n).is_file()]
        if not found:
            raise FileNotFoundError(f"{path}: holds no {' or '.join(names)}")
        path = found[0]
    elif not path.is_file():
        raise FileNotFoundError(f"{path}: no such file or directory")
    return path


def _plain(value):
    """An HDF5 attribute value as a Python value (str, float, int, lists of them)."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray):
        return [_plain(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        return value.item()
    return value


def _root(f: h5py.File) -> dict[str, object]:
    return {key: _plain(value) for key, value in f.attrs.items()}


def _decode(values, info) -> list[str]:
    """Strings of a compound field as str. h5py hands them over as bytes, in the encoding
    ``h5py.check_string_dtype`` names (fixed-length fields say ASCII; files of an older
    loadcalc stored UTF-8 there, a superset, so they are read as UTF-8)."""
    encoding = "utf-8" if info.encoding == "ascii" else info.encoding
    return [v.decode(encoding) if isinstance(v, bytes) else str(v) for v in values]


def _field_units(dset: h5py.Dataset) -> dict[str, str]:
    """Column → unit from the table's ``units`` attribute (one entry per field; files of an
    older loadcalc: a sentence, and ``channel_units`` for the concurrent columns)."""
    names = dset.dtype.names
    units = dset.attrs.get("units")
    if units is not None and not isinstance(units, str) and len(units) == len(names):
        return {n: str(u) for n, u in zip(names, _plain(units), strict=True) if str(u)}
    out = {"time": "s"} if "time" in names else {}
    channel_units = _plain(dset.attrs.get("channel_units", []))
    if channel_units:
        out.update(zip(names[len(names) - len(channel_units) :], channel_units, strict=True))
    return out


def _records(f: h5py.File, dataset: str) -> pd.DataFrame:
    pd = _pandas()
    if dataset not in f:
        raise KeyError(f"{f.filename}: no table '{dataset}'")
    dset = f[dataset]
    if not isinstance(dset, h5py.Dataset) or dset.dtype.names is None:
        raise KeyError(f"{f.filename}: '{dataset}' is not a table (a compound dataset)")
    rec = dset[()]
    columns = {}
    for name in dset.dtype.names:
        info = h5py.check_string_dtype(dset.dtype[name])
        if info is None:
            columns[name] = pd.Series(rec[name])
        else:
            columns[name] = pd.Series(_decode(rec[name], info), dtype=str)
    df = pd.DataFrame(columns)
    df.attrs["units"] = _field_units(dset)
    df.attrs["file"] = _root(f)
    return df


def read_records(path: str | Path, dataset: str) -> pd.DataFrame:
    """Any table (compound dataset) of a loadcalc HDF5 file: one column per field, in the
    file's order; ``path`` a file, or a directory holding results.h5, extremes.h5 or
    sensitivity.h5."""
    with _open(path, _FILES) as f:
        return _records(f, dataset)


def read_peaks(path: str | Path) -> pd.DataFrame:
    """A run's peak table (``/peaks`` of results.h5): ``channel``, ``kind`` (max, min),
    ``time``, ``value``, ``unit``, ``phase``, ``mechanism``, then every channel's value at
    that sample (``joint.J1.fx`` …), one row per peak."""
    with _open(path, ("results.h5",)) as f:
        return _records(f, "peaks")


def read_extremes(path: str | Path) -> pd.DataFrame:
    """A sweep's extreme table (``/extremes`` of extremes.h5): the columns of
    :func:`read_peaks` with the governing ``case`` after ``kind``."""
    with _open(path, ("extremes.h5",)) as f:
        return _records(f, "extremes")


def read_envelopes(path: str | Path) -> pd.DataFrame:
    """The pin-force envelopes (``/envelope`` of extremes.h5, over every case, or of one
    case's ``cases/<case>.h5``): one row per joint (index ``joint``), one column per 10°
    sector of the force's direction in the joint's ``on`` body frame, named by the sector's
    start angle in degrees (column 90: 90°…100°); the largest force there [N]."""
    pd = _pandas()
    with _open(path, ("extremes.h5",)) as f:
        if "envelope" not in f:
            raise KeyError(f"{f.filename}: no envelope (a sweep's extremes.h5 or case file)")
        dset = f["envelope"]
        env = dset[()]
        joints = [str(j) for j in _plain(dset.attrs["joints"])]
        step = 360 // env.shape[1]
        columns = pd.Index(range(0, 360, step), name="sector_deg")
        df = pd.DataFrame(env, index=pd.Index(joints, name="joint", dtype=str), columns=columns)
        df.attrs["units"] = {c: str(dset.attrs.get("units", "N")) for c in columns}
        df.attrs["file"] = _root(f)
    return df


def _components(name: str, width: int) -> tuple[str, ...]:
    """Column names of an n×width dataset: force → fx, fy; force_local → fx_local, fy_local;
    position, velocity, acceleration → x, y; vx, vy; ax, ay; others name_x, name_y."""
    if width == 2:
        if name in _PAIRS:
            return _PAIRS[name]
        base, _, suffix = name.partition("_")
        if base == "force":
            return (f"fx_{suffix}", f"fy_{suffix}")
        return (f"{name}_x", f"{name}_y")
    return tuple(f"{name}_{k}" for k in range(width))


def read_histories(path: str | Path, group: str | None = None) -> pd.DataFrame:
    """Time histories of a run's results.h5 as one frame indexed by ``time`` [s], one column
    per scalar history.

    ``group`` selects a part of the file (``"joints"``, ``"joints/J12"``,
    ``"cylinders/lift/pressure_piston"``, ``"soil"``); default: every history in it. A column
    is named by the dataset's path below ``group`` with ``.`` for ``/``; an n×2 dataset gives
    two columns, its components in the dataset's frame: ``joints/J12/force`` is ``J12.fx``,
    ``J12.fy`` with ``group="joints"`` (``joints.J12.fx`` … without), ``force_local`` gives
    ``fx_local``, ``fy_local``, ``position``, ``velocity``, ``acceleration`` give ``x``,
    ``y``, ``vx``, ``vy``, ``ax``, ``ay``. ``soil/phase`` is categorical, with the phase
    names. Tables (``/peaks``, ``soil/transitions``) are not histories: :func:`read_peaks`,
    :func:`read_records`."""
    pd = _pandas()
    with _open(path, ("results.h5",)) as f:
        t = f["time"][()]
        key = (group or "").strip("/")
        if key and key not in f:
            raise KeyError(f"{f.filename}: no group or dataset '{group}'")
        top = f[key] if key else f
        items: list[tuple[str, h5py.Dataset]] = []

        def collect(name: str, obj) -> None:
            if isinstance(obj, h5py.Dataset):
                items.append((name, obj))

        if isinstance(top, h5py.Dataset):
            collect(key.rsplit("/", 1)[-1], top)
        else:
            top.visititems(collect)  # in name order, depth first
        columns, units = {}, {"time": "s"}
        for name, dset in items:
            if dset.name == "/time" or dset.dtype.names is not None:
                continue
            if dset.ndim not in (1, 2) or dset.shape[0] != t.size:
                continue
            prefix, _, last = name.rpartition("/")
            prefix = prefix.replace("/", ".") + "." if prefix else ""
            data = dset[()]
            unit = str(dset.attrs.get("units", ""))
            if data.ndim == 1:
                names = [last]
                if "names" in dset.attrs and np.issubdtype(data.dtype, np.integer):
                    categories = [str(c) for c in _plain(dset.attrs["names"])]
                    values = [pd.Categorical.from_codes(data, categories=categories)]
                else:
                    values = [data]
            else:
                names = list(_components(last, data.shape[1]))
                values = list(data.T)
            for column, value in zip(names, values, strict=True):
                columns[prefix + column] = value
                units[prefix + column] = unit
        df = pd.DataFrame(columns, index=pd.Index(t, name="time"))
        df.attrs["units"] = units
        df.attrs["file"] = _root(f)
    return df
