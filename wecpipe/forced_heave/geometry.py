"""Forced-heave set-up (SPEC section 6): the body's particles, the tank, the solver settings.

The body heaves z(t) = a sin(omega t), ramped in over the first period; the
vertical fluid force on it is Fourier-analysed ([FH-1]..[FH-4]).

Tank rule: the tank's half-width is R + tank_wavelengths x lambda (lambda the
radiated wavelength at the forcing period and tank depth; default 2), with a damping
zone over its outer damping_wavelengths x lambda (default 1: a zone of half a
wavelength reflects enough of the radiated wave to move Cd once the reflection is
back at the body, see return_times and docs/validation.md, 'Tank size'); the depth is the case's water
depth, or max(draft + D, lambda/2) in deep water (the radiated wave has decayed
to exp(-pi) = 4 % there), unless forced_heave.tank_depth says otherwise.
In 3D an axisymmetric body can run on a quarter of the tank (symmetry planes
through its axis, mirror particles); in 2D on a half. Axisymmetric (dim = "axi",
SPEC section 5b): the meridian half-plane r >= 0 of the same tank, each particle a
ring; the tank half-width is then its radius and the damping zone a ring.

Geometry: the still water level is z = 0; the tank floor is z = -depth; the body
axis is x = y = 0 (2D: the vertical x-z plane, the body a rectangular section of
width D or a circle of diameter D).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import sph
from ..casefields import MAX_PARTICLES, MAX_PERIOD, MIN_PERIOD
from ..cases import Case, CaseError
from ..models.freqdomain import wavenumber


@dataclass(frozen=True)
class ForcedHeaveSetup:
    """Everything a run needs, and what a user should see about it (SI units).

    dim is the lattice dimension (2 for the axisymmetric meridian plane); geometry is
    "3d", "2d" or "axi".
    """
    dim: int
    dp: float
    quarter: bool
    omega: float
    amplitude: float
    wavelength: float
    half_width: float
    depth: float
    damping_length: float
    settings: sph.SolverSettings
    particles: sph.ParticleSet
    symmetry_factor: float        # full-body force / accumulated force
    body_volume: float            # submerged volume from the particle lattice (full body) [m^3 or m^2]
    body_volume_exact: float
    waterplane: float             # A_d [m^2] (3D) or width [m] (2D)
    waterplane_lattice: float
    counts: dict = field(default_factory=dict)
    geometry: str = "3d"
    diameter: float = math.nan     # body diameter D [m] (2D: section width)
    # how far the body's surfaces lie from midway between lattice lines, in dp (0: midway,
    # 0.5: a fluid line on the surface): "side" (R / dp; 2D and axisymmetric), "bottom"
    # (a cylinder's flat bottom, (depth - draft) / dp), "surface" (the still level, depth / dp);
    # see lattice_offsets()
    offsets: dict = field(default_factory=dict)
    body_refine: int = 1          # the body's lattice spacing is dp / body_refine
    cleared: int = 0              # fluid lattice points left out on flat faces (clear_of_flat_faces)
    remesh: bool = False          # axisymmetric: split and merge fluid rings during the run (remesh.py)
    # two resolution levels (refined.py): spacings, box and particles per level; empty: one level
    refinement: dict = field(default_factory=dict)

    @property
    def kc(self) -> float:
        """Keulegan-Carpenter number of the forced motion, KC = 2 pi a / D (SPEC section 6)."""
        return 2 * math.pi * self.amplitude / self.diameter

    @property
    def axisymmetric(self) -> bool:
        return self.geometry == "axi"

    @property
    def dim_label(self):
        """The dim reported in keys and JSON: 2, 3 or "axi"."""
        return "axi" if self.axisymmetric else self.dim

    @property
    def three_dimensional_force(self) -> bool:
        """True when the force is that on the whole 3D body (3D and axisymmetric runs)."""
        return self.geometry != "2d"


def inside_body(pts, shape, dim, r, draft, top):
    """Solid body: cylinder (2D: rectangle) or sphere (2D: circle) about the z axis."""
    rad = np.abs(pts[:, 0]) if dim == 2 else np.hypot(pts[:, 0], pts[:, 1])
    if shape == "cylinder":
        return (rad < r) & (pts[:, 2] > -draft) & (pts[:, 2] < top)
    return np.sqrt(rad ** 2 + pts[:, 2] ** 2) < r


def clear_of_flat_faces(water, shape, dim, r, draft, top, dp):
    """Mask of the fluid lattice points that are not within dp/4 outside a flat face of the
    body in the section plane: the cylinder's bottom, and its side in 2D and axisymmetric runs
    (in 3D the side is curved in plan). Used with a body on a finer lattice (body_refine > 1).

    Where a flat face lies on or near a fluid lattice line (cylinder2's side at D/dp = 25,
    R / dp = 12.5; its bottom, 0.1 dp from a row, at D/dp = 24), a whole row of fluid starts on
    the face, a quarter dp from the fine body's outer particles. mDBC gives the wall particles
    the pressure of the fluid next to them, so it does not push such a row out: at D/dp = 25
    (axisymmetric) the row on the side sank through the shell, crossed the hollow body to the
    axis and stopped the run at t = 1.03 s (a particle at 0.69 rho0 inside the body). That row is
    left out; the next one starts dp to 1.25 dp from the face, and the gap closes under the
    hydrostatic pressure during the ramp. A curved face keeps its staircase: its few points
    that start as close are each held by the fluid around them (the circle, the hemisphere and
    the sphere run through with them, and leaving them out raised the circle's B33 from +6 % to
    +15 % against Ursell, measured).
    """
    if shape != "cylinder":
        return np.ones(len(water), bool)
    rad = np.abs(water[:, 0]) if dim == 2 else np.hypot(water[:, 0], water[:, 1])
    z = water[:, 2]
    near = 0.25 * dp
    below = (rad < r + near) & (z <= -draft) & (z > -draft - near)
    beside = (dim == 2) & (z > -draft - near) & (z < top) & (rad >= r) & (rad < r + near)
    return ~(below | beside)


def _surface_distance_and_ghost(pts, shape, dim, r, draft, top, shell):
    """Distance to the body surface (inside points) and the mDBC ghost offset: mirror across
    the nearest surface along its outward normal; at the cylinder's bottom edge, mirror across
    the edge (the bisector) when both faces are within the shell thickness."""
    if dim == 2:
        rad = np.abs(pts[:, 0])
        er = np.stack([np.sign(pts[:, 0]), np.zeros(len(pts)), np.zeros(len(pts))], axis=1)
    else:
        rad = np.hypot(pts[:, 0], pts[:, 1])
        safe = np.where(rad > 0, rad, 1.0)
        er = np.stack([pts[:, 0] / safe, pts[:, 1] / safe, np.zeros(len(pts))], axis=1)
    ez = np.array([0.0, 0.0, 1.0])
    if shape == "sphere":
        rr = np.linalg.norm(np.stack([rad, pts[:, 2]], axis=1), axis=1)
        d = r - rr
        u = pts / np.where(rr > 0, rr, 1.0)[:, None]
        if dim == 2:
            u[:, 1] = 0.0
        return d, 2.0 * d[:, None] * u
    d_side = r - rad
    d_bot = pts[:, 2] + draft
    d_top = top - pts[:, 2]
    d = np.minimum(np.minimum(d_side, d_bot), d_top)
    ghost = np.where((d == d_side)[:, None], 2 * d_side[:, None] * er, 0.0)
    ghost = np.where((d == d_bot)[:, None] & (d != d_side)[:, None], -2 * d_bot[:, None] * ez, ghost)
    ghost = np.where((d == d_top)[:, None] & (d != d_side)[:, None] & (d != d_bot)[:, None], 2 * d_top[:, None] * ez, ghost)
    corner = (d_side < shell) & (d_bot < shell)
    ghost[corner] = 2 * d_side[corner, None] * er[corner] - 2 * d_bot[corner, None] * ez
    return d, ghost


def body_shell(solid, blo, bhi, shape, dim, r, draft, top, dp, shell, refine):
    """The body's particles, the shell of thickness `shell` inside its surface, and their mDBC
    ghost offsets; the body about the z axis in [blo, bhi], `solid` its points on the fluid's
    lattice (refine 1) or on a lattice of spacing dp / refine filling the true shape."""
    fine = solid
    if refine > 1:
        fine = sph.lattice(blo, bhi, dp / refine, dim)
        fine = fine[inside_body(fine, shape, dim, r, draft, top)]
    dist, ghost = _surface_distance_and_ghost(fine, shape, dim, r, draft, top, shell)
    keep = dist < shell
    return fine[keep], ghost[keep]


def _geometry_kind(case, dim, quarter, remesh):
    """setup's geometry: ("3d" | "2d" | "axi", axisymmetric, the lattice's dim, ring remeshing)."""
    b, fh = case.body, case.forced_heave
    geometry = {3: "3d", 2: "2d", "3": "3d", "2": "2d", "axi": "axi"}.get(dim)
    if geometry is None:
        raise CaseError(f"dim = {dim!r}: must be 2, 3 or 'axi'")
    axi = geometry == "axi"
    if axi:
        if not b.axisymmetric:
            raise CaseError(f"body.shape = {b.shape!r}: the axisymmetric test needs a body of revolution "
                            "(cylinder or sphere) heaving along its axis; run it in 3D")
        if not quarter:
            raise CaseError("--full with --axisymmetric: the axisymmetric model is the half-plane r >= 0 "
                            "of the whole tank; there is no full tank to run")
        dim = 2
    dim = int(dim)
    if remesh and not axi:
        raise CaseError("remesh: splitting and merging of rings is for the axisymmetric mode (dim 'axi') only; "
                        "2D and 3D particles keep their area")
    remesh = bool(fh.axi_remesh if remesh is None else remesh) and axi
    return geometry, axi, dim, remesh


def _point(case, dp, d_over_dp, amplitude, period, draft_rows=6):
    """setup's spacing, amplitude and period (the case's where not given), checked."""
    b, fh = case.body, case.forced_heave
    D, r, draft = b.diameter, b.radius, b.draft
    a = fh.amplitude if amplitude is None else amplitude
    T = fh.period if period is None else period
    if dp is None:
        dp = D / (fh.d_over_dp if d_over_dp is None else d_over_dp)
    if not (math.isfinite(dp) and dp > 0):
        raise CaseError(f"dp = {dp:g}: must be a finite number > 0 [m]")
    if not (math.isfinite(a) and a > 0):
        raise CaseError(f"amplitude = {a:g}: must be a finite number > 0 [m]")
    if not (math.isfinite(T) and T > 0):
        raise CaseError(f"period = {T:g}: must be a finite number > 0 [s]")
    if not MIN_PERIOD <= T <= MAX_PERIOD:
        raise CaseError(f"period = {T:g}: must be from {MIN_PERIOD:g} to {MAX_PERIOD:g} s")
    if b.shape == "cylinder" and a >= draft:
        raise CaseError(f"amplitude = {a:g} m: must be < body.draft = {draft:g} m (the cylinder would leave the water)")
    if b.shape == "sphere" and a >= r:
        raise CaseError(f"amplitude = {a:g} m: must be < the sphere's radius {r:g} m")
    n_draft = draft / dp
    if n_draft < draft_rows:
        raise CaseError(f"dp = {dp:g} m gives {n_draft:.1f} particles across the draft {draft:g} m: at least "
                        f"{draft_rows} are needed (dp <= {draft / draft_rows:.4g} m, D/dp >= {draft_rows * D / draft:.3g})")
    return dp, a, T


def _lattice_measures(b, solid, dp, dim, quarter, axi):
    """The body's volume and waterplane area on the lattice (whole body) beside the exact ones,
    and the factor from the modelled part to the whole body: (factor, vol, vol_exact,
    area_exact, area_lat)."""
    D, r, draft = b.diameter, b.radius, b.draft
    sub = solid[solid[:, 2] < 0]
    cell = dp ** dim
    factor = (4.0 if dim == 3 else 2.0) if quarter else 1.0
    vol = len(sub) * cell * factor
    top_layer = solid[np.abs(solid[:, 2] + 0.5 * dp) < 0.25 * dp]
    if axi:
        factor = 1.0   # ring masses: the force is already that on the whole body
        vol = float(np.sum(2 * math.pi * sub[:, 0])) * dp ** 2
        vol_exact, area_exact = b.volume, b.waterplane_area
        area_lat = float(np.sum(2 * math.pi * top_layer[:, 0])) * dp
    elif dim == 3:
        vol_exact = b.volume
        area_exact = b.waterplane_area
        area_lat = len(top_layer) * dp ** 2 * factor
    else:
        vol_exact = D * draft if b.shape == "cylinder" else 0.5 * math.pi * r ** 2
        area_exact = D
        area_lat = len(top_layer) * dp * factor
    return factor, vol, vol_exact, area_exact, area_lat


def _check_size(quarter, half, depth, dp, dim):
    """Refuse a tank of more than MAX_PARTICLES fluid lattice points before building it."""
    across = (1 if quarter else 2) * half / dp   # products, not **: a float power overflows with an exception
    n_est = (across if dim == 3 else 1.0) * across * depth / dp
    if n_est > MAX_PARTICLES:
        raise CaseError(f"the forced-heave tank would hold about {n_est:.3g} particles (half-width {half:.3g} m, "
                        f"depth {depth:.3g} m, dp = {dp:.3g} m): more than {MAX_PARTICLES:.0e}; reduce "
                        "forced_heave.tank_wavelengths or tank_depth, or coarsen dp")


def _tank_box(half, depth, wall_top, dim, quarter):
    """The tank's corners (lo, hi): a quarter (or a half in 2D) starts at the symmetry planes."""
    lo = [-half, -half if dim == 3 else 0.0, -depth]
    hi = [half, half if dim == 3 else 0.0, wall_top]
    if quarter:
        lo[0] = 0.0
        if dim == 3:
            lo[1] = 0.0
    return lo, hi


