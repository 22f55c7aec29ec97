"""A/B throughput of two builds of the C++ core on the same workloads, run alternately so
that both see the same machine state: the check that a change to cpp/ left the SPH speed
unchanged.

    python benchmarks/bench_core_ab.py --a DIR_A --b DIR_B [--rounds 5] [--threads 2]
        [--steps 60] [--json benchmarks/bench_core_ab.json]

DIR_A and DIR_B each hold a built `_core` extension (for example one compiled from the last
release's cpp/ and one from the working tree with the same compiler flags). Each timing is a
subprocess that loads one of them as wecpipe._core, builds the workload, takes 20 warm-up
steps and times --steps steps. Printed per workload: the median and best particle-steps per
second of A and B, and B / A of the medians.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

CHILD = r"""
import importlib.util, sys, time, glob
core = glob.glob(sys.argv[1] + "/_core*.so")[0]
spec = importlib.util.spec_from_file_location("wecpipe._core", core)
mod = importlib.util.module_from_spec(spec); spec.loader.exec_module(mod); sys.modules["wecpipe._core"] = mod
import numpy as np
from wecpipe import cases, forced_heave as forced, sph
from wecpipe.sph import simulate
work, steps = sys.argv[2], int(sys.argv[3])
if work == "dambreak3d":
    c = simulate.load_sph_case("cases/dambreak3d.toml")
    sim = sph.make_simulation(c.settings, simulate.build_particles(c))
else:
    geometry, d_over_dp = {"axi30": ("axi", 30), "forced2d": (2, 30)}[work]
    case = cases.load_case("cases/cylinder2_axi.toml" if geometry == "axi" else "cases/cylinder2.toml")
    fs = forced.setup(case, d_over_dp=d_over_dp, dim=geometry)
    sim = sph.make_simulation(fs.settings, fs.particles)
    t, z, v = forced.motion_table(fs.omega, fs.amplitude, 5.0)
    zero = np.zeros_like(t)
    sim.set_motion(0, t, zero, zero, z, zero, zero, v, [0.0, 0.0, 0.0])
for _ in range(20):
    sim.step()
t0 = time.perf_counter()
for _ in range(steps):
    sim.step()
print(sim.size * steps / (time.perf_counter() - t0))
"""

WORKLOADS = ("axi30", "forced2d", "dambreak3d")


def timing(core_dir, work, steps, threads):
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    out = subprocess.run([sys.executable, "-c", CHILD, str(core_dir), work, str(steps)], cwd=ROOT, env=env,
                         capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a", type=Path, required=True)
    ap.add_argument("--b", type=Path, required=True)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--only", default=",".join(WORKLOADS))
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    rows = []
    for work in args.only.split(","):
        runs = {"a": [], "b": []}
        for _ in range(args.rounds):
            for key in ("a", "b"):
                runs[key].append(timing(getattr(args, key), work, args.steps, args.threads))
        ma, mb = statistics.median(runs["a"]), statistics.median(runs["b"])
        row = {"workload": work, "threads": args.threads, "steps": args.steps, "a": runs["a"], "b": runs["b"],
               "median_a": ma, "median_b": mb, "best_a": max(runs["a"]), "best_b": max(runs["b"]), "b_over_a": mb / ma}
        rows.append(row)
        print(f"{work}: A {ma:.3g} (best {row['best_a']:.3g}), B {mb:.3g} (best {row['best_b']:.3g}) "
              f"particle-steps/s; B/A = {mb / ma:.3f}", flush=True)
    if args.json:
        tmp = args.json.with_suffix(".tmp")
        tmp.write_text(json.dumps({"a": str(args.a), "b": str(args.b), "rows": rows}, indent=1) + "\n")
        tmp.replace(args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
