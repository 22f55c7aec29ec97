"""Case files: TOML -> :class:`Case`, every field checked.

Defaults live here and nowhere else. Every error is a :class:`CaseError`
whose message names the file, the key, the value and what is allowed, so the
CLI can print it as one line and exit with status 2.
"""
from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass, fields, asdict
from pathlib import Path
from typing import Any

from .casefields import (AXI_MOMENTUM, MAX_HEIGHT, MAX_PERIOD, MAX_SETTING, MIN_HEIGHT, MIN_PERIOD, WALL_FORCE,
                         CaseError, _Section, read_case_text)
from .errors import InputError, check_name


# ---------------------------------------------------------------------------
# dataclasses (SI units everywhere)

@dataclass(frozen=True)
class Body:
    """Body geometry.

    shape : "cylinder" (vertical, truncated, flat bottom) or "sphere" (centre at still water)
    diameter : m
    draft : m (cylinder); for the sphere it is the radius
    mass : kg (default: displaced mass, the body floats freely)
    drag_coefficient : Morison Cd used by rao/power-sweep when --cd is not given
    """
    shape: str
    diameter: float
    draft: float
    mass: float
    drag_coefficient: float

    @property
    def radius(self) -> float:
        return 0.5 * self.diameter

    @property
    def waterplane_area(self) -> float:
        """A_d = pi D^2 / 4 (SPEC section 1) [m^2]."""
        return math.pi * self.diameter ** 2 / 4.0

    @property
    def volume(self) -> float:
        """Exact displaced volume [m^3]."""
        if self.shape == "cylinder":
            return self.waterplane_area * self.draft
        return 2.0 / 3.0 * math.pi * self.radius ** 3

    @property
    def drag_depth(self) -> float:
        """z_b = draft/2, depth where the incident wave velocity is taken ([FD-4])."""
        return 0.5 * self.draft

    @property
    def axisymmetric(self) -> bool:
        return self.shape in ("cylinder", "sphere")


@dataclass(frozen=True)
class Water:
    """depth : m (math.inf for deep water); density : kg/m^3; gravity : m/s^2."""
    depth: float
    density: float
    gravity: float


@dataclass(frozen=True)
class Bem:
    """BEM settings.

    panel_size : target panel size [m]
    omega_min, omega_max : solved band [rad/s]
    n_omega : number of solved frequencies (uniform in omega)
    lid : lid panels against irregular frequencies
    """
    panel_size: float
    omega_min: float
    omega_max: float
    n_omega: int
    lid: bool


@dataclass(frozen=True)
class Waves:
    """Regular waves: height [m], period [s]; RAO period range [s]; the SPH wave tank's
    numerics: sph_coefh (h = sph_coefh sqrt(2) dp) and sph_alpha (artificial viscosity), chosen
    for low wave damping along the tank (docs/waves.md, "Numerics"); absorption: the paddle's
    active absorption [WV-2] (experimental, default off); the 3D half tank's full width
    tank_width [m] (None: the rule of waves.tank.tank_width) and its smoothing sph_coefh_3d
    (h = sph_coefh_3d sqrt(3) dp)."""
    height: float
    period: float
    rao_period_start: float
    rao_period_stop: float
    rao_n: int
    sph_coefh: float = 2.0
    sph_alpha: float = 0.0
    absorption: bool = False
    tank_width: float | None = None
    sph_coefh_3d: float = 1.2


@dataclass(frozen=True)
class Pto:
    """PTO sweeps: linear damping range [N s/m], Coulomb force range [N]."""
    kind: str
    damping: float
    linear_start: float
    linear_stop: float
    coulomb_start: float
    coulomb_stop: float
    n: int


