"""Does the tank change the per-period Cd of the axisymmetric forced heave?

Over six periods the per-period Cd of cylinder1 at D/dp 28 fell from 1.73 (period 2) to 0.93
(periods 5 and 6) in the default tank (radius R + 1 wavelength, damping over its outer half
wavelength). The radiated ring wave needs about 3.5 periods to go out to the tank wall and back
(group velocity at the tank's depth), so a wave reflected by the damping zone or by the wall
through it could reach the body in the analysed periods. This script runs the same viscous test
(alpha and B33 from BEM as the CLI) in tanks of several sizes and damping lengths and records:

- A33, B33 and Cd of every whole period after the ramp ([FH-1]..[FH-4], SPEC section 6);
- the surface elevation at gauges between the body and the damping zone, and per period its
  first-harmonic amplitude there: an outgoing wave alone keeps it period to period; a returning
  wave makes it beat;
- the arrival time of a wave from the tank wall, 2 (half-width - R) / c_g, in periods.

If the per-period coefficients of two tanks agree while both are free of returning waves, the
settled value is the body's; if they part when the returning wave arrives, the tank is in it.

    python studies/axi_tank_check.py [--case cylinder1] [--d-over-dp 28] [--periods 6]
        [--tanks 1.0:0.5 2.0:1.0]     (tank_wavelengths:damping_wavelengths)

Writes studies/axi_tank_check.json (rows kept across runs, keyed by case, D/dp, tank,
damping length and periods; a finished row is not rerun).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import time

import numpy as np
import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import ROOT, merge_rows, read, update

from wecpipe import forced_heave as forced
from wecpipe.bem import hydro
from wecpipe.cases import load_case

NAME = "axi_tank_check"


def first_harmonic(t, eta, omega, t0, t1):
    """Amplitude of the omega component of eta over [t0, t1] (a whole number of periods), from
    the gauge's uniform samples in it. (fourier.fit_harmonics asks the record to reach the end
    of its last period within 1 % of T, which gauges sampled every T/32 need not.)"""
    m = (t >= t0) & (t < t1)
    if m.sum() < 8:
        return float("nan")
    tt, e = t[m], eta[m] - eta[m].mean()
    c = 2.0 * np.mean(e * np.cos(omega * tt))
    s = 2.0 * np.mean(e * np.sin(omega * tt))
    return float(math.hypot(c, s))


def one(name, d_over_dp, periods, tank, damp):
    case = load_case(ROOT / "cases" / f"{name}.toml")
    fh = dataclasses.replace(case.forced_heave, tank_wavelengths=tank, damping_wavelengths=damp)
    case = dataclasses.replace(case, forced_heave=fh)
    coeffs, _ = hydro.load_coefficients(case, None)
    omega = 2 * math.pi / fh.period
    a33, b33, _fe = coeffs.at(np.array([omega]))
    fs = forced.setup(case, dim="axi", d_over_dp=d_over_dp, alpha=fh.alpha)
    R, lam = case.body.radius, fs.wavelength
    inner = fs.half_width - fs.damping_length
    gauges = [R + 0.25 * lam, R + 0.5 * (inner - R), inner]
    back = forced.return_times(fs, R)
    row = {"case": name, "d_over_dp": d_over_dp, "tank_wavelengths": tank, "damping_wavelengths": damp,
           "periods": periods, "dp": fs.dp, "particles": fs.counts["total"], "alpha": fh.alpha,
           "half_width": fs.half_width, "damping_start": inner, "wavelength": lam,
           "group_velocity": forced.group_velocity(fs),
           "wall_return_periods": back["wall"], "zone_return_periods": back["zone"],
           "kc": fs.kc, "a33_bem": float(a33[0]), "b33_bem": float(b33[0]), "gauges": gauges}
    print(f"{name} D/dp {d_over_dp:g}, tank {tank:g}:{damp:g} wavelengths: {row['particles']} particles, "
          f"radius {fs.half_width:.3f} m, a wave from the wall is back after "
          f"{row['wall_return_periods']:.2f} periods (from the zone's start {row['zone_return_periods']:.2f})",
          flush=True)
    t0 = time.perf_counter()
    try:
        run, t, eta, _wall = forced.gauged_run(fs, periods, gauges, fh.period / 32)
        _fit, co = forced.analyse(run, case, periods - 1, radiation_damping=float(b33[0]))
        T = fh.period
        row.update(status="ok", added_mass=co.added_mass, radiation_damping=co.radiation_damping,
                   drag_coefficient=co.drag_coefficient, per_period=co.per_period, steps=run.steps,
                   particle_area_range=list(run.area_range),
                   gauge_amplitude=[[first_harmonic(t, eta[:, j], omega, p * T, (p + 1) * T)
                                     for p in range(1, periods)] for j in range(len(gauges))],
                   gauge_times=t[::2].tolist(), gauge_elevation=eta[::2].T.tolist())
    except RuntimeError as exc:
        row.update(status=str(exc))
    row["wall_time_s"] = time.perf_counter() - t0
    return row


def key(r):
    return (r["case"], r["d_over_dp"], r["tank_wavelengths"], r["damping_wavelengths"], r["periods"])


def report(rows):
    for r in rows:
        if r.get("status") != "ok":
            print(f"{key(r)}: {r.get('status')}")
            continue
        pp = r["per_period"]
        print(f"{r['case']} D/dp {r['d_over_dp']:g} tank {r['tank_wavelengths']:g}:{r['damping_wavelengths']:g} "
              f"({r['particles']} particles, {r['wall_time_s']:.0f} s; wall wave back after "
              f"{r['wall_return_periods']:.2f} periods)")
        print("  period:          " + " ".join(f"{p:7d}" for p in range(2, r["periods"] + 1)))
        print("  Cd:              " + " ".join(f"{v:7.3f}" for v in pp["drag_coefficient"]))
        print("  A33 [kg]:        " + " ".join(f"{v:7.2f}" for v in pp["added_mass"]))
        print("  B33 [N s/m]:     " + " ".join(f"{v:7.2f}" for v in pp["radiation_damping"]))
        for g, amp in zip(r["gauges"], r["gauge_amplitude"]):
            print(f"  |eta1| at r={g:5.2f}: " + " ".join(f"{1e3 * v:7.3f}" for v in amp) + "  mm")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default="cylinder1")
    ap.add_argument("--d-over-dp", type=float, default=28.0)
    ap.add_argument("--periods", type=int, default=6)
    ap.add_argument("--tanks", nargs="+", default=["1.0:0.5", "2.0:1.0"])
    args = ap.parse_args()
    rows = read(NAME).get("runs", [])
    for spec in args.tanks:
        tank, damp = (float(v) for v in spec.split(":"))
        k = (args.case, args.d_over_dp, tank, damp, args.periods)
        if any(key(r) == k and r.get("status") == "ok" for r in rows):
            continue
        new = one(args.case, args.d_over_dp, args.periods, tank, damp)
        # merged into the rows on disk now: another run of this script may have written some meanwhile
        rows = update(NAME, lambda old: {"runs": merge_rows(old.get("runs", []), [new], key)})["runs"]
    report(rows)


if __name__ == "__main__":
    main()
