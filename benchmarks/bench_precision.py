"""The error of single-precision pair arithmetic against double on the
dam breaks. At a developed state (simulated time --time, the column well into its collapse) the fluid rates of [SPH-2]..[SPH-5] are
evaluated twice on the same particles: in double (the solver) and with every pair term in float
(positions kept in double, separations rounded to float, as DualSPHysics does). Reported: the rms
and max of |a_float - a_double| over the rms of |a_double - g| (the hydrodynamic acceleration),
and the rms error of the density rate over its rms.

    python benchmarks/bench_precision.py [--time 0.15]
"""
import argparse
import dataclasses

import numpy as np
from _common import ROOT, write

from wecpipe import sph
from wecpipe.sph.simulate import build_particles, load_sph_case


def errors(sim, gravity):
    d = sim.precision_study()
    f = np.asarray(d["kind"]) == sph.FLUID
    ad = np.asarray(d["acc_double"]).reshape(-1, 3)[f]
    af = np.asarray(d["acc_single"]).reshape(-1, 3)[f]
    hyd = np.linalg.norm(ad - [0.0, 0.0, -gravity], axis=1)
    scale = float(np.sqrt(np.mean(hyd ** 2)))
    e = np.linalg.norm(af - ad, axis=1)
    dd, df = np.asarray(d["drho_double"])[f], np.asarray(d["drho_single"])[f]
    return {"acc_rms_rel": float(np.sqrt(np.mean(e ** 2)) / scale), "acc_max_rel": float(e.max() / scale),
            "acc_scale": scale,
            "drho_rms_rel": float(np.sqrt(np.mean((df - dd) ** 2)) / np.sqrt(np.mean(dd ** 2)))}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--time", type=float, default=0.15, help="simulated time before the comparison [s]")
    args = ap.parse_args()
    rows = []
    for name, dps in (("dambreak2d", (0.005, 0.0025)), ("dambreak3d", (0.02,))):
        case = load_sph_case(ROOT / "cases" / f"{name}.toml")
        for dp in dps:
            st = dataclasses.replace(case.settings, dp=dp)
            c = dataclasses.replace(case, settings=st)
            sim = sph.make_simulation(st, build_particles(c))
            sim.run_until(args.time, 10 ** 9)
            r = {"case": name, "dp": dp, "particles": sim.size, "steps": sim.steps, "time_s": sim.time,
                 **errors(sim, st.gravity)}
            rows.append(r)
            print(f"{name} dp = {dp} ({sim.size} particles, t = {sim.time:.3f} s): acceleration error rms "
                  f"{r['acc_rms_rel']:.2e}, max {r['acc_max_rel']:.2e} (of rms |a - g| = {r['acc_scale']:.3g} m/s^2); "
                  f"density-rate error rms {r['drho_rms_rel']:.2e}", flush=True)
    write("bench_precision", {"runs": rows})


if __name__ == "__main__":
    main()
