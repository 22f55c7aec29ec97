"""The 2D dam break front against Martin & Moyce (1952), n^2 = 2,
at increasing resolution, for DBC and mDBC; errors per time, written as JSON.

    python benchmarks/bench_dambreak2d.py [--n 20,40,80]

Two comparisons are printed: the raw one (SPH at the tabulated T) and one with a single
time offset T0 (SPH at T - T0), fitted per run to all seven points. The offset is the one
free parameter that the experiment leaves open: the column in a real tank is not released
in an instant, and a slower release delays the early front by a near-constant time, which a
simulation started from rest at t = 0 does not see. Both are written to the JSON; the fitted
T0 is reported so that it can be judged (a few hundredths of the time scale is plausible, a
large one would hide a real error).

A third comparison is against a numerical solution of the same problem rather than the
experiment: the MPS simulation of Koshizuka & Oka (1996), their figure of the front (n^2 = 2,
instantaneous release, as digitised with PySPH's examples), raw, for 0.3 < T <= 2.5 and over
all its points (to T = 2.94). Two independent models of the instantaneous release should agree
with each other without an offset, and what they both miss is the experiment's release.
`--reanalyse` recomputes the comparisons of the leading front from the series stored in the
JSON, without running anything.

The front is the farthest fluid particle ("leading", the figures above). Two more definitions
are written beside it, so that a few particles shot ahead of the surge can be told from the
surge: "contiguous", the end of the run of occupied columns of width dp that starts at the wall
(particles beyond an empty column are left out), and "two_layer", the end of the run of columns
holding at least two particles (a film one particle thick is left out).
"""
import argparse
import math
import sys
import time

import numpy as np
from scipy.optimize import minimize_scalar

from _common import merge_rows, read, update, write

from wecpipe import sph

# Martin & Moyce (1952) figure 3, n^2 = 2, a = 2.25 in: T = t sqrt(2 g / a), Z = front / a
MM = np.array([[0.832, 1.217], [1.219, 1.474], [1.997, 2.292], [2.547, 2.995], [3.345, 4.134],
               [4.034, 4.944], [4.418, 5.881]])
# Koshizuka & Oka (1996), MPS simulation, n^2 = 2: T = t sqrt(2 g / a), Z = front / a
KO_MPS = np.array([[0.000, 1.002], [0.227, 1.019], [0.416, 1.091], [0.591, 1.205], [0.778, 1.351],
                   [0.958, 1.512], [1.095, 1.637], [1.226, 1.771], [1.381, 1.931], [1.536, 2.100],
                   [1.684, 2.268], [1.858, 2.480], [2.043, 2.707], [2.278, 3.004], [2.451, 3.251],
                   [2.604, 3.481], [2.752, 3.700], [2.943, 3.997]])
TO_2_5 = MM[:, 0] <= 2.5   # the points up to T = 2.5, the range of the accuracy target
DT_STAR = 0.025   # sampling of the SPH front in T (linear interpolation between samples)


def fronts(x, dp):
    """(leading, contiguous, two_layer) front positions of fluid particles at x >= 0 (see above)."""
    counts = np.bincount(np.maximum(np.floor(x / dp), 0).astype(int))   # x < 0: a particle pressed into the wall

    def run_end(ok):
        bad = np.flatnonzero(~ok)
        return float((bad[0] if bad.size else ok.size) * dp)

    return float(x.max()), run_end(counts > 0), run_end(counts >= 2)


def analyse(ts, zs):
    """Comparisons of a leading-front series Z(T): against Martin & Moyce raw and with a fitted
    offset T0 (SPH at T - T0), and against Koshizuka & Oka's MPS raw."""
    def front(t_star):
        return np.interp(t_star, ts, zs)

    z = front(MM[:, 0])
    err = z / MM[:, 1] - 1
    fit = minimize_scalar(lambda s: float(np.sum((front(MM[:, 0] - s) / MM[:, 1] - 1) ** 2)),
                          bounds=(-0.5, 0.8), method="bounded")
    shift = float(fit.x)
    err_s = front(MM[:, 0] - shift) / MM[:, 1] - 1
    m_all = KO_MPS[:, 0] > 0.3               # the first points are within a particle of the start
    m_25 = m_all & (KO_MPS[:, 0] <= 2.5)
    err_m = front(KO_MPS[:, 0]) / KO_MPS[:, 1] - 1
    return {"T": MM[:, 0], "Z_sph": z, "Z_ref": MM[:, 1], "relative_error": err,
            "max_abs_error_T_le_2_5": float(np.abs(err[TO_2_5]).max()),
            "fitted_offset_T0": shift, "relative_error_offset": err_s,
            "max_abs_error_offset_T_le_2_5": float(np.abs(err_s[TO_2_5]).max()),
            "mps": {"reference": "Koshizuka & Oka (1996), MPS simulation", "T": KO_MPS[m_all, 0],
                    "relative_error": err_m[m_all],
                    "max_abs_error_T_le_2_5": float(np.abs(err_m[m_25]).max()),
                    "max_abs_error_all": float(np.abs(err_m[m_all]).max())}}


