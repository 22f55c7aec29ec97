"""A standing wave through the edges of a refined box (issue: variable resolution, test 2).

The first sloshing mode of a 2D tank (length L, depth d, k = pi / L), started from a flat
surface with linear theory's velocity field at zero elevation,
  u = -(a g k / w) cosh(k z) / cosh(k d) sin(k x),  w_z = (a g k / w) sinh(k z) / cosh(k d) cos(k x)
(z from the bottom), so that eta(x, t) = a sin(w t) cos(k x). A box of fine particles
(dp / 2) spans the middle third of the tank from a third of the depth to above the surface:
the horizontal velocity's antinode at x = L / 2 runs through it and its side edges.

The mode's amplitude is the projection of the active particles' velocity on the mode's own
velocity field (mass-weighted; the modes of the tank are orthogonal in that product, so the
third mode, strong near the walls, does not enter); a damped sinusoid fitted to its record
gives the period and the decay per period. A free-surface gauge near a wall mixes the modes:
over three periods its zero crossings put the period several per cent away from the mode's.
The tank's walls are mDBC (the forced heave's boundary; `--boundary dbc` for the plain form).

  python benchmarks/refine_standing_wave.py [--d-over-dp 12.5] [--periods 4] [--coefh 1.0]
      [--box surface|submerged] [--overlap 0] [--json out.json]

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
from scipy.optimize import curve_fit

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from wecpipe import sph  # noqa: E402
from wecpipe.sph import refine  # noqa: E402

L, DEPTH, A = 1.0, 0.5, 0.01
# the fine box: through the surface (the default), or under it
BOXES = {"surface": lambda: ((L / 3, 0.0, DEPTH / 3), (2 * L / 3, 0.0, DEPTH + 0.1)),
         "submerged": lambda: ((L / 3, 0.0, DEPTH / 6), (2 * L / 3, 0.0, 2 * DEPTH / 3))}


def _tank(dp, levels, velocity="shepard", boundary="mdbc", coefh=1.0, box="surface", overlap=0.0):
    k = math.pi / L
    w = math.sqrt(9.81 * k * math.tanh(k * DEPTH))
    box = BOXES[box]()
    lo, hi = (0.0, 0.0, 0.0), (L, 0.0, 1.6 * DEPTH)
    ref = refine.Refinement(box[0], box[1], dp, 2, coefh=coefh)
    inner = refine.overlap_box(ref, overlap * ref.h, lo, (L, 0.0, DEPTH)) if levels and overlap > 0 else ()
    st = sph.SolverSettings(dim=2, dp=dp, c0=20 * math.sqrt(9.81 * DEPTH), coefh=coefh, lo=lo, hi=hi,
                            boundary=boundary, refine_box=box if levels else (), refine_inner_box=inner,
                            refine_velocity=velocity)
    coarse = sph.lattice(lo, (L, 0, DEPTH), dp, 2)
    wa = sph.box_walls(lo, hi, dp, 2, sph.wall_layers(dp, 2, coefh))
    walls = (wa, 1, -1, sph.box_wall_ghosts(wa, lo, hi, 2) if boundary == "mdbc" else None)
    if levels:
        ps = refine.two_level_set(coarse, [walls], ref, 1000.0, 9.81, st.eos_b, DEPTH)
    else:
        ps = sph.assemble([(coarse, 0, -1), walls], dp, 2, 1000.0, 9.81, st.eos_b, DEPTH)
    level = ps.level if levels else np.zeros(ps.n, np.int32)
    x, z = ps.pos[:, 0], ps.pos[:, 2]
    amp = A * 9.81 * k / w / math.cosh(k * DEPTH)
    fl = ps.kind == 0
    ps.vel[fl, 0] = -amp * np.cosh(k * z[fl]) * np.sin(k * x[fl])
    ps.vel[fl, 2] = amp * np.sinh(k * z[fl]) * np.cos(k * x[fl])
    return st, ps, ref, 2 * math.pi / w, int(np.sum(level[fl] == 0)), int(np.sum(level[fl] == 1))


def modal_amplitude(sim, k, level=None, ref=None):
    """The first mode's amplitude in the fluid: sum m u.f / sum m f.f, f the mode's velocity
    field up to a constant. Each place is counted once: with two levels (`level` by particle
    id, `ref` the refine.Refinement), the fine particles inside the box and the coarse ones
    outside."""
    a = sim.arrays()
    fl = np.asarray(a["kind"]) == 0
    if level is not None:
        fl &= (np.asarray(level)[np.asarray(a["id"])] == 1) == ref.inside(np.c_[a["x"], a["y"], a["z"]])
    m, x, z = (np.asarray(a[c])[fl] for c in ("mass", "x", "z"))
    fu, fw = -np.cosh(k * z) * np.sin(k * x), np.sinh(k * z) * np.cos(k * x)
    u, w = np.asarray(a["vx"])[fl], np.asarray(a["vz"])[fl]
    return float(np.sum(m * (u * fu + w * fw)) / np.sum(m * (fu * fu + fw * fw)))


def damped_fit(t, q, period):
    """Period, decay per period and the rms misfit over the amplitude of
    q = exp(-g t) (A cos w t + B sin w t), started from linear theory's w."""
    def f(t, a, b, g, w):
        return np.exp(-g * t) * (a * np.cos(w * t) + b * np.sin(w * t))
    p, _ = curve_fit(f, t, q, p0=[q[0], 0.0, 0.1, 2 * math.pi / period])
    per = 2 * math.pi / abs(p[3])
    return per, math.exp(-p[2] * per), float(np.sqrt(np.mean((f(t, *p) - q) ** 2)) / math.hypot(p[0], p[1]))


