"""A standing wave through the edges of a refined box (issue: variable resolution, test 2).

The first sloshing mode of a 2D tank (length L, depth d, k = pi / L), started from a flat
surface with linear theory's velocity field at zero elevation,
  u = -(a g k / w) cosh(k z) / cosh(k d) sin(k x),  w_z = (a g k / w) sinh(k z) / cosh(k d) cos(k x)
(z from the bottom), so that eta(x, t) = a sin(w t) cos(k x). A box of fine particles
(dp / 2) spans the middle third of the tank from a third of the depth to above the surface:
the horizontal velocity's antinode at x = L / 2 runs through it and its side edges. The wall
gauge's record gives the period (zero crossings) and the decay (ratio of successive peak
magnitudes), for the uniform coarse, uniform fine and two-level runs.

  python benchmarks/refine_standing_wave.py [--d-over-dp 12.5] [--periods 3] [--json out.json]

The two-level run is made twice: passive velocities by the Shepard average (the default) and
to first order (refine_velocity = "mls").
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from wecpipe import sph  # noqa: E402
from wecpipe.sph import refine  # noqa: E402

L, DEPTH, A = 1.0, 0.5, 0.01


def _tank(dp, levels, velocity="shepard"):
    k = math.pi / L
    w = math.sqrt(9.81 * k * math.tanh(k * DEPTH))
    box = ((L / 3, 0.0, DEPTH / 3), (2 * L / 3, 0.0, DEPTH + 0.1))
    st = sph.SolverSettings(dim=2, dp=dp, c0=20 * math.sqrt(9.81 * DEPTH), lo=(0, 0, 0), hi=(L, 0, 1.6 * DEPTH),
                            refine_box=box if levels else (), refine_velocity=velocity)
    coarse = sph.lattice((0, 0, 0), (L, 0, DEPTH), dp, 2)
    ref = refine.Refinement(box[0], box[1], dp, 2)
    wa = sph.box_walls((0, 0, 0), (L, 0, 1.6 * DEPTH), dp, 2, sph.wall_layers(dp, 2))
    if levels:
        ps = refine.two_level_set(coarse, [(wa, 1, -1)], ref, 1000.0, 9.81, st.eos_b, DEPTH)
    else:
        ps = sph.assemble([(coarse, 0, -1), (wa, 1, -1)], dp, 2, 1000.0, 9.81, st.eos_b, DEPTH)
    level = ps.level if levels else np.zeros(ps.n, np.int32)
    x, z = ps.pos[:, 0], ps.pos[:, 2]
    amp = A * 9.81 * k / w / math.cosh(k * DEPTH)
    fl = ps.kind == 0
    ps.vel[fl, 0] = -amp * np.cosh(k * z[fl]) * np.sin(k * x[fl])
    ps.vel[fl, 2] = amp * np.sinh(k * z[fl]) * np.cos(k * x[fl])
    return st, ps, ref, 2 * math.pi / w, int(np.sum(level[fl] == 0)), int(np.sum(level[fl] == 1))


def run(dp, periods, levels, velocity="shepard"):
    st, ps, ref, period, n_coarse, n_fine = _tank(dp, levels, velocity)
    sim = sph.make_simulation(st, ps)
    gauge = np.array([0.05 * L])
    times, eta = [], []
    t0 = time.perf_counter()
    every = period / 40
    t = 0.0
    while t < periods * period:
        t += every
        sph.run(sim, t)
        times.append(sim.time)
        eta.append(float(sim.surface_elevation(gauge, np.zeros(1), 0.0, 1.5 * DEPTH)[0]) - DEPTH)
    wall = time.perf_counter() - t0
    times, eta = np.asarray(times), np.asarray(eta)
    eta = eta - np.mean(eta)
    up = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))
    tc = times[up] - eta[up] * (times[up + 1] - times[up]) / (eta[up + 1] - eta[up])
    per = float(np.mean(np.diff(tc))) if len(tc) > 1 else math.nan
    peaks = [np.max(np.abs(eta[(times >= i * period / 2) & (times < (i + 1) * period / 2)]))
             for i in range(int(2 * periods))]
    decay = float(np.exp(np.mean(np.diff(np.log(peaks[1:]))) * 2)) if len(peaks) > 2 else math.nan
    return {"levels": levels, "velocity": velocity if levels else None, "dp": dp, "particles": int(ps.n), "coarse": n_coarse, "fine": n_fine,
            "period": per, "period_theory": period, "decay_per_period": decay, "wall_s": wall, "steps": int(sim.steps)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--d-over-dp", type=float, default=12.5, help="depth over the coarse spacing")
    ap.add_argument("--periods", type=float, default=3.0)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    dp = DEPTH / a.d_over_dp
    rows = {"coarse": run(dp, a.periods, False), "two_level": run(dp, a.periods, True, "shepard"),
            "two_level_mls": run(dp, a.periods, True, "mls"), "fine": run(dp / 2, a.periods, False)}
    for name, r in rows.items():
        print(f"{name:10s} particles {r['particles']:6d}  period {r['period']:.4f} s (linear {r['period_theory']:.4f})"
              f"  decay/period {r['decay_per_period']:.4f}  wall {r['wall_s']:.1f} s")
    f = rows["fine"]
    for name in ("coarse", "two_level", "two_level_mls"):
        t = rows[name]
        print(f"{name} against fine: period {t['period'] / f['period'] - 1:+.2%}, decay per period "
              f"{t['decay_per_period'] / f['decay_per_period'] - 1:+.2%}")
    if a.json:
        a.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