def _body_refine(fh, body_refine):
    """The body lattice's refinement K (dp / K), the option's or the case's, checked."""
    refine = fh.body_refine if body_refine is None else body_refine
    if isinstance(refine, bool) or int(refine) != refine or not 1 <= refine <= 4:
        raise CaseError(f"body_refine = {refine!r}: must be an integer from 1 to 4")
    return int(refine)


def _body_solid(shape, dim, quarter, r, draft, top_body, dp, lo, depth):
    """The body's solid region on the tank's lattice (its lattice measures come from it) and
    the lattice-snapped box (blo, bhi) around it."""
    solid_lo = [-(r + dp), -(r + dp) if dim == 3 else 0.0, -draft - dp]
    solid_hi = [r + dp, r + dp if dim == 3 else 0.0, top_body + dp]
    if quarter:
        solid_lo[0] = 0.0
        if dim == 3:
            solid_lo[1] = 0.0
    # snap the body box to the tank lattice
    def snap(v):
        return [math.floor((v[0] - lo[0]) / dp) * dp + lo[0], v[1] if dim == 2 else math.floor((v[1] - lo[1]) / dp) * dp + lo[1],
                math.floor((v[2] + depth) / dp) * dp - depth]
    blo = snap(solid_lo)
    bhi = [blo[i] + math.ceil((solid_hi[i] - blo[i]) / dp) * dp if not (dim == 2 and i == 1) else 0.0 for i in range(3)]
    body_box = sph.lattice(blo, bhi, dp, dim)
    inside = inside_body(body_box, shape, dim, r, draft, top_body)
    return body_box[inside], blo, bhi