def run(dp, periods, levels, velocity="shepard", boundary="mdbc", coefh=1.0, box="surface", overlap=0.0):
    st, ps, ref, period, n_coarse, n_fine = _tank(dp, levels, velocity, boundary, coefh, box, overlap)
    sim = sph.make_simulation(st, ps)
    k = math.pi / L
    times, q = [], []
    t0 = time.perf_counter()
    t = 0.0
    while t < periods * period:
        t += period / 40
        sph.run(sim, t)
        times.append(sim.time)
        q.append(modal_amplitude(sim, k, ps.level, ref) if levels else modal_amplitude(sim, k))
    wall = time.perf_counter() - t0
    per, decay, misfit = damped_fit(np.asarray(times), np.asarray(q), period)
    return {"levels": levels, "velocity": velocity if levels else None, "boundary": boundary, "coefh": coefh,
            "box": box,
            "overlap": overlap if levels else None, "dp": dp,
            "particles": int(ps.n), "coarse": n_coarse, "fine": n_fine, "period": per, "period_theory": period,
            "decay_per_period": decay, "fit_misfit": misfit, "wall_s": wall, "steps": int(sim.steps)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--d-over-dp", type=float, default=12.5, help="depth over the coarse spacing")
    ap.add_argument("--periods", type=float, default=4.0)
    ap.add_argument("--boundary", choices=("mdbc", "dbc"), default="mdbc")
    ap.add_argument("--coefh", type=float, default=1.0,
                    help="h = coefh sqrt(2) dp (1.0: forced heave; 2.0: the wave tank)")
    ap.add_argument("--box", choices=tuple(BOXES), default="surface")
    ap.add_argument("--overlap", type=float, default=0.0,
                    help="the band inside the box's edges where both levels are active, in coarse h")
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    dp = DEPTH / a.d_over_dp
    two = {"boundary": a.boundary, "coefh": a.coefh, "box": a.box, "overlap": a.overlap}
    rows = {"coarse": run(dp, a.periods, False, boundary=a.boundary, coefh=a.coefh),
            "two_level": run(dp, a.periods, True, "shepard", **two),
            "two_level_mls": run(dp, a.periods, True, "mls", **two),
            "fine": run(dp / 2, a.periods, False, boundary=a.boundary, coefh=a.coefh)}
    f = rows["fine"]
    for name, r in rows.items():
        print(f"{name:13s} particles {r['particles']:6d}  period {r['period']:.4f} s "
              f"({r['period'] / r['period_theory'] - 1:+.2%} of linear {r['period_theory']:.4f}, "
              f"{r['period'] / f['period'] - 1:+.2%} of fine)  decay/period {r['decay_per_period']:.4f} "
              f"({r['decay_per_period'] / f['decay_per_period'] - 1:+.2%} of fine)  misfit {r['fit_misfit']:.3f}"
              f"  wall {r['wall_s']:.1f} s")
    if a.json:
        tmp = a.json.with_suffix(a.json.suffix + ".tmp")
        tmp.write_text(json.dumps(rows, indent=2))
        tmp.replace(a.json)


if __name__ == "__main__":
    main()
