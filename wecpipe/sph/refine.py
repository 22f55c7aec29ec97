"""Two resolution levels (SPEC section 9, docs/refinement.md): adaptive particle refinement.

The coarse level (spacing dp) fills the whole domain; the fine level (dp / 2) fills the
refinement box and a guard band around it. Each particle interacts with its own level only;
fine particles are active inside the box, coarse ones outside it, and the passive ones take
their velocity and density from the other level (cpp/sph/levels.hpp). This module builds the
two levels and keeps the fine one in step with the flow between segments of a run:

- children: a coarse particle in the box or its guard band with no fine particles in its cell
  (fluid came in) gets 2^dim children at the centres of its cell's quarters, with its velocity
  and density and masses that add up to its own (a ring's in proportion to their radii), so
  each split conserves mass and momentum exactly; the parent stays, passive inside the box;
- deletion: a fine particle beyond the guard band (fluid went out) is dropped; the coarse
  level, active there, already carries that fluid.

Barcarolo et al. (2014, JCP 273) and Chiron et al. (2018, JCP 354) for the method; the choice
over the split-and-merge of Vacondio et al. (2013, 2016) is measured in
studies/refine_hydrostatic.py.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .particles import FLUID, smoothing_length

COARSE, FINE = 0, 1


@dataclass(frozen=True)
class Refinement:
    """The refinement box [lo, hi] (y ignored in 2D) and the coarse spacing dp; the fine
    spacing is dp / 2. guard: the band [m] of passive fine particles around the box (None:
    2 h_fine + dp_fine, a full kernel of them for the fine particles at its edge)."""
    lo: tuple
    hi: tuple
    dp: float
    dim: int
    coefh: float = 1.0
    guard: float | None = None

    @property
    def dp_fine(self):
        return 0.5 * self.dp

    @property
    def h(self):
        return smoothing_length(self.dp, self.dim, self.coefh)

    @property
    def h_fine(self):
        return 0.5 * self.h

    @property
    def band(self):
        return self.guard if self.guard is not None else 2.0 * self.h_fine + self.dp_fine

    def inside(self, pos, grow=0.0):
        """Which points lie in the box grown by `grow` [m] on every side."""
        pos = np.asarray(pos, float)
        ok = np.ones(len(pos), bool)
        for d in (0, 1, 2):
            if self.dim == 2 and d == 1:
                continue
            ok &= (pos[:, d] >= self.lo[d] - grow) & (pos[:, d] <= self.hi[d] + grow)
        return ok


def overlap_box(ref: Refinement, width, fluid_lo, fluid_hi):
    """The box inside which the coarse particles are passive (SolverSettings.refine_inner_box):
    ref's box moved in by `width` [m] on each side that lies within the fluid's extent
    [fluid_lo, fluid_hi] (not at an axis, a symmetry plane or above the surface). The band in
    between is active on both levels, so a passive particle near an edge interpolates from a
    full kernel of the other level's active particles (the overlapping domains of Schwarz's
    method; docs/refinement.md). Returns (lo, hi)."""
    lo, hi = list(ref.lo), list(ref.hi)
    for d in (0, 1, 2):
        if ref.dim == 2 and d == 1:
            continue
        if fluid_lo[d] < ref.lo[d] < fluid_hi[d]:
            lo[d] = ref.lo[d] + width
        if fluid_lo[d] < ref.hi[d] < fluid_hi[d]:
            hi[d] = ref.hi[d] - width
    return tuple(lo), tuple(hi)


def _offsets(dim):
    """The 2^dim quarter-cell directions."""
    if dim == 2:
        return np.array([[sx, 0.0, sz] for sx in (-1, 1) for sz in (-1, 1)], float)
    return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)


def children(pos, mass, dp, dim, axisymmetric=False):
    """The children of particles of spacing dp: positions (n, 2^dim, 3) at +- dp/4 along each
    axis and masses (n, 2^dim) that add up to each parent's (a ring's split by radius)."""
    pos, mass = np.asarray(pos, float), np.asarray(mass, float)
    c_pos = pos[:, None, :] + 0.25 * dp * _offsets(dim)[None, :, :]
    k = c_pos.shape[1]
    if axisymmetric:
        c_mass = mass[:, None] * (c_pos[:, :, 0] / np.sum(c_pos[:, :, 0], axis=1, keepdims=True))
    else:
        c_mass = np.repeat(mass[:, None] / k, k, axis=1)
    return c_pos, c_mass


def fine_points(coarse_points, ref: Refinement, axisymmetric=False):
    """The fine level's starting points: the children of the coarse lattice points that lie in
    the box grown by the guard band (so the fine lattice nests in the coarse one)."""
    pts = np.asarray(coarse_points, float)
    near = pts[ref.inside(pts, ref.band + 0.5 * ref.dp)]
    c_pos, _m = children(near, np.ones(len(near)), ref.dp, ref.dim, axisymmetric)
    c_pos = c_pos.reshape(-1, 3)
    return c_pos[ref.inside(c_pos, ref.band)]


def two_level_set(coarse, boundary, ref: Refinement, rho0, gravity, b, surface, axisymmetric=False):
    """The ParticleSet of a two-level start: the coarse fluid lattice `coarse`, the fine level's
    points (fine_points) and the boundary groups (points, kind, body[, ghosts]) of
    particles.assemble, all but the fine fluid on level 0; hydrostatic densities from `surface`,
    fine masses those of the fine lattice, each particle's smoothing length from its level."""
    from .particles import assemble
    fine = fine_points(coarse, ref, axisymmetric)
    ps = assemble([(np.concatenate([coarse, fine]), FLUID, -1)] + list(boundary), ref.dp, ref.dim, rho0, gravity,
                  b, surface, axisymmetric=axisymmetric)
    level = np.zeros(ps.n, np.int32)
    level[len(coarse):len(coarse) + len(fine)] = FINE
    fine_rows = level == FINE
    if axisymmetric:
        ps.mass[fine_rows] = rho0 * 2.0 * np.pi * ps.pos[fine_rows, 0] * ref.dp_fine ** 2
    else:
        ps.mass[fine_rows] = rho0 * ref.dp_fine ** ref.dim
    ps.h, ps.level = smoothing(level, ref), level
    return ps


