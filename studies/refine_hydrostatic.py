"""A 2D tank at rest with a refined box: which variable-resolution scheme keeps it at rest.

Tank 1 m x 0.4 m, coarse spacing 0.02 m, a box x in [0.3, 0.7], z in [0.1, 0.3] at 0.01 m
(level edges across and along the depth), 1 s (about nine sloshing periods of the start-up
transient). Schemes:
- uniform: the coarse tank, no box (the reference for the discretisation's own offset);
- mean_h: one particle system, fine particles in the box, every pair through the kernel at
  h_ab = (h_a + h_b) / 2 (the split-and-merge scheme of Vacondio et al. 2013), with the h jump
  at the box edge (band 0) or graded over two coarse smoothing lengths inside it (band 2);
- two_level: adaptive particle refinement (wecpipe.sph.refine, cpp/sph/levels.hpp).
Printed: the largest displacement of an active particle over its own spacing, the largest
speed over sqrt(g d), and the pressure of the active particles near points along lines
through the box, over rho g (d - z), as its range.

  python studies/refine_hydrostatic.py [--json out.json]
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

WIDTH, DEPTH, DP = 1.0, 0.4, 0.02
LO, HI = (0.3, 0.0, 0.1), (0.7, 0.0, 0.3)


def _walls():
    return sph.box_walls((0, 0, 0), (WIDTH, 0, 1.5 * DEPTH), DP, 2, sph.wall_layers(DP, 2))


def _settings(**kw):
    return sph.SolverSettings(dim=2, dp=DP, c0=20 * math.sqrt(9.81 * DEPTH), lo=(0, 0, 0), hi=(WIDTH, 0, 1.5 * DEPTH),
                              **kw)


def build(scheme, band=0.0):
    """(settings, particles, spacing per particle) of one scheme."""
    coarse = sph.lattice((0, 0, 0), (WIDTH, 0, DEPTH), DP, 2)
    ref = refine.Refinement(LO, HI, DP, 2)
    wa = _walls()
    if scheme == "uniform":
        st = _settings()
        ps = sph.assemble([(coarse, 0, -1), (wa, 1, -1)], DP, 2, 1000.0, 9.81, st.eos_b, DEPTH)
        return st, ps, np.full(ps.n, DP)
    if scheme == "two_level":
        st = _settings(refine_box=(LO, HI))
        ps = refine.two_level_set(coarse, [(wa, 1, -1)], ref, 1000.0, 9.81, st.eos_b, DEPTH)
        return st, ps, np.where(ps.level == 1, ref.dp_fine, DP)
    # mean_h: the box's coarse points replaced by their children, every pair at h_ab
    st = _settings(half_pairs=False)
    inside = ref.inside(coarse)
    kids, _m = refine.children(coarse[inside], np.ones(int(inside.sum())), DP, 2)
    pts = np.concatenate([coarse[~inside], kids.reshape(-1, 3)])
    s = np.concatenate([np.full(int((~inside).sum()), DP), np.full(kids.shape[0] * kids.shape[1], ref.dp_fine)])
    ps = sph.assemble([(pts, 0, -1), (wa, 1, -1)], DP, 2, 1000.0, 9.81, st.eos_b, DEPTH)
    nf = len(pts)
    ps.mass[:nf] = 1000.0 * s ** 2
    depth_in = np.minimum.reduce([pts[:, 0] - LO[0], HI[0] - pts[:, 0], pts[:, 2] - LO[2], HI[2] - pts[:, 2]])
    ramp = np.clip(depth_in / (band * st.h), 0, 1) if band > 0 else (depth_in > 0).astype(float)
    h = np.maximum(st.h + (0.5 * st.h - st.h) * ramp, st.h / DP * s)
    ps.h = np.concatenate([h, np.full(len(wa), st.h)])
    return st, ps, np.concatenate([s, np.full(len(wa), DP)])


def measure(scheme, band=0.0, t_end=1.0):
    st, ps, spacing = build(scheme, band)
    sim = sph.make_simulation(st, ps)
    t0 = time.perf_counter()
    try:
        sph.run(sim, t_end)
    except RuntimeError as e:   # an instability report: the scheme failed
        return {"scheme": scheme, "band": band, "failed": str(e).splitlines()[0]}
    wall = time.perf_counter() - t0
    a = sim.arrays()
    o = np.argsort(a["id"])
    x, z, rho = a["x"][o], a["z"][o], a["rho"][o]
    active = a["kind"][o] == 0
    if ps.level is not None:
        active &= np.asarray(sim.passive())[o] == 0
    disp = np.hypot(x - ps.pos[:, 0], z - ps.pos[:, 2]) / spacing
    speed = np.hypot(a["vx"][o], a["vz"][o]) / math.sqrt(9.81 * DEPTH)
    p = sim.eos_b * ((rho / 1000.0) ** 7 - 1.0) + 1000 * 9.81 * z
    ratios = []
    for zq in (0.05, 0.09, 0.11, 0.2, 0.29, 0.31):
        for xq in (0.15, 0.28, 0.32, 0.5, 0.68, 0.72, 0.85):
            near = active & (np.hypot(x - xq, z - zq) < 1.5 * DP)
            ratios.append((p[near].mean() - 1000 * 9.81 * zq) / (1000 * 9.81 * (DEPTH - zq)))
    return {"scheme": scheme, "band": band, "particles": int(ps.n), "wall_s": wall, "steps": int(sim.steps),
            "max_disp_over_spacing": float(disp[active].max()), "max_speed_over_sqrt_gd": float(speed[active].max()),
            "pressure_ratio_min": float(min(ratios)), "pressure_ratio_max": float(max(ratios))}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", type=Path)
    a = ap.parse_args(argv)
    rows = [measure("uniform"), measure("mean_h", 0.0), measure("mean_h", 2.0), measure("two_level")]
    for r in rows:
        name = r["scheme"] + (f" (band {r['band']:g})" if r["scheme"] == "mean_h" else "")
        if "failed" in r:
            print(f"{name:20s} failed: {r['failed']}")
            continue
        print(f"{name:20s} particles {r['particles']:5d}  max disp {r['max_disp_over_spacing']:.3f} spacing  "
              f"max speed {r['max_speed_over_sqrt_gd']:.4f} sqrt(gd)  p / rho g (d - z) in "
              f"[{r['pressure_ratio_min']:.4f}, {r['pressure_ratio_max']:.4f}]  wall {r['wall_s']:.1f} s")
    if a.json:
        a.json.write_text(json.dumps(rows, indent=2))


if __name__ == "__main__":
    main()
