"""The one-pass pair loop (SolverSettings.half_pairs) against the gather form, timed side by side.

`interact` evaluates the fluid-fluid pairs either from each end (the gather form: one SIMD loop
per particle, every pair twice) or once for both ends (half_pairs: Simulation::half_pass, the far
end's share summed per thread). The two give the same rates to about 1e-11
(tests/test_sph_core.py::test_half_pairs_give_the_rates_of_the_gather_form); this script says
which is faster. One process per thread count (OMP_NUM_THREADS takes effect at start) builds
the forced-heave set-up of a case twice, one simulation per form, takes ten steps with each, then
times blocks of ten steps with the two forms alternately (ABBA order), so that a change in the
machine's speed during the run (other tenants) falls on both alike. It prints, per configuration,
the fastest and the median block per form and their ratios (gather / half: above 1, half is
faster).

The bodies start from rest, so the lists' automatic skin is at its widest and the lists serve
more stages than late in a run; what changes between the forms is the pair arithmetic, which the
two do in both cases, so the ratio is the figure to read, not the step time.

    python benchmarks/bench_half_pairs.py [--configs axi:30 axi:50 2:30 3:8] [--threads 1 2] [--reps 8]
        [--case cylinder2]

Run alone (OpenMP threads spin). Writes benchmarks/bench_half_pairs.json (rows keyed by case,
configuration and threads; a rerun replaces its own rows).
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

from _common import ROOT, merge_rows, update

NAME = "bench_half_pairs"


def child(case_path, dim, d_over_dp, reps):
    import dataclasses
    import time

    import numpy as np

    from wecpipe import forced_heave as forced, sph
    from wecpipe.cases import load_case
    case = load_case(case_path)
    fs = forced.setup(case, d_over_dp=d_over_dp, dim=dim)
    sims = {}
    for half in (False, True):
        sim = sph.make_simulation(dataclasses.replace(fs.settings, half_pairs=half), fs.particles)
        t, z, v = forced.motion_table(fs.omega, fs.amplitude, 10.0)
        zz = np.zeros_like(t)
        sim.set_motion(0, t, zz, zz, z, zz, zz, v, [0.0, 0.0, 0.0])
        for _ in range(10):
            sim.step()
        sims[half] = sim
    blocks = {False: [], True: []}
    for rep in range(reps):
        for half in ((False, True) if rep % 2 == 0 else (True, False)):
            t0 = time.perf_counter()
            for _ in range(10):
                sims[half].step()
            blocks[half].append((time.perf_counter() - t0) / 10)
    g, h = np.array(blocks[False]), np.array(blocks[True])
    print(json.dumps({"particles": int(fs.particles.n), "gather_min_ms": 1e3 * g.min(),
                      "gather_median_ms": 1e3 * float(np.median(g)), "half_min_ms": 1e3 * h.min(),
                      "half_median_ms": 1e3 * float(np.median(h)), "ratio_of_mins": float(g.min() / h.min()),
                      "ratio_of_medians": float(np.median(g) / np.median(h))}))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--configs", nargs="+", default=["axi:30", "axi:50", "2:30", "3:8"],
                    help="DIM:D_OVER_DP, DIM = axi, 2 or 3")
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    ap.add_argument("--reps", type=int, default=8)
    ap.add_argument("--case", default="cylinder2")
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    case_path = ROOT / "cases" / f"{args.case}.toml"
    if args.child:
        dim, dodp, reps = args.child
        child(case_path, dim if dim == "axi" else int(dim), float(dodp), int(reps))
        return
    rows = []
    for cfg in args.configs:
        dim, dodp = cfg.split(":")
        for nt in args.threads:
            env = {**os.environ, "OMP_NUM_THREADS": str(nt)}
            out = subprocess.run([sys.executable, __file__, "--case", args.case, "--child", dim, dodp, str(args.reps)],
                                 env=env, capture_output=True, text=True, check=True).stdout
            r = {"case": args.case, "dim": dim, "d_over_dp": float(dodp), "threads": nt, "reps": args.reps,
                 **json.loads(out.strip().splitlines()[-1])}
            rows.append(r)
            print(f"{args.case} {dim} D/dp {dodp} ({r['particles']} particles), {nt} thread(s): gather "
                  f"{r['gather_median_ms']:.1f} ms/step (fastest {r['gather_min_ms']:.1f}), half "
                  f"{r['half_median_ms']:.1f} ({r['half_min_ms']:.1f}): gather/half {r['ratio_of_medians']:.2f} "
                  f"of medians, {r['ratio_of_mins']:.2f} of fastest", flush=True)
    key = lambda r: (r["case"], r["dim"], r["d_over_dp"], r["threads"])
    update(NAME, lambda old: {"description": "ms per step of the gather form and of half_pairs, blocks of ten "
                                             "steps timed alternately; ratio > 1: half_pairs faster",
                              "runs": merge_rows(old.get("runs", []), rows, key)})


if __name__ == "__main__":
    main()