@dataclass(frozen=True)
class ForcedHeave:
    """Forced-heave test (SPEC section 6).

    amplitude [m], period [s], d_over_dp (D/dp), alpha (artificial viscosity of the viscous
    run), periods simulated (the first is the ramp), analysis_periods (last whole periods
    Fourier-analysed), tank_wavelengths (tank half-width = R + this x radiated wavelength,
    default 2), damping_wavelengths (length of the damping zone at the tank's edge, in
    wavelengths, default 1: a shorter zone reflects enough to move Cd, docs/validation.md 'Tank size'),
    tank_depth [m] (0: the water depth, or max(draft + D, wavelength/2) in deep water),
    coefsound (c0 = coefsound sqrt(g depth)), boundary ("mdbc" or "dbc"), axi_momentum (the
    axisymmetric mode's form of [AX-2]: "ring", the corrected ring form and default;
    "ring_uncorrected", "blend" or "area", see sph.SolverSettings and docs/axisymmetric.md), wall_force (mDBC:
    "normal", the pressure force of a wall on the fluid along the wall's normal, or "pair",
    along the pair lines as DualSPHysics, the default; "normal" is experimental, see
    sph.SolverSettings and docs/validation.md, "Wall roughness"), body_refine (the body's particles on a lattice
    of spacing dp / body_refine, 1 to 4, default 2: a finer body is a smoother wall;
    docs/validation.md, "Wall roughness"), axi_remesh (the axisymmetric mode splits and merges fluid rings whose area
    V/dp^2 leaves [0.6, 1.7], SPEC section 5b; default false; docs/axisymmetric.md),
    axi_axis_alpha (the axisymmetric mode's artificial viscosity floor near the axis: a pair whose
    nearer ring lies within 2h of the axis has at least axi_axis_alpha (1 - r_min / 2h), also in
    the inviscid run; default 0.01, below the viscous run's alpha, so only the inviscid run
    changes; docs/axisymmetric.md), dissipation_coefsound (0, the default: alpha, the
    density diffusion delta and axi_axis_alpha act at the run's c0; a number: they are the values
    at c0 = dissipation_coefsound sqrt(g depth) and are scaled by dissipation_coefsound /
    coefsound, which keeps every term that scales with h c0 while a lower coefsound takes fewer
    steps; docs/axisymmetric.md, studies/axi_same_dissipation.py), dim (the geometry
    `wecpipe forced-heave` runs when neither --dim nor --axisymmetric is given: "3", the default,
    "2" or "axi"; a choice of model, not of physics, so it stays out of the case hash: the run
    keys carry the geometry a run used).
    """
    amplitude: float
    period: float
    d_over_dp: float
    alpha: float
    periods: int
    analysis_periods: int
    tank_wavelengths: float = 2.0
    damping_wavelengths: float = 1.0
    tank_depth: float = 0.0
    coefsound: float = 15.0
    boundary: str = "mdbc"
    axi_momentum: str = "ring"
    wall_force: str = "pair"
    body_refine: int = 2
    axi_remesh: bool = False
    axi_axis_alpha: float = 0.01
    dissipation_coefsound: float = 0.0
    dim: str = "3"

    @property
    def dissipation_scale(self) -> float:
        """Factor on alpha, delta and axi_axis_alpha: dissipation_coefsound / coefsound (1 at 0)."""
        return self.dissipation_coefsound / self.coefsound if self.dissipation_coefsound else 1.0


@dataclass(frozen=True)
class Refinement:
    """[refinement]: forced heave on two resolution levels (docs/refinement.md). The fine level
    (the run's D/dp) fills a box reaching `margin` body diameters beyond the body's surface, the
    coarse level (half the D/dp) the rest of the tank. shift: the passive particles' shifting
    within their level (0.01, the default, keeps the axisymmetric run from opening a void under
    the box; 0 leaves them where the other level's velocity takes them); velocity: how a passive
    particle's velocity is taken from the other level ("shepard", the default, or "mls");
    overlap: a band inside the box's edges where both levels are active, in coarse smoothing
    lengths (0, the default: none; docs/refinement.md, "An overlap band")."""
    margin: float = 1.0
    shift: float = 0.01
    velocity: str = "shepard"
    overlap: float = 0.0


