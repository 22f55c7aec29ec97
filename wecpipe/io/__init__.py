"""Result files: HDF5, CSV and JSON, always written atomically.

Every writer goes through :func:`atomic_path`: the data is written to a
temporary file in the destination folder and renamed over the target only
when complete, so an interrupted run never leaves a half-written result.

HDF5 layout (README.md, "Results on disk"): ``/case`` (TOML text, hash as
attribute), ``/meta`` (attributes: code version, start/end time, wall time,
threads used, cpus), ``/series/<name>`` datasets with ``units`` attributes, ``/result``
for curves and coefficients. A file without ``/result`` is an unfinished run.
"""
from __future__ import annotations

import contextlib
import csv
import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it over ``path`` on success."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + path.name + ".", suffix=".part", dir=path.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    try:
        yield Path(tmp)
        # mkstemp makes the file private (0600); the result gets a new file's usual mode
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _version():
    from .. import __version__
    return __version__


def _threads():
    """The OpenMP threads the C++ core runs with (not the machine's CPU count)."""
    from .. import _core
    return int(_core.openmp_threads())


def write_hdf5(path, case, result: dict, series: dict | None = None, meta: dict | None = None, units=None):
    """Write one run: case text, meta, optional series and the result group.

    result : nested dict of arrays/scalars/strings (groups for dicts).
    series : {name: array} (a "time" entry if time series).
    units : {dotted name: unit string} stored as ``units`` attributes.
    """
    import h5py
    units = units or {}
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            ds = f.create_dataset("case", data=case.text)
            ds.attrs["hash"] = case.hash
            ds.attrs["name"] = case.name
            m = f.create_group("meta")
            m.attrs["code_version"] = _version()
            m.attrs["written"] = time.strftime("%Y-%m-%dT%H:%M:%S%z")
            m.attrs["threads"] = _threads()
            m.attrs["cpus"] = os.cpu_count() or 1
            for k, v in (meta or {}).items():
                m.attrs[k] = v
            if series:
                g = f.create_group("series")
                for k, v in series.items():
                    d = g.create_dataset(k, data=np.asarray(v))
                    if k in units:
                        d.attrs["units"] = units[k]
            _write_group(f.create_group("result"), result, units, "")


def _write_group(g, d, units, prefix):
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            _write_group(g.create_group(k), v, units, name + ".")
        elif isinstance(v, (list, tuple)) and v and isinstance(v[0], dict):
            sub = g.create_group(k)
            for i, item in enumerate(v):
                _write_group(sub.create_group(str(i)), item, units, name + ".")
        elif v is None:
            g.attrs[k] = "none"
        elif isinstance(v, str):
            g.attrs[k] = v
        elif isinstance(v, (list, tuple)) and v and all(isinstance(x, str) for x in v):
            import h5py   # lines of text (warnings): a dataset of UTF-8 strings
            g.create_dataset(k, data=list(v), dtype=h5py.string_dtype())
        else:
            arr = np.asarray(v)
            if arr.ndim == 0:
                g.attrs[k] = arr.item()
                if name in units:
                    g.attrs[k + "_units"] = units[name]
            else:
                ds = g.create_dataset(k, data=arr)
                if name in units:
                    ds.attrs["units"] = units[name]
                elif k in units:
                    ds.attrs["units"] = units[k]


def write_csv(path, columns: dict, header_comment: str = ""):
    """Columns of equal length as CSV (header line: names with units in brackets)."""
    names = list(columns)
    arrays = [np.asarray(columns[n]) for n in names]
    n = len(arrays[0])
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="") as fh:
            if header_comment:
                for line in header_comment.splitlines():
                    fh.write(f"# {line}\n")
            w = csv.writer(fh)
            w.writerow(names)
            for i in range(n):
                w.writerow([f"{a[i]:.10g}" if np.ndim(a[i]) == 0 and not isinstance(a[i], str) else a[i]
                            for a in arrays])


def to_jsonable(obj):
    """numpy -> plain Python for json.dumps (inf/nan become null)."""
    if isinstance(obj, dict):
        return {k: to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        x = float(obj)
        return x if np.isfinite(x) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, (np.bool_,)):
        return bool(obj)
    return obj


def write_json(path, obj):
    with atomic_path(path) as tmp:
        Path(tmp).write_text(json.dumps(to_jsonable(obj), indent=1) + "\n")


def save_figure(fig, path):
    """Save a matplotlib figure atomically (PNG)."""
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=120, bbox_inches="tight")
