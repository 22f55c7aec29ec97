"""SPH particle sets and runs: the only importer of ``_core``'s SPH solver.

Builds particle arrays (fluid blocks, tank walls with enough layers to fill
the kernel support, obstacles, bodies), hands them to the C++ ``Simulation``
and runs it with callbacks every N steps for output and progress.

Geometry: ``dim = 3``, or ``dim = 2`` in the vertical (x, z) plane (y = 0);
with ``axisymmetric`` the 2D plane is the meridian plane (r = x > 0, z) of a body
of revolution and every particle a ring (SPEC section 5b).
Lattice: particles at cell centres of spacing dp; walls are the lattice
points outside the fluid box, in ``layers`` rows.

References
----------
Crespo et al. (2015), DualSPHysics: open-source parallel CFD solver based on SPH, CPC 187.
Fourtakas et al. (2019), Local uniform stencil (LUST) boundary condition..., C&F 190 (density diffusion).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

FLUID, WALL, MOVING = 0, 1, 2
AXI_COEFH = 1.2   # axisymmetric runs: h = 1.2 sqrt(2) dp (with 1.0, about 25 neighbours, the J0 sloshing
                  # period is 3-5 % short at any dp; see wecpipe.sph.axiverify)


def smoothing_length(dp, dim, coefh=1.0):
    """h = coefh sqrt(dim) dp (SPEC section 5)."""
    return coefh * math.sqrt(dim) * dp


def wall_layers(dp, dim, coefh=1.0):
    """Rows of wall particles that fill the kernel support 2h."""
    return int(math.ceil(2.0 * smoothing_length(dp, dim, coefh) / dp - 1e-9))


def lattice(lo, hi, dp, dim):
    """Cell-centre lattice points inside the box [lo, hi] (y ignored in 2D). Returns (n, 3)."""
    axes = []
    for d in range(3):
        if dim == 2 and d == 1:
            axes.append(np.array([0.0]))
            continue
        n = int(round((hi[d] - lo[d]) / dp))
        axes.append(lo[d] + dp * (np.arange(n) + 0.5))
    g = np.meshgrid(*axes, indexing="ij")
    return np.stack([a.ravel() for a in g], axis=1)


def box_walls(lo, hi, dp, dim, layers, top=None):
    """Wall particles around the box [lo, hi] (bottom and sides, open top up to `top`).

    The lattice is continued outward by `layers` rows; points inside the box are dropped.
    """
    top = hi[2] if top is None else top
    ext_lo = [lo[d] - layers * dp for d in range(3)]
    ext_hi = [hi[d] + layers * dp for d in range(3)]
    ext_hi[2] = top
    if dim == 2:
        ext_lo[1], ext_hi[1] = 0.0, 0.0
    pts = lattice(ext_lo, ext_hi, dp, dim)
    inside_h = np.ones(len(pts), bool)
    for d in (0, 1):
        if dim == 2 and d == 1:
            continue
        inside_h &= (pts[:, d] > lo[d]) & (pts[:, d] < hi[d])
    return pts[~inside_h | (pts[:, 2] < lo[2])]


def box_wall_ghosts(pts, lo, hi, dim):
    """mDBC ghost offsets of tank-wall particles outside the box [lo, hi]: the mirror image
    across the nearest wall plane; a corner particle (outside along two or three axes) is
    mirrored across the edge or corner, along the bisector (SPEC section 5)."""
    g = np.array(pts, dtype=float)
    for d in range(3):
        if dim == 2 and d == 1:
            continue
        below = pts[:, d] < lo[d]
        above = pts[:, d] > hi[d]
        g[below, d] = 2 * lo[d] - pts[below, d]
        g[above, d] = 2 * hi[d] - pts[above, d]
    return g - pts


def solid_box_ghosts(pts, lo, hi, dim):
    """mDBC ghost offsets of particles inside a solid box: mirror across the nearest face."""
    axes = [d for d in range(3) if not (dim == 2 and d == 1)]
    dist = np.stack([np.minimum(pts[:, d] - lo[d], hi[d] - pts[:, d]) for d in axes], axis=1)
    near = np.argmin(dist, axis=1)
    off = np.zeros_like(pts)
    for k, d in enumerate(axes):
        sel = near == k
        to_lo = pts[sel, d] - lo[d] <= hi[d] - pts[sel, d]
        off_d = np.where(to_lo, 2 * (lo[d] - pts[sel, d]), 2 * (hi[d] - pts[sel, d]))
        off[np.where(sel)[0], d] = off_d
    return off


def solid_box(lo, hi, dp, dim):
    """A solid block of boundary particles (an obstacle) on the same lattice."""
    return lattice(lo, hi, dp, dim)


def hydrostatic_density(z, surface, rho0, gravity, b):
    """rho = rho0 (1 + rho0 g (surface - z) / B)^(1/7): the EOS [SPH-6] inverted for p = rho0 g depth."""
    depth = np.maximum(surface - np.asarray(z), 0.0)
    return rho0 * (1.0 + rho0 * gravity * depth / b) ** (1.0 / 7.0)


@dataclass
class ParticleSet:
    """Particle arrays for a Simulation (SI units). kind: 0 fluid, 1 wall, 2 moving body."""
    pos: np.ndarray
    vel: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    kind: np.ndarray
    body: np.ndarray
    nbodies: int = 0
    ghost: np.ndarray | None = None   # mDBC: r_ghost - r_k per particle (zeros: none)
    # variable resolution (SPEC section 9): each particle's smoothing length (None: all the
    # settings' h, which must be the largest of them)
    h: np.ndarray | None = None
    # two resolution levels (refine.py): 0 coarse, 1 fine per particle (None: one level)
    level: np.ndarray | None = None

    @property
    def n(self):
        return len(self.kind)

    def count(self, kind):
        return int(np.sum(self.kind == kind))


def assemble(groups, dp, dim, rho0, gravity, b, surface, axisymmetric=False):
    """Stack (points, kind, body[, ghost offsets]) groups into a ParticleSet with hydrostatic densities.

    axisymmetric: x is the radius and each particle a ring of mass rho0 2 pi r dp^2 (SPEC section 5b).
    """
    pos = np.concatenate([g[0] for g in groups]) if groups else np.zeros((0, 3))
    ghost = np.concatenate([g[3] if len(g) > 3 and g[3] is not None else np.zeros_like(g[0]) for g in groups])
    kind = np.concatenate([np.full(len(g[0]), g[1], np.int32) for g in groups])
    body = np.concatenate([np.full(len(g[0]), g[2], np.int32) for g in groups])
    rho = hydrostatic_density(pos[:, 2], surface, rho0, gravity, b)
    # boundary particles start hydrostatic only where fluid is in reach; a dry wall keeps rho0
    # (a dry wall at hydrostatic density would push the fluid away for ever: it has no
    # fluid neighbours to relax it)
    fluid = kind == FLUID
    if np.any(fluid) and np.any(~fluid):
        from scipy.spatial import cKDTree
        tree = cKDTree(pos[fluid])
        d, _ = tree.query(pos[~fluid], k=1, distance_upper_bound=2.0 * smoothing_length(dp, dim) + 1e-12)
        wet = np.isfinite(d)
        rb = rho[~fluid]
        rb[~wet] = rho0
        rho[~fluid] = rb
    elif not np.any(fluid):
        rho[:] = rho0
    if axisymmetric:
        if dim != 2:
            raise ValueError("axisymmetric particle sets are two-dimensional (r, z)")
        if len(pos) and not np.all(pos[:, 0] > 0):
            raise ValueError("axisymmetric particle sets need r = x > 0 for every particle")
        mass = rho0 * 2.0 * math.pi * pos[:, 0] * dp ** 2
    else:
        mass = np.full(len(pos), rho0 * dp ** dim)
    nb = int(body.max()) + 1 if len(body) and body.max() >= 0 else 0
    return ParticleSet(pos, np.zeros_like(pos), rho, mass, kind, body, nb, ghost)
