"""Axisymmetric forced heave with a refined box round the body, against the uniform runs.

cylinder2 (cases/cylinder2_axi.toml: a = 0.1 m, T = 1.2 s, 3 periods, A33 and B33 over the
last 2) three ways: uniform at D/dp = N, uniform at 2N, and two levels (`forced-heave
--refine`, wecpipe.forced_heave.refined): the coarse set-up's fluid and walls at N, the fine
set-up's body and its fluid in the box r < R + D, -draft - D < z (up to above the surface) and
its guard band at 2N. B33 here is the whole damping of the run ([FH-3]: radiation and drag
together).

  python benchmarks/refine_forced_heave.py [--d-over-dp 12] [--json out.json]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
from wecpipe import forced_heave as forced  # noqa: E402
from wecpipe.cases import Refinement, load_case  # noqa: E402
from wecpipe.forced_heave import refined  # noqa: E402


def two_level_setup(case, n):
    """The forced-heave set-up with the fine level (D/dp = 2n) in a box one diameter round the
    body (wecpipe.forced_heave.refined, as `forced-heave --refine`), and its particle counts."""
    fs = refined.setup(case, Refinement(), d_over_dp=2 * n, dim="axi")
    p = fs.refinement["particles"]
    return fs, {"coarse": p["coarse_fluid"], "fine": p["fine_fluid"], "total": int(fs.particles.n)}


def measure(case, fs, label, counts=None):
    per = case.forced_heave.periods
    t0 = time.perf_counter()
    run = forced.run(fs, per, snapshot=False)
    wall = time.perf_counter() - t0
    _fit, co = forced.analyse(run, case, case.forced_heave.analysis_periods)
    row = {"run": label, "particles": counts or {"total": int(fs.particles.n)}, "steps": int(run.steps),
           "wall_s": wall, "A33": co.added_mass, "B33": co.radiation_damping, "spread": co.spread}
    print(f"{label:14s} particles {row['particles']['total']:6d}  A33 {co.added_mass:8.3f} "
          f"(+-{co.spread['added_mass']:.3f}) kg  B33 {co.radiation_damping:8.3f} "
          f"(+-{co.spread['radiation_damping']:.3f}) kg/s  wall {wall:.0f} s", flush=True)
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--d-over-dp", type=int, default=12, help="the coarse D/dp (the fine is twice it)")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    case = load_case(ROOT / "cases" / "cylinder2_axi.toml")
    n = a.d_over_dp
    fs2, counts = two_level_setup(case, n)
    rows = [measure(case, forced.setup(case, d_over_dp=n, dim="axi"), f"uniform {n}"),
            measure(case, fs2, f"two levels {n}/{2 * n}", counts),
            measure(case, forced.setup(case, d_over_dp=2 * n, dim="axi"), f"uniform {2 * n}")]
    f, t = rows[2], rows[1]
    print(f"two levels against uniform {2 * n}: A33 {t['A33'] / f['A33'] - 1:+.2%}, B33 {t['B33'] / f['B33'] - 1:+.2%}")
    if a.json:
        a.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
