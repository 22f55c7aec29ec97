"""Free heave decay of a floating body in SPH (SPEC section 5, "Bodies"): the body is built
raised by an offset in water at rest, held while the start-up pressure waves settle, then
released; its heave decays, damped by radiation, viscous drag and the PTO.

The tank is the forced-heave tank (forced_heave.geometry: damping zones over the outer band,
the symmetry planes, the axisymmetric meridian plane) sized for the estimated natural period.
The decay is analysed as in a tank test: the damped period from the extrema, the linear and
quadratic damping from the decrement per half cycle, and a Cd from the quadratic part.
"""
from __future__ import annotations

import dataclasses
import math
import time as _time
from dataclasses import dataclass

import numpy as np

from .. import sph
from ..cases import Case, CaseError
from ..forced_heave import geometry
from ..io import runstate
from . import body as fbody


@dataclass(frozen=True)
class DecaySetup:
    fs: geometry.ForcedHeaveSetup   # tank, particles and settings (fs.amplitude: the offset's size)
    offset: float                   # initial heave from equilibrium [m] (a whole number of dp)
    mass: float                     # the full body's mass [kg] (2D: per metre)
    stiffness: float                # hydrostatic K33 [N/m] (2D: per metre)
    period_estimate: float          # natural period the tank is sized for [s]
    hold: float                     # the body is held at its offset until this time [s]
    pto: fbody.PtoSpec


def estimate_period(case: Case, dim):
    """2 pi sqrt((m + A33) / K33) with A33 ~ (4/3) rho R^3, the heaving disk's half added mass
    in the free surface (3D), or rho pi R^2 / 2 per metre (2D section): only to size the tank."""
    b, rho = case.body, case.water.density
    if dim == 2:
        m = b.mass / b.volume * (b.diameter * b.draft)
        return 2 * math.pi * math.sqrt((m + 0.5 * rho * math.pi * b.radius ** 2) / (rho * case.water.gravity * b.diameter))
    return 2 * math.pi * math.sqrt((b.mass + 4.0 / 3.0 * rho * b.radius ** 3) / case.hydrostatic_stiffness)


def setup(case: Case, *, dim="axi", offset=None, d_over_dp=None, dp=None, pto=fbody.PtoSpec(), mass=None,
          hold=None) -> DecaySetup:
    """The decay of `case` from `offset` [m] above equilibrium (default a quarter of the draft;
    negative: pushed down), rounded to whole dp so that the lattice keeps its alignment with
    the body's faces. mass: the full body's [kg] (default the case's, body.mass)."""
    b = case.body
    if b.shape != "cylinder" and dim == "axi" and not b.axisymmetric:
        raise CaseError(f"body.shape = {b.shape!r}: the axisymmetric decay needs a body of revolution")
    label = dim if dim == "axi" else int(dim)
    if dp is None:
        dp = b.diameter / (case.forced_heave.d_over_dp if d_over_dp is None else d_over_dp)
    if not (isinstance(dp, float) or isinstance(dp, int)) or not math.isfinite(dp) or not dp > 0:
        raise CaseError(f"dp = {dp!r}: must be a finite number > 0 [m]")
    z0 = 0.25 * b.draft if offset is None else float(offset)
    if not math.isfinite(z0):
        raise CaseError(f"offset = {z0!r}: must be a finite number [m]")
    z0 = round(z0 / dp) * dp
    limit = b.draft if b.shape == "cylinder" else b.radius
    if abs(z0) >= 0.5 * limit:
        raise CaseError(f"offset = {z0:g} m (rounded to whole dp = {dp:g} m): must be within half the "
                        f"{'draft' if b.shape == 'cylinder' else 'radius'} ({0.5 * limit:g} m)")
    period = estimate_period(case, 2 if label == 2 else 3)
    # the tank's depth in whole dp puts the still level at z = 0, so the body floats at its draft
    # (the lattice's top row would otherwise be off by up to dp/2: 3.6 % of cylinder2's draft at
    # D/dp = 10); fluid points within dp/4 of a flat face are left out (geometry.setup)
    depth = case.forced_heave.tank_depth or case.water.depth
    if math.isfinite(depth):
        depth = max(round(depth / dp), 1) * dp
        case = dataclasses.replace(case, forced_heave=dataclasses.replace(case.forced_heave, tank_depth=depth))
    # the body's top clears the water over the whole decay: the forced-heave set-up's amplitude
    amp = max(abs(z0), dp)
    fs = geometry.setup(case, dp=dp, dim=label, amplitude=amp, period=period, offset=z0, body_refine=1,
                        clear_faces=True)
    if fs.geometry == "2d":
        k33 = case.water.density * case.water.gravity * b.diameter
        m_full = b.mass / b.volume * fs.body_volume_exact if mass is None else mass
    else:
        k33 = case.hydrostatic_stiffness
        m_full = b.mass if mass is None else mass
    if not (math.isfinite(m_full) and m_full > 0):
        raise CaseError(f"mass = {m_full!r}: must be a finite number > 0 [kg]")
    held = 0.25 * period if hold is None else float(hold)
    if not (math.isfinite(held) and held >= 0):
        raise CaseError(f"hold = {held!r}: must be a finite number >= 0 [s]")
    return DecaySetup(fs, z0, float(m_full), k33, period, held, pto)


