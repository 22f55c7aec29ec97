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
import time as _time
from dataclasses import dataclass

import numpy as np

FLUID, WALL, MOVING = 0, 1, 2
DIFFUSION = {"none": 0, "molteni": 1, "fourtakas": 2}
# [AX-2] for fluid pairs in the axisymmetric mode (Params::axi_momentum in cpp/sph/simulation.hpp)
AXI_MOMENTUM = {"ring": 0, "blend": 1, "area": 2, "ring_uncorrected": 3}
# mDBC fluid-wall pressure force: along the wall normal or the pair line (Params::wall_force)
WALL_FORCE = {"pair": 0, "normal": 1}
# list_skin = "auto": the range [least, most] of the chosen skin, in units of h
LIST_SKIN_AUTO = (0.05, 0.3)


AXI_COEFH = 1.2   # axisymmetric runs: h = 1.2 sqrt(2) dp (with 1.0, about 25 neighbours, the J0 sloshing
                  # period is 3-5 % short at any dp; see wecpipe.axiverify)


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


@dataclass
class SolverSettings:
    """Solver parameters (SPEC section 5). c0 [m/s], domain bounds [m]."""
    dim: int
    dp: float
    c0: float
    coefh: float = 1.0
    rho0: float = 1000.0
    gravity: float = 9.81
    alpha: float = 0.01
    # axisymmetric: artificial viscosity floor of pairs near the axis, axis_alpha (1 - r_min / 2h)
    # with r_min the nearer ring's radius (Params::axis_alpha; 0: none)
    axis_alpha: float = 0.0
    delta: float = 0.1
    diffusion: str = "fourtakas"
    boundary: str = "dbc"        # "dbc" or "mdbc"
    cfl: float = 0.2
    lo: tuple = (0.0, 0.0, 0.0)
    hi: tuple = (1.0, 1.0, 1.0)
    periodic: tuple = (False, False, False)
    damping: tuple = ()          # ((x0, x1), ...) damping zones along x, weight rising from x0 to x1
    damping_rate: float = 0.0    # [1/s]
    damping_box: tuple = ()      # (cx, cy, ax, ay, length): weight rises over `length` beyond |x-cx| > ax, |y-cy| > ay
    symmetry: tuple = (None, None)   # positions of the mirror planes x = ., y = . (None: none)
    axisymmetric: bool = False   # dim 2 as the meridian plane (r = x >= 0, z), SPEC section 5b
    relax: tuple = ()            # (until [s], rate [1/s]): start-up relaxation of all fluid velocities
    reuse_lists: bool = True     # neighbour lists (to 2h + skin) serve later stages and steps while valid
    # each fluid-fluid pair evaluated once for both ends (Params::half_pairs, the default: 1.04-1.31x
    # as fast, benchmarks/bench_half_pairs.py); False: from each end (the SIMD gather loop)
    half_pairs: bool = True
    # that skin in units of h, or "auto": chosen again at each gather from the drift rate, in
    # [0.05, 0.3] h (Simulation::choose_skin; about 0.05 h in forced heave, 0.15-0.2 h in a dam break)
    list_skin: float | str = "auto"
    # axisymmetric [AX-2]: "ring" (corrected ring form), "ring_uncorrected", "blend" (the
    # uncorrected form blended to the area form within 2h of the axis), "area" (docs/axisymmetric.md)
    axi_momentum: str = "ring"
    # mDBC: the pressure part of a fluid-wall pair's force along the pair line ("pair",
    # DualSPHysics' form, the default) or along the wall's normal ("normal", experimental: the
    # normal is the ghost offset's direction, true only where the ghost mirrors through a face;
    # see Params::wall_force and docs/validation.md, "Wall roughness")
    wall_force: str = "pair"

    @property
    def h(self):
        return smoothing_length(self.dp, self.dim, self.coefh)

    @property
    def eos_b(self):
        return self.c0 ** 2 * self.rho0 / 7.0