@dataclass(frozen=True)
class TimeDomain:
    """Time-domain settings: steps per wave period, periods simulated, ramp periods, kernel length [s]."""
    steps_per_period: int
    periods: int
    ramp_periods: int
    kernel_duration: float


@dataclass(frozen=True)
class Case:
    name: str
    path: str
    text: str
    body: Body
    water: Water
    bem: Bem
    waves: Waves
    pto: Pto
    forced_heave: ForcedHeave
    time_domain: TimeDomain
    drag: Any = None   # models.drag.DragTable from [drag], or None: Cd is body.drag_coefficient
    refinement: Refinement | None = None   # [refinement], or None: one resolution level

    @property
    def hash(self) -> str:
        """Hash of the physical content (not the file name or comments)."""
        d = {f.name: asdict(getattr(self, f.name)) for f in fields(self)
             if f.name not in ("name", "path", "text", "drag", "refinement")}
        # drag: read by the models only, never cached; refinement: the run keys carry the levels a run used
        del d["forced_heave"]["dim"]   # the geometry to run, not physics: the run keys carry it
        for k in ("tank_width", "sph_coefh_3d"):   # the 3D tank's; its run key carries them
            del d["waves"][k]
        return hashlib.sha256(repr(sorted(d.items())).encode()).hexdigest()[:16]

    @property
    def hydrostatic_stiffness(self) -> float:
        """K33 = rho g A_d (SPEC section 2) [N/m]."""
        return self.water.density * self.water.gravity * self.body.waterplane_area


_SECTIONS = ("body", "water", "bem", "waves", "pto", "forced_heave", "time_domain", "drag", "refinement")


def _water(fname, raw):
    """[water]: depth, density, gravity."""
    s = _Section(fname, "water", raw.get("water"))
    water = Water(
        depth=s.number("depth", math.inf, gt=0, le=1e4, unit="m", allow_inf=True),
        # physical ranges: any liquid (fresh water 1000, sea water 1025, mercury 13,600) and any
        # gravity a body floats in (the Moon 1.6 to a large planet's 30); outside them the
        # solvers overflow (gravity = 1e300 gave an all-NaN BEM)
        density=s.number("density", 1000.0, gt=0, le=1e5, unit="kg/m3"),
        gravity=s.number("gravity", 9.81, ge=0.1, le=100.0, unit="m/s2"),   # a moon's to a giant planet's
    )
    s.finish()
    return water


def _body(fname, raw, water):
    """[body]: shape, size, mass and Cd."""
    if "body" not in raw:
        raise CaseError(f"{fname}: [body] is missing: shape and diameter are required")
    s = _Section(fname, "body", raw.get("body"))
    shape = s.choice("shape", None, ("cylinder", "sphere"))
    diameter = s.number("diameter", ge=1e-3, le=1e3, unit="m", required=True)
    if shape == "cylinder":
        draft = s.number("draft", ge=1e-3, le=1e3, unit="m", required=True)
    else:
        draft = s.number("draft", 0.5 * diameter, ge=1e-3, le=1e3, unit="m")
        if abs(draft - 0.5 * diameter) > 1e-12 * diameter:
            raise s._err("draft", draft, f"a sphere has its centre at still water: draft must equal "
                                         f"diameter/2 = {0.5 * diameter:g} [m]")
    if draft >= water.depth:
        raise s._err("draft", draft, f"must be < water.depth = {water.depth:g} [m]")
    volume = (math.pi * diameter ** 2 / 4 * draft if shape == "cylinder"
              else 2.0 / 3.0 * math.pi * (diameter / 2) ** 3)
    displaced = water.density * volume
    mass = s.number("mass", displaced, gt=0, le=1e12, unit="kg")
    cd = s.number("drag_coefficient", 0.0, ge=0, le=20)
    s.finish()
    body = Body(shape, diameter, draft, mass, cd)
    return body


