"""Cd of cylinder2 and cylinder1 from the axisymmetric forced heave at
increasing D/dp, against SPEC section 1, with wall time and particle count per run, and the
cost of D/dp = 50 and 100 extrapolated from the measured scaling.

Each run is the viscous test of `wecpipe forced-heave CASE --axisymmetric` (alpha = 0.01, B33
from BEM, the case's amplitude and period) for `--periods` periods, the last periods - 1
analysed (a run through the CLI, see below, analyses at most the case's analysis_periods, 3:
periods 4 to 6 of a six-period run; rows carry analysis_periods). Points already in the JSON are kept (the study resumes); the JSON is rewritten
atomically after every point.

Each row records the form of [AX-2] it ran with (`axi_momentum`; rows written before the
corrected ring form became the default carry "ring_uncorrected") and the sound-speed factor
(`coefsound`, c0 = coefsound sqrt(g d); 15 unless given), and a point counts as done only for
the same periods, form and coefsound. `--coefsound` shows how Cd depends on the terms that
scale with h c0 at a fixed alpha and h: the artificial viscosity (a kinematic viscosity of about
alpha h c0 / 8) and the density diffusion.

Runs with the case's own form and sound speed are the user's command (`wecpipe forced-heave
CASE --axisymmetric ... --out CLI_OUT`), so a long run (D/dp = 100: hours) checkpoints, resumes
after an interruption and, once finished, is read back; the other forms run through the API.

Run alone (OpenMP threads spin):
    python benchmarks/ladder_axisymmetric.py [--periods 3] [--points cylinder2:20,25,30 cylinder1:28]
        [--form ring] [--coefsound 15] [--body-refine 2] [--cli-out results/ladder_axi]
Rows carry the tank they ran in (tank_wavelengths, damping_wavelengths: rows from before the
larger default tank, docs/validation.md 'Tank size', ran in the earlier one, 1 and 0.5); only rows in the case's own tank count for the
convergence and the cost fit, and a point is rerun when the case's tank changed.
Rows carry body_refine (the body's spacing dp/K; rows from before it existed ran at K = 1), and
the cost extrapolation uses the default K = 2 rows. A row run with --shared-cpu (beside another
job) carries shared_cpu: its wall time is not a timing and the extrapolation leaves it out.
Once a case has three default runs (the case's form and sound speed, body at dp/2, 3 periods), the
three finest give a Richardson extrapolation of Cd and its grid convergence index
(wecpipe.analysis.convergence), printed with the recommended Cd and stored under "convergence".
Writes benchmarks/ladder_axisymmetric.json.
"""
from __future__ import annotations

import argparse
import dataclasses
import functools
import json
import math
import time
from pathlib import Path

import numpy as np
from _common import HERE, ROOT, CliFailed, cli_json, locked, write

from wecpipe import forced_heave as forced
from wecpipe.bem import hydro
from wecpipe.cases import load_case
from wecpipe.io import to_jsonable

# SPEC section 1: the paper's converged SPH Cd and the experimental / reference value
REFERENCE = {"cylinder2": {"sph": 1.50, "experiment": 1.4}, "cylinder1": {"sph": 1.65, "experiment": 1.5}}


@functools.lru_cache(maxsize=None)
def case_tank(name):
    """The tank the shipped case `name` runs in: (tank_wavelengths, damping_wavelengths). Rows
    from before the larger default tank (docs/validation.md, 'Tank size') ran in the earlier one
    (1, 0.5) and carry it."""
    fh = load_case(ROOT / "cases" / f"{name}.toml").forced_heave
    return fh.tank_wavelengths, fh.damping_wavelengths


def same_tank(row):
    return (row.get("tank_wavelengths", 1.0), row.get("damping_wavelengths", 0.5)) == case_tank(row["case"])


