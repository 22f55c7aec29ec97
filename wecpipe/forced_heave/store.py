"""The forced-heave run store: a finished run's HDF5 file is read back instead of repeated,
and a run in progress saves its state to a checkpoint beside it (OUT/.NAME.checkpoint.h5),
both keyed by the case and the run's settings (run_key) and written atomically.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np

from .. import io
from .experiment import STATE_FIELDS

CHECKPOINT_EVERY = 600.0   # s of wall time between checkpoints: a crash loses at most ten minutes


def applied_alpha(case, alpha):
    """The artificial viscosity a run applies: alpha as given (the case's or --alpha) times
    forced_heave.dissipation_scale (1 by default; see geometry.setup)."""
    return alpha * case.forced_heave.dissipation_scale


# 1: the keys before versioning; 2: every field named (the case hash over all of its fields)
KEY_VERSION = 2


def checkpoint_path(path):
    """The checkpoint file of the run file `path`."""
    return path.with_name(f".{path.stem}.checkpoint.h5")


def save_checkpoint(path, key, state):
    """Write an experiment.run state atomically (temporary file, then rename)."""
    import h5py
    with io.atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as f:
            f.attrs["run_key"] = key
            for k in ("time", "steps", "wall_time"):
                f.attrs[k] = state[k]
            f.attrs["area_range"] = np.asarray(state["area_range"], float)
            for k in STATE_FIELDS + ("force_time", "force"):
                f.create_dataset(k, data=np.asarray(state[k]))
            if "mass" in state:   # a run that splits and merges rings (experiment.run, fs.remesh)
                f.create_dataset("mass", data=np.asarray(state["mass"]))
                f.create_dataset("kind", data=np.asarray(state["kind"]))
                f.attrs["split"], f.attrs["merged"] = int(state["split"]), int(state["merged"])
                f.attrs["next_remesh"] = float(state["next_remesh"])


def load_checkpoint(path, key, n=None):
    """The state saved for this run key, or None (no file, another run's, one of another
    particle count n, or unreadable)."""
    import h5py
    if not path.exists():
        return None
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("run_key") != key:
                return None
            if n is not None and f["x"].shape[0] != n:
                return None
            st = {k: f[k][:] for k in STATE_FIELDS + ("force_time", "force")}
            st.update(time=float(f.attrs["time"]), steps=int(f.attrs["steps"]),
                      wall_time=float(f.attrs["wall_time"]), area_range=tuple(f.attrs["area_range"]))
            if "mass" in f:
                st.update(mass=f["mass"][:], kind=f["kind"][:], split=int(f.attrs["split"]),
                          merged=int(f.attrs["merged"]), next_remesh=float(f.attrs["next_remesh"]))
            return st
    except (OSError, KeyError):
        return None


def _refinement_key(r):
    """The levels' part of a run key (None for one level); the inner box only where there is an
    overlap band, so the keys of runs without one stand."""
    if not r:
        return None
    key = {k: r[k] for k in ("dp_coarse", "box_lo", "box_hi", "shift", "velocity")}
    if r.get("overlap", 0.0) > 0:
        key |= {"inner_lo": r["inner_lo"], "inner_hi": r["inner_hi"]}
    return key


def run_key(case, fs, alpha, periods):
    """A run's key: a versioned hash of every input that changes its result. The case hash
    covers the case's physics, with the body lattice and ring remeshing the run uses (the
    option's or the case's); the set-up's own choices (fluid left out on a flat face, the
    near-axis floor, two levels) are named. KEY_VERSION goes up when a change of the code alters
    the result of the same inputs."""
    ran = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, body_refine=fs.body_refine,
                                                                     axi_remesh=fs.remesh))
    r = fs.refinement
    fields = {"v": KEY_VERSION, "case": ran.hash, "dim": fs.dim_label, "dp": fs.dp, "quarter": fs.quarter,
              "omega": fs.omega, "a": fs.amplitude, "alpha": alpha, "periods": periods,
              "boundary": fs.settings.boundary, "cleared": fs.cleared,
              "axis_alpha": fs.settings.axis_alpha if fs.axisymmetric else 0.0,
              "refinement": _refinement_key(r)}
    payload = json.dumps(fields, sort_keys=True)
    return hashlib.sha256(payload.encode()).hexdigest()[:16]


def cached_run(path, key):
    """The series of the finished run stored at `path` under `key`, or None."""
    import h5py
    if not path.exists():
        return None
    try:
        with h5py.File(path, "r") as f:
            if "result" not in f or f["result"].attrs.get("run_key") != key:
                return None
            # a list is written as a dataset of /result (io._write_group); files from before
            # the area monitor have none
            ar = f["result"]["particle_area_range"][()] if "particle_area_range" in f["result"] else None
            return {k: f["series"][k][:] for k in ("time", "force", "heave", "velocity")} | {
                "wall_time": float(f["result"].attrs["wall_time_s"]), "steps": int(f["result"].attrs["steps"]),
                "area_range": tuple(float(v) for v in ar) if ar is not None else (1.0, 1.0),
                "split": int(f["result"].attrs.get("rings_split", 0)),
                "merged": int(f["result"].attrs.get("rings_merged", 0)),
                "particles_end": int(f["result"].attrs.get("particles_end", f["meta"].attrs["particles"]
                                                           if "meta" in f else 0))}
    except OSError:
        return None

