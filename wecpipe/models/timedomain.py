"""Time-domain heave model (Cummins), SPEC section 4.

    (m + A_inf) z'' + int_0^t K(t - s) z'(s) ds + K33 z = F_e(t) + F_v(t) + F_pto(t)

K(t) and A_inf come from the BEM coefficients here (numpy); the integration,
the Morison drag on the relative velocity and the PTO (linear, or Coulomb with
true stick-slip) run in C++ (`_core.cummins_run`), with the same PTO code as
the SPH floating body.

References
----------
Cummins, W. E. (1962). The impulse response function and ship motions. DTMB report 1661.
Ogilvie, T. F. (1964). Recent progress toward the understanding and prediction of ship motions.
"""
from __future__ import annotations

import contextlib
import contextvars
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from . import freqdomain as fd
from ..casefields import CaseError
from ..cases import Case
from ..bem.hydro import HydroCoefficients


@dataclass(frozen=True)
class RadiationKernel:
    """K(t_j) at t_j = j dt [kg/s^2] and the infinite-frequency added mass A_inf [kg]."""
    dt: float
    values: np.ndarray
    added_mass_inf: float

    @property
    def time(self):
        return np.arange(len(self.values)) * self.dt


def _fine_damping(coeffs: HydroCoefficients, n_fine: int = 4000):
    """B33 on a fine uniform grid over [0, omega_max]: cubic spline inside the
    solved band, linear to B(0) = 0 below it (B33 -> 0 as omega -> 0), zero
    above omega_max (the band must reach where B33 has decayed)."""
    w_max = coeffs.omega[-1]
    w = np.linspace(0.0, w_max, n_fine)
    inside = w >= coeffs.omega[0]
    b = np.zeros_like(w)
    b[inside] = coeffs.at(w[inside])[1]
    b[~inside] = coeffs.radiation_damping[0] * w[~inside] / coeffs.omega[0]
    return w, b


def radiation_kernel(coeffs: HydroCoefficients, dt: float, duration: float) -> RadiationKernel:
    """K(t) = (2/pi) int_0^inf B33(omega) cos(omega t) d omega, and
    A_inf = A33(omega) + (1/omega) int_0^inf K(t) sin(omega t) dt averaged over the band (SPEC section 4).

    Parameters
    ----------
    dt : float
        Kernel sampling step = integration step [s].
    duration : float
        Memory length [s]; K is truncated beyond it.
    """
    w, b = _fine_damping(coeffs)
    n = max(2, int(np.ceil(duration / dt)) + 1)
    t = np.arange(n) * dt
    k = np.empty(n)
    for s in range(0, n, 512):   # chunks keep the cos table small
        tt = t[s:s + 512]
        k[s:s + 512] = 2.0 / np.pi * np.trapezoid(b[None, :] * np.cos(np.outer(tt, w)), w, axis=1)
    a_inf = np.mean(coeffs.added_mass + sine_transform(k, dt, coeffs.omega) / coeffs.omega)
    return RadiationKernel(dt, k, float(a_inf))


def sine_transform(k, dt, omega):
    """int_0^T K(t) sin(omega t) dt (trapezoid)."""
    t = np.arange(len(k)) * dt
    return np.trapezoid(k[None, :] * np.sin(np.outer(omega, t)), t, axis=1)


def cosine_transform(k, dt, omega):
    """int_0^T K(t) cos(omega t) dt (trapezoid): gives B33 back."""
    t = np.arange(len(k)) * dt
    return np.trapezoid(k[None, :] * np.cos(np.outer(omega, t)), t, axis=1)


def ramp(t, duration):
    """Half-cosine ramp from 0 to 1 over [0, duration]."""
    if duration <= 0:
        return np.ones_like(t)
    r = np.clip(t / duration, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(np.pi * r))


@dataclass(frozen=True)
class TimeSeries:
    """Time-domain run: time [s], heave z [m], velocity [m/s], forces [N] (excitation,
    radiation memory, drag, PTO), wave elevation at the axis [m]."""
    time: np.ndarray
    heave: np.ndarray
    velocity: np.ndarray
    excitation: np.ndarray
    radiation: np.ndarray
    drag: np.ndarray
    pto_force: np.ndarray
    elevation: np.ndarray
    period: float
    added_mass_inf: float
    wave_velocity: np.ndarray = None   # incident vertical velocity at the drag depth [m/s]

    @property
    def power(self):
        """Instantaneous absorbed power -F_pto v [W]."""
        return -self.pto_force * self.velocity

    def last_periods(self, n):
        """Index slice of the last n whole wave periods."""
        dt = self.time[1] - self.time[0]
        m = int(round(self.period / dt))
        end = len(self.time) - 1
        return slice(end - n * m, end)