def _bem(fname, raw, water, body):
    """[bem]: panels and the frequency band."""
    # [bem]: defaults from the body size. The band kR = omega^2 R / g in
    # [0.02, 4] covers heave resonance and the tail of B33 (needed for K(t)).
    r, draft = 0.5 * body.diameter, body.draft
    s = _Section(fname, "bem", raw.get("bem"))
    panel = s.number("panel_size", min(r / 6.0, draft / 4.0), ge=1e-4, unit="m")
    w_min = s.number("omega_min", math.sqrt(0.02 * water.gravity / r), gt=0, le=1e3, unit="rad/s")
    w_max = s.number("omega_max", math.sqrt(4.0 * water.gravity / r), gt=0, le=1e3, unit="rad/s")
    if w_max <= w_min:
        raise s._err("omega_max", w_max, f"must be > bem.omega_min = {w_min:g} [rad/s]")
    n_omega = s.integer("n_omega", 40, ge=2, le=2000)
    lid = s.boolean("lid", True)
    s.finish()
    if panel > draft / 2 or panel > r / 2:
        raise CaseError(f"{fname}: bem.panel_size = {panel!r}: must be <= min(draft, radius)/2 = "
                        f"{min(draft, r) / 2:g} [m] to resolve the body")
    bem = Bem(panel, w_min, w_max, n_omega, lid)
    return bem


def _waves(fname, raw, body, bem):
    """[waves]: the regular wave, the RAO's periods, the SPH tank's numerics."""
    s = _Section(fname, "waves", raw.get("waves"))
    t_lo, t_hi = 2 * math.pi / bem.omega_max, 2 * math.pi / bem.omega_min
    height = s.number("height", 0.1 * body.diameter, ge=MIN_HEIGHT, le=MAX_HEIGHT, unit="m")
    period = s.number("period", math.sqrt(t_lo * t_hi), gt=0, le=MAX_PERIOD, unit="s")
    rs = s.number("rao_period_start", t_lo * 1.0001, gt=0, le=MAX_PERIOD, unit="s")
    re_ = s.number("rao_period_stop", t_hi * 0.9999, gt=0, le=MAX_PERIOD, unit="s")
    if re_ <= rs:
        raise s._err("rao_period_stop", re_, f"must be > waves.rao_period_start = {rs:g} [s]")
    rn = s.integer("rao_n", 60, ge=2, le=100000)
    # h/dp from 1.41 to 3.5 (docs/waves.md, "Numerics": at 1.0 a wave decays 10-20 % a wavelength)
    wave_coefh = s.number("sph_coefh", 2.0, ge=1.0, le=2.5)
    wave_alpha = s.number("sph_alpha", 0.0, ge=0, le=1)
    absorption = s.boolean("absorption", False)
    # the 3D tank: h = coefh sqrt(3) dp, 1.2 gives h/dp 2.08, about 2D's 1.5 (2h holds ~300
    # neighbours, against ~1,400 at 2.0); its full width, the spacing of the row of buoys it models
    coefh_3d = s.number("sph_coefh_3d", 1.2, ge=1.0, le=2.0)
    width = s.number("tank_width", None, gt=0, le=1e4, unit="m")
    s.finish()
    waves = Waves(height, period, rs, re_, rn, wave_coefh, wave_alpha, absorption, width, coefh_3d)
    return waves


def _pto(fname, raw, water, body, waves):
    """[pto]: the PTO and the ranges of the power sweeps."""
    s = _Section(fname, "pto", raw.get("pto"))
    kind = s.choice("kind", "linear", ("linear", "coulomb"))
    damping = s.number("damping", 0.0, ge=0, le=MAX_SETTING, unit="N s/m")
    k33 = water.density * water.gravity * math.pi * body.diameter ** 2 / 4
    b_scale = 2.0 * math.sqrt(k33 * 2 * body.mass)   # critical damping of m + A ~ 2m
    ls = s.number("linear_start", 0.0, ge=0, le=MAX_SETTING, unit="N s/m")
    le_ = s.number("linear_stop", 2.0 * b_scale, gt=0, le=MAX_SETTING, unit="N s/m")
    f_scale = k33 * waves.height / 2
    cs = s.number("coulomb_start", 0.0, ge=0, le=MAX_SETTING, unit="N")
    ce = s.number("coulomb_stop", f_scale, gt=0, le=MAX_SETTING, unit="N")
    n = s.integer("n", 201, ge=2, le=100000)
    s.finish()
    if le_ <= ls:
        raise CaseError(f"{fname}: pto.linear_stop = {le_!r}: must be > pto.linear_start = {ls:g} [N s/m]")
    if ce <= cs:
        raise CaseError(f"{fname}: pto.coulomb_stop = {ce!r}: must be > pto.coulomb_start = {cs:g} [N]")
    pto = Pto(kind, damping, ls, le_, cs, ce, n)
    return pto


