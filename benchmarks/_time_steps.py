"""Child process of the throughput benchmarks (a fresh process, so OMP_NUM_THREADS takes effect):
builds an SPH case, takes 20 warm-up steps, times `steps` more three times and prints one JSON
line with the fastest.

    python benchmarks/_time_steps.py CASE.toml|- STEPS [DP]    (- : the case text on stdin)
"""
import dataclasses
import json
import resource
import sys
import time

from wecpipe import sph
from wecpipe.simulate import build_particles, load_sph_case, parse_sph_case


def main():
    source, steps = sys.argv[1], int(sys.argv[2])
    case = parse_sph_case(sys.stdin.read(), "<stdin>") if source == "-" else load_sph_case(source)
    if len(sys.argv) > 3:
        case = dataclasses.replace(case, settings=dataclasses.replace(case.settings, dp=float(sys.argv[3])))
    ps = build_particles(case)
    sim = sph.make_simulation(case.settings, ps)
    for _ in range(20):
        sim.step()
    # the fastest of three timings: this machine's cores are shared (KVM), and another guest's
    # load only ever slows a timing down
    wall = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        wall = min(wall, time.perf_counter() - t0)
    print(json.dumps({"particles": ps.n, "fluid": ps.count(sph.FLUID), "steps": steps, "wall_s": wall,
                      "particle_steps_per_s": ps.n * steps / wall,
                      "peak_rss_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))


if __name__ == "__main__":
    main()
