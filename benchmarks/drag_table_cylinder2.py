"""Amplitude-dependent drag of cylinder2: Cd(KC) from axisymmetric forced heave over several
amplitudes at T = 1.2 s, then the linear and Coulomb power curves at H = 0.15 m, T = 1.2 s with
that table against the constant Cd = 1.5 of the paper (SPEC section 1, [DC-2]).

    python benchmarks/drag_table_cylinder2.py [--d-over-dp 30] [--amplitudes 0.02,0.04,0.07,0.1,0.15]
        [--out results/drag_cyl2]

Runs, in order (each resumable, finished runs read back from OUT):
    wecpipe forced-heave cases/cylinder2_axi.toml --amplitudes A --d-over-dp N --out OUT --json
    wecpipe power-sweep cases/cylinder2_axi.toml --pto linear|coulomb --cd OUT/cylinder2_axi_drag.toml
        --method fd,td --json
and writes benchmarks/drag_table_cylinder2.json (the table, its power-law fit, and each curve's
maximum power and where it lies, for Cd = 0, the table and Cd = 1.5; rows keyed by D/dp), and
the figures benchmarks/drag_table_cylinder2.png (Cd against KC) and
drag_table_cylinder2_{linear,coulomb}.png (the power curves with both drag models).
The estimate printed first scales the case's measured D/dp = 50 run (45.6 min, 101629 particles,
27699 steps; docs/axisymmetric.md) by (N/50)^3 per amplitude. Run alone: OpenMP threads spin.
"""
from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import time

from _common import HERE, ROOT, merge_rows, read, write

NAME = "drag_table_cylinder2"
CASE = ROOT / "cases" / "cylinder2_axi.toml"
MINUTES_AT_50 = 45.6


def wecpipe(*args):
    """Run one wecpipe command; its --json output parsed, its stderr passed through."""
    t0 = time.perf_counter()
    p = subprocess.run([sys.executable, "-m", "wecpipe.cli", *map(str, args)], stdout=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.exit(f"wecpipe {' '.join(map(str, args))} exited {p.returncode}")
    return json.loads(p.stdout), time.perf_counter() - t0


def curve_summary(result):
    return [{"method": c["method"], "drag_model": c["drag_model"], "cd": c["cd"],
             "power_max": c["power_max"], "setting_at_max": c["damping_opt_argmax"],
             "formula_setting": c["damping_opt_formula"], "power_at_formula": c["power_at_formula"],
             "kc_at_max": None if c.get("kc") is None else _at(c, result),
             "td_iterations": c.get("td_iterations"), "td_converged": c.get("td_converged")} for c in result["curves"]]


def _at(curve, result):
    """KC of the curve's point nearest its argmax."""
    xs = result["damping"]
    i = min(range(len(xs)), key=lambda j: abs(xs[j] - curve["damping_opt_argmax"]))
    return curve["kc"][i]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--d-over-dp", type=float, default=30.0)
    ap.add_argument("--amplitudes", default="0.02,0.04,0.07,0.1,0.15")
    ap.add_argument("--out", default=str(ROOT / "results" / "drag_cyl2"))
    args = ap.parse_args()
    n_amp = len(args.amplitudes.split(","))
    est = MINUTES_AT_50 * (args.d_over_dp / 50.0) ** 3
    print(f"estimate: {n_amp} amplitudes x {est:.0f} min at D/dp = {args.d_over_dp:g} = {n_amp * est:.0f} min")
    fh, wall = wecpipe("forced-heave", CASE, "--amplitudes", args.amplitudes, "--d-over-dp", args.d_over_dp,
                       "--out", args.out, "--json")
    table = fh["drag_table"]
    if wall < sum(r["wall_time_s"] for r in fh["runs"]):   # the runs were read back: keep the timing of the run
        wall = next((r["command_wall_s"] for r in read(NAME).get("rows", []) if r["d_over_dp"] == args.d_over_dp), None)
    shutil.copyfile(table["file"].replace(".toml", ".png"), HERE / f"{NAME}.png")
    row = {"d_over_dp": args.d_over_dp, "amplitudes": args.amplitudes, "command_wall_s": wall,
           "points": table["points"], "fits": table["fits"],
           "runs": [{"amplitude": r["amplitude"], "kc": r["kc"], "cd": r["drag_coefficient"],
                     "spread": r["spread"]["drag_coefficient"], "added_mass": r["added_mass"],
                     "particles": r["particles"], "steps": r["steps"], "wall_time_s": r["wall_time_s"]}
                    for r in fh["runs"]]}
    for p in table["points"]:
        print(f"KC {p['kc']:.3f}: Cd = {p['cd']:.3f} +- {p['spread']:.3f} (a = {p['amplitude']:g} m)")
    for f in table["fits"]:
        if "a" in f:
            print(f"fit: Cd = {f['a']:.3g} KC^-{f['b']:.3g}, R^2 {f['r2']:.3f}")
    for pto, rng in (("linear", "0:150:151"), ("coulomb", "0:16:161")):
        res, _ = wecpipe("power-sweep", CASE, "--pto", pto, "--range", rng, "--height", 0.15, "--period", 1.2,
                         "--cd", table["file"], "--method", "fd,td", "--json", "--out", args.out)
        shutil.copyfile(f"{args.out}/cylinder2_axi_power_{pto}.png", HERE / f"{NAME}_{pto}.png")
        row[pto] = curve_summary(res)
        row[f"{pto}_warnings"] = res["warnings"]
        for c in row[pto]:
            label = "table" if c["drag_model"] == "table" else f"Cd {c['cd']:g}"
            print(f"{pto} {c['method']} {label}: P_max {c['power_max']:.4g} W at {c['setting_at_max']:.4g}"
                  + ("" if c["kc_at_max"] is None else f" (KC {c['kc_at_max']:.3g})"))
    old = read(NAME).get("rows", [])
    write(NAME, {"rows": merge_rows(old, [row], key=lambda r: r["d_over_dp"])})


if __name__ == "__main__":
    main()
