"""Cylinder2's Cd at D/dp = 50 from one command, and how long it takes.

Runs `wecpipe forced-heave CASE --json --out OUT` (default cases/cylinder2_axi.toml: the
axisymmetric model at coefsound 5 with every h c0 term of coefsound 15, docs/axisymmetric.md, "A Cd in
under an hour"), times the whole command (BEM included, solved or from the cache), and sets the
Cd beside the ladder's coefsound 15 rows at the same D/dp (benchmarks/ladder_axisymmetric.json):
the one in the same tank, when there is one, and the one in the default tank (R + 2 wavelengths,
a zone of 1), which the recommended Cd (1.20 +- 0.05) rests on.

    python benchmarks/axi_one_command.py [--case cases/cylinder2_axi.toml] [--tank T --zone Z]
        [--out results/axi_one_command] [--read RUN.json --command-wall S]

--tank / --zone override forced_heave.tank_wavelengths / damping_wavelengths, and --set KEY=VALUE
(repeatable, VALUE in TOML) any other [forced_heave] key, through a copy of the case beside OUT:
    python benchmarks/axi_one_command.py --case cases/cylinder1.toml --set 'dim="axi"'
        --set d_over_dp=28 --set coefsound=5 --set dissipation_coefsound=15 --out results/c1_cs5
is cylinder1 at the fast sound speed of cylinder2_axi. The Cd is set beside the ladder's
coefsound 15 rows of the same body, D/dp and number of periods. --read takes a finished run's
--json output instead of running (for a run made by hand; --command-wall gives its
whole-command wall time, e.g. from /usr/bin/time; without it the row carries the SPH run's own
wall time only). The command resumes from its checkpoint when stopped, so a row whose run was
continued is marked `resumed` and its wall time is not a timing. Run alone (OpenMP threads
spin). Writes benchmarks/axi_one_command.json (rows keyed by case, D/dp, coefsound, tank and
the --set amplitude, if any; a rerun replaces its row).
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

from _common import ROOT, merge_rows, read, update

from wecpipe.cases import load_case

NAME = "axi_one_command"


def ladder_rows(case_name, d_over_dp, tank, zone, periods=3):
    """The ladder's coefsound 15 rows of body case `case_name` at this D/dp and number of periods:
    (same tank, default tank)."""
    rows = [r for r in read("ladder_axisymmetric").get("runs", [])
            if r["case"] == case_name and r["d_over_dp"] == d_over_dp and r.get("status") == "ok"
            and r.get("coefsound", 15.0) == 15.0 and r.get("body_refine", 1) == 2 and r.get("periods") == periods
            and r.get("axi_momentum") == "ring"]

    def pick(t, z):
        hits = [r for r in rows if (r.get("tank_wavelengths", 1.0), r.get("damping_wavelengths", 0.5)) == (t, z)]
        return hits[-1] if hits else None
    return pick(tank, zone), pick(2.0, 1.0)


def _case_copy(case_path, out, sets):
    """A copy of the case in `out` with the [forced_heave] keys of `sets` replaced."""
    out.mkdir(parents=True, exist_ok=True)
    run_case = out / case_path.name
    lines, section = [], None
    for ln in case_path.read_text().splitlines():
        if ln.strip().startswith("["):
            section = ln.strip()
        if section == "[forced_heave]" and ln.split("=")[0].strip() in sets:
            continue
        lines.append(ln)
    if "[forced_heave]" not in lines:
        lines.append("[forced_heave]")
    i = lines.index("[forced_heave]")
    lines[i + 1:i + 1] = [f"{k} = {v}" for k, v in sets.items()]
    run_case.write_text("\n".join(lines) + "\n")
    return run_case


def _result(args, run_case, out):
    """The run's --json result, read back (--read) or from running the command: (result, the
    command, its wall time, whether it resumed from a checkpoint)."""
    if args.read:
        return json.loads(Path(args.read).read_text()), f"(read back from {args.read})", args.command_wall, False
    resumed = any(out.glob(".*.checkpoint.h5")) if out.exists() else False
    cmd = ["wecpipe", "forced-heave", str(run_case), "--json", "--out", str(out)]
    command = " ".join(cmd)
    print(command, flush=True)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"the command failed (exit status {p.returncode}); nothing recorded")
    return json.loads(p.stdout), command, wall, resumed


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", default=str(ROOT / "cases" / "cylinder2_axi.toml"))
    ap.add_argument("--tank", type=float, help="forced_heave.tank_wavelengths (default: the case's)")
    ap.add_argument("--zone", type=float, help="forced_heave.damping_wavelengths (default: the case's)")
    ap.add_argument("--out", default=str(ROOT / "results" / "axi_one_command"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="another [forced_heave] key for the run's copy of the case (VALUE in TOML; repeatable)")
    ap.add_argument("--read", help="a finished run's --json output: record it instead of running")
    ap.add_argument("--command-wall", type=float, help="with --read: the whole command's wall time [s]")
    args = ap.parse_args()
    case_path = Path(args.case)
    case = load_case(case_path)
    fh = case.forced_heave
    tank = fh.tank_wavelengths if args.tank is None else args.tank
    zone = fh.damping_wavelengths if args.zone is None else args.zone
    out = Path(args.out)
    sets = {}
    for kv in args.set:
        key, sep, value = kv.partition("=")
        if not sep or not key.strip():
            sys.exit(f"--set {kv!r}: give KEY=VALUE, a [forced_heave] key and a TOML value")
        sets[key.strip()] = value.strip()
    if (tank, zone) != (fh.tank_wavelengths, fh.damping_wavelengths):
        sets.update(tank_wavelengths=repr(tank), damping_wavelengths=repr(zone))
    run_case = case_path
    if sets:   # a copy of the case with these [forced_heave] keys (the loader checks them)
        run_case = _case_copy(case_path, out, sets)
        case = load_case(run_case)
        fh = case.forced_heave
    result, command, wall, resumed = _result(args, run_case, out)
    cd, spread = result["drag_coefficient"], result["spread"]["drag_coefficient"]
    row = {"case": case.name, "d_over_dp": result["d_over_dp"], "coefsound": fh.coefsound,
           "periods": result.get("periods"), "dissipation_coefsound": fh.dissipation_coefsound,
           "tank_wavelengths": tank, "damping_wavelengths": zone, "command": command, "set": sets,
           "command_wall_s": wall, "sph_wall_s": result["wall_time_s"], "resumed": resumed,
           "particles": result["particles"], "steps": result["steps"], "drag_coefficient": cd,
           "spread": result["spread"], "per_period": result["per_period"], "added_mass": result["added_mass"],
           "bem_added_mass": result.get("bem_added_mass"), "c0": result.get("c0"),
           "alpha_applied": result.get("alpha_applied"), "delta": result.get("delta"), "tank": result.get("tank")}
    # the ladder's case is the body's (cylinder2_axi is cylinder2 with another [forced_heave])
    base = next((b for b in ("cylinder1", "cylinder2") if case.name.startswith(b)), case.name)
    same, default = ladder_rows(base, result["d_over_dp"], tank, zone, result.get("periods", 3))
    for label, ref in (("same_tank", same), ("default_tank", default)):
        if ref:
            row[f"ladder_{label}"] = {k: ref.get(k) for k in ("drag_coefficient", "per_period", "added_mass", "steps")}
            row[f"ladder_{label}"]["difference"] = cd - ref["drag_coefficient"]
    timing = (f"{wall / 60:.1f} min for the whole command" if wall else
              f"{result['wall_time_s'] / 60:.1f} min of SPH") + (" (resumed: not a timing)" if resumed else "")
    print(f"{case.name} D/dp {result['d_over_dp']:g}, coefsound {fh.coefsound:g} (dissipation at "
          f"{fh.dissipation_coefsound:g}), tank {tank:g} / zone {zone:g}: Cd = {cd:.3f} +- {spread:.3f} "
          f"(per period {', '.join(f'{v:.3f}' for v in result['per_period']['drag_coefficient'])}), "
          f"A33 = {result['added_mass']:.3g} kg, {result['particles']} particles, {result['steps']} steps, {timing}")
    for label, ref in (("same tank", same), ("default tank", default)):
        if ref:
            print(f"  ladder at coefsound 15, {label}: Cd = {ref['drag_coefficient']:.3f} "
                  f"(difference {cd - ref['drag_coefficient']:+.3f})")
    # a run with another amplitude (--set amplitude=..., to measure the scatter between runs) is a
    # row of its own
    key = lambda r: (r["case"], r["d_over_dp"], r["coefsound"], r["tank_wavelengths"], r["damping_wavelengths"],
                     r.get("set", {}).get("amplitude"))
    update(NAME, lambda old: {"runs": merge_rows(old.get("runs", []), [row], key)})


if __name__ == "__main__":
    main()