def make_simulation(settings: SolverSettings, particles: ParticleSet):
    """The C++ Simulation for these particles and settings."""
    from . import _core
    p = _core.SphParams()
    p.dim, p.dp, p.h, p.rho0, p.c0 = settings.dim, settings.dp, settings.h, settings.rho0, settings.c0
    p.gravity, p.alpha, p.delta, p.cfl = settings.gravity, settings.alpha, settings.delta, settings.cfl
    p.diffusion = DIFFUSION[settings.diffusion]
    p.boundary = {"dbc": 0, "mdbc": 1}[settings.boundary]
    pad = 3 * settings.h
    lo = [settings.lo[d] - (0 if settings.periodic[d] else pad) for d in range(3)]
    hi = [settings.hi[d] + (0 if settings.periodic[d] else pad) for d in range(3)]
    if settings.dim == 2:
        lo[1], hi[1] = -0.5, 0.5
    p.set_domain(lo, hi, list(settings.periodic))
    if settings.damping:
        p.damping_rate = settings.damping_rate
        p.damping_x0, p.damping_x1 = settings.damping[0]
        if len(settings.damping) > 1:
            p.damping2_x0, p.damping2_x1 = settings.damping[1]
    if settings.damping_box:
        p.damping_rate = settings.damping_rate
        (p.damping_box_cx, p.damping_box_cy, p.damping_box_ax, p.damping_box_ay,
         p.damping_box_length) = settings.damping_box
    sx, sy = settings.symmetry
    p.axisymmetric = bool(settings.axisymmetric)
    p.axis_alpha = float(settings.axis_alpha)
    if settings.relax:
        p.relax_until, p.relax_rate = (float(v) for v in settings.relax)
    p.reuse_lists = bool(settings.reuse_lists)
    p.half_pairs = bool(settings.half_pairs)
    if settings.list_skin == "auto":
        p.list_skin, p.list_skin_max, p.list_skin_auto = LIST_SKIN_AUTO + (True,)
    elif isinstance(settings.list_skin, (str, bool)) or not 0.0 <= settings.list_skin <= 1.0:
        # a negative skin would drop pairs within 2h
        raise ValueError(f"list_skin = {settings.list_skin!r}: must be \"auto\" or in [0, 1] (units of h)")
    else:
        p.list_skin, p.list_skin_auto = float(settings.list_skin), False
    if settings.axi_momentum not in AXI_MOMENTUM:
        raise ValueError(f"axi_momentum = {settings.axi_momentum!r}: must be one of {', '.join(AXI_MOMENTUM)}")
    p.axi_momentum = AXI_MOMENTUM[settings.axi_momentum]
    if settings.wall_force not in WALL_FORCE:
        raise ValueError(f"wall_force = {settings.wall_force!r}: must be one of {', '.join(WALL_FORCE)}")
    p.wall_force = WALL_FORCE[settings.wall_force]
    if settings.axisymmetric:
        sx = None   # the axis is the mirror plane; the core sets it
    if sx is not None:
        p.sym_x_on, p.sym_x = True, float(sx)
    if sy is not None:
        p.sym_y_on, p.sym_y = True, float(sy)
    ps = particles
    sim = _core.Simulation(p, ps.pos[:, 0], ps.pos[:, 1], ps.pos[:, 2], ps.vel[:, 0], ps.vel[:, 1], ps.vel[:, 2],
                           ps.rho, ps.mass, ps.kind, ps.body, ps.nbodies)
    if ps.ghost is not None:
        sim.set_ghosts(ps.ghost[:, 0], ps.ghost[:, 1], ps.ghost[:, 2])
    return sim


@dataclass
class RunStats:
    steps: int = 0
    wall_time: float = 0.0
    particle_steps_per_s: float = 0.0
    dt_warnings: int = 0
    interrupted: bool = False


def run(sim, t_end, *, every=None, callback=None, progress=None, chunk_steps=50, report_every=1.0):
    """Advance `sim` to t_end, calling callback(sim) whenever simulated time passes a
    multiple of `every` and progress(sim, steps_per_s, eta_s) about every `report_every`
    seconds of wall time (after each chunk when 0).

    Steps are taken in chunks inside C++ (GIL released). A KeyboardInterrupt stops the
    loop cleanly after the current chunk (stats.interrupted = True); whatever the
    callbacks wrote stays.
    """
    stats = RunStats()
    t0 = _time.perf_counter()
    last_report = t0
    next_out = (math.floor(sim.time / every + 1e-9) + 1) * every if every else math.inf
    n = sim.size
    steps0 = sim.steps
    try:
        while sim.time < t_end - 1e-12:
            target = min(t_end, next_out)
            while sim.time < target - 1e-12:
                sim.run_until(target, chunk_steps)
                now = _time.perf_counter()
                if progress and now - last_report >= report_every:
                    rate = (sim.steps - steps0) / max(now - t0, 1e-9)
                    sim_rate = sim.time / max(now - t0, 1e-9)
                    eta = (t_end - sim.time) / sim_rate if sim_rate > 0 else math.inf
                    progress(sim, rate, eta)
                    last_report = now
            if sim.time >= next_out - 1e-12:
                if callback:
                    callback(sim)
                next_out += every
    except KeyboardInterrupt:
        stats.interrupted = True
    stats.wall_time = _time.perf_counter() - t0
    stats.steps = sim.steps - steps0
    stats.particle_steps_per_s = stats.steps * n / max(stats.wall_time, 1e-12)
    stats.dt_warnings = sim.dt_warnings
    return stats
