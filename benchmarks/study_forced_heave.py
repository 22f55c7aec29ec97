"""Forced-heave coefficients at increasing resolution.

(a) the sphere's A33 and B33 (inviscid, a = 0.25 m) at three periods against Capytaine;
(b) Cd of cylinder2 (a = 0.1 m, T = 1.2 s) and cylinder1 (a = 0.045 m, T = 1.5 s) against
    SPEC section 1, with wall time per run and its scaling.

At the end the JSON gets `cost_estimate`: the wall time of cylinder2 at D/dp = 10, 20, 50 and of
cylinder1 at D/dp = 28 (its coarsest) and 50 in the same dimension, from the measured cost per
particle-step of the finest cylinder2 run times the particles of the tank rule and the steps
of [SPH-7] at each D/dp (and the measured exponent of wall time in D/dp where there are two runs).

Runs are the `wecpipe forced-heave` command (so they resume: finished runs are read back), and
each invocation merges its rows into the JSON (a sphere study and a Cd study can run apart).
Long: the 3D runs take minutes to hours each on 2 cores (cylinder2 at D/dp = 10: 4.2 h); --dim 2
gives the (cheaper, 2D-section) study.
The sphere needs D/dp >= 12 and cylinder2 D/dp >= 6.5 (six particles across the draft);
cylinder1's draft of 0.11 m needs D/dp >= 27, about 2e6 particles in the 3D quarter tank.

    python benchmarks/study_forced_heave.py --dim 2 --d-over-dp 10,20
    python benchmarks/study_forced_heave.py --dim 3 --cases "" --sphere-periods 2.0 --sphere-d-over-dp 12,20 --periods 5
    python benchmarks/study_forced_heave.py --dim 3 --cases cylinder2 --d-over-dp 7 --periods 3
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from _common import HERE, ROOT, CliFailed, cli_json, merge_rows, read, update

ap = argparse.ArgumentParser()
ap.add_argument("--dim", default="2")
ap.add_argument("--d-over-dp", default="10,20", help="resolutions of the Cd study")
ap.add_argument("--sphere-periods", default="")
ap.add_argument("--sphere-d-over-dp", default=None, help="resolutions of the sphere study (default: --d-over-dp)")
ap.add_argument("--sphere-amplitude", default="0.25")
ap.add_argument("--periods", default=None, help="periods simulated per run (default: the case's)")
ap.add_argument("--cases", default="cylinder2,cylinder1")
args = ap.parse_args()
name_json = f"study_forced_heave_{args.dim}d"


def save(section, key, runs):
    """Merge `runs` (by D/dp) into out[section][key] of the JSON as it is on disk now (another
    invocation may have written other rows meanwhile), write it, return the merged document."""
    def build(old):
        doc = {"dim": int(args.dim), "cd": old.get("cd", {}), "sphere": old.get("sphere", {})}
        # rows by D/dp and body lattice (rows from before body_refine ran with the body at dp)
        doc[section][key] = merge_rows(doc[section].get(key, []), runs,
                                       lambda r: (float(f"{r['d_over_dp']:.6g}"), r.get("body_refine", 1)))
        return doc
    return update(name_json, build)


out = None
extra = ["--periods", args.periods] if args.periods else []


def run(cmd):
    try:
        d = cli_json(["forced-heave"] + cmd)
    except CliFailed as e:
        sys.exit(f"error: the command above failed: {e}")
    return d["runs"] if "runs" in d else [d]


for name in [c for c in args.cases.split(",") if c]:
    runs = run([str(ROOT / "cases" / f"{name}.toml"), "--dim", args.dim, "--d-over-dp-sweep", args.d_over_dp,
                       "--json", "--out", str(HERE / "out" / f"fh_{name}_{args.dim}d")] + extra)
    for row in runs:
        print(f"{name} {args.dim}D D/dp = {row['d_over_dp']:.3g}: Cd = {row['drag_coefficient']:.3g} "
              f"+- {row['spread'].get('drag_coefficient', 0):.2g} (published {row['published_cd']}), "
              f"A33 = {row['added_mass']:.4g}, {row['particles']} particles, {row['wall_time_s']:.0f} s", flush=True)
    out = save("cd", name, runs)
for period in [p for p in args.sphere_periods.split(",") if p]:
    runs = run([str(ROOT / "cases" / "sphere.toml"), "--dim", args.dim, "--inviscid", "--amplitude",
                       args.sphere_amplitude, "--period", period, "--d-over-dp-sweep",
                       args.sphere_d_over_dp or args.d_over_dp, "--json", "--out",
                       str(HERE / "out" / f"fh_sphere_{args.dim}d_T{period}")] + extra)
    for row in runs:
        print(f"sphere T = {period} s D/dp = {row['d_over_dp']:.3g}: A33 = {row['added_mass']:.4g} "
              f"(BEM {row['bem_added_mass']:.4g}), B33 = {row['radiation_damping']:.4g} "
              f"(BEM {row['bem_radiation_damping']:.4g}), {row['particles']} particles, {row['wall_time_s']:.0f} s",
              flush=True)
    out = save("sphere", f"{float(period):g}", runs)


def plot(out, path):
    """The sphere's A33 and B33 against the period (SPH per D/dp, Capytaine), and Cd against D/dp."""
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    by_res = {}
    for period, rows in out["sphere"].items():
        for r in rows:
            by_res.setdefault((r["d_over_dp"], r.get("body_refine", 1)), []).append((float(period), r))
    bem = sorted({(float(p), rows[0]["bem_added_mass"], rows[0]["bem_radiation_damping"])
                  for p, rows in out["sphere"].items() if rows})
    for k, (key, label) in enumerate((("added_mass", "A33 [kg]"), ("radiation_damping", "B33 [N s/m]"))):
        if bem:
            ax[k].plot([b[0] for b in bem], [b[1 + k] for b in bem], "k-", label="Capytaine")
        for res, pts in sorted(by_res.items()):
            pts.sort(key=lambda v: v[0])
            ax[k].errorbar([v[0] for v in pts], [v[1][key] for v in pts],
                           yerr=[v[1]["spread"].get(key, 0) for v in pts], fmt="o", capsize=3,
                           label=f"SPH D/dp = {res[0]:g}, body dp/{res[1]}")
        ax[k].set_xlabel("period [s]")
        ax[k].set_ylabel(label)
        ax[k].set_title(f"sphere, inviscid: {label.split()[0]}")
        ax[k].legend(fontsize=8)
    for name, rows in out["cd"].items():
        # one series per body lattice (rows from before body_refine ran with the body at dp)
        for k in sorted({r.get("body_refine") or 1 for r in rows}):
            sub = sorted((r for r in rows if (r.get("body_refine") or 1) == k), key=lambda r: r["d_over_dp"])
            ax[2].errorbar([r["d_over_dp"] for r in sub], [r["drag_coefficient"] for r in sub],
                           yerr=[r["spread"].get("drag_coefficient", 0) for r in sub], fmt="o-", capsize=3,
                           label=f"{name} ({out['dim']}D), body dp/{k}")
        if rows and rows[0].get("published_cd"):
            ax[2].axhline(rows[0]["published_cd"], ls="--", lw=1, label=f"{name}: published SPH")
    ax[2].set_xlabel("D/dp")
    ax[2].set_ylabel("Cd")
    ax[2].set_title("drag coefficient")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def cost_estimate(doc):
    """Wall time of the Cd runs at finer D/dp, from the measured cost per particle-step (the finest
    run here) times the particles and steps the tank rule and [SPH-7] give there. Particles: the
    fluid lattice of the tank (quarter in 3D) scaled by the measured ratio of all particles to
    fluid; steps: t_end / (CFL h / c0) for the case's periods, the sound-speed limit of [SPH-7],
    scaled by the measured steps over that model in the reference run (within 0.2 % of 1 at
    D/dp = 7 and 10). Also the exponent of the measured wall time in D/dp between the two
    finest runs, where there are two."""
    from wecpipe.cases import load_case
    from wecpipe.forced_heave import tank_size
    import math
    rows2 = doc["cd"].get("cylinder2", [])
    if not rows2:
        return {}
    ref = max(rows2, key=lambda r: r["d_over_dp"])
    dim = int(doc["dim"])

    def size(name, n, periods=None):
        c = load_case(ROOT / "cases" / f"{name}.toml")
        fh, g = c.forced_heave, c.water.gravity
        dp = c.body.diameter / n
        depth, _lam, half = tank_size(c, 2 * math.pi / fh.period, dp)
        fluid = (half / dp) ** (dim - 1) * depth / dp
        h = math.sqrt(dim) * dp
        dt = 0.2 * h / (fh.coefsound * math.sqrt(g * depth))
        return fluid, (periods or fh.periods) * fh.period / dt

    f_ref, s_ref = size("cylinder2", ref["d_over_dp"], ref.get("periods"))
    per_fluid = ref["particles"] / f_ref                  # all particles per fluid lattice point
    cps = ref["wall_time_s"] / (ref["particles"] * ref["steps"])
    est = {"basis": f"cylinder2 3D at D/dp = {ref['d_over_dp']:g}: {cps:.3g} s per particle-step, "
                    f"{per_fluid:.3f} particles per fluid lattice point, {ref['steps']} steps (model {s_ref:.0f})",
           "periods": "the case's", "runs": []}   # --periods sets the runs made, not the estimate
    for name, targets in (("cylinder2", (10, 20, 50)), ("cylinder1", (28, 50))):
        for n in targets:
            fl, st = size(name, n)
            st *= ref["steps"] / s_ref       # the model's steps calibrated on the measured run
            parts = fl * per_fluid
            est["runs"].append({"case": name, "d_over_dp": n, "particles": parts, "steps": st,
                                "wall_time_s": cps * parts * st})
    if len(rows2) >= 2:
        # wall time per simulated period (the rows may have run different numbers of periods)
        a, b = sorted(rows2, key=lambda r: r["d_over_dp"])[-2:]
        wa, wb = (r["wall_time_s"] / (r.get("periods") or 1) for r in (a, b))
        est["measured_exponent"] = math.log(wb / wa) / math.log(b["d_over_dp"] / a["d_over_dp"])
    for r in est["runs"]:
        print(f"estimate: {r['case']} {dim}D D/dp = {r['d_over_dp']}: {r['particles']:.3g} particles, "
              f"{r['steps']:.3g} steps, {r['wall_time_s'] / 3600:.3g} h", flush=True)
    if "measured_exponent" in est:
        print(f"measured: wall time per period ~ (D/dp)^{est['measured_exponent']:.2f} between the two finest "
              "cylinder2 runs")
    return est


if out is None:
    out = read(name_json)
if out and out.get("cd"):
    def with_estimate(old):
        doc = {k: v for k, v in old.items() if k != "machine"}
        est = cost_estimate(old)
        if est:
            doc["cost_estimate"] = est
        return doc
    out = update(name_json, with_estimate)
if out:
    plot(out, HERE / f"{name_json}.png")