@dataclass
class LevelsPass:
    """The particle arrays after one pass (boundary particles first, in input order), with the
    input row of each output row (children: their parent's) and what changed."""
    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    level: np.ndarray
    source: np.ndarray
    created: int    # coarse particles that got children
    removed: int    # fine particles dropped beyond the guard band


def adapt(pos, vel, rho, mass, kind, level, ref: Refinement, axisymmetric=False) -> LevelsPass:
    """One pass: children for coarse fluid particles in the box or band whose cell holds no fine
    fluid particle, and the fine fluid beyond the band dropped. Vectorised (no particle loop)."""
    from scipy.spatial import cKDTree
    pos, vel = np.asarray(pos, float), np.asarray(vel, float)
    rho, mass, kind, level = (np.asarray(a) for a in (rho, mass, kind, level))
    fluid = kind == FLUID
    fine = fluid & (level == FINE)
    drop = fine & ~ref.inside(pos, ref.band + 0.25 * ref.dp_fine)
    keep_fine = np.flatnonzero(fine & ~drop)
    cols = [0, 2] if ref.dim == 2 else [0, 1, 2]
    cand = np.flatnonzero(fluid & (level == COARSE) & ref.inside(pos, ref.band))
    if axisymmetric:   # children must stay off the axis
        cand = cand[pos[cand, 0] > 0.5 * ref.dp]
    new = np.zeros(0, int)
    if len(cand):
        if len(keep_fine):
            tree = cKDTree(pos[keep_fine][:, cols])
            # a cell with fluid of the fine level has a fine particle within about dp / 2 of the
            # parent; its children would sit 0.35 dp from it
            d, _ = tree.query(pos[cand][:, cols], k=1)
            empty = cand[d > 0.6 * ref.dp]
            if len(empty):
                c_pos, _m = children(pos[empty], mass[empty], ref.dp, ref.dim, axisymmetric)
                dc, _ = tree.query(c_pos.reshape(-1, 3)[:, cols], k=1)
                clear = np.all(dc.reshape(len(empty), -1) > 0.5 * ref.dp_fine, axis=1)
                new = empty[clear]
        else:
            new = cand
    c_pos, c_mass = children(pos[new], mass[new], ref.dp, ref.dim, axisymmetric)
    k = c_pos.shape[1]
    rest = np.flatnonzero(~drop)
    order = np.concatenate([rest[~fluid[rest]], rest[fluid[rest]]])
    n_new = k * len(new)
    return LevelsPass(
        pos=np.concatenate([pos[order], c_pos.reshape(-1, 3)]),
        vel=np.concatenate([vel[order], np.repeat(vel[new], k, axis=0)]),
        rho=np.concatenate([rho[order], np.repeat(rho[new], k)]),
        mass=np.concatenate([mass[order], c_mass.reshape(-1)]),
        kind=np.concatenate([kind[order], np.full(n_new, FLUID, kind.dtype)]),
        level=np.concatenate([level[order], np.full(n_new, FINE, level.dtype)]),
        source=np.concatenate([order, np.repeat(new, k)]),
        created=int(len(new)), removed=int(drop.sum()))


