"""Solver settings (SPEC section 5) and their translation into the C++ core's parameters:
the only place that builds a `_core.Simulation`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# the solver's named choices and their codes in the core live with the case fields that check
# them (below this package); wecpipe.sph passes them on
from ..casefields import AXI_MOMENTUM, DIFFUSION, WALL_FORCE
from .particles import ParticleSet, smoothing_length

# list_skin = "auto": the range [least, most] of the chosen skin, in units of h
LIST_SKIN_AUTO = (0.05, 0.3)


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
    symmetry_y2: float | None = None  # a second y mirror plane, the fluid below it (3D)
    axisymmetric: bool = False   # dim 2 as the meridian plane (r = x >= 0, z), SPEC section 5b
    relax: tuple = ()            # (until [s], rate [1/s]): start-up relaxation of all fluid velocities
    reuse_lists: bool = True     # neighbour lists (to 2h + skin) serve later stages and steps while valid
    # each fluid-fluid pair evaluated once for both ends (Params::half_pairs; speed in
    # docs/validation.md, "Speed"); False: from each end (the SIMD gather loop)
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
    # two resolution levels (refine.py, cpp/sph/levels.hpp): the refinement box (lo, hi), where
    # the fine particles (ParticleSet.level 1) are active; () for one level
    refine_box: tuple = ()
    # the box (lo, hi) within refine_box inside which the coarse particles are passive; () for
    # refine_box itself. The band between is active on both levels, so that every passive
    # particle's interpolation draws on a full kernel of the other level (refine.overlap_box)
    refine_inner_box: tuple = ()
    # the passive particles' velocity: "shepard" (stable; a wave through the box edges keeps
    # its period within 3-4 %) or "mls" (first order; made such a wave grow: docs/refinement.md)
    refine_velocity: str = "shepard"
    # shifting of the passive particles within their level, per step, in h^2 (0: none). 0.01 let
    # the axisymmetric forced heave of docs/refinement.md run (without it a void opened under
    # the box), but moved the tank at rest and spoilt the standing wave: experimental
    refine_shift: float = 0.0

    @property
    def h(self):
        return smoothing_length(self.dp, self.dim, self.coefh)

    @property
    def eos_b(self):
        return self.c0 ** 2 * self.rho0 / 7.0


def make_simulation(settings: SolverSettings, particles: ParticleSet):
    """The C++ Simulation for these particles and settings."""
    from .. import _core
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
    if settings.symmetry_y2 is not None:
        p.sym_y2_on, p.sym_y2 = True, float(settings.symmetry_y2)
    if settings.refine_velocity not in ("shepard", "mls"):
        raise ValueError(f"refine_velocity = {settings.refine_velocity!r}: must be \"shepard\" or \"mls\"")
    p.refine_mls_velocity = settings.refine_velocity == "mls"
    p.refine_shift = float(settings.refine_shift)
    ps = particles
    sim = _core.Simulation(p, ps.pos[:, 0], ps.pos[:, 1], ps.pos[:, 2], ps.vel[:, 0], ps.vel[:, 1], ps.vel[:, 2],
                           ps.rho, ps.mass, ps.kind, ps.body, ps.nbodies)
    if ps.ghost is not None:
        sim.set_ghosts(ps.ghost[:, 0], ps.ghost[:, 1], ps.ghost[:, 2])
    if ps.h is not None:
        sim.set_smoothing(np.asarray(ps.h, float))
    if ps.level is not None:
        if not settings.refine_box:
            raise ValueError("particles with levels need SolverSettings.refine_box")
        lo, hi = settings.refine_box
        sim.set_levels(np.asarray(ps.level, np.int32), [float(v) for v in lo], [float(v) for v in hi])
        if settings.refine_inner_box:
            ilo, ihi = settings.refine_inner_box
            sim.set_level_overlap([float(v) for v in ilo], [float(v) for v in ihi])
    return sim