def report(row):
    err, err_s, mps = row["relative_error"], row["relative_error_offset"], row["mps"]
    print(f"n = {row['n_across']:3d} ({row['particles']} particles), {row['boundary']}: front against Martin & Moyce "
          f"{100 * min(err):+.1f} .. {100 * max(err):+.1f} %, max |error| for T <= 2.5: "
          f"{100 * row['max_abs_error_T_le_2_5']:.1f} %; with T0 = {row['fitted_offset_T0']:.3f}: "
          f"{100 * min(err_s):+.1f} .. {100 * max(err_s):+.1f} %, for T <= 2.5: "
          f"{100 * row['max_abs_error_offset_T_le_2_5']:.1f} %; against the MPS of Koshizuka & Oka "
          f"{100 * min(mps['relative_error']):+.1f} .. {100 * max(mps['relative_error']):+.1f} %, "
          f"max |error| for T <= 2.5: {100 * mps['max_abs_error_T_le_2_5']:.1f} %; {row['wall_time_s']:.0f} s", flush=True)
    if "other_fronts" in row:
        o = row["other_fronts"]
        print(f"    raw max |error| for T <= 2.5 of the contiguous / two-layer front against Martin & Moyce: "
              f"{100 * o['contiguous']['max_abs_error_T_le_2_5']:.1f} / "
              f"{100 * o['two_layer']['max_abs_error_T_le_2_5']:.1f} %", flush=True)


ap = argparse.ArgumentParser()
ap.add_argument("--n", default="20,40", help="particles across the column width")
ap.add_argument("--reanalyse", action="store_true",
                help="recompute the comparisons from the front series in the JSON; run nothing")
args = ap.parse_args()
a = 0.1
scale = math.sqrt(2 * 9.81 / a)
out = {"reference": "Martin & Moyce (1952), n^2 = 2; numerical: Koshizuka & Oka (1996) MPS", "runs": [],
       "offset_note": "Z_sph(T - T0) against Z_ref(T), T0 fitted to all points by least squares in the "
                      "relative error"}
if args.reanalyse:
    for r in read("bench_dambreak2d").get("runs", []):
        r.update(analyse(np.array(r["front_series"]["T"]), np.array(r["front_series"]["Z"])))
        report(r)
        out["runs"].append(r)
    write("bench_dambreak2d", out)
    sys.exit(0)
for n in [int(v) for v in args.n.split(",")]:
    for boundary in ("dbc", "mdbc"):
        dp = a / n
        L = 8 * a
        st = sph.SolverSettings(dim=2, dp=dp, c0=20 * math.sqrt(9.81 * 2 * a), lo=(0, 0, 0), hi=(L, 0, 3 * a),
                                boundary=boundary)
        walls = sph.box_walls((0, 0, 0), (L, 0, 3 * a), dp, 2, sph.wall_layers(dp, 2))
        ps = sph.assemble([(sph.lattice((0, 0, 0), (a, 0, 2 * a), dp, 2), 0, -1),
                           (walls, 1, -1, sph.box_wall_ghosts(walls, (0, 0, 0), (L, 0, 3 * a), 2))],
                          dp, 2, 1000.0, 9.81, st.eos_b, 2 * a)
        sim = sph.make_simulation(st, ps)
        t0 = time.perf_counter()
        ts, fr = [0.0], [(1.0, 1.0, 1.0)]
        for t_star in np.arange(DT_STAR, MM[-1, 0] + 1e-9, DT_STAR):
            sph.run(sim, t_star / scale)
            arr = sim.arrays()
            ts.append(t_star)
            fr.append(tuple(v / a for v in fronts(arr["x"][arr["kind"] == 0], dp)))
        wall = time.perf_counter() - t0
        ts, fr = np.array(ts), np.array(fr)
        other = {}
        for k, name in ((1, "contiguous"), (2, "two_layer")):
            e = np.interp(MM[:, 0], ts, fr[:, k]) / MM[:, 1] - 1
            other[name] = {"relative_error": e, "max_abs_error_T_le_2_5": float(np.abs(e[TO_2_5]).max()),
                           "Z": fr[:, k]}
        row = {"n_across": n, "boundary": boundary, "particles": ps.n, **analyse(ts, fr[:, 0]),
               "front_series": {"T": ts, "Z": fr[:, 0]}, "other_fronts": other,
               "wall_time_s": wall, "steps": sim.steps}
        report(row)
        out["runs"].append(row)
# rows of resolutions not rerun now are kept from the earlier JSON
update("bench_dambreak2d",
       lambda old: {**out, "runs": merge_rows(old.get("runs", []), out["runs"], lambda r: (r["n_across"], r["boundary"]))})
