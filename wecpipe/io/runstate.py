"""Checkpoints and progress of an SPH command's run (the floating-body and wave commands): one
format, written atomically beside the run's result file, keyed by the run's inputs.

A state is a flat dict: numbers and strings go to HDF5 attributes, arrays to datasets, and a
dict value to a group (its numbers as attributes, its arrays as datasets), read back as they
were written.
"""
from __future__ import annotations

import numpy as np

from . import atomic_path


def checkpoint_path(path):
    """The checkpoint file of the result file `path`: .NAME.checkpoint.h5 beside it."""
    return path.with_name(f".{path.stem}.checkpoint.h5")


def _put(group, name, value):
    if isinstance(value, dict):
        g = group.create_group(name)
        for k, v in value.items():
            _put(g, k, v)
    elif isinstance(value, (str, bool, int, float, np.integer, np.floating, np.bool_)):
        group.attrs[name] = value
    else:
        group.create_dataset(name, data=np.asarray(value))


def _get(group):
    import h5py
    out = {k: (v.item() if isinstance(v, np.generic) else v) for k, v in group.attrs.items()}
    for k, v in group.items():
        out[k] = _get(v) if isinstance(v, h5py.Group) else v[()]
    return out


def save(path, key, state):
    """Write `state` under the run key `key`, atomically."""
    import h5py
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["run_key"] = key
            for k, v in state.items():
                _put(f, k, v)


def load(path, key, n=None):
    """The state saved for `key`, or None: no file, another run's, one whose particle arrays
    ("x") are not n long, or unreadable."""
    import h5py
    if path is None or not path.exists():
        return None
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("run_key") != key or (n is not None and f["x"].shape[0] != n):
                return None
            st = _get(f)
    except (OSError, KeyError):
        return None
    st.pop("run_key", None)
    return st


def checkpointed(run, *, path, key, n, t_end, every, quiet, say, what):
    """Run `run(progress=, resume=, checkpoint=, checkpoint_every=)` (a run function of the
    floating-body or wave modules) with its checkpoint beside the result file `path` (None: no
    checkpoints): continue from a saved state of this key, save every `every` seconds and on
    Ctrl-C, say(msg) what happens. A run that stops on its state check becomes a
    SimulationError naming `what`; an interrupted run, once saved, a KeyboardInterrupt."""
    from ..errors import SimulationError
    ckpt = checkpoint_path(path) if path is not None else None
    resume = load(ckpt, key, n)
    if resume is not None:
        say(f"  continuing from the checkpoint at t = {resume['time']:.4g} s ({ckpt})")
    from .progress import RunProgress
    progress = RunProgress(t_end, resume["time"] if resume is not None else 0.0)
    saver = (lambda st: save(ckpt, key, st)) if ckpt is not None else None
    monitor = None if quiet else progress
    if path is not None:   # its progress beside the result, for `wecpipe status`
        from . import records as store
        monitor = store.heartbeat(path, t_end, {"what": what}, inner=monitor)
    try:
        r = run(progress=monitor, resume=resume, checkpoint=saver, checkpoint_every=every)
    except RuntimeError as exc:
        progress.finish()
        kept = f"; the last checkpoint stays in {ckpt}" if ckpt is not None and ckpt.exists() else ""
        if path is not None:
            store.mark_failed(path, exc, {"what": what})
        raise SimulationError(f"{what}: {exc}; no result was written{kept}") from None
    progress.finish()
    if r.interrupted:
        if ckpt is not None:
            say(f"  stopped; the state is saved in {ckpt} and the same command continues from it")
        raise KeyboardInterrupt
    return r


PARTICLE_FIELDS = ("x", "y", "z", "vx", "vy", "vz", "rho")


def particle_state(sim):
    """The particle state between two steps, in particle-id order, with time and step count
    (what Simulation.restore takes back)."""
    arr = sim.arrays()
    order = np.argsort(arr["id"])
    return {**{k: np.asarray(arr[k])[order] for k in PARTICLE_FIELDS}, "time": sim.time, "steps": sim.steps}


def write_run(path, case, result, series, units, meta, figure, say, csv_names=None):
    """A finished run's files: PATH (.h5: the case, series with units, /result), the CSV (of the
    series csv_names, equal in length; default all) and the PNG of `figure` beside it, each
    written atomically; the run's checkpoint and its status records go."""
    from . import records, save_figure, write_csv, write_hdf5
    from .. import plots
    write_hdf5(path, case, result, series=series, units=units, meta=meta)
    checkpoint_path(path).unlink(missing_ok=True)
    records.mark_finished(path)
    say(f"wrote {path}")
    csv = path.with_suffix(".csv")
    write_csv(csv, {f"{k} [{units[k]}]": series[k] for k in (csv_names or series)})
    say(f"wrote {csv}")
    png = path.with_suffix(".png")
    save_figure(figure, png)
    plots.close(figure)
    say(f"wrote {png}")


def run_key(fields):
    """A run's key: a short hash of every input that changes its result (fields, a JSON-able
    dict that carries its own version number)."""
    import hashlib
    import json
    return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:16]


def finished(path, key, names):
    """The series `names`, wall time and steps of the finished run stored at `path` under `key`
    (written by write_run), or None: no file, no /result, another key, or unreadable."""
    import h5py
    if path is None or not path.exists():
        return None
    try:
        with h5py.File(path, "r") as f:
            if "result" not in f or f["result"].attrs.get("run_key") != key:
                return None
            return ({k: f["series"][k][:] for k in names}, float(f["result"].attrs["wall_time_s"]),
                    int(f["result"].attrs["steps"]))
    except (OSError, KeyError):
        return None
