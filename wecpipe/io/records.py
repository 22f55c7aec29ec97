"""The records of the runs in an output folder, for `wecpipe status`.

A run's result is RESULT.h5, written atomically when it finishes, with a /result group (the
commands read a finished run back by its key instead of repeating it). Beside it a run keeps:
  .STEM.checkpoint.h5   its state, while it is unfinished (the same command continues from it);
  .STEM.progress.json   its simulated time, end time and rate, rewritten every few seconds
                        while it runs (a heartbeat: a stale one is a run that stopped);
  .STEM.failed.json     the one-line error of its last attempt, when that failed.
All three are written atomically; the result writers (io.runstate.write_run,
forced_heave.output.write_run) remove them once the result is on disk.
"""
from __future__ import annotations

import contextlib
import json
import os
import socket
import time
from pathlib import Path

import numpy as np

HEARTBEAT_EVERY = 5.0   # s of wall time between progress records
STALE_AFTER = 120.0     # s without a progress record: the run is no longer running


def _side(path, what):
    path = Path(path)
    return path.with_name(f".{path.stem}.{what}")


def progress_path(path):
    return _side(path, "progress.json")


def failed_path(path):
    return _side(path, "failed.json")


@contextlib.contextmanager
def run_lock(path):
    """Hold .STEM.lock beside the result file `path` while a run writes it: a second process that
    would write the same run into the same folder gets a one-line InputError naming the holder
    (an advisory fcntl lock, released when the holder exits however it exits)."""
    import fcntl
    from ..errors import InputError
    lock = _side(path, "lock")
    lock.parent.mkdir(parents=True, exist_ok=True)
    fh = open(lock, "a+")
    try:
        fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        fh.seek(0)
        holder = fh.read().strip() or "another process"
        fh.close()
        raise InputError(f"{path}: {holder} is writing this run into the same folder; wait for it to finish, "
                         "or give another --out") from None
    try:
        fh.seek(0)
        fh.truncate()
        fh.write(f"wecpipe (pid {os.getpid()} on {socket.gethostname()})")
        fh.flush()
        yield
    finally:
        fh.close()


def _write(path, doc):
    from . import atomic_path
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(doc))


def heartbeat(path, t_end, inputs=None, inner=None):
    """A progress callback for sph.run (sim, steps_per_s, eta_s) that records the run's progress
    beside the result file `path` every HEARTBEAT_EVERY seconds and then calls `inner`.
    `inputs` (a JSON-able dict) names what the run computes, for `wecpipe status`."""
    started, last, first = time.time(), [0.0], []
    failed_path(path).unlink(missing_ok=True)

    def progress(sim, rate, eta):
        now = time.time()
        if not first:
            first.append(float(sim.time))   # where this attempt started (a resumed run: its checkpoint)
        if now - last[0] >= HEARTBEAT_EVERY:
            _write(progress_path(path), {"time": float(sim.time), "t_end": float(t_end), "steps": int(sim.steps),
                                         "time_started": first[0],
                                         "steps_per_s": float(rate), "started": started, "updated": now,
                                         "host": socket.gethostname(), "pid": os.getpid(), "inputs": inputs or {}})
            last[0] = now
        if inner is not None:
            inner(sim, rate, eta)
    return progress


def mark_failed(path, error, inputs=None):
    """Record that the run of `path` stopped with `error` (one line)."""
    progress_path(path).unlink(missing_ok=True)
    _write(failed_path(path), {"error": str(error), "when": time.time(), "inputs": inputs or {}})


def mark_finished(path):
    """The run of `path` is written: its progress and failure records go."""
    progress_path(path).unlink(missing_ok=True)
    failed_path(path).unlink(missing_ok=True)


def _read_json(path):
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def _result_state(path):
    """'done' with the run's meta, or 'incomplete' for a file without /result or unreadable."""
    import h5py
    try:
        with h5py.File(path, "r") as f:
            if "result" not in f:
                return "incomplete", {}
            info = {k: v for k, v in (f["meta"].attrs.items() if "meta" in f else ())
                    if k in ("written", "particles", "threads", "code_version")}
            wall = f["result"].attrs.get("wall_time_s", f["result"].attrs.get("wall_time"))
            if wall is not None and np.ndim(wall) == 0:
                info["wall_time"] = wall
            return "done", {k: (v.item() if hasattr(v, "item") else v) for k, v in info.items()}
    except (OSError, KeyError):
        return "incomplete", {}


def scan(folder, now=None):
    """Every run in `folder`: dicts of name, status (done, running, stopped, failed,
    incomplete), and what is known of it (time, t_end, ETA, error, inputs), sorted by name."""
    folder, now = Path(folder), time.time() if now is None else now
    runs = {}
    for p in folder.glob("*.h5"):
        if p.name.startswith("."):   # pathlib's * matches hidden files: checkpoints, resume copies
            continue
        status, meta = _result_state(p)
        runs[p.stem] = {"name": p.stem, "status": status, **meta}
    for p in folder.glob(".*.checkpoint.h5"):
        stem = p.name[1:-len(".checkpoint.h5")]
        if runs.get(stem, {}).get("status") != "done":
            runs[stem] = {"name": stem, "status": "stopped"}
    for p in folder.glob(".*.progress.json"):
        stem, doc = p.name[1:-len(".progress.json")], _read_json(p)
        if doc is None or runs.get(stem, {}).get("status") == "done":
            continue
        fresh = now - doc.get("updated", 0) < STALE_AFTER
        row = runs.setdefault(stem, {"name": stem})
        row.update(status="running" if fresh else "stopped", time=doc.get("time"), t_end=doc.get("t_end"),
                   host=doc.get("host"), inputs=doc.get("inputs", {}))
        el = doc.get("updated", now) - doc.get("started", now)
        done = doc.get("time", 0.0) - doc.get("time_started", 0.0)
        if fresh and el > 0 and done > 0:   # from the rate since this attempt started
            row["eta_s"] = (doc["t_end"] - doc["time"]) * el / done
    for p in folder.glob(".*.failed.json"):
        stem, doc = p.name[1:-len(".failed.json")], _read_json(p)
        if doc is None or runs.get(stem, {}).get("status") in ("done", "running"):
            continue
        runs.setdefault(stem, {"name": stem}).update(status="failed", error=doc.get("error"),
                                                     inputs=doc.get("inputs", {}))
    return [runs[k] for k in sorted(runs)]


def running_lines(folder):
    """A line per run in progress in `folder` (its heartbeat record): simulated time and ETA, for
    a sweep that has had no point finish for a while."""
    rows = [r for r in scan(folder) if r["status"] == "running"]
    return [f"{r['name']}: t = {r['time']:.3g} / {r['t_end']:.3g} s"
            + (f", ETA {r['eta_s']:.0f} s" if r.get("eta_s") is not None else "") for r in rows]