def settings(ds: DecaySetup):
    """The solver settings of the decay: the tank's damping band at rate 3 omega of the estimated
    period (as the forced-heave run) and, in (r, z), the start-up relaxation while held."""
    fs = ds.fs
    inner = fs.half_width - fs.damping_length
    omega = 2 * math.pi / ds.period_estimate
    relax = (ds.hold, 12.0 / ds.period_estimate) if fs.axisymmetric and ds.hold > 0 else ()
    return sph.SolverSettings(**{**fs.settings.__dict__, "damping_box": (0.0, 0.0, inner, inner, fs.damping_length),
                                 "damping_rate": 3.0 * omega, "relax": relax})


@dataclass
class DecayRun:
    series: dict
    wall_time: float
    steps: int
    interrupted: bool


def run(ds: DecaySetup, t_end, *, progress=None, resume=None, checkpoint=None, checkpoint_every=600.0) -> DecayRun:
    """Run the decay to t_end [s]. checkpoint(state) about every checkpoint_every seconds of wall
    time and on Ctrl-C; run(..., resume=state) continues from such a state."""
    sim = sph.make_simulation(settings(ds), ds.fs.particles)
    fbody.attach(sim, mass=ds.mass, scale=ds.fs.symmetry_factor, origin=ds.offset, release=ds.hold, pto=ds.pto)
    before, wall0 = None, 0.0
    if resume is not None:
        sim.restore(*(np.asarray(resume[k], dtype=float) for k in runstate.PARTICLE_FIELDS), float(resume["time"]),
                    int(resume["steps"]))
        fbody.restore(sim, resume["body"])
        before, wall0 = resume["series"], float(resume["wall_time"])
    t0 = _time.perf_counter()

    def state(s):
        return {**runstate.particle_state(s), "wall_time": wall0 + _time.perf_counter() - t0,
                "body": fbody.state(s), "series": fbody.series(s, before)}
    stats = sph.run_saving(sim, t_end, state, progress=progress, checkpoint=checkpoint,
                                checkpoint_every=checkpoint_every)
    return DecayRun(fbody.series(sim, before), wall0 + _time.perf_counter() - t0, sim.steps, stats.interrupted)


@dataclass(frozen=True)
class DecayFit:
    """[DC-1] fitted to a decay."""
    damped_period: float      # mean of the peak-to-peak times [s]
    natural_period: float     # undamped, T_d sqrt(1 - zeta^2) [s]
    zeta: float               # damping ratio from the mean half-cycle decrement
    equilibrium: float        # heave the decay settles about [m]
    extrema: np.ndarray       # (time, heave) of the turning points used
    intercept: float          # delta_n = intercept + slope abar_n (per half cycle)
    slope: float              # [1/m]
    residual: float           # rms of the fit's residual in delta_n
    b_linear: float           # B of [DC-1] [N s/m]
    drag_coefficient: float   # Cd of [DC-1]
    kc_range: tuple           # 2 pi abar / D over the half cycles fitted


