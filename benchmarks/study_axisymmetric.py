"""Verification ladder of the axisymmetric (r, z) SPH mode (SPEC section 5b).

(a) still cylindrical tank: bottom pressure / (rho g d), rms and max radial velocity /
    sqrt(g d), density noise near the axis and elsewhere, particle area range; two
    resolutions, h = sqrt(2) dp and 1.2 sqrt(2) dp.
(b) J0 standing wave: period against omega^2 = g k tanh(k d) at three resolutions,
    beside the planar cos mode of the same code.
(c) forced heave of cylinder2 (D/dp = 20, three periods), inviscid and alpha = 0.01:
    whether it runs, and when it stops if not.

Run alone (OpenMP threads spin): python benchmarks/study_axisymmetric.py [--quick] [--no-forced-heave]
Writes benchmarks/study_axisymmetric.json.
"""
from __future__ import annotations

import argparse

from _common import write
from ladder_axisymmetric import one

from wecpipe.sph import axiverify


def still(quick):
    rows = []
    for dp in ((0.02,) if quick else (0.02, 0.01)):
        for coefh in (1.0, 1.2):
            try:
                # settled as in the test: a 3 s relaxation, statistics over 4.5-6 s
                r = axiverify.still_tank(0.3, 0.3, dp, t_end=6.0, settle=4.5, coefh=coefh, relax=3.0)
                r["status"] = "ok"
            except RuntimeError as exc:
                r = {"dp": dp, "status": str(exc)}
            r["coefh"] = coefh
            rows.append(r)
            print(f"(a) still tank dp = {dp} coefh = {coefh}: " + (
                f"p/(rho g d) = {[round(v, 4) for v in r['bottom_pressure_ratio']]}, "
                f"u_rms = {r['radial_velocity_rms']:.2e}, u_max = {r['radial_velocity_max']:.2e} sqrt(g d), "
                f"density noise axis/rest = {r['density_noise_axis']:.1e}/{r['density_noise_rest']:.1e}, "
                f"area {r['area_range']}, {r['wall_time_s']:.0f} s" if r["status"] == "ok" else r["status"]),
                flush=True)
    return rows


def standing(quick):
    rows = []
    for dp in ((0.025, 0.0125) if quick else (0.025, 0.0125, 0.00625)):
        for axi in (True, False):
            try:
                r = axiverify.standing_wave(0.5, 0.25, dp, periods=3.0, axisymmetric=axi)
            except RuntimeError as exc:
                rows.append({"dp": dp, "axisymmetric": axi, "status": str(exc)})
                print(f"(b) standing wave {'J0 (axi)' if axi else 'cos (planar)'} dp = {dp}: {exc}", flush=True)
                continue
            r.pop("time")
            r.pop("modal_velocity")
            r["status"] = "ok"
            rows.append(r)
            print(f"(b) standing wave {'J0 (axi)' if axi else 'cos (planar)'} dp = {dp}: T_sph = "
                  f"{r['period_sph']:.4f} s vs {r['period_theory']:.4f} s ({100 * r['period_error']:+.2f} %), "
                  f"amplitude ratio per period {r['decay_per_period'] ** (1 / 2):.3f}, {r['wall_time_s']:.0f} s",
                  flush=True)
    return rows


def forced_heave():
    """(c) on cylinder2 at D/dp = 20: the inviscid run's A33 and B33 against BEM, and the viscous
    run's Cd (the ladder's runs, benchmarks/ladder_axisymmetric.py, at one resolution)."""
    rows = []
    for alpha in (0.0, 0.01):
        r = one("cylinder2", 20, 3, alpha=alpha)
        if r["status"] == "ok":
            status = (f"ok: A33 = {r['added_mass']:.3g} kg (BEM {r['a33_bem']:.3g}), B33 = {r['radiation_damping']:.3g} "
                      f"N s/m (BEM {r['b33_bem']:.3g})" + (f", Cd = {r['drag_coefficient']:.3g} +- "
                                                           f"{r['spread']['drag_coefficient']:.2g}" if alpha > 0 else ""))
        else:
            status = r["status"]
        rows.append({"case": "cylinder2", "d_over_dp": 20, "alpha": alpha, "particles": r["particles"],
                     "status": status, "wall_time_s": r["wall_time_s"]})
        print(f"(c) cylinder2 axi D/dp = 20, alpha = {alpha}: {status} ({r['wall_time_s']:.0f} s)", flush=True)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="coarse resolutions only")
    ap.add_argument("--no-forced-heave", action="store_true",
                    help="skip (c); benchmarks/ladder_axisymmetric.py has the forced-heave ladder")
    args = ap.parse_args()
    out = {"still_tank": still(args.quick), "standing_wave": standing(args.quick)}
    if not args.no_forced_heave:
        out["forced_heave"] = forced_heave()
    write("study_axisymmetric", out)


if __name__ == "__main__":
    main()