def from_cli(name, case, d_over_dp, periods, body_refine, out, checkpoint_every=None):
    """The viscous run of the case's own settings as the user's command, which checkpoints and
    resumes (and reads back a run finished earlier in `out`):
        wecpipe forced-heave cases/NAME.toml --axisymmetric --d-over-dp N --periods P --body-refine K --json --out OUT
    (the CLI analyses min(periods - 1, analysis_periods) periods: periods - 1 for P <= 4)."""
    fh = case.forced_heave
    cmd = ["forced-heave", ROOT / "cases" / f"{name}.toml", "--axisymmetric", "--d-over-dp", f"{d_over_dp:g}",
           "--periods", periods, "--body-refine", body_refine, "--json", "--out", out]
    row = {"case": name, "d_over_dp": d_over_dp, "axi_momentum": fh.axi_momentum, "coefsound": fh.coefsound,
           "dissipation_coefsound": fh.dissipation_coefsound, "body_refine": body_refine, "periods": periods,
           "alpha": fh.alpha, "amplitude": fh.amplitude,
           "tank_wavelengths": fh.tank_wavelengths, "damping_wavelengths": fh.damping_wavelengths,
           "period": fh.period, "command": " ".join(["wecpipe"] + [str(a) for a in cmd]).replace(str(ROOT) + "/", "")}
    if checkpoint_every is not None:   # how often the state is saved, not what is computed: not in the row's command
        cmd += ["--checkpoint-every", f"{checkpoint_every:g}"]
    try:
        d = cli_json(cmd)
    except CliFailed as exc:
        row.update(status=str(exc), wall_time_s=None)
        return row
    row.update(status="ok", dp=d["dp"], particles=d["particles"], kc=d["kc"], a33_bem=d["bem_added_mass"],
               b33_bem=d["bem_radiation_damping"], added_mass=d["added_mass"],
               radiation_damping=d["radiation_damping"], drag_coefficient=d["drag_coefficient"],
               spread=d["spread"], per_period=d["per_period"], steps=d["steps"],
               particle_area_range=d["particle_area_range"], wall_time_s=d["wall_time_s"],
               analysis_periods=d["analysis_periods"])
    return row


def one(name, d_over_dp, periods, alpha=None, form="ring", coefsound=None, body_refine=None, cli_out=None,
        checkpoint_every=None):
    """One axisymmetric forced-heave run of case `name`: alpha (default: the case's) > 0 takes
    B33 from BEM for Cd; alpha = 0 is the inviscid run, whose A33 and B33 are compared with BEM.
    With cli_out, a run of the case's own alpha, form and sound speed goes through the CLI
    (from_cli: resumable, which the hours-long six-period runs of cylinder1 need), which analyses
    the last min(periods - 1, analysis_periods) periods (3 of 6: after the start-up); the others
    go through the API and analyse the last periods - 1. Rows carry analysis_periods."""
    case = load_case(ROOT / "cases" / f"{name}.toml")
    if (cli_out is not None and alpha is None and form == case.forced_heave.axi_momentum
            and coefsound in (None, case.forced_heave.coefsound)):
        return from_cli(name, case, d_over_dp, periods, body_refine or case.forced_heave.body_refine, cli_out,
                        checkpoint_every)
    fh = dataclasses.replace(case.forced_heave, axi_momentum=form)
    if coefsound is not None:
        fh = dataclasses.replace(fh, coefsound=coefsound)
    if body_refine is not None:
        fh = dataclasses.replace(fh, body_refine=body_refine)
    case = dataclasses.replace(case, forced_heave=fh)
    coeffs, _ = hydro.load_coefficients(case, None)
    omega = 2 * math.pi / case.forced_heave.period
    a33, b33, _fe = coeffs.at(np.array([omega]))
    alpha = case.forced_heave.alpha if alpha is None else alpha
    fs = forced.setup(case, dim="axi", d_over_dp=d_over_dp, alpha=alpha)
    row = {"case": name, "d_over_dp": d_over_dp, "axi_momentum": form, "coefsound": fh.coefsound,
           "dissipation_coefsound": fh.dissipation_coefsound, "body_refine": fs.body_refine, "dp": fs.dp,
           "tank_wavelengths": fh.tank_wavelengths, "damping_wavelengths": fh.damping_wavelengths,
           "alpha": alpha,
           "particles": fs.counts["total"],
           "fluid_particles": fs.counts["fluid"], "periods": periods, "analysis_periods": periods - 1,
           "amplitude": fs.amplitude,
           "period": case.forced_heave.period, "kc": fs.kc, "a33_bem": float(a33[0]), "b33_bem": float(b33[0])}
    t0 = time.perf_counter()
    try:
        run = forced.run(fs, periods, snapshot=False)
        _fit, co = forced.analyse(run, case, periods - 1, radiation_damping=float(b33[0]) if alpha > 0 else None)
        row.update(status="ok", added_mass=co.added_mass, radiation_damping=co.radiation_damping,
                   spread=co.spread, per_period=co.per_period, steps=run.steps,
                   particle_area_range=list(run.area_range))
        if alpha > 0:
            row["drag_coefficient"] = co.drag_coefficient
    except RuntimeError as exc:
        row.update(status=str(exc))
    row["wall_time_s"] = time.perf_counter() - t0
    return row


