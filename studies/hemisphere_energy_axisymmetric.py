"""Where the hemisphere's B33 error comes from, by an energy budget.

The inviscid forced heave of the hemisphere (cases/sphere.toml, R = 2.5 m, centre at the still
level; T = 3.2 s, a = 0.25 m, the tank of hemisphere_axisymmetric.py) in the axisymmetric mode,
with free-surface gauges at r = 3 to 10 m. Per run it reports, against Capytaine (solved here at
the SPH tank's depth):

- B33 from the force ([FH-3]) and the mean power the body puts into the fluid, P_in = <-F v>;
- the first harmonic of the surface elevation at each gauge, |eta_1| / a, against Capytaine's
  radiated elevation; Capytaine's elevation is per unit heave displacement here (checked: at
  r = 10 m it equals the far-field Hankel wave whose energy flux is 1/2 B33 omega^2 a^2);
- the radiated power P_wave = (|eta_1| / |eta_BEM|)^2 P_BEM from the mean ratio at the outer
  gauges (7.5 and 10 m, where the evanescent modes have died out), so that
  P_in - P_wave is the power lost between the body and the gauges.

In an inviscid run P_in and P_wave should both be P_BEM = 1/2 B33_BEM omega^2 a^2. A gap between
them is numerical dissipation near the body, which the force-based B33 counts as radiation (and
a viscous run's Cd, with B33 from BEM, as drag).

The gauge is forced.column_elevation, the water column height from the particle areas:
eta(r) = sum_a w(r_a - r) V_a - d, V_a = m_a / (2 pi r_a rho_a) the ring's area in the meridian
plane and w a Gaussian of standard deviation 1.5 dp (integral 1), i.e. mass conservation in a
strip, smooth in time.

    python studies/hemisphere_energy_axisymmetric.py [--d-over-dp 25,35,50] [--boundary mdbc]
        [--periods 5] [--body-refine 2]

Rows merge into studies/hemisphere_energy_axisymmetric.json by (D/dp, boundary, periods,
body_refine); rows without body_refine ran with the body at dp (K = 1).
Run alone (OpenMP threads spin); D/dp 25 / 35 / 50 take about 1.5 / 4.5 / 10 min on 2 cores.
"""
from __future__ import annotations

import argparse
import math

import numpy as np

import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import merge_rows, read, update
from hemisphere_axisymmetric import case_text

from wecpipe import cases, forced_heave as forced

NAME = "hemisphere_energy_axisymmetric"
PERIOD, AMPLITUDE, RADIUS = 3.2, 0.25, 2.5
GAUGES = np.array([3.0, 3.75, 5.0, 6.25, 7.5, 10.0])
OUTER = GAUGES >= 7.5


def capytaine_reference(case, depth):
    """A33, B33 and the complex radiated elevation at GAUGES per unit heave displacement, on the
    mesh wecpipe's BEM uses for the case (hydro.body_mesh), solved at the tank's depth."""
    import capytaine as cpt
    from wecpipe.bem import hydro
    cpt.set_logging("WARNING")
    rho, g = case.water.density, case.water.gravity
    mesh, lid = hydro.body_mesh(case)
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(only=["Heave"]))
    omega = 2 * math.pi / PERIOD
    solver = cpt.BEMSolver()
    res = solver.solve(cpt.RadiationProblem(body=body, omega=omega, radiating_dof="Heave", water_depth=depth,
                                            rho=rho, g=g))
    pts = np.stack([GAUGES, np.zeros_like(GAUGES)], axis=1)
    eta = np.asarray(solver.compute_free_surface_elevation(pts, res))
    return float(res.added_mass["Heave"]), float(res.radiation_damping["Heave"]), eta


def first_harmonic(t, y, omega, t0, t1):
    """Amplitude of the omega component of y over [t0, t1] (least squares with a mean)."""
    sel = (t > t0 - 1e-9) & (t <= t1 + 1e-9)
    tt = t[sel]
    m = np.stack([np.ones_like(tt), np.sin(omega * tt), np.cos(omega * tt)], axis=1)
    c, *_ = np.linalg.lstsq(m, y[sel], rcond=None)
    return float(math.hypot(c[1], c[2]))


def the_case():
    return cases.parse_case(case_text(1.5, 1.0, "ring"), "sphere.toml")


def reference(ref_cache, depth):
    key = round(depth, 9)
    if key not in ref_cache:
        ref_cache[key] = capytaine_reference(the_case(), depth)
    return ref_cache[key]


def one(d_over_dp, boundary, periods, ref_cache, body_refine=2):
    case = the_case()
    fs = forced.setup(case, d_over_dp=d_over_dp, dim="axi", amplitude=AMPLITUDE, period=PERIOD, alpha=0.0,
                      boundary=boundary, body_refine=body_refine)
    dp, depth = fs.dp, fs.depth
    run, t, eta, wall = forced.gauged_run(fs, periods, GAUGES, PERIOD / 64)
    n_an = periods - 2
    _fit, co = forced.analyse(run, case, n_an)
    omega = fs.omega
    t1 = periods * PERIOD
    t_an = t1 - n_an * PERIOD
    amp = np.array([first_harmonic(t, eta[:, j], omega, t_an, t1) for j in range(len(GAUGES))])
    ft, fz, v = run.time, run.force, run.velocity
    sel = ft > t_an - 1e-9
    p_in = float(np.trapezoid(-fz[sel] * v[sel], ft[sel]) / (ft[sel][-1] - ft[sel][0]))
    raw = {"d_over_dp": d_over_dp, "boundary": boundary, "periods": periods, "body_refine": body_refine, "dp": dp,
           "particles": fs.counts["total"], "wall_time_s": wall, "depth": depth,
           "added_mass": co.added_mass, "radiation_damping": co.radiation_damping,
           "gauges_m": GAUGES.tolist(), "eta_over_a": (amp / AMPLITUDE).tolist(), "power_in_w": p_in}
    return against_bem(raw, reference(ref_cache, depth))