def extrema(t, z, w, min_gap):
    """Turning points (time, heave) of a decay: where the velocity w changes sign (linear in
    between, so the heave gains w_i (t* - t_i) / 2). Crossings closer than min_gap [s] to the
    last kept one are the noise of a turn: both go (the next crossing is the turn again)."""
    s = np.sign(w)
    nz = np.flatnonzero(s != 0)
    out = []
    for i, j in zip(nz[:-1], nz[1:]):
        if s[i] == s[j]:
            continue
        tc = t[i] + (t[j] - t[i]) * w[i] / (w[i] - w[j])
        zc = z[i] + 0.5 * w[i] * (tc - t[i])
        if out and tc - out[-1][0] < min_gap:
            out.pop()   # a turn and its echo cancel; the next crossing is the turn again
            continue
        out.append((tc, zc))
    return np.asarray(out, float).reshape(-1, 2)


def fit_decay(t, z, w, *, t_from, period_estimate, stiffness, rho, area, diameter, min_amplitude=0.0):
    """[DC-1]: the turning points after t_from (the release is the first), the equilibrium from
    their midpoints, delta_n = ln(a_n / a_n+1) per half cycle (from the second on, given four)
    fitted by a straight line in the mean amplitude abar_n: B = 2 M omega_d intercept / pi, Cd = 3 M slope / (2 rho A_d), with
    M = m + A33 = K33 / omega_n^2 from the measured period."""
    sel = t >= t_from
    start = np.array([[t[sel][0], z[sel][0]]])   # the body starts at rest
    ex = np.vstack([start, extrema(t[sel], z[sel], w[sel], 0.25 * period_estimate)])
    if len(ex) < 4:
        raise ValueError(f"the decay has {len(ex)} turning points after release; at least 4 are needed "
                         "(run more periods)")
    mids = 0.5 * (ex[:-1, 1] + ex[1:, 1])
    eq = float(np.median(0.5 * (mids[:-1] + mids[1:])))   # the decay's drift cancels in pairs
    amp = np.abs(ex[:, 1] - eq)
    low = np.flatnonzero(amp <= min_amplitude)
    n = int(low[0]) if len(low) else len(amp)   # the first turn lost in the noise ends the record
    ex, amp = ex[:n], amp[:n]
    if n < 4:
        raise ValueError(f"only {n} turning points stand above the noise ({min_amplitude:.3g} m); "
                         "start from a larger offset")
    te = ex[:, 0]
    td = float(np.mean(te[2:] - te[:-2]))
    delta = np.log(amp[:-1] / amp[1:])
    abar = 0.5 * (amp[:-1] + amp[1:])
    if len(delta) >= 4:
        # the first half cycle leaves out: the radiated wave (the memory of the radiation force)
        # builds up over it, so its decrement is low
        delta, abar = delta[1:], abar[1:]
    zeta_d = float(np.mean(delta)) * 2.0   # per full cycle
    zeta = zeta_d / math.sqrt(4 * math.pi ** 2 + zeta_d ** 2)
    tn = td * math.sqrt(1 - zeta ** 2)
    wd, wn = 2 * math.pi / td, 2 * math.pi / tn
    M = stiffness / wn ** 2
    if len(delta) >= 3 and np.ptp(abar) > 0:
        (slope, icpt), res, *_ = np.polyfit(abar, delta, 1, full=True)
        rms = math.sqrt(float(res[0]) / len(delta)) if len(res) else 0.0
    else:
        slope, icpt, rms = 0.0, float(np.mean(delta)), float(np.std(delta))
    return DecayFit(td, tn, zeta, eq, ex, float(icpt), float(slope), rms, float(2 * M * wd * icpt / math.pi),
                    float(3 * M * slope / (2 * rho * area)),
                    (float(2 * math.pi * abar.min() / diameter), float(2 * math.pi * abar.max() / diameter)))