def extrapolate(rows, target=50):
    """Wall time at D/dp = target from a power law fitted to the measured runs of one case."""
    # the default form and sound speed, the latest run at each D/dp (older rows ran slower code)
    latest = {r["d_over_dp"]: r for r in rows if r["status"] == "ok" and r.get("coefsound", 15.0) == 15.0
              and r.get("axi_momentum") == "ring" and r.get("body_refine", 1) == 2
              and r.get("periods") == 3 and not r.get("shared_cpu", False) and same_tank(r)}
    ok = list(latest.values())
    if len(ok) < 2:
        return None
    x = np.log([r["d_over_dp"] for r in ok])
    y = np.log([r["wall_time_s"] for r in ok])
    slope, icpt = np.polyfit(x, y, 1)
    return {"exponent": float(slope), "wall_time_s": float(math.exp(icpt + slope * math.log(target))),
            "d_over_dp": target}


def costs(rows, target=50):
    return {c: extrapolate([q for q in rows if q["case"] == c], target) for c in REFERENCE}


def default_rows(rows, name, periods):
    """The finished runs of case `name` over `periods` periods with the default form, sound speed
    and body lattice, the latest at each D/dp (timing does not matter here, so shared-CPU rows
    count)."""
    return {r["d_over_dp"]: r for r in rows if r["case"] == name and r["status"] == "ok"
            and r.get("axi_momentum") == "ring" and r.get("coefsound", 15.0) == 15.0
            and r.get("body_refine", 1) == 2 and r.get("periods") == periods and same_tank(r)}


def ladder_rows(rows, name):
    """The ladder that convergence() reads for case `name`: the default runs of the longest
    duration that has three resolutions or more, as (periods, rows by D/dp); (None, {}) for none.
    Runs of different lengths are not mixed: cylinder1's three-period runs measured a start-up
    transient, and its ladder is the six-period one (docs/validation.md, 'Tank size'); cylinder2's is the
    three-period one."""
    for periods in sorted({r.get("periods") for r in rows if r["case"] == name and r.get("periods")}, reverse=True):
        use = default_rows(rows, name, periods)
        if len(use) >= 3:
            return periods, use
    return None, {}


def convergence(rows):
    """Richardson extrapolation and GCI of Cd over the three finest default runs of each case
    (wecpipe.analysis.convergence) of one duration (ladder_rows: the longest with three), with the finest
    run's per-period spread beside it; None for a case with fewer than three. `finest` is the
    finest run's Cd, `uncertainty` the GCI band (or half the range where no order is measured)
    and the per-period spread added in quadrature: what a run at that resolution gives, and how
    far from the limit it may be. The Cd wecpipe recommends weighs these rows with the other
    tank's ladder (docs/axisymmetric.md)."""
    from wecpipe.analysis.convergence import richardson
    out = {}
    for name in REFERENCE:
        periods, use = ladder_rows(rows, name)
        if not use:
            out[name] = None
            continue
        est = richardson([use[n]["dp"] for n in use], [use[n]["drag_coefficient"] for n in use])
        fine = next(r for r in use.values() if r["dp"] == est.spacings[0])
        spread = fine["spread"]["drag_coefficient"]
        out[name] = {"periods": periods, "d_over_dp": [fine["d_over_dp"] * est.spacings[0] / h for h in est.spacings],
                     "drag_coefficient": list(est.values), "monotonic": est.monotonic, "order": est.order,
                     "extrapolated": est.extrapolated, "gci": est.gci, "band": est.band,
                     "finest_spread": spread, "finest": est.values[0],
                     "uncertainty": math.hypot(est.band, spread)}
    return out


def normalise(rows):
    """Rows as written by earlier versions of this script, with the fields they lacked."""
    for r in rows:
        r.setdefault("axi_momentum", "ring_uncorrected")   # written before the corrected form
        r.setdefault("coefsound", 15.0)                    # written before --coefsound
        r.setdefault("dissipation_coefsound", 0.0)         # before it existed: alpha at the run's c0
        r.setdefault("body_refine", 1)                     # written before body_refine (dp/1)
        r.setdefault("tank_wavelengths", 1.0)              # written before docs/validation.md 'Tank size':
        r.setdefault("damping_wavelengths", 0.5)           # the earlier default tank
    return rows


def load_rows():
    path = HERE / "ladder_axisymmetric.json"
    return normalise(json.loads(path.read_text())["runs"]) if path.exists() else []