def _tank_walls(lo, hi, dp, dim, layers, quarter):
    """The tank's wall particles and their mDBC ghost nodes."""
    walls = sph.box_walls(lo, hi, dp, dim, layers)
    wall_ghost = sph.box_wall_ghosts(walls, lo, hi, dim)
    if quarter:
        # no walls on the symmetry planes: their images continue the far walls and the floor
        sel = walls[:, 0] > lo[0]
        if dim == 3:
            sel &= walls[:, 1] > 0.0
        walls, wall_ghost = walls[sel], wall_ghost[sel]
    return walls, wall_ghost


def _solver_settings(case, dim, dp, coefh, axi, depth, alpha, boundary, lo, hi, quarter):
    """The forced-heave run's SolverSettings (before the run adds its damping band)."""
    fh, g = case.forced_heave, case.water.gravity
    c0 = fh.coefsound * math.sqrt(g * depth)
    # forced_heave.dissipation_coefsound: alpha, delta and the near-axis floor given at another
    # c0, scaled so that alpha c0 and delta c0 (the [SPH-3] and [SPH-5] terms, about h c0) are
    # those of that c0 (1 by default); studies/axi_same_dissipation.py: Cd stays, in fewer steps
    ds = fh.dissipation_scale
    return sph.SolverSettings(dim=dim, dp=dp, c0=c0, coefh=coefh, rho0=case.water.density, gravity=g,
                              axisymmetric=axi, axi_momentum=fh.axi_momentum, wall_force=fh.wall_force,
                              alpha=(fh.alpha if alpha is None else alpha) * ds,
                              delta=sph.SolverSettings.delta * ds,
                              axis_alpha=fh.axi_axis_alpha * ds if axi else 0.0,
                              boundary=fh.boundary if boundary is None else boundary,
                              lo=tuple(lo), hi=tuple(hi),
                              symmetry=((0.0 if quarter and not axi else None), (0.0 if quarter and dim == 3 else None)))


