"""SPH throughput in particle-steps per second for the 3D dam
break with obstacle (cases/dambreak3d.toml) and the 2D dam break at three sizes, with 1 and
2 OpenMP threads, and the parallel efficiency. Each size runs a fixed number of steps from
the initial state (after 20 warm-up steps), three times, the fastest kept (shared cores).

    python benchmarks/bench_sph_throughput.py [--steps 100] [--whole-run 0.02] [--only whole]
        [--skins 0.05,0.1] [--no-fresh] [--whole-threads 1,2]

The neighbour lists serve several stages while the particles drift less than half their skin,
so the cost of a step depends on the flow: the 40-step windows right after the gate opens
(slow flow: most stages reuse the lists) give the lower bound of the cost; --whole-run DP also
times the whole 3D dam break (t = 0 to 1 s, 2 threads) at that dp with the lists reused and with
a fresh search at every stage, the figure to compare with other codes' run times; --skins
times the whole run at each of these list skins (in units of h, or auto: chosen at each gather from the
drift rate, the default) and
--no-fresh leaves out the run without lists; --whole-threads runs each whole-run variant
with these OpenMP thread counts (default 2).

Each run is a subprocess (benchmarks/_time_steps.py) so OMP_NUM_THREADS takes effect.
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

from _common import ROOT, merge_rows, read, write

CHILD = str(Path(__file__).resolve().parent / "_time_steps.py")

ap = argparse.ArgumentParser()
ap.add_argument("--steps", type=int, default=40)
ap.add_argument("--whole-run", type=float, default=None, help="dp of the whole-run 3D timing")
ap.add_argument("--only", choices=("windows", "whole"), default=None)
ap.add_argument("--skins", default="0.05", help="list skins [h] of the whole-run timings")
ap.add_argument("--no-fresh", action="store_true", help="whole run: leave out the run without lists")
ap.add_argument("--whole-threads", default="2", help="OpenMP thread counts of the whole-run timings")
args = ap.parse_args()
# 3D: the reference resolutions and a coarser one (with our four wall layers the three
# span only 6.6x in particle count); 2D: a 10x span
runs = {"3d": (ROOT / "cases" / "dambreak3d.toml", [0.03, 0.02, 0.0135, 0.0085]),
        "2d": (ROOT / "cases" / "dambreak2d.toml", [0.005, 0.0025, 0.00125])}
out = {}
for geom, (case, dps) in (runs.items() if args.only != "whole" else []):
    out[geom] = []
    for dp in dps:
        row = {"dp": dp}
        for threads in (1, 2):
            env = dict(os.environ, OMP_NUM_THREADS=str(threads))
            r = subprocess.run([sys.executable, CHILD, str(case), str(args.steps), str(dp)], env=env,
                               check=True, capture_output=True, text=True)
            res = json.loads(r.stdout.strip().splitlines()[-1])
            row[f"threads{threads}"] = res
            row["particles"] = res["particles"]
        row["parallel_efficiency"] = (row["threads2"]["particle_steps_per_s"]
                                      / (2 * row["threads1"]["particle_steps_per_s"]))
        row["bytes_per_particle"] = row["threads2"]["peak_rss_bytes"] / row["particles"]
        for t in (1, 2):
            r_t = row[f"threads{t}"]
            r_t["steps_per_s"] = r_t["steps"] / r_t["wall_s"]
            r_t["fluid_particle_steps_per_s"] = r_t["fluid"] * r_t["steps_per_s"]
        print(f"{geom} dp = {dp:g} m, {row['particles']} particles: "
              f"{row['threads1']['particle_steps_per_s']:.3g} (1 thread), "
              f"{row['threads2']['particle_steps_per_s']:.3g} (2 threads) particle-steps/s, "
              f"efficiency {100 * row['parallel_efficiency']:.0f} %, peak RSS {row['bytes_per_particle']:.0f} B/particle; "
              f"{row['threads1']['fluid']} fluid: {row['threads1']['steps_per_s']:.3g} / "
              f"{row['threads2']['steps_per_s']:.3g} steps/s, lists reused at "
              f"{100 * row['threads2'].get('list_reuse_fraction', 0):.0f} % of the stages")
        out[geom].append(row)
    c = [r["threads2"]["particle_steps_per_s"] for r in out[geom]]
    print(f"{geom}: cost per particle-step varies by {100 * (max(c) / min(c) - 1):.0f} % over a "
          f"{out[geom][-1]['particles'] / out[geom][0]['particles']:.1f}x range of particle counts")
whole = []
if args.whole_run and args.only != "windows":
    case = runs["3d"][0]
    variants = ([(True, v if v == "auto" else float(v)) for v in args.skins.split(",")]
                + ([] if args.no_fresh else [(False, None)]))
    threads_list = [int(v) for v in args.whole_threads.split(",")]
    for (reuse, skin), threads in ((v, t) for v in variants for t in threads_list):
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        cmd = [sys.executable, CHILD, str(case), "0", str(args.whole_run), "--until", "1.0"]
        cmd += ["--skin", str(skin)] if reuse else ["--no-reuse"]
        r = subprocess.run(cmd, env=env, check=True, capture_output=True, text=True)
        res = json.loads(r.stdout.strip().splitlines()[-1])
        res.update(dp=args.whole_run, threads=threads, reuse_lists=reuse, list_skin=skin,
                   steps_per_s=res["steps"] / res["wall_s"])
        how = ("reused (skin auto, " + f"{res['list_skin_end']:.3g} h at the end)" if skin == "auto"
               else f"reused (skin {skin:g} h)") if reuse else "fresh every stage"
        print(f"3d whole run to t = {res['simulated_time_s']:.2f} s, dp = {args.whole_run:g} m, {threads} "
              f"thread{'s' if threads > 1 else ''}, {res['particles']} "
              f"particles, lists {how}: {res['steps']} steps in "
              f"{res['wall_s']:.0f} s = {res['steps_per_s']:.3g} steps/s, {res['particle_steps_per_s']:.3g} "
              f"particle-steps/s (lists reused at {100 * res['list_reuse_fraction']:.0f} % of the stages), "
              f"peak RSS {res['peak_rss_bytes'] / res['particles']:.0f} B/particle")
        whole.append(res)
def whole_key(r):
    """A whole-run row's dp, list setting and threads (rows written before list_skin existed used
    0.05 h; all rows before --whole-threads ran on 2 threads)."""
    skin = r.get("list_skin") or (0.05 if r.get("reuse_lists") else 0.0)
    return (r.get("dp"), bool(r.get("reuse_lists")), -1.0 if skin == "auto" else skin, r.get("threads", 2))


def cost_model(rows, threads):
    """O(N) with two kinds of particle: the wall time of a step fitted as a N_fluid + b N_wall
    over the sizes (least squares on the relative error). A wall particle costs a few per cent
    of a fluid one (the fit's b / a), so the cost per particle-step falls as the walls' share
    falls with dp; a fit that leaves every size within a few per cent shows the cost growing
    linearly in both counts."""
    import numpy as np
    key = f"threads{threads}"
    fluid = np.array([r[key]["fluid"] for r in rows], float)
    wall = np.array([r["particles"] for r in rows], float) - fluid
    t = np.array([r[key]["wall_s"] / r[key]["steps"] for r in rows])
    A = np.c_[fluid, wall] / t[:, None]
    (a, b), *_ = np.linalg.lstsq(A, np.ones(len(t)), rcond=None)
    dev = (a * fluid + b * wall) / t - 1
    return {"s_per_fluid_particle_step": float(a), "s_per_wall_particle_step": float(b),
            "wall_over_fluid": float(b / a), "model_over_measured_minus_1": [float(v) for v in dev],
            "max_abs_deviation": float(np.abs(dev).max())}


old_json = read("bench_sph_throughput")   # a partial run (--only) keeps the other part's figures
runs_now = out or old_json.get("runs", {})
models = {}
for geom, rows in runs_now.items():
    models[geom] = {f"threads{t}": cost_model(rows, t) for t in (1, 2)}
    for t in (1, 2):
        m = models[geom][f"threads{t}"]
        print(f"{geom}, {t} thread{'s' if t > 1 else ''}: step time = {m['s_per_fluid_particle_step']:.3g} s x fluid + "
              f"{m['s_per_wall_particle_step']:.3g} s x wall particles (a wall particle {100 * m['wall_over_fluid']:.1f} % "
              f"of a fluid one), within {100 * m['max_abs_deviation']:.1f} % at every size")

write("bench_sph_throughput", {"runs": runs_now, "cost_model": models, "steps": args.steps,
                               "whole_run": merge_rows(old_json.get("whole_run", []), whole, whole_key),
                               "note": "peak RSS includes the Python interpreter and numpy"})