def simulate(case: Case, coeffs: HydroCoefficients, omega, height, cd, *, pto="linear", setting=0.0,
             kernel: RadiationKernel | None = None, periods=None, steps_per_period=None, ramp_periods=None,
             z0=0.0, v0=0.0) -> TimeSeries:
    """Regular-wave time-domain run of the case body.

    Parameters
    ----------
    omega : float
        Wave angular frequency [rad/s].
    height : float
        Wave height H [m] (0 for a free decay test from z0).
    cd : float
        Drag coefficient.
    pto : {"linear", "coulomb"}
    setting : float
        PTO damping [N s/m] (linear) or Coulomb force [N].
    """
    from .. import _core
    tdc = case.time_domain
    periods = periods or tdc.periods
    spp = steps_per_period or tdc.steps_per_period
    rp = tdc.ramp_periods if ramp_periods is None else ramp_periods
    period = 2 * np.pi / omega
    dt = period / spp
    if kernel is None or abs(kernel.dt - dt) > 1e-15 * dt:
        kernel = radiation_kernel(coeffs, dt, tdc.kernel_duration)
    n = periods * spp + 1
    t = np.arange(n) * dt
    r = ramp(t, rp * period)
    if height > 0:
        _, _, fe = coeffs.at(omega)
        fe_hat = fe * 0.5 * height
        v0_hat = fd.wave_vertical_velocity(omega, height, case.water.depth, case.body.drag_depth, case.water.gravity)
    else:
        fe_hat = 0j
        v0_hat = 0j
    e = np.exp(1j * omega * t)
    f_exc = r * np.real(fe_hat * e)
    v_wave = r * np.real(v0_hat * e)
    p = _core.PtoParams()
    if pto == "linear":
        p.damping = float(setting)
    else:
        p.friction = float(setting)
    drag = 0.5 * case.water.density * case.body.waterplane_area * cd
    out = _core.cummins_run(case.body.mass + kernel.added_mass_inf, coeffs.hydrostatic_stiffness, dt, drag, p,
                            float(z0), float(v0), f_exc, v_wave, kernel.values)
    return TimeSeries(t, out["z"], out["v"], f_exc, out["f_rad"], out["f_drag"], out["f_pto"],
                      r * np.real(0.5 * height * e), period, kernel.added_mass_inf, v_wave)


def first_harmonic(ts: TimeSeries, x, n_periods):
    """Complex amplitude X of x(t) ~ Re(X exp(i omega t)) over the last n whole periods."""
    sl = ts.last_periods(n_periods)
    t = ts.time[sl]
    w = 2 * np.pi / ts.period
    y = x[sl] * np.exp(-1j * w * t)
    return 2.0 / (t[-1] - t[0]) * np.trapezoid(y, t) if len(t) > 1 else 0j