def setup(case: Case, *, dp=None, d_over_dp=None, dim=3, quarter=True, amplitude=None, period=None,
          alpha=None, boundary=None, coefh=None, body_refine=None, remesh=None, offset=0.0,
          clear_faces=None, draft_rows=6) -> ForcedHeaveSetup:
    """Particles and solver settings of the forced-heave test of `case`.

    dim: 3, 2 (a section per unit length) or "axi" (the body of revolution in the meridian
    plane, SPEC section 5b; quarter must then be True: the half-plane r >= 0 is the whole model).
    body_refine: the body's particles on a lattice of spacing dp / body_refine nested in the
    fluid's (None: the case's forced_heave.body_refine), each of mass rho0 (dp / body_refine)^dim
    (axisymmetric: rho0 2 pi r (dp / body_refine)^2). The shell keeps its thickness (the kernel
    support) and the lattice measures of the body stay those of the fluid's lattice.
    remesh: axisymmetric only, split and merge fluid rings whose area leaves the band of
    remesh.RemeshLimits during the run (None: the case's forced_heave.axi_remesh).
    offset: the body built raised by this much [m] above its draft, the fluid filling the rest
    of the tank (a free decay's start); a whole number of dp keeps the lattice alignment.
    clear_faces: leave out the fluid points within dp/4 outside the body's flat faces
    (clear_of_flat_faces; None: with body_refine > 1 only).
    draft_rows: the fewest particles across the draft (a coarse level, whose body is the fine
    level's, needs 3: refined.setup).
    """
    b, fh = case.body, case.forced_heave
    geometry, axi, dim, remesh = _geometry_kind(case, dim, quarter, remesh)
    dp, a, T = _point(case, dp, d_over_dp, amplitude, period, draft_rows)
    if coefh is None:
        coefh = sph.AXI_COEFH if axi else 1.0
    D, r, draft = b.diameter, b.radius, b.draft
    omega = 2 * math.pi / T
    g, rho0 = case.water.gravity, case.water.density
    depth, lam, half = tank_size(case, omega, dp)
    ldamp = fh.damping_wavelengths * lam
    _check_size(quarter, half, depth, dp, dim)
    top_body = a + max(3 * dp, 0.5 * draft) if b.shape == "cylinder" else r
    wall_top = a + max(4 * dp, 0.2 * depth)
    layers = sph.wall_layers(dp, dim, coefh)
    shell = layers * dp

    # one lattice over the tank; the body occupies its solid region
    lo, hi = _tank_box(half, depth, wall_top, dim, quarter)
    water = sph.lattice((lo[0], lo[1], -depth), (hi[0], hi[1], 0.0), dp, dim)
    solid, blo, bhi = _body_solid(b.shape, dim, quarter, r, draft, top_body, dp, lo, depth)
    refine = _body_refine(fh, body_refine)
    # the fine lattice fills the true shape, which smooths a curved surface's staircase (most of
    # a rough body's loss: docs/validation.md, "Wall roughness"); fluid points on a flat face
    # that would start among its particles are left out (clear_of_flat_faces)
    body_pts, body_ghost = body_shell(solid, blo, bhi, b.shape, dim, r, draft, top_body, dp, shell, refine)
    body_pts = body_pts + np.array([0.0, 0.0, offset])
    lifted = water - np.array([0.0, 0.0, offset])   # the water lattice seen from the raised body
    wet = ~inside_body(lifted, b.shape, dim, r, draft, top_body)
    water, lifted = water[wet], lifted[wet]
    cleared = 0
    if refine > 1 if clear_faces is None else clear_faces:
        clear = clear_of_flat_faces(lifted, b.shape, dim, r, draft, top_body, dp)
        cleared = int(np.sum(~clear))
        water = water[clear]
    walls, wall_ghost = _tank_walls(lo, hi, dp, dim, layers, quarter)
    st = _solver_settings(case, dim, dp, coefh, axi, depth, alpha, boundary, lo, hi, quarter)
    # hydrostatic initial densities measured from the still level z = 0
    ps = sph.assemble([(water, sph.FLUID, -1), (walls, sph.WALL, -1, wall_ghost),
                       (body_pts, sph.MOVING, 0, body_ghost)], dp, dim, rho0, g, st.eos_b, 0.0,
                      axisymmetric=axi)
    if refine > 1:
        ps.mass[ps.kind == sph.MOVING] /= refine ** dim
    factor, vol, vol_exact, area_exact, area_lat = _lattice_measures(b, solid, dp, dim, quarter, axi)
    return ForcedHeaveSetup(dim, dp, quarter, omega, a, lam, half, depth, ldamp, st, ps, factor, vol, vol_exact,
                            area_exact, area_lat,
                            {"fluid": ps.count(sph.FLUID), "wall": ps.count(sph.WALL), "body": ps.count(sph.MOVING),
                             "total": ps.n}, geometry, D, lattice_offsets(b.shape, geometry, r, draft, depth, dp),
                            refine, cleared, remesh)


