"""What splitting and merging of rings (`--remesh`, wecpipe/sph/remesh.py) does to the
axisymmetric forced heave of cylinder2: particle areas reached, rings split and merged, A33 and
Cd, against the same run without it.

Each point CASE D/dp : periods runs the user's command
    wecpipe forced-heave cases/CASE.toml --axisymmetric --d-over-dp N --periods P [--remesh] --json --out OUT
(viscous, alpha from the case, B33 from BEM, the last min(periods - 1, analysis_periods) periods
analysed). The runs' HDF5 files in OUT (default results/axi_remesh) are read back by a later
call, so the study resumes and a point already run by that command is not repeated. The run
without remeshing is taken from benchmarks/ladder_axisymmetric.json when it holds the same
point (case, D/dp, periods, default form, coefsound and body lattice), and run otherwise.

Run alone (OpenMP threads spin):
    python studies/axi_remesh.py [--points cylinder2:10:6 cylinder2:30:3 cylinder2:50:3] [--out results/axi_remesh]
Writes studies/axi_remesh.json.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import BENCHMARKS, ROOT, CliFailed, cli_json, read, write

FIELDS = ("added_mass", "radiation_damping", "drag_coefficient", "spread", "per_period", "particles",
          "particles_end", "rings_split", "rings_merged", "particle_area_range", "wall_time_s", "steps",
          "bem_added_mass", "published_cd")


def command(case, n, periods, remesh, out):
    return (["forced-heave", str(ROOT / "cases" / f"{case}.toml"),
             "--axisymmetric", "--d-over-dp", f"{n:g}", "--periods", str(periods), "--json", "--out", str(out)]
            + (["--remesh"] if remesh else []))


def run(case, n, periods, remesh, out):
    try:
        row = cli_json(command(case, n, periods, remesh, out), capture_stderr=True)
    except CliFailed as e:
        return {"status": str(e)}
    return {"status": "ok", **{k: row.get(k) for k in FIELDS}}


def from_ladder(case, n, periods):
    for r in reversed(read("ladder_axisymmetric", folder=BENCHMARKS).get("runs", [])):
        if (r["case"], r["d_over_dp"], r["periods"]) == (case, n, periods) and r.get("status") == "ok" \
                and r.get("axi_momentum") == "ring" and r.get("coefsound", 15.0) == 15.0 \
                and r.get("body_refine", 1) == 2:
            return {"status": "ok", "source": "benchmarks/ladder_axisymmetric.json",
                    **{k: r.get(k) for k in ("added_mass", "radiation_damping", "drag_coefficient", "spread",
                                             "particles", "particle_area_range", "wall_time_s", "steps")}}
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", nargs="+", default=["cylinder2:10:6", "cylinder2:30:3", "cylinder2:50:3"],
                    help="CASE:D/dp:periods")
    # the commands run from the repository root: a relative --out is taken from where it was typed
    ap.add_argument("--out", type=lambda d: str(Path(d).resolve()), default=str(ROOT / "results" / "axi_remesh"))
    args = ap.parse_args()
    rows = []
    for spec in args.points:
        case, n, periods = spec.split(":")
        n, periods = float(n), int(periods)
        base = from_ladder(case, n, periods) or run(case, n, periods, False, args.out)
        rem = run(case, n, periods, True, args.out)
        rows.append({"case": case, "d_over_dp": n, "periods": periods, "without": base, "remesh": rem,
                     "command": " ".join(["wecpipe"] + command(case, n, periods, True, args.out))})
        for label, r in (("without", base), ("remesh", rem)):
            if r["status"] != "ok":
                print(f"{case} D/dp {n:g}, {periods} periods, {label}: {r['status']}", flush=True)
                continue
            lo, hi = r["particle_area_range"]
            extra = (f", {r['rings_split']} split, {r['rings_merged']} merged, {r['particles']} -> "
                     f"{r['particles_end']} particles" if label == "remesh" else "")
            print(f"{case} D/dp {n:g}, {periods} periods, {label}: Cd = {r['drag_coefficient']:.3f} +- "
                  f"{r['spread']['drag_coefficient']:.3f}, A33 = {r['added_mass']:.3f} kg, areas {lo:.2f}-{hi:.2f}"
                  f"{extra}; {r['wall_time_s']:.0f} s", flush=True)
    old = read("axi_remesh").get("runs", [])
    keep = {(r["case"], r["d_over_dp"], r["periods"]): r for r in old}
    keep.update({(r["case"], r["d_over_dp"], r["periods"]): r for r in rows})
    write("axi_remesh", {"runs": [keep[k] for k in sorted(keep)]})


if __name__ == "__main__":
    main()
