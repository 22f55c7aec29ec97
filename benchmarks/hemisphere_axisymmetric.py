"""The inviscid forced heave of the hemisphere (cases/sphere.toml: R = 2.5 m,
centre at the still level) in the axisymmetric mode, A33 and B33 against Capytaine.

Each point is the user's command, run as a subprocess:
    wecpipe forced-heave CASE --axisymmetric --d-over-dp N --period 3.2 --amplitude A
        --inviscid --periods P --json
(omega^2 R / g = 0.98; A = 0.25 m: KC = 0.31, and the radiated wave's amplitude at r = 2R is
about 0.07 m from B33, 0.7 dp at D/dp = 50; the first period is the ramp, the rest are
analysed), where
CASE is cases/sphere.toml with [forced_heave] tank_wavelengths, damping_wavelengths,
axi_momentum and coefsound set from the options. Rows merge into the JSON by (D/dp, amplitude, periods, tank,
damping, form, coefsound), so a rerun of one point keeps the others.

Run alone (OpenMP threads spin):
    python benchmarks/hemisphere_axisymmetric.py [--d-over-dp 25,50] [--periods 5]
        [--tank 1.5] [--damping 1.0] [--form ring] [--amplitude 0.25] [--coefsound 15]
        [--body-refine 1,2]
Writes benchmarks/hemisphere_axisymmetric.json.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import ROOT, merge_rows, update

NAME = "hemisphere_axisymmetric"


def case_text(tank, damping, form, coefsound=15.0, body_refine=2):
    src = (ROOT / "cases" / "sphere.toml").read_text()
    if "[forced_heave]" not in src:
        raise SystemExit("cases/sphere.toml has no [forced_heave] table")
    keys = (f'[forced_heave]\ntank_wavelengths = {tank}\ndamping_wavelengths = {damping}\naxi_momentum = "{form}"'
            f'\ncoefsound = {coefsound}\nbody_refine = {body_refine}')
    return src.replace("[forced_heave]", keys, 1)


def one(d_over_dp, periods, tank, damping, form, workdir, amplitude=0.25, coefsound=15.0, body_refine=2):
    case = Path(workdir) / "sphere.toml"   # the name keeps the case's "sphere" in the output
    case.write_text(case_text(tank, damping, form, coefsound, body_refine))
    cmd = ["wecpipe", "forced-heave", str(case), "--axisymmetric", "--d-over-dp", f"{d_over_dp:g}",
           "--period", "3.2", "--amplitude", f"{amplitude:g}", "--inviscid", "--periods", str(periods), "--json",
           "--out", str(Path(workdir) / "out")]
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    row = {"d_over_dp": d_over_dp, "amplitude": amplitude, "periods": periods, "tank_wavelengths": tank,
           "damping_wavelengths": damping, "axi_momentum": form, "coefsound": coefsound, "body_refine": body_refine,
           "command_wall_s": wall}
    if proc.returncode != 0:
        row["status"] = (proc.stderr.strip().splitlines() or ["failed"])[-1]
        return row
    res = json.loads(proc.stdout)
    pa, pb = res["per_period"]["added_mass"], res["per_period"]["radiation_damping"]
    row.update(status="ok", particles=res["particles"], steps=res["steps"], dp=res["dp"],
               added_mass=res["added_mass"], radiation_damping=res["radiation_damping"],
               bem_added_mass=res["bem_added_mass"], bem_radiation_damping=res["bem_radiation_damping"],
               error_added_mass=res["added_mass"] / res["bem_added_mass"] - 1.0,
               error_radiation_damping=res["radiation_damping"] / res["bem_radiation_damping"] - 1.0,
               per_period_error_added_mass=[v / res["bem_added_mass"] - 1.0 for v in pa],
               per_period_error_radiation_damping=[v / res["bem_radiation_damping"] - 1.0 for v in pb],
               particle_area_range=res["particle_area_range"], sph_wall_s=res["wall_time_s"])
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--d-over-dp", default="25,50")
    ap.add_argument("--periods", type=int, default=5)
    ap.add_argument("--tank", type=float, default=1.5, help="forced_heave.tank_wavelengths")
    ap.add_argument("--damping", type=float, default=1.0, help="forced_heave.damping_wavelengths")
    ap.add_argument("--form", default="ring", help="forced_heave.axi_momentum")
    ap.add_argument("--amplitude", type=float, default=0.25, help="heave amplitude [m]")
    ap.add_argument("--coefsound", type=float, default=15.0, help="forced_heave.coefsound (c0 / sqrt(g d))")
    ap.add_argument("--body-refine", default="2", help="forced_heave.body_refine: K1,K2,... (body spacing dp/K; default 2)")
    args = ap.parse_args(argv)
    key = lambda r: (r["d_over_dp"], r.get("amplitude", 0.25), r["periods"], r["tank_wavelengths"],
                     r["damping_wavelengths"], r["axi_momentum"], r.get("coefsound", 15.0), r.get("body_refine", 1))
    grid = [(float(v), int(k)) for v in args.d_over_dp.split(",") for k in args.body_refine.split(",")]
    for n, k in grid:
        with tempfile.TemporaryDirectory() as work:
            row = one(n, args.periods, args.tank, args.damping, args.form, work, args.amplitude, args.coefsound, k)
        if row["status"] == "ok":
            print(f"D/dp {n:g}, body dp/{k} ({row['particles']} particles, {row['command_wall_s']:.0f} s): "
                  f"A33 {row['error_added_mass']:+.1%} per period "
                  + ", ".join(f"{e:+.1%}" for e in row["per_period_error_added_mass"])
                  + f"; B33 {row['error_radiation_damping']:+.1%} per period "
                  + ", ".join(f"{e:+.1%}" for e in row["per_period_error_radiation_damping"]), flush=True)
        else:
            print(f"D/dp {n:g}, body dp/{k}: {row['status']}", flush=True)
        # merged into the document on disk now (another run may have added rows since this one started)
        update(NAME, lambda old: {
            "command": "python benchmarks/hemisphere_axisymmetric.py " + " ".join(sys.argv[1:] if argv is None else argv),
            "note": "the hemisphere (R = 2.5 m, centre at the still level) inviscid, "
                    "T = 3.2 s, a = 0.25 m, tank depth 8 m (lambda/2), against Capytaine in deep water; "
                    "errors are SPH / BEM - 1; per-period values show the run-to-run scatter",
            "runs": merge_rows(old.get("runs", []), [row], key),
            **{k: v for k, v in old.items() if k not in ("machine", "runs", "command", "note")}})


if __name__ == "__main__":
    main()