def analysis_periods(case: Case):
    tdc = case.time_domain
    return max(1, min(10, (tdc.periods - tdc.ramp_periods) // 3))


# the series of the runs a command holds at once (9 arrays of float64 a step, and the wave inputs):
# beyond MAX_SERIES_BYTES the command is refused before anything is allocated
SERIES_BYTES_PER_STEP = 11 * 8
MAX_SERIES_BYTES = 4e9


def check_budget(case, n_runs, periods=None):
    """Refuse n_runs time-domain runs (of `periods`, default time_domain.periods) whose series
    would not fit in MAX_SERIES_BYTES, with a one-line CaseError naming the fields."""
    steps = (case.time_domain.periods if periods is None else int(periods)) * case.time_domain.steps_per_period
    need = float(n_runs) * steps * SERIES_BYTES_PER_STEP
    if need > MAX_SERIES_BYTES:
        raise CaseError(f"{n_runs} time-domain run{'s' if n_runs != 1 else ''} of {steps} steps (periods x "
                        f"time_domain.steps_per_period) would hold about {need / 1e9:.3g} GB of series, more than "
                        f"{MAX_SERIES_BYTES / 1e9:g} GB: ask for fewer points or periods")


# map_fn(fn, items) -> [fn(*item)] that steady_runs hands its runs to (rao and power-sweep
# --workers: Dask workers, wecpipe.runs.mapper); None: threads in this process
_MAP = contextvars.ContextVar("wecpipe_td_map", default=None)


@contextlib.contextmanager
def runs_mapped_by(map_fn):
    """Within this block steady_runs computes its runs through map_fn (None: in this process)."""
    token = _MAP.set(map_fn)
    try:
        yield
    finally:
        _MAP.reset(token)


def _steady_point(case, coeffs, omega, height, cd, pto, setting, kernel):
    return simulate(case, coeffs, omega, height, cd, pto=pto, setting=setting, kernel=kernel)


def steady_runs(case, coeffs, omega, height, cd, pto, settings):
    """Run one simulation per (omega, setting) pair: on the cores of this machine (the C++
    releases the GIL), or through the map of runs_mapped_by; cd is one drag coefficient or one
    per point."""
    check_budget(case, int(np.size(settings)))
    omega = np.broadcast_to(np.asarray(omega, float), np.shape(settings))
    settings = np.asarray(settings, float)
    cd = np.broadcast_to(np.asarray(cd, float), settings.shape)
    kernels = {}
    for w in np.unique(omega):
        kernels[w] = radiation_kernel(coeffs, 2 * np.pi / w / case.time_domain.steps_per_period,
                                      case.time_domain.kernel_duration)
    items = [(case, coeffs, float(omega.flat[i]), height, float(cd.flat[i]), pto, float(settings.flat[i]),
              kernels[omega.flat[i]]) for i in range(settings.size)]
    map_fn = _MAP.get()
    if map_fn is not None:
        return map_fn(_steady_point, items)

    def one(i):
        return _steady_point(*items[i])
    with ThreadPoolExecutor(max_workers=min(os.cpu_count() or 1, 8)) as ex:
        return list(ex.map(one, range(settings.size)))


def relative_kc(case, ts: TimeSeries, n_periods):
    """KC = 2 pi |V'| / (omega D) of the first harmonic V' of the relative velocity v - v_wave over
    the last n periods: the KC at which a Cd(KC) table is read ([DC-2], as the frequency domain)."""
    vr = first_harmonic(ts, ts.velocity - ts.wave_velocity, n_periods)
    return 2 * np.pi * abs(vr) / ((2 * np.pi / ts.period) * case.body.diameter)


TABLE_TOL = 1e-3       # Cd change between iterations at which a table run counts as self-consistent
TABLE_ITERATIONS = 8


def table_runs(case, coeffs, omega, height, table, pto, settings, cd_start):
    """Steady runs with Cd from a Cd(KC) table at the KC of each run's own steady relative motion.

    Cd is fixed within a run (the Morison force of SPEC section 4 with a constant Cd) and
    updated between runs: start from cd_start (the frequency domain's table Cd), run, read Cd at
    the run's KC, repeat until no point's Cd moves by more than TABLE_TOL relative. Returns
    (runs, cd per point, kc per point, iterations, converged)."""
    n = analysis_periods(case)
    cd = np.asarray(cd_start, float) * np.ones(np.shape(settings))
    period = 2 * np.pi / np.broadcast_to(np.asarray(omega, float), np.shape(settings))
    for it in range(1, TABLE_ITERATIONS + 1):
        runs = steady_runs(case, coeffs, omega, height, cd, pto, settings)
        kc = np.array([relative_kc(case, ts, n) for ts in runs]).reshape(np.shape(settings))
        cd_new = table.cd_at(kc, period)
        if np.all(np.abs(cd_new - cd) <= TABLE_TOL * np.maximum(np.abs(cd_new), 1e-12)):
            return runs, cd, kc, it, True
        cd = cd_new
    return runs, cd, kc, TABLE_ITERATIONS, False


def steady_amplitudes(case, coeffs, omega, height, cd, *, pto, setting, runs=None):
    """First-harmonic complex heave amplitude in steady state, per point."""
    n = analysis_periods(case)
    runs = runs if runs is not None else steady_runs(case, coeffs, omega, height, cd, pto, setting)
    return np.array([first_harmonic(ts, ts.heave, n) for ts in runs])


def steady_power(case, coeffs, omega, height, cd, *, pto, settings, runs=None):
    """Mean absorbed power, first-harmonic heave amplitude and the fraction of
    time the body is held at rest (Coulomb latching), over the last steady periods."""
    n = analysis_periods(case)
    runs = runs if runs is not None else steady_runs(case, coeffs, omega, height, cd, pto, settings)
    power, amp, stuck, latched = [], [], [], []
    for ts in runs:
        sl = ts.last_periods(n)
        power.append(float(np.mean(ts.power[sl])))
        amp.append(abs(first_harmonic(ts, ts.heave, n)))
        frac = float(np.mean(ts.velocity[sl] == 0.0))
        latched.append(frac)
        stuck.append(frac > 0.999)
    return {"power": np.array(power), "amplitude": np.array(amp), "stuck": np.array(stuck),
            "latched_fraction": np.array(latched), "kc": np.array([relative_kc(case, ts, n) for ts in runs])}