def save(mine):
    """Write the JSON: the rows on disk now, plus this process's new rows `mine` not yet among
    them (compared as the JSON writes them). Two ladders may run side by side (one thread each):
    each used to write back the rows it had read at its start, so the one that finished last
    dropped the other's new rows (two were lost that way). Returns all rows."""
    def canon(r):
        return json.dumps(to_jsonable(normalise([dict(r)])[0]), sort_keys=True)
    with locked("ladder_axisymmetric"):
        rows = load_rows()
        have = {canon(r) for r in rows}
        rows += [r for r in mine if canon(r) not in have]
        write("ladder_axisymmetric", {"reference": REFERENCE, "runs": rows, "cost_at_50": costs(rows),
                                      "cost_at_100": costs(rows, 100), "convergence": convergence(rows)})
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--periods", type=int, default=3)
    ap.add_argument("--points", nargs="+", default=["cylinder2:20,25,30", "cylinder1:28"],
                    help="CASE:N1,N2,... (D/dp values)")
    ap.add_argument("--form", default="ring", help="forced_heave.axi_momentum ([AX-2])")
    ap.add_argument("--coefsound", type=float, default=15.0, help="forced_heave.coefsound (c0 / sqrt(g d))")
    ap.add_argument("--body-refine", type=int, default=2, help="forced_heave.body_refine (body spacing dp/K)")
    ap.add_argument("--cli-out", type=lambda d: str(Path(d).resolve()), default=str(ROOT / "results" / "ladder_axi"),
                    help="folder of the CLI runs (the default form and sound speed run as the user's command, "
                         "which checkpoints and resumes; a run finished there is read back)")
    ap.add_argument("--checkpoint-every", type=float, default=None, metavar="SECONDS",
                    help="wall time between the CLI runs' checkpoints (wecpipe forced-heave --checkpoint-every; "
                         "default 600)")
    ap.add_argument("--shared-cpu", action="store_true",
                    help="the run shares the CPU with another job: its wall time is kept, marked, and "
                         "left out of the cost extrapolation")
    args = ap.parse_args()
    rows, mine = load_rows(), []
    # a point is done when it has a finished run; one whose run failed is tried again
    done = {(r["case"], r["d_over_dp"], r["periods"], r["axi_momentum"], r["coefsound"], r["body_refine"],
             r["tank_wavelengths"], r["damping_wavelengths"]) for r in rows if r["status"] == "ok"}
    for spec in args.points:
        name, ns = spec.split(":")
        for n in (float(v) for v in ns.split(",")):
            if (name, n, args.periods, args.form, args.coefsound, args.body_refine, *case_tank(name)) in done:
                continue
            r = one(name, n, args.periods, form=args.form, coefsound=args.coefsound, body_refine=args.body_refine,
                    cli_out=args.cli_out, checkpoint_every=args.checkpoint_every)
            if args.shared_cpu:
                r["shared_cpu"] = True
            mine.append(r)
            msg = (f"A33 = {r['added_mass']:.3g} kg (BEM {r['a33_bem']:.3g}), Cd = {r['drag_coefficient']:.3g} "
                   f"+- {r['spread']['drag_coefficient']:.2g} (paper SPH {REFERENCE[name]['sph']}), "
                   f"areas {[round(v, 2) for v in r['particle_area_range']]}" if r["status"] == "ok" else r["status"])
            wall = f"{r['wall_time_s']:.0f} s" if r.get("wall_time_s") is not None else "wall time not recorded"
            print(f"{name} axi D/dp = {n:g}, body dp/{r['body_refine']} ({r.get('particles', '?')} particles): {msg}; {wall}",
                  flush=True)
            rows = save(mine)
    rows = save(mine)   # also when every point was done: the summary follows the code
    for c, e in convergence(rows).items():
        if e is None:
            continue
        d = ", ".join(f"{v:.3g}" for v in e["d_over_dp"])
        cds = ", ".join(f"{v:.3g}" for v in e["drag_coefficient"])
        how = (f"order {e['order']:.2f}, dp -> 0: {e['extrapolated']:.3g}, GCI {100 * e['gci']:.1f} %"
               if e["order"] is not None else ("oscillatory" if not e["monotonic"] else "not converging")
               + ": no order, half the range")
        print(f"{c}: Cd = {cds} at D/dp = {d}, {e['periods']} periods ({how}); finest run Cd = {e['finest']:.3g} +- "
              f"{e['uncertainty']:.2g} (discretisation {e['band']:.2g}, per-period spread {e['finest_spread']:.2g}; "
              f"paper SPH {REFERENCE[c]['sph']}, experiment/reference {REFERENCE[c]['experiment']})")
    for c, e in costs(rows).items():
        if e:
            e100 = costs(rows, 100)[c]
            print(f"{c}: wall time ~ (D/dp)^{e['exponent']:.2f}; D/dp = 50 would take about "
                  f"{e['wall_time_s'] / 3600:.1f} h here, D/dp = 100 about {e100['wall_time_s'] / 3600:.1f} h")


if __name__ == "__main__":
    main()
