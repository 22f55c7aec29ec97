"""The energy budget of an inviscid 2D forced heave, with no BEM.

The hemisphere's B33 is 10-20 % above Capytaine's while its radiated wave is 5-10 % low
(hemisphere_energy_axisymmetric.py). This script asks whether that loss belongs to the
axisymmetric mode or to the moving body in any geometry. It runs the planar section of the
same body: the half-immersed circle R = 2.5 m of cases/sphere.toml in 2D (a half tank with its
symmetry plane), heaving at T = 3.2 s, and compares two powers per unit length, neither from BEM:

- P_in = <-F v>, the mean power the body puts in (equal to 1/2 B33 omega^2 a^2 of [FH-3]);
- P_wave = 2 x 1/2 rho g |eta_1|^2 c_g, the linear energy flux of the radiated waves, one each side
  (exact in 2D once the evanescent modes have died out, a few metres from the body), from
  |eta_1| the first harmonic of the surface at gauges x = 3 to 8 m (forced.column_elevation:
  the water column height from the particle areas).

An inviscid run should give P_wave = P_in at every gauge past the near field; the difference
is power lost near the body, and the force counts it as radiation damping. B33_wave =
B33 P_wave / P_in is the damping the radiated wave implies.

Reference: Ursell's (1949) multipole solution for the heaving half-immersed circle in deep
water gives the radiated wave amplitude per heave amplitude, |eta| / a = pi K R / sqrt(A^2 + B^2)
(K = omega^2 / g; A and B from a least-squares fit of the multipole coefficients on the body,
written here from the formulas of Ursell's paper), and B33 = rho g^2 (|eta| / a)^2 / omega^3 (the
energy flux of the two waves, deep water). The tank is 8 m deep, K d = 3.1: the deep-water
flux differs from the finite-depth one by under 1 %.

    python studies/energy_budget_2d.py [--d-over-dp 26] [--boundary mdbc] [--wall-force normal]
        [--amplitude 0.25] [--delta 0.1] [--coefsound 15] [--periods 6] [--body-refine 2]

Lists (comma-separated) run every combination. Rows merge into studies/energy_budget_2d.json
by all of these. Run alone: D/dp 26 takes about 2.5 min on one thread, 52 about 8 times that.
"""
from __future__ import annotations

import argparse
import dataclasses
import itertools
import math

import numpy as np

import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import merge_rows, update
from hemisphere_axisymmetric import case_text
from hemisphere_energy_axisymmetric import PERIOD, first_harmonic

from scipy.integrate import quad

from wecpipe import cases, forced_heave as forced
from wecpipe.models.freqdomain import wavenumber