def tank_size(case: Case, omega, dp):
    """The tank rule of the module docstring: (depth, radiated wavelength, half-width) [m] at
    the forcing frequency omega; the half-width is whole particles (the lattice is symmetric
    about the axis)."""
    b, fh, g = case.body, case.forced_heave, case.water.gravity
    depth = fh.tank_depth or case.water.depth
    if not math.isfinite(depth):
        lam_deep = 2 * math.pi * g / omega ** 2
        depth = max(b.draft + b.diameter, lam_deep / 2)
    lam = 2 * math.pi / float(wavenumber(np.array([omega]), depth, g)[0])
    half = math.ceil((b.radius + fh.tank_wavelengths * lam) / dp) * dp
    return depth, lam, half


def group_velocity(fs: ForcedHeaveSetup):
    """Group velocity of the radiated wave in the tank, c_g = (omega / 2k)(1 + 2kd / sinh 2kd) [m/s]."""
    k = 2 * math.pi / fs.wavelength
    kd = k * fs.depth
    return 0.5 * fs.omega / k * (1.0 + (2.0 * kd / math.sinh(2.0 * kd) if kd < 350 else 0.0))


def return_times(fs: ForcedHeaveSetup, radius):
    """When a wave reflected in the tank is back at the body, in forcing periods from the start:
    {"zone": from where the damping zone starts, "wall": from the tank wall (through the zone
    twice)}, at the group velocity of the radiated wave over the path 2 (r - R) between the
    body's side R and the reflector r."""
    travel = group_velocity(fs) * 2 * math.pi / fs.omega   # metres in one period
    inner = fs.half_width - fs.damping_length
    return {"zone": 2 * (inner - radius) / travel, "wall": 2 * (fs.half_width - radius) / travel}