def smoothing(level, ref: Refinement):
    """Each particle's smoothing length from its level."""
    return np.where(np.asarray(level) == FINE, ref.h_fine, ref.h)

def particle_set(base, res: LevelsPass, ref: Refinement):
    """The ParticleSet after a pass: the boundary particles are base's, in its order and at its
    rest positions (bodies move from them; restore() then places everything), the fluid the
    pass's, with each particle's level and smoothing length."""
    from .particles import ParticleSet
    bnd = base.kind != FLUID
    n_b = int(np.sum(bnd))
    if int(np.sum(res.kind != FLUID)) != n_b:
        raise ValueError("levels: the state's boundary particles are not this set-up's")
    pos = res.pos.copy()
    pos[:n_b] = base.pos[bnd]
    body = np.full(len(pos), -1, np.int32)
    body[:n_b] = base.body[bnd]
    ghost = np.zeros_like(pos)
    if base.ghost is not None:
        ghost[:n_b] = base.ghost[bnd]
    level = res.level.astype(np.int32)
    return ParticleSet(pos, np.zeros_like(pos), res.rho.copy(), res.mass.copy(), res.kind.astype(np.int32), body,
                       base.nbodies, ghost, smoothing(level, ref), level)


def state_in_id_order(sim):
    """The fields adapt() needs, in id order, from a simulation."""
    arr = sim.arrays()
    o = np.argsort(arr["id"])
    pos = np.column_stack([np.asarray(arr[k])[o] for k in ("x", "y", "z")])
    vel = np.column_stack([np.asarray(arr[k])[o] for k in ("vx", "vy", "vz")])
    return pos, vel, np.asarray(arr["rho"])[o], np.asarray(arr["mass"])[o], np.asarray(arr["kind"])[o], \
        np.asarray(arr["level"])[o]


def rebuild(sim, base, ref: Refinement, new_sim, axisymmetric=False):
    """One adapt() pass on a running simulation. Returns (the simulation to go on with, the
    pass): `sim` itself when nothing changed, else new_sim(ParticleSet) (a simulation with its
    bodies' motion set) restored to sim's state, time and step count."""
    res = adapt(*state_in_id_order(sim), ref, axisymmetric)
    if res.created == 0 and res.removed == 0:
        return sim, res
    nsim = new_sim(particle_set(base, res, ref))
    nsim.restore(res.pos[:, 0], res.pos[:, 1], res.pos[:, 2], res.vel[:, 0], res.vel[:, 1], res.vel[:, 2], res.rho,
                 sim.time, sim.steps)
    return nsim, res
