"""Forced heave on two resolution levels (docs/refinement.md, SPEC section 9): the fine spacing
in a box round the body, twice it everywhere else, coupled by adaptive particle refinement
(wecpipe.sph.refine, cpp/sph/levels.hpp).

The fine level is the fine set-up's body and its fluid in the box and its guard band; the coarse
level is the coarse set-up's fluid and tank walls. The box reaches `margin` body diameters
beyond the body's surface and up above the still level; it stays clear of the floor and of the
damping zone (the walls and the zone are the coarse level's), and is clipped where the tank is
shallower or narrower than the margin asks.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from .. import sph
from ..cases import CaseError, Refinement as CaseRefinement
from ..sph import refine
from . import geometry


def setup(case, refinement: CaseRefinement | None = None, **kw) -> geometry.ForcedHeaveSetup:
    """geometry.setup(case, **kw), on two levels when `refinement` is given: dp / d_over_dp then
    name the fine spacing at the body, the coarse level has twice it."""
    if refinement is None:
        return geometry.setup(case, **kw)
    fine = geometry.setup(case, **kw)
    if fine.remesh:
        raise CaseError("remesh with refinement: the ring splitting and merging is for one level only; "
                        "give one of --remesh (or forced_heave.axi_remesh) and --refine (or [refinement])")
    coarse_kw = {k: v for k, v in kw.items() if k not in ("dp", "d_over_dp")}
    coarse = geometry.setup(case, dp=2.0 * fine.dp, draft_rows=3, **coarse_kw)
    return two_level(case, coarse, fine, refinement)


def refinement_box(case, coarse, fine, margin):
    """The box (lo, hi) of the fine level and the sph.refine.Refinement that goes with it."""
    b = case.body
    ref0 = refine.Refinement((0, 0, 0), (0, 0, 0), coarse.dp, coarse.dim, coefh=coarse.settings.coefh)
    band, h_fine = ref0.band, ref0.h_fine
    reach = b.radius + margin * b.diameter
    inner = coarse.half_width - coarse.damping_length - band   # the band stays out of the zone
    side = min(reach, inner)
    bottom = max(-b.draft - margin * b.diameter, -coarse.depth + band)   # the band stays off the floor
    # the body's own fine particles need a full fine kernel of fluid round them inside the box
    if side < b.radius + 2 * h_fine or bottom > -b.draft - 2 * h_fine:
        raise CaseError(f"refinement.margin = {margin:g}: the tank leaves no room for a refinement box round "
                        f"the body (side at {side:.3g} m against the body's {b.radius:.3g} m, bottom at "
                        f"{bottom:.3g} m against the draft {b.draft:.3g} m, with a guard band of {band:.3g} m); "
                        "a finer resolution or a larger tank (forced_heave.tank_wavelengths, tank_depth) makes room")
    top = fine.amplitude + 2.0 * coarse.dp   # above the still level by the heave and two coarse rows
    lo = (-side, -side if coarse.dim == 3 else 0.0, bottom)
    hi = (side, side if coarse.dim == 3 else 0.0, top)
    return lo, hi, refine.Refinement(lo, hi, coarse.dp, coarse.dim, coefh=coarse.settings.coefh)


def inner_box(case, coarse_particles, ref, overlap, amplitude):
    """The box inside which the coarse level is passive, `overlap` coarse smoothing lengths in
    from the box's sides that lie in the water (refine.overlap_box); None without an overlap.
    The body keeps a coarse kernel of passive coarse fluid round it at its lowest, so no
    active coarse particle comes within reach of the body, which it does not see."""
    if overlap <= 0:
        return None
    fl = coarse_particles.pos[coarse_particles.kind == sph.FLUID]
    half = 0.5 * ref.dp
    lo, hi = refine.overlap_box(ref, overlap * ref.h, fl.min(axis=0) - half, fl.max(axis=0) + half)
    b, reach = case.body, 2.0 * ref.h
    lowest = -b.draft - amplitude
    if hi[0] < b.radius + reach or lo[2] > lowest - reach:
        raise CaseError(f"refinement.overlap = {overlap:g}: the band leaves the body less than a coarse kernel "
                        f"({reach:.3g} m) of passive coarse fluid (side at {hi[0]:.3g} m against the body's "
                        f"{b.radius:.3g} m, bottom at {lo[2]:.3g} m against the body's lowest {lowest:.3g} m); "
                        "a smaller overlap or a larger refinement.margin gives room")
    return lo, hi


def two_level(case, coarse, fine, refinement: CaseRefinement) -> geometry.ForcedHeaveSetup:
    """The two-level set-up from the coarse and fine one-level set-ups of the same point."""
    lo, hi, ref = refinement_box(case, coarse, fine, refinement.margin)
    pc, pf = coarse.particles, fine.particles
    fine_fluid = (pf.kind == sph.FLUID) & ref.inside(pf.pos, ref.band)
    parts = [(pc, pc.kind != sph.MOVING, refine.COARSE),   # the coarse fluid and the tank's walls
             (pf, fine_fluid, refine.FINE), (pf, pf.kind == sph.MOVING, refine.FINE)]
    cat = {k: np.concatenate([getattr(p, k)[m] for p, m, _ in parts])
           for k in ("pos", "vel", "rho", "mass", "kind", "body", "ghost")}
    level = np.concatenate([np.full(int(m.sum()), lv, np.int32) for _p, m, lv in parts])
    ps = sph.ParticleSet(cat["pos"], cat["vel"], cat["rho"], cat["mass"], cat["kind"], cat["body"], pc.nbodies,
                         cat["ghost"], refine.smoothing(level, ref), level)
    inner = inner_box(case, pc, ref, refinement.overlap, fine.amplitude)
    st = dataclasses.replace(coarse.settings, refine_box=(lo, hi), refine_shift=refinement.shift,
                             refine_velocity=refinement.velocity, refine_inner_box=inner or ())
    fluid = ps.kind == sph.FLUID
    n_coarse, n_fine = int(np.sum(fluid & (level == refine.COARSE))), int(np.sum(fluid & (level == refine.FINE)))
    counts = {"fluid": n_coarse + n_fine, "wall": ps.count(sph.WALL), "body": ps.count(sph.MOVING), "total": ps.n,
              "coarse_fluid": n_coarse, "fine_fluid": n_fine}
    D = case.body.diameter
    info = {"dp_fine": fine.dp, "dp_coarse": coarse.dp, "d_over_dp_fine": D / fine.dp,
            "d_over_dp_coarse": D / coarse.dp, "box_lo": list(lo), "box_hi": list(hi), "guard_band": ref.band,
            "margin": refinement.margin, "shift": refinement.shift, "velocity": refinement.velocity,
            "overlap": refinement.overlap, "inner_lo": list(inner[0]) if inner else list(lo),
            "inner_hi": list(inner[1]) if inner else list(hi),
            "particles": {"coarse_fluid": n_coarse, "fine_fluid": n_fine}}
    return dataclasses.replace(fine, particles=ps, settings=st, half_width=coarse.half_width,
                               damping_length=coarse.damping_length, counts=counts, refinement=info)


def describe(fs) -> str:
    """One line on the levels of a two-level set-up (for the command's announcement)."""
    r = fs.refinement
    lo, hi = r["box_lo"], r["box_hi"]
    where = (f"r < {hi[0]:.3g} m" if fs.axisymmetric else
             f"|x| < {hi[0]:.3g} m" + (f", |y| < {hi[1]:.3g} m" if fs.dim == 3 else ""))
    return (f"two levels: D/dp = {r['d_over_dp_fine']:.3g} in the box {where}, {lo[2]:.3g} < z < {hi[2]:.3g} m "
            f"({r['particles']['fine_fluid']} fluid particles) and {r['d_over_dp_coarse']:.3g} elsewhere "
            f"({r['particles']['coarse_fluid']}); the time step is the fine level's")