def _forced_heave(fname, raw, body, waves):
    """[forced_heave]: the SPH forced-heave test."""
    s = _Section(fname, "forced_heave", raw.get("forced_heave"))
    draft, shape = body.draft, body.shape
    fa = s.number("amplitude", 0.25 * draft, gt=0, unit="m")
    fp = s.number("period", waves.period, ge=MIN_PERIOD, le=MAX_PERIOD, unit="s")
    dodp = s.number("d_over_dp", 20.0, gt=0, le=1e4)
    alpha = s.number("alpha", 0.01, ge=0, le=1)
    fperiods = s.integer("periods", 6, ge=2, le=1000)
    aperiods = s.integer("analysis_periods", 3, ge=1, le=1000)
    # the default tank: a zone of one wavelength reflects a few per cent of the radiated wave and
    # leaves cylinder1's per-period Cd steady; half a wavelength in a tank of R + 1 wavelength
    # moved it from 1.4 to 0.93 by the fifth period (docs/validation.md, 'Tank size')
    tank_wl = s.number("tank_wavelengths", ForcedHeave.tank_wavelengths, gt=0, le=20)
    damp_wl = s.number("damping_wavelengths", ForcedHeave.damping_wavelengths, gt=0, le=20)
    tank_depth = s.number("tank_depth", 0.0, ge=0, le=1e4, unit="m")
    coefsound = s.number("coefsound", 15.0, ge=5, le=100)
    fh_boundary = s.choice("boundary", "mdbc", ("mdbc", "dbc"))
    axi_momentum = s.choice("axi_momentum", ForcedHeave.axi_momentum, tuple(AXI_MOMENTUM))
    wall_force = s.choice("wall_force", ForcedHeave.wall_force, tuple(WALL_FORCE))
    body_refine = s.integer("body_refine", ForcedHeave.body_refine, ge=1, le=4)
    axi_remesh = s.boolean("axi_remesh", ForcedHeave.axi_remesh)
    axi_axis_alpha = s.number("axi_axis_alpha", ForcedHeave.axi_axis_alpha, ge=0, le=1)
    diss_cs = s.number("dissipation_coefsound", 0.0, ge=0, le=100)
    if type(s.table.get("dim")) is int and s.table["dim"] in (2, 3):
        s.table = {**s.table, "dim": str(s.table["dim"])}   # dim = 3 reads as dim = "3"
    fh_dim = s.choice("dim", ForcedHeave.dim, ("3", "2", "axi"))
    s.finish()
    if 0 < diss_cs < 5:
        raise CaseError(f"{fname}: forced_heave.dissipation_coefsound = {diss_cs!r}: must be 0 (alpha and delta "
                        "at the run's own c0) or in [5, 100], like coefsound")
    if damp_wl >= tank_wl:
        raise CaseError(f"{fname}: forced_heave.damping_wavelengths = {damp_wl:g}: must be < "
                        f"forced_heave.tank_wavelengths = {tank_wl:g} (the zone lies inside the tank)")
    if tank_depth and tank_depth <= draft:
        raise CaseError(f"{fname}: forced_heave.tank_depth = {tank_depth:g}: must be > body.draft = {draft:g} [m]")
    if aperiods >= fperiods:
        raise CaseError(f"{fname}: forced_heave.analysis_periods = {aperiods}: must be < "
                        f"forced_heave.periods = {fperiods} (the first period is the ramp)")
    if shape == "cylinder" and fa >= draft:
        raise CaseError(f"{fname}: forced_heave.amplitude = {fa!r}: must be < body.draft = {draft:g} [m] "
                        "(the cylinder would leave the water)")
    forced = ForcedHeave(fa, fp, dodp, alpha, fperiods, aperiods, tank_wl, damp_wl, tank_depth, coefsound, fh_boundary,
                         axi_momentum, wall_force, body_refine, axi_remesh, axi_axis_alpha, diss_cs, fh_dim)
    return forced


