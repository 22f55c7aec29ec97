"""Child process of the throughput benchmarks (a fresh process, so OMP_NUM_THREADS takes effect):
builds an SPH case, takes 20 warm-up steps, times `steps` more three times and prints one JSON
line with the fastest; with --until T it times instead the whole run from t = 0 to T (once).

    python benchmarks/_time_steps.py CASE.toml|- STEPS [DP] [--no-reuse] [--skin S] [--until T]
    (- : case text on stdin; S: the lists' skin in units of h, or auto)

The neighbour lists serve several stages while the particles drift little, so the cost per
step depends on the flow: `list_reuse_fraction` says what share of the timed stages reused them.
"""
import argparse
import dataclasses
import json
import resource
import sys
import time

from wecpipe import sph
from wecpipe.sph.simulate import build_particles, load_sph_case, parse_sph_case


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("steps", type=int)
    ap.add_argument("dp", type=float, nargs="?")
    ap.add_argument("--no-reuse", action="store_true")
    ap.add_argument("--skin", help='skin in units of h, or "auto"')
    ap.add_argument("--until", type=float)
    args = ap.parse_args()
    case = parse_sph_case(sys.stdin.read(), "<stdin>") if args.case == "-" else load_sph_case(args.case)
    st = case.settings
    if args.dp:
        st = dataclasses.replace(st, dp=args.dp)
    if args.no_reuse:
        st = dataclasses.replace(st, reuse_lists=False)
    if args.skin is not None:
        st = dataclasses.replace(st, list_skin=args.skin if args.skin == "auto" else float(args.skin))
    case = dataclasses.replace(case, settings=st)
    ps = build_particles(case)
    sim = sph.make_simulation(case.settings, ps)
    if args.until:
        t0 = time.perf_counter()
        sim.run_until(args.until, 10 ** 9)
        wall, steps, reuses = time.perf_counter() - t0, sim.steps, sim.list_reuses
    else:
        for _ in range(20):
            sim.step()
        # the fastest of three timings: this machine's cores are shared (KVM), and another guest's
        # load only ever slows a timing down
        wall = float("inf")
        for _ in range(3):
            r0 = sim.list_reuses
            t0 = time.perf_counter()
            for _ in range(args.steps):
                sim.step()
            w = time.perf_counter() - t0
            if w < wall:
                wall, reuses = w, sim.list_reuses - r0
        steps = args.steps
    print(json.dumps({"particles": ps.n, "fluid": ps.count(sph.FLUID), "steps": steps, "wall_s": wall,
                      "particle_steps_per_s": ps.n * steps / wall, "list_reuse_fraction": reuses / (2 * steps),
                      "simulated_time_s": sim.time, "list_skin_end": sim.list_skin_now,
                      "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))


if __name__ == "__main__":
    main()
