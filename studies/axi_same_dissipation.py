"""Does a lower sound speed with the same numerical dissipation give the same Cd?

The axisymmetric forced heave of cylinder2 takes its time step from the sound speed
(dt = CFL h / c0, [SPH-7]): c0 = coefsound sqrt(g d) with coefsound 15 (the paper's). Its Cd
moves with coefsound (at D/dp 25: 1.18, 1.35, 1.45 for 10, 15, 20; docs/axisymmetric.md, 'Axisymmetric
mode'), but through the terms that scale with h c0: the artificial viscosity of [SPH-3]
(a kinematic viscosity of about alpha h c0 / 8), the density diffusion of [SPH-5] (delta h c0)
and the near-axis viscosity floor (axis_alpha). At the flow's Mach number, 0.5 m/s against
c0 = 31 to 47 m/s, compressibility itself should not matter. If so, a run at a lower coefsound
with alpha, delta and axis_alpha raised by the same factor keeps every dissipative term and
takes 15 / coefsound times fewer steps. This script runs that and sets it beside the ladder's
row at the same D/dp (benchmarks/ladder_axisymmetric.json, the default tank, 3 periods).

    python studies/axi_same_dissipation.py [--case cylinder2] [--d-over-dp 30] [--coefsound 10]
        [--periods 3]

Run alone (OpenMP threads spin). Writes studies/axi_same_dissipation.json (rows keyed by case,
D/dp, coefsound and periods; a rerun replaces its row).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import sys
import time

import numpy as np
import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import BENCHMARKS, ROOT, merge_rows, read, update

from wecpipe import forced_heave as forced
from wecpipe.bem import hydro
from wecpipe.cases import load_case

NAME = "axi_same_dissipation"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default="cylinder2")
    ap.add_argument("--d-over-dp", type=float, default=30.0)
    ap.add_argument("--coefsound", type=float, default=10.0)
    ap.add_argument("--periods", type=int, default=3)
    args = ap.parse_args()
    case = load_case(ROOT / "cases" / f"{args.case}.toml")
    fh0 = case.forced_heave
    scale = fh0.coefsound / args.coefsound
    # forced_heave.dissipation_coefsound: the case's alpha, delta and axi_axis_alpha scaled by `scale`
    case = dataclasses.replace(case, forced_heave=dataclasses.replace(fh0, coefsound=args.coefsound,
                                                                      dissipation_coefsound=fh0.coefsound))
    coeffs, _ = hydro.load_coefficients(case, None)
    a33, b33, _fe = coeffs.at(np.array([2 * math.pi / fh0.period]))
    fs = forced.setup(case, dim="axi", d_over_dp=args.d_over_dp)
    st = fs.settings
    print(f"{args.case} axi D/dp {args.d_over_dp:g}: coefsound {args.coefsound:g} (c0 {st.c0:.3g} m/s), alpha "
          f"{st.alpha:.4g}, delta {st.delta:.4g}, axis_alpha {st.axis_alpha:.4g} (x {scale:.3g}: alpha c0, delta c0 "
          f"as at coefsound {fh0.coefsound:g}); {fs.particles.n} particles", flush=True)

    def progress(s, rate, eta):
        sys.stderr.write(f"\r  t = {s.time:.3f} s, {rate:.0f} steps/s, ETA {eta:.0f} s   ")
        sys.stderr.flush()
    t0 = time.perf_counter()
    run = forced.run(fs, args.periods, snapshot=False, progress=progress)
    wall = time.perf_counter() - t0
    _fit, co = forced.analyse(run, case, args.periods - 1, radiation_damping=float(b33[0]))
    row = {"case": args.case, "d_over_dp": args.d_over_dp, "coefsound": args.coefsound, "periods": args.periods,
           "scale": scale, "c0": st.c0, "alpha": st.alpha, "delta": st.delta, "axis_alpha": st.axis_alpha,
           "tank_wavelengths": fh0.tank_wavelengths, "damping_wavelengths": fh0.damping_wavelengths,
           "body_refine": fs.body_refine, "particles": int(fs.particles.n), "steps": run.steps, "wall_time_s": wall,
           "added_mass": co.added_mass, "a33_bem": float(a33[0]), "drag_coefficient": co.drag_coefficient,
           "spread": co.spread, "per_period": co.per_period}
    ladder = [r for r in read("ladder_axisymmetric", folder=BENCHMARKS).get("runs", [])
              if r["case"] == args.case and r["d_over_dp"] == args.d_over_dp and r.get("status") == "ok"
              and r.get("periods") == args.periods and r.get("coefsound", 15.0) == fh0.coefsound
              and r.get("body_refine", 1) == fs.body_refine and r.get("axi_momentum") == fh0.axi_momentum
              and (r.get("tank_wavelengths", 1.0), r.get("damping_wavelengths", 0.5))
              == (fh0.tank_wavelengths, fh0.damping_wavelengths)]
    if ladder:
        ref = ladder[-1]
        row["reference"] = {k: ref.get(k) for k in ("drag_coefficient", "added_mass", "steps", "wall_time_s", "spread")}
        print(f"\nCd = {co.drag_coefficient:.3f} +- {co.spread['drag_coefficient']:.2g}, A33 = {co.added_mass:.3g} kg "
              f"in {run.steps} steps ({wall:.0f} s), against Cd = {ref['drag_coefficient']:.3f}, A33 = "
              f"{ref['added_mass']:.3g} kg in {ref['steps']} steps at coefsound {fh0.coefsound:g} (ladder row)")
    else:
        print(f"\nCd = {co.drag_coefficient:.3f} +- {co.spread['drag_coefficient']:.2g}, A33 = {co.added_mass:.3g} kg "
              f"in {run.steps} steps ({wall:.0f} s); no ladder row at this D/dp to compare")
    key = lambda r: (r["case"], r["d_over_dp"], r["coefsound"], r["periods"])
    update(NAME, lambda old: {"runs": merge_rows(old.get("runs", []), [row], key)})


if __name__ == "__main__":
    main()
