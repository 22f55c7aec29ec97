"""Cylinder2's forced heave at one D/dp in the 3D quarter tank and in the
axisymmetric mode, side by side, to show how much the axisymmetric assumption changes A33 and
Cd at a resolution the 3D run can afford.

Both halves are the user's commands (viscous, alpha from the case, B33 from BEM):
    wecpipe forced-heave cases/cylinder2.toml --dim 3 --d-over-dp N [--periods P] --json --out OUT3
    wecpipe forced-heave cases/cylinder2.toml --axisymmetric --d-over-dp N [--periods P] --json --out OUTAXI
so a run already finished in OUT3 / OUTAXI is read back, and an unfinished 3D run continues
from its checkpoint (the 3D half takes hours: cylinder2 at D/dp = 10 over the case's 6 periods,
270k particles, about 4 h alone on 2 cores). The entry `d_over_dp_N` of
benchmarks/axi_vs_3d_cylinder2.json is replaced; the entries of other D/dp are kept.

Run alone (OpenMP threads spin):
    python benchmarks/axi_vs_3d.py --d-over-dp 10 [--periods P] [--out-3d results/fh_cyl2_d10] [--out-axi DIR]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from _common import HERE, ROOT, CliFailed, cli_json, read, write

FIELDS = ("d_over_dp", "dp", "periods", "analysis_periods", "particles", "steps", "wall_time_s",
          "drag_coefficient", "added_mass", "radiation_damping", "spread", "per_period", "kc",
          "bem_added_mass", "b33_for_cd", "body_volume", "body_volume_exact", "particle_area_range",
          "lattice_offsets", "published_cd")


def command(mode, n, periods, out):
    geo = ["--axisymmetric"] if mode == "axi" else ["--dim", "3"]
    return (["wecpipe", "forced-heave", "cases/cylinder2.toml"] + geo + ["--d-over-dp", f"{n:g}"]
            + (["--periods", str(periods)] if periods else []) + ["--json", "--out", str(out)])


def run(cmd):
    try:
        return cli_json(cmd[1:])
    except CliFailed as e:
        sys.exit(f"error: the command above failed: {e}")


ap = argparse.ArgumentParser()
ap.add_argument("--d-over-dp", type=float, default=10.0)
ap.add_argument("--periods", type=int, default=None, help="periods simulated (default: the case's)")
ap.add_argument("--out-3d", default=None, help="default benchmarks/out/axi_vs_3d/3d")
ap.add_argument("--out-axi", default=None, help="default benchmarks/out/axi_vs_3d/axi")
args = ap.parse_args()
n = args.d_over_dp
# the commands run from the repository root: the user's folders are made absolute from where they typed them
outs = {"3d": Path(args.out_3d).resolve() if args.out_3d else HERE / "out" / "axi_vs_3d" / "3d",
        "axi": Path(args.out_axi).resolve() if args.out_axi else HERE / "out" / "axi_vs_3d" / "axi"}
entry = {"commands": {}, "note": "cylinder2 (a = 0.1 m, T = 1.2 s), viscous, B33 from BEM, the body on "
                                  "the dp/2 lattice in both; written by benchmarks/axi_vs_3d.py"}
for mode in ("3d", "axi"):
    cmd = command(mode, n, args.periods, outs[mode])
    res = run(cmd)
    entry["commands"][mode] = " ".join(cmd).replace(str(ROOT) + "/", "")   # paths from the repository root
    entry[mode] = {k: res.get(k) for k in FIELDS}
r3, ra = entry["3d"], entry["axi"]
entry["cd_ratio_axi_over_3d"] = ra["drag_coefficient"] / r3["drag_coefficient"]
entry["a33_ratio_axi_over_3d"] = ra["added_mass"] / r3["added_mass"]
entry["speedup_axi"] = r3["wall_time_s"] / ra["wall_time_s"]
for mode, r in (("3D quarter tank", r3), ("axisymmetric", ra)):
    sp = r["spread"] or {}
    print(f"{mode:16s} D/dp = {n:g}: Cd = {r['drag_coefficient']:.3f} +- {sp.get('drag_coefficient', 0):.3f} "
          f"(per period {', '.join(f'{v:.3f}' for v in r['per_period']['drag_coefficient'])}), "
          f"A33 = {r['added_mass']:.3f} kg (BEM {r['bem_added_mass']:.3f}), {r['particles']} particles, "
          f"{r['wall_time_s']:.0f} s", flush=True)
print(f"axisymmetric / 3D: Cd x {entry['cd_ratio_axi_over_3d']:.3f}, A33 x {entry['a33_ratio_axi_over_3d']:.3f}, "
      f"{entry['speedup_axi']:.0f} times faster")
doc = {k: v for k, v in read("axi_vs_3d_cylinder2").items() if k != "machine"}
doc[f"d_over_dp_{n:g}"] = entry
write("axi_vs_3d_cylinder2", doc)