def _refinement(fname, raw):
    """[refinement]: two resolution levels in the forced-heave runs (None without the table)."""
    if "refinement" not in raw:
        return None
    s = _Section(fname, "refinement", raw["refinement"])
    margin = s.number("margin", Refinement.margin, gt=0, le=20, unit="body diameters")
    shift = s.number("shift", Refinement.shift, ge=0, le=0.1)
    velocity = s.choice("velocity", Refinement.velocity, ("shepard", "mls"))
    overlap = s.number("overlap", Refinement.overlap, ge=0, le=10, unit="coarse smoothing lengths")
    s.finish()
    return Refinement(margin, shift, velocity, overlap)


def _time_domain(fname, raw, water, body):
    """[time_domain]: the Cummins model's steps and periods."""
    s = _Section(fname, "time_domain", raw.get("time_domain"))
    spp = s.integer("steps_per_period", 200, ge=20, le=100000)
    tper = s.integer("periods", 40, ge=3, le=100000)
    rper = s.integer("ramp_periods", 5, ge=0, le=100000)
    kdur = s.number("kernel_duration", 0.0, ge=0, le=1e5, unit="s")
    s.finish()
    if rper + 2 >= tper:
        raise CaseError(f"{fname}: time_domain.periods = {tper}: must exceed time_domain.ramp_periods + 2 = {rper + 2}")
    if kdur == 0.0:
        kdur = 40.0 * math.sqrt(0.5 * body.diameter / water.gravity)   # ~ 13 natural periods of radiation decay
    td = TimeDomain(spp, tper, rper, kdur)
    return td


def parse_case(text: str, fname: str = "<case>", base_dir=None) -> Case:
    """Parse and validate case text.

    Parameters
    ----------
    text : str
        TOML text.
    fname : str
        Name used in error messages.
    base_dir : path, optional
        Folder that a relative drag.file is read from (the case file's; default: the current one).
    """
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{fname}: not valid TOML: {exc}") from None
    for key in raw:
        if key not in _SECTIONS and key != "name":
            raise CaseError(f"{fname}: {key} = {raw[key]!r}: unknown key (allowed: name, "
                            + ", ".join(f"[{s}]" for s in _SECTIONS) + ")")
    name = raw.get("name", Path(fname).stem)
    try:
        check_name(name, f"{fname}: name")
    except InputError as exc:
        raise CaseError(str(exc)) from None

    water = _water(fname, raw)
    body = _body(fname, raw, water)
    bem = _bem(fname, raw, water, body)
    waves = _waves(fname, raw, body, bem)
    pto = _pto(fname, raw, water, body, waves)
    forced = _forced_heave(fname, raw, body, waves)
    td = _time_domain(fname, raw, water, body)
    refinement = _refinement(fname, raw)
    drag = None
    if "drag" in raw:   # SPEC [DC-2]
        from .models.drag import parse_table
        try:
            drag = parse_table(raw["drag"], fname, base_dir)
        except InputError as exc:
            raise CaseError(str(exc)) from None

    return Case(name=name, path=fname, text=text, body=body, water=water, bem=bem,
                waves=waves, pto=pto, forced_heave=forced, time_domain=td, drag=drag,
                refinement=refinement)


def load_case(path: str | Path) -> Case:
    """Load a case file. Raises :class:`CaseError` (never another exception) on bad input."""
    p = Path(path)
    return parse_case(read_case_text(p), p.name, p.parent)
