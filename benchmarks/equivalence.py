"""Behaviour record of the SPH core and the models: a fixed set of short runs whose
outputs are hashed bit for bit, so a refactoring can show that it changed nothing.

    python benchmarks/equivalence.py --record benchmarks/equivalence.json   # before
    python benchmarks/equivalence.py --check benchmarks/equivalence.json    # after

Each SPH run takes a fixed number of steps on one OpenMP thread (with more, the order
in which the threads' body-force sums are added depends on the schedule) and records,
in particle-id order, the SHA-256 of positions, velocities and densities, the time
reached, and the body-force history. The models record the power sweep and the
time-domain series. --check prints, per run, "bitwise" or the largest relative
difference, and exits 1 when a run differs by more than --rtol (default 0: bitwise).
Runs that share no code path with a change still prove it did not leak into them.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
from pathlib import Path

os.environ["OMP_NUM_THREADS"] = "1"

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
FIELDS = ("x", "y", "z", "vx", "vy", "vz", "rho")


def _digest(arrays):
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(a, dtype=np.float64).tobytes())
    return h.hexdigest()


def _state(sim):
    arrays = sim.arrays()
    order = np.argsort(np.asarray(arrays["id"]))
    return {k: np.asarray(arrays[k])[order] for k in FIELDS}


def _sph_record(sim, steps, bodies=0):
    for _ in range(steps):
        sim.step()
    st = _state(sim)
    rec = {"time": float(sim.time), "steps": int(sim.steps), "state_sha256": _digest(st[k] for k in FIELDS),
           "state": {k: [float(np.min(v)), float(np.max(v)), float(np.sum(v))] for k, v in st.items()}}
    if bodies:
        fz = np.asarray(sim.body_forces(0)["fz"])
        rec["force_sha256"] = _digest([fz])
        rec["force"] = [float(v) for v in fz[-5:]]
    return rec


def dambreak(path, steps, **over):
    from wecpipe import sph
    from wecpipe.sph import simulate
    case = simulate.load_sph_case(ROOT / path)
    ps = simulate.build_particles(case)
    st = sph.SolverSettings(**{**case.settings.__dict__, **over})
    return _sph_record(sph.make_simulation(st, ps), steps)


def forced(case_file, dim, d_over_dp, steps, **over):
    from wecpipe import cases, forced_heave as fh, sph
    case = cases.load_case(ROOT / case_file)
    fs = fh.setup(case, d_over_dp=d_over_dp, dim=dim)
    st = sph.SolverSettings(**{**fs.settings.__dict__, **over})
    sim = sph.make_simulation(st, fs.particles)
    omega = fs.omega
    t, z, v = fh.motion_table(omega, fs.amplitude, 2.0)
    zeros = np.zeros_like(t)
    sim.set_motion(0, t, zeros, zeros, z, zeros, zeros, v, [0.0, 0.0, 0.0])
    return _sph_record(sim, steps, bodies=1)


def _cli_json(*args):
    import subprocess
    cmd = [sys.executable, "-c", "from wecpipe.cli import main; main()", *args, "--json"]
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def models():
    """The frequency-domain power sweeps and a Coulomb time-domain run of cylinder2, by the CLI."""
    case = "cases/cylinder2.toml"
    rec = {}
    for pto in ("linear", "coulomb"):
        rec[f"power_{pto}"] = _numbers(_cli_json("power-sweep", case, "--pto", pto))
    rec["timeseries_coulomb"] = _numbers(_cli_json("timeseries", case, "--pto", "coulomb", "--b-pto", "6"))
    return rec


def _numbers(obj):
    """The arrays of a result (dataclass, dict or xarray) as a digest and a few values."""
    out = {}
    for k, v in sorted(_flatten(obj).items()):
        try:
            a = np.asarray(v, dtype=float)
        except (TypeError, ValueError):
            continue
        if a.size == 0:
            continue
        out[k] = {"sha256": _digest([a]), "sum": float(np.nansum(a))}
    return out


def _flatten(obj, prefix=""):
    """Nested dicts and lists of dicts as {"a.b.0.c": value}."""
    if isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, list) and obj and isinstance(obj[0], (dict, list)):
        items = enumerate(obj)
    else:
        return {prefix.rstrip("."): obj}
    flat = {}
    for k, v in items:
        flat.update(_flatten(v, f"{prefix}{k}."))
    return flat


RUNS = {
    "dambreak2d_dbc": lambda: dambreak("cases/dambreak2d.toml", 100),
    "dambreak2d_mdbc": lambda: dambreak("cases/dambreak2d.toml", 100, boundary="mdbc"),
    "dambreak2d_gather": lambda: dambreak("cases/dambreak2d.toml", 60, half_pairs=False, reuse_lists=False),
    "dambreak3d": lambda: dambreak("cases/dambreak3d.toml", 100),
    "forced_2d_mdbc": lambda: forced("cases/cylinder2.toml", 2, 12, 150),
    "forced_axi": lambda: forced("cases/cylinder2_axi.toml", "axi", 12, 150),
    "forced_axi_gather": lambda: forced("cases/cylinder2_axi.toml", "axi", 12, 80, half_pairs=False),
    "forced_axi_blend": lambda: forced("cases/cylinder2_axi.toml", "axi", 12, 80, axi_momentum="blend"),
    "forced_3d_quarter": lambda: forced("cases/cylinder2.toml", 3, 7, 30),
    "models": models,
}


def _compare(old, new, rtol, path=""):
    """Differences between two records: [(where, old, new)]."""
    bad = []
    if isinstance(old, dict):
        for k in old:
            if k not in new:
                bad.append((f"{path}{k}", "present", "missing"))
            else:
                bad += _compare(old[k], new[k], rtol, f"{path}{k}.")
    elif isinstance(old, list):
        a, b = np.asarray(old, float), np.asarray(new, float)
        if a.shape != b.shape or not np.allclose(a, b, rtol=rtol, atol=0.0):
            bad.append((path.rstrip("."), old, new))
    elif old != new and not (isinstance(old, float) and abs(old - new) <= rtol * abs(old)):
        bad.append((path.rstrip("."), old, new))
    return bad


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--record", type=Path)
    g.add_argument("--check", type=Path)
    ap.add_argument("--only", default="", help="comma-separated run names")
    ap.add_argument("--rtol", type=float, default=0.0)
    args = ap.parse_args(argv)
    names = [n for n in args.only.split(",") if n] or list(RUNS)
    results = {}
    for name in names:
        results[name] = RUNS[name]()
        print(f"{name}: done", flush=True)
    if args.record:
        old = json.loads(args.record.read_text()) if args.record.exists() else {}
        old.update(results)
        tmp = args.record.with_suffix(".tmp")
        tmp.write_text(json.dumps(old, indent=1, sort_keys=True) + "\n")
        tmp.replace(args.record)
        print(f"wrote {args.record}")
        return 0
    ref = json.loads(args.check.read_text())
    failed = 0
    for name in names:
        diffs = [d for d in _compare(ref[name], results[name], args.rtol)
                 if not d[0].endswith("sha256") or args.rtol == 0.0]
        if not diffs:
            print(f"{name}: {'bitwise' if args.rtol == 0 else f'within rtol {args.rtol:g}'}")
        else:
            failed += 1
            for where, a, b in diffs[:6]:
                print(f"{name}: {where}: {a} -> {b}")
    print(json.dumps({"runs": len(names), "differing": failed}))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