NAME = "energy_budget_2d"
GAUGES = np.array([3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
FAR = GAUGES >= 5.0   # evanescent modes of a 2.5 m body are below 1 % beyond 2.5 m from it


def ursell_amplitude_ratio(kr, n_theta=60, n_multipoles=12):
    """|eta| / a of the waves radiated by a half-immersed circle heaving in deep water, at
    K R = kr (Ursell 1949: a wave source at the centre plus multipoles of order 2m, whose
    coefficients make the stream function on the body that of the heave, by least squares at
    n_theta angles). Converged to 1e-4 at n_theta 60, 12 multipoles (30 and 6 differ by 2e-4)."""
    k0 = kr   # radius 1

    def psi_c(th):
        return math.pi * math.exp(-k0 * math.cos(th)) * math.sin(k0 * math.sin(th))

    def psi_s(th):
        # int_0^inf exp(-k sin th) / (K^2 + k^2) [k sin(k cos th) + K cos(k cos th)] dk: a Fourier
        # integral (QUADPACK's QAWF) where it oscillates, towards the bottom of the body
        s, c = math.sin(th), math.cos(th)
        g1 = lambda k: math.exp(-k * s) * k / (k0 * k0 + k * k)
        g2 = lambda k: math.exp(-k * s) * k0 / (k0 * k0 + k * k)
        if c > 1e-9:
            integral = (quad(g1, 0.0, math.inf, weight="sin", wvar=c)[0]
                        + quad(g2, 0.0, math.inf, weight="cos", wvar=c)[0])
        else:
            integral = quad(g2, 0.0, math.inf)[0]
        return integral - math.pi * math.exp(-k0 * c) * math.cos(k0 * s)

    th = np.linspace(0.0, 0.5 * math.pi, n_theta)
    m = np.arange(1, n_multipoles + 1)
    fm = np.array([-np.sin(2 * m * t) - k0 / (2 * m - 1) * (np.sin((2 * m - 1) * t) - math.sin(t) * np.sin(math.pi * m - 0.5 * math.pi))
                   for t in th])
    top_c, top_s = psi_c(0.5 * math.pi), psi_s(0.5 * math.pi)
    p = np.linalg.lstsq(fm, np.array([psi_c(t) - top_c * math.sin(t) for t in th]), rcond=None)[0]
    q = np.linalg.lstsq(fm, np.array([psi_s(t) - top_s * math.sin(t) for t in th]), rcond=None)[0]
    w = (-1.0) ** (m - 1) * k0 / (2 * m - 1)
    return math.pi * k0 / math.hypot(top_c + w @ p, top_s + w @ q)


def one(d_over_dp, boundary, amplitude, delta, coefsound, periods, wall_force="normal", body_refine=2):
    case = cases.parse_case(case_text(1.5, 1.0, "ring", coefsound), "sphere.toml")
    fs = forced.setup(case, d_over_dp=d_over_dp, dim=2, amplitude=amplitude, period=PERIOD, alpha=0.0,
                      boundary=boundary, body_refine=body_refine)
    fs = dataclasses.replace(fs, settings=dataclasses.replace(fs.settings, delta=delta, wall_force=wall_force))
    inner = fs.half_width - fs.damping_length
    if GAUGES[-1] > inner - 1.0:
        raise SystemExit(f"gauges reach {GAUGES[-1]} m but the damping zone starts at {inner:.2f} m")
    run, t, eta, wall = forced.gauged_run(fs, periods, GAUGES, PERIOD / 64)
    n_an = periods - 3   # a ramp period, then two for the waves to pass the gauges
    _fit, co = forced.analyse(run, case, n_an)
    omega = fs.omega
    t1 = periods * PERIOD
    t_an = t1 - n_an * PERIOD
    amp = np.array([first_harmonic(t, eta[:, j], omega, t_an, t1) for j in range(len(GAUGES))])
    rho, g = case.water.density, case.water.gravity
    k = float(wavenumber(np.array([omega]), fs.depth, g)[0])
    cg = 0.5 * omega / k * (1.0 + 2.0 * k * fs.depth / math.sinh(2.0 * k * fs.depth))
    sel = run.time > t_an - 1e-9
    p_in = float(np.trapezoid(-run.force[sel] * run.velocity[sel], run.time[sel]) / (run.time[sel][-1] - run.time[sel][0]))
    p_wave = 2 * 0.5 * rho * g * amp ** 2 * cg
    ratio = float(np.mean(p_wave[FAR]) / p_in)
    radius = case.body.radius
    amp_ref = ursell_amplitude_ratio(omega ** 2 / g * radius)
    b33_ref = rho * g ** 2 * amp_ref ** 2 / omega ** 3
    return {"wall_force": wall_force, "body_refine": body_refine, "body_particles": fs.counts["body"],
            "ursell_eta_over_a": amp_ref, "ursell_radiation_damping": b33_ref,
            "error_radiation_damping": co.radiation_damping / b33_ref - 1,
            "error_eta": float(np.mean(amp[FAR]) / amplitude / amp_ref - 1),
            "d_over_dp": d_over_dp, "boundary": boundary, "amplitude": amplitude, "delta": delta,
            "coefsound": coefsound, "periods": periods, "dp": fs.dp, "particles": fs.counts["total"],
            "lattice_offsets": fs.offsets, "wall_time_s": wall, "depth": fs.depth,
            "added_mass": co.added_mass, "radiation_damping": co.radiation_damping,
            "gauges_m": GAUGES.tolist(), "eta_over_a": (amp / amplitude).tolist(),
            "power_in_w_per_m": p_in, "power_wave_w_per_m": p_wave.tolist(),
            "power_wave_over_in": ratio, "radiation_damping_from_wave": co.radiation_damping * ratio}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d-over-dp", default="26")
    ap.add_argument("--boundary", default="mdbc")
    ap.add_argument("--amplitude", default="0.25")
    ap.add_argument("--delta", default="0.1")
    ap.add_argument("--coefsound", default="15")
    ap.add_argument("--periods", type=int, default=6)
    ap.add_argument("--wall-force", default="normal", help="mDBC wall force: normal, pair or both (normal,pair)")
    ap.add_argument("--body-refine", default="2", help="body particle spacing dp/K: K1,K2,... (1 to 4; the tool's default 2)")
    args = ap.parse_args(argv)
    if args.periods < 4:
        raise SystemExit(f"--periods = {args.periods}: must be >= 4 (ramp, two to reach the gauges, one to analyse)")
    floats = lambda s: [float(v) for v in s.split(",") if v.strip()]
    key = lambda r: (r["d_over_dp"], r["boundary"], r["wall_force"], r.get("body_refine", 1), r["amplitude"], r["delta"],
                     r["coefsound"], r["periods"])
    for n, b, wf, k, a, d, c in itertools.product(floats(args.d_over_dp), args.boundary.split(","),
                                                  args.wall_force.split(","),
                                                  [int(v) for v in args.body_refine.split(",")], floats(args.amplitude),
                                                  floats(args.delta), floats(args.coefsound)):
        if b == "dbc" and wf != "normal":
            continue   # DBC walls have no normals: one run, labelled "normal"
        row = one(n, b, a, d, c, args.periods, wf, k)
        print(f"D/dp {n:g} {b} ({wf} wall force, body dp/{k}), a = {a:g} m, delta {d:g}, coefsound {c:g} ({row['particles']} particles, "
              f"{row['wall_time_s']:.0f} s): B33 {row['radiation_damping']:.4g} N s/m per m, P_in "
              f"{row['power_in_w_per_m']:.4g} W/m; wave |eta|/a at " + ", ".join(f"{x:g}" for x in GAUGES) + " m: "
              + ", ".join(f"{e:.3f}" for e in row["eta_over_a"])
              + f"; P_wave / P_in = {row['power_wave_over_in']:.3f} (B33 from the wave "
              f"{row['radiation_damping_from_wave']:.4g}); against Ursell (|eta|/a {row['ursell_eta_over_a']:.4f}, "
              f"B33 {row['ursell_radiation_damping']:.4g}): B33 {row['error_radiation_damping']:+.1%}, "
              f"wave {row['error_eta']:+.1%}", flush=True)
        # merged into the rows on disk now (another run may have added some since this one started)
        update(NAME, lambda old: {
            "command": "python studies/energy_budget_2d.py " + " ".join(argv if argv is not None else __import__("sys").argv[1:]),
            "note": "issues 5/6: inviscid 2D forced heave of the half-immersed circle R = 2.5 m, T = 3.2 s: "
                    "power put in by the body against the radiated waves' energy flux at x = 5-8 m",
            "runs": merge_rows(old.get("runs", []), [row], key)})


if __name__ == "__main__":
    main()
