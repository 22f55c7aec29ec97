"""A four-point SPH sweep on two Dask workers against the same sweep in one process,
and the same sweep killed with SIGKILL once its first point is written, then started again.

    python benchmarks/sweep_scale.py [--d-over-dp 20,22,24,26] [--periods 3]

The sweep is a forced-heave resolution ladder of a 2D cylinder section (D = 0.2 m, draft
0.12 m, depth 0.3 m, a = 0.03 m, T = 0.8 s, inviscid). Prints and writes (sweep_scale.json):
the wall time of each way, the largest relative difference of A33 and B33 between the workers'
runs and the serial runs on one OpenMP thread (the workers' count: the same arithmetic), and
beside it the difference from the serial runs on every core's thread (the order of the force
sums changes; in this inviscid ladder the round-off grows in the flow and shows in the second
analysed period), and for the killed sweep how many points the restart read back instead of
running.
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import ROOT, write

CASE = """name = "section2d"
[body]
shape = "cylinder"
diameter = 0.2
draft = 0.12
[water]
depth = 0.3
[forced_heave]
amplitude = 0.03
period = 0.8
d_over_dp = 20
alpha = 0.01
periods = {periods}
analysis_periods = {analysis}
tank_wavelengths = 0.75
damping_wavelengths = 0.35
coefsound = 10
"""


def sweep(case, ladder, out, extra=(), kill_after_first=False, threads=None):
    """Run the ladder; returns (wall s, JSON document or None when killed, stderr text)."""
    cmd = [sys.executable, "-m", "wecpipe.cli", "forced-heave", str(case), "--dim", "2", "--inviscid", "--json",
           "--d-over-dp-sweep", ladder, "--out", str(out), *extra]
    print("$ " + " ".join(cmd[2:]), flush=True)
    t0 = time.perf_counter()
    env = {**os.environ, **({"OMP_NUM_THREADS": str(threads)} if threads else {})}
    p = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         start_new_session=True, env=env)
    if kill_after_first:
        while p.poll() is None and not any(out.glob("*_inviscid.h5")):
            time.sleep(0.2)
        os.killpg(p.pid, signal.SIGKILL)   # the command and its workers, as a machine that goes down
        p.wait()
        return time.perf_counter() - t0, None, ""
    so, se = p.communicate()
    if p.returncode != 0:
        raise SystemExit(f"sweep failed ({p.returncode}): {se.strip().splitlines()[-1] if se.strip() else ''}")
    return time.perf_counter() - t0, json.loads(so.strip().splitlines()[-1]), se


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d-over-dp", default="20,22,24,26")
    ap.add_argument("--periods", type=int, default=3)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        case = tmp / "section2d.toml"
        case.write_text(CASE.format(periods=args.periods, analysis=args.periods - 1))
        t_serial, serial, _ = sweep(case, args.d_over_dp, tmp / "serial")
        t_one, one, _ = sweep(case, args.d_over_dp, tmp / "serial1", threads=1)
        t_par, par, _ = sweep(case, args.d_over_dp, tmp / "par", ("--workers", "2"))

        def differ(x):
            return max(abs(b[k] / a[k] - 1) for a, b in zip(x["runs"], par["runs"])
                       for k in ("added_mass", "radiation_damping"))
        diff, diff_threads = differ(one), differ(serial)
        t_kill, _, _ = sweep(case, args.d_over_dp, tmp / "killed", ("--workers", "2"), kill_after_first=True)
        written = len(list((tmp / "killed").glob("*_inviscid.h5")))
        t_rest, rest, err = sweep(case, args.d_over_dp, tmp / "killed", ("--workers", "2"))
        read_back = err.count("not repeated")
    row = {"ladder": args.d_over_dp, "periods": args.periods, "serial_s": t_serial, "serial_one_thread_s": t_one,
           "two_workers_s": t_par, "speed_up": t_serial / t_par, "max_relative_difference": diff,
           "max_relative_difference_other_threads": diff_threads,
           "killed_after_s": t_kill, "written_when_killed": written, "restart_s": t_rest,
           "restart_read_back": read_back, "restart_points": len(rest["runs"]),
           "run_wall_s": [r["wall_time_s"] for r in serial["runs"]]}
    print(f"serial {t_serial:.1f} s ({t_one:.1f} s on one thread), two workers {t_par:.1f} s "
          f"(x{row['speed_up']:.2f}); A33/B33 differ from the one-thread serial runs by at most {diff:.1e} (from "
          f"the serial runs on every core {diff_threads:.1e}); killed after {t_kill:.1f} s with {written} point(s) written, the restart read "
          f"{read_back} back and ran the rest in {t_rest:.1f} s")
    write("sweep_scale", {"rows": [row], "cpus": os.cpu_count()})


if __name__ == "__main__":
    main()
