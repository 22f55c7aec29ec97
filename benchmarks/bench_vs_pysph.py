"""PySPH's own 3D dam break (SPHERIC test 2, pysph.examples.dam_break_3d,
--hdx 1.732) and wecpipe on the same geometry, resolution and smoothing length, timed in one
run of this script, with 1 and 2 OpenMP threads. Prints particle-steps per second for both and
their ratio, per particle and per fluid particle, and writes bench_vs_pysph.json.

PySPH lives in its own virtual environment (it needs numpy < 2 and Cython 3):

    python -m venv /tmp/pysph_env
    /tmp/pysph_env/bin/pip install 'numpy<2' 'cython>=3' mako setuptools wheel pytools beaker cyarray compyle
    /tmp/pysph_env/bin/pip install --no-build-isolation pysph
    python benchmarks/bench_vs_pysph.py --pysph-python /tmp/pysph_env/bin/python

How close the setups are: the same tank (3.22 x 1 x 1 m), water column (1.228 x 1 x 0.55 m)
and obstacle, dx = 0.02 m, Wendland kernel with h = 1.732 dx, Tait EOS with c0 = 10 sqrt(2 g 0.55),
artificial viscosity alpha = 0.25 and no density diffusion on both sides. They differ in the
integrator (PySPH: EPEC predictor-corrector with fixed-then-adaptive dt; ours: symplectic with
[SPH-7]), the walls (PySPH: 1 layer of boundary particles with the Hughes-Graham correction;
ours: DBC walls with the layers that fill 2h, so more wall particles) and the neighbour search
(PySPH: its linked list over a 2h grid; ours: cells of h scanned two each side). The PySPH rate is
(steps of the long run - steps of the short run) x particles / (time difference), which removes its
start-up (code generation is cached after the first call, which is untimed).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import write

SPHERIC = """
name = "spheric_test2"
[solver]
dim = 3
dp = {dp}
coefh = 1.0
coefsound = 14.142135623730951   # c0 = 10 sqrt(2 g 0.55), as PySPH's example
reference_depth = 0.55
alpha = 0.25
diffusion = "none"
[run]
end_time = 1.0
output_interval = 1.0
[tank]
length = 3.22
width = 1.0
height = 1.0
[[fluid]]
lo = [1.992, 0.0, 0.0]
hi = [3.22, 1.0, 0.55]
[[obstacle]]
lo = [0.6635, 0.2985, 0.0]
hi = [0.8245, 0.7015, 0.161]
"""

OURS = str(Path(__file__).resolve().parent / "_time_steps.py")

PYSPH_COUNT = r"""
import json
from pysph.examples._db_geometry import DamBreak3DGeometry
g = DamBreak3DGeometry(dx=%r, nboundary_layers=1, hdx=1.732, rho0=1000.0)
pas = g.create_particles()
print(json.dumps({p.name: p.get_number_of_particles() for p in pas}))
"""


def pysph_run(python, steps, dx, threads, workdir):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    cmd = [python, "-m", "pysph.examples.dam_break_3d", "--openmp", "--hdx", "1.732", "--dx", str(dx),
           "--max-steps", str(steps), "--disable-output", "-d", str(workdir)]
    t0 = time.perf_counter()
    subprocess.run(cmd, env=env, check=True, capture_output=True, text=True, cwd=workdir)
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--pysph-python", default="/tmp/pysph_env/bin/python")
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--steps", type=int, default=40, help="timed steps (PySPH: long run minus a 10-step run)")
    args = ap.parse_args()
    if not Path(args.pysph_python).exists():
        sys.exit(f"--pysph-python = {args.pysph_python}: no such interpreter (see this script's docstring)")
    counts = json.loads(subprocess.run([args.pysph_python, "-c", PYSPH_COUNT % args.dx], check=True,
                                       capture_output=True, text=True).stdout.strip().splitlines()[-1])
    n_pysph = sum(counts.values())
    print(f"PySPH particles: {counts} (total {n_pysph})", flush=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        wd = Path(tmp)
        pysph_run(args.pysph_python, 2, args.dx, 2, wd)   # compile and cache its generated code
        for threads in (1, 2):
            t_short = pysph_run(args.pysph_python, 10, args.dx, threads, wd)
            t_long = pysph_run(args.pysph_python, 10 + args.steps, args.dx, threads, wd)
            py_rate = args.steps * n_pysph / (t_long - t_short)
            env = dict(os.environ, OMP_NUM_THREADS=str(threads))
            r = subprocess.run([sys.executable, OURS, "-", str(args.steps)], input=SPHERIC.format(dp=args.dx),
                               env=env, check=True, capture_output=True, text=True)
            ours = json.loads(r.stdout.strip().splitlines()[-1])
            our_rate = ours["particles"] * ours["steps"] / ours["wall_s"]
            row = {"threads": threads, "pysph": {"particles": n_pysph, "fluid": counts.get("fluid"),
                                                  "particle_steps_per_s": py_rate,
                                                  "fluid_particle_steps_per_s": py_rate * counts.get("fluid", 0) / n_pysph,
                                                  "wall_short_s": t_short, "wall_long_s": t_long},
                   "wecpipe": {**ours, "particle_steps_per_s": our_rate,
                               "fluid_particle_steps_per_s": our_rate * ours["fluid"] / ours["particles"]}}
            row["ratio_per_particle"] = our_rate / py_rate
            row["ratio_per_fluid_particle"] = (row["wecpipe"]["fluid_particle_steps_per_s"]
                                               / row["pysph"]["fluid_particle_steps_per_s"])
            rows.append(row)
            print(f"{threads} thread(s): PySPH {py_rate:.3g} particle-steps/s ({n_pysph} particles), wecpipe "
                  f"{our_rate:.3g} ({ours['particles']} particles, {ours['fluid']} fluid): ratio "
                  f"{row['ratio_per_particle']:.2f} per particle, {row['ratio_per_fluid_particle']:.2f} per fluid "
                  "particle", flush=True)
    write("bench_vs_pysph", {"dx": args.dx, "steps": args.steps, "runs": rows})


if __name__ == "__main__":
    main()