def lattice_offsets(shape, geometry, radius, draft, depth, dp):
    """Distance of the body's side and flat bottom from midway between lattice lines, in dp.

    The lattice lines sit at x = (i + 1/2) dp from the axis and z = -depth + (j + 1/2) dp. With
    R / dp whole, the side lies midway between the last body column and the first fluid column;
    with R / dp = n + 1/2 the fluid starts on it and the body is half a dp small. Measured on the
    hemisphere (axisymmetric, T = 3.2 s): A33 +20 % and +18 % at D/dp = 25 and 35 (R / dp = 12.5,
    17.5) against +6.8 %, -0.2 %, +3.3 % at 24, 26, 50 (a waterplane smaller by dp / R lowers the
    stiffness, which [FH-2] reads as added mass), and a radiated wave 16 % low against 5-9 %. A
    flat bottom 0.1 dp from a row made cylinder2's axisymmetric run at D/dp = 26 stop (fluid
    inside the body at the axis). One dp cannot align both in general, so nothing is rounded:
    the offsets are reported and the command warns. In 3D a circle on the square lattice
    averages the side's offset over its perimeter, so only the bottom is reported. "surface":
    the fluid column's top, -depth + round(depth / dp) dp, against the still level z = 0 (the
    body's draft is off by that much; depth / dp whole aligns it).
    """
    def off(v):
        f = v - math.floor(v)
        return float(min(f, 1.0 - f))
    out = {}
    if geometry != "3d":
        out["side"] = off(radius / dp)
    if shape == "cylinder":
        out["bottom"] = off((depth - draft) / dp)
    out["surface"] = off(depth / dp)
    return out