def against_bem(row, ref):
    """The row's SPH figures (A33, B33, eta/a, P_in) against the Capytaine reference ref."""
    a33_bem, b33_bem, eta_bem = ref
    omega = 2 * math.pi / PERIOD
    ratio = np.asarray(row["eta_over_a"]) / np.abs(eta_bem)
    p_bem = 0.5 * b33_bem * (omega * AMPLITUDE) ** 2
    p_wave = float(np.mean(ratio[OUTER]) ** 2 * p_bem)
    p_in = row["power_in_w"]
    return {**row, "bem_added_mass": a33_bem, "bem_radiation_damping": b33_bem,
            "error_added_mass": row["added_mass"] / a33_bem - 1,
            "error_radiation_damping": row["radiation_damping"] / b33_bem - 1,
            "eta_over_a_bem": np.abs(eta_bem).tolist(), "eta_error": (ratio - 1).tolist(),
            "power_wave_w": p_wave, "power_bem_w": p_bem,
            "power_in_over_bem": p_in / p_bem, "power_wave_over_bem": p_wave / p_bem,
            "power_lost_over_bem": (p_in - p_wave) / p_bem}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d-over-dp", default="25,35,50", help="comma-separated; empty: only re-reference the rows")
    ap.add_argument("--boundary", default="mdbc", help="mdbc, dbc or both (mdbc,dbc)")
    ap.add_argument("--periods", type=int, default=5)
    ap.add_argument("--body-refine", default="2", help="body particle spacing dp/K: K1,K2,... (default 2, the tool's)")
    args = ap.parse_args(argv)
    if args.periods < 3:
        raise SystemExit(f"--periods = {args.periods}: must be >= 3 (the ramp, then whole periods to analyse)")
    rows = list(read(NAME).get("runs", []))
    # rows from before body_refine ran with the body at dp (K = 1)
    key = lambda r: (r["d_over_dp"], r["boundary"], r["periods"], r.get("body_refine", 1))
    ref_cache = {}
    # every row against the same reference: the current Capytaine solve of the case's own mesh
    rows = [against_bem(r, reference(ref_cache, r["depth"])) for r in rows]
    grid = [(b, float(v), int(k)) for b in args.boundary.split(",") for v in args.d_over_dp.split(",") if v.strip()
            for k in args.body_refine.split(",")]
    for boundary, n, k in grid:
        row = one(n, boundary, args.periods, ref_cache, k)
        print(f"D/dp {n:g} {boundary}, body dp/{k} ({row['particles']} particles, {row['wall_time_s']:.0f} s): "
              f"B33 {row['error_radiation_damping']:+.1%}, A33 {row['error_added_mass']:+.1%}; wave at r = "
              + ", ".join(f"{r:g}" for r in GAUGES) + " m: "
              + ", ".join(f"{e:+.1%}" for e in row["eta_error"])
              + f"; P_in / P_BEM = {row['power_in_over_bem']:.2f}, P_wave / P_BEM = {row['power_wave_over_bem']:.2f}",
              flush=True)
        # merged into the rows on disk now (another run may have added some since this one started),
        # each against the same reference as at the start
        rows = update(NAME, lambda old: {
            "command": "python studies/hemisphere_energy_axisymmetric.py "
                       + " ".join(argv if argv is not None else __import__("sys").argv[1:]),
            "note": "energy budget of the hemisphere's inviscid forced heave (axisymmetric, "
                    "T = 3.2 s, a = 0.25 m): power put in by the body against the power carried by the "
                    "radiated wave (gauges at 7.5 and 10 m), both over Capytaine's 1/2 B33 omega^2 a^2",
            "runs": merge_rows([against_bem(r, reference(ref_cache, r["depth"])) for r in old.get("runs", [])],
                               [row], key)})["runs"]
    if not args.d_over_dp.strip():
        update(NAME, lambda old: {**old, "runs": [against_bem(r, reference(ref_cache, r["depth"]))
                                                  for r in old.get("runs", [])]})
        rows = read(NAME)["runs"]
        for r in rows:
            print(f"D/dp {r['d_over_dp']:g} {r['boundary']}, body dp/{r.get('body_refine', 1)}: B33 {r['error_radiation_damping']:+.1%}, "
                  f"A33 {r['error_added_mass']:+.1%}; P_in / P_BEM = {r['power_in_over_bem']:.2f}, "
                  f"P_wave / P_BEM = {r['power_wave_over_bem']:.2f}")


if __name__ == "__main__":
    main()
