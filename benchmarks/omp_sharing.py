"""SPH throughput when the cores are shared: the 2D dam break (4,658
particles, 0.05 s of simulated time) alone, beside one busy single-threaded process, and two
runs at once, each with OpenMP threads that spin while waiting (OMP_WAIT_POLICY=active, about
libgomp's default before wecpipe set its own), that sleep (passive, wecpipe's default), or that
spin briefly and then sleep (spinN: GOMP_SPINCOUNT=N with no policy).

    python benchmarks/omp_sharing.py [--repeat 2] [--policies active,passive,spin2000]

Each figure is the best of --repeat runs, in particle-steps per second; the JSON also holds
each scenario's ratio to the run alone with the same policy.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import ROOT, merge_rows, update

CASE = ROOT / "cases" / "dambreak2d.toml"
BUSY = "import time\nt = time.time()\nwhile time.time() - t < 600: pass\n"


def short_case(folder):
    """The shipped dam break cut to 0.05 s (about 2,000 steps, a few seconds alone)."""
    text = CASE.read_text().replace("end_time = 0.3", "end_time = 0.05")
    path = Path(folder) / "dambreak_short.toml"
    path.write_text(text)
    return path


def start(case, out, policy):
    env = {k: v for k, v in os.environ.items() if k not in ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT")}
    if policy.startswith("spin"):
        env["GOMP_SPINCOUNT"] = policy[4:]
        env["OMP_WAIT_POLICY"] = ""   # wecpipe sets passive only where the variable is absent
    else:
        env["OMP_WAIT_POLICY"] = policy
    cmd = [sys.executable, "-m", "wecpipe.cli", "simulate", str(case), "--out", str(out), "--no-vtk", "-q", "--json"]
    return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=ROOT)


def rate(proc):
    out, _ = proc.communicate()
    if proc.returncode != 0:
        raise SystemExit(f"simulate failed (exit {proc.returncode})")
    line = [ln for ln in out.splitlines() if ln.startswith("{")][-1]
    return json.loads(line)["particle_steps_per_s"]


def scenario(case, tmp, policy, kind):
    """Particle-steps/s of one run (kind 'alone' or 'busy') or the mean of two ('pair')."""
    busy = subprocess.Popen([sys.executable, "-c", BUSY]) if kind == "busy" else None
    try:
        if busy:
            time.sleep(0.5)
        n = 2 if kind == "pair" else 1
        procs = [start(case, Path(tmp) / f"{kind}_{policy}_{i}_{time.monotonic_ns()}", policy) for i in range(n)]
        rates = [rate(p) for p in procs]
    finally:
        if busy:
            busy.kill()
            busy.wait()
    return sum(rates) / len(rates)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--policies", default="active,passive,spin2000")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        case = short_case(tmp)
        for policy in args.policies.split(","):
            row = {"policy": policy}
            for kind in ("alone", "busy", "pair"):
                row[kind] = max(scenario(case, tmp, policy, kind) for _ in range(args.repeat))
            row["busy_over_alone"] = row["busy"] / row["alone"]
            row["pair_over_alone"] = row["pair"] / row["alone"]
            rows.append(row)
            print(f"{policy:8s} alone {row['alone']:.3e}  beside a busy process {row['busy']:.3e} "
                  f"({row['busy_over_alone']:.2f})  two at once {row['pair']:.3e} each ({row['pair_over_alone']:.2f})",
                  flush=True)
    update("omp_sharing", lambda old: {
        "case": "dambreak2d, end_time 0.05 s", "cpus": os.cpu_count(),
        "rows": merge_rows(old.get("rows", []), rows, key=lambda r: r["policy"]),
        "unit": "particle-steps per second (best of repeats; pair: mean of the two runs)"})


if __name__ == "__main__":
    main()
