"""Fourier analysis of forced-heave force records (SPEC section 6).

z(t) = a sin(omega t), v = a omega cos(omega t). Over whole periods:
[FH-1] b1 = (2/T) int F sin(omega t) dt,  a1 = (2/T) int F cos(omega t) dt
[FH-2] A33 = (b1 + rho g A_d a) / (omega^2 a)
[FH-3] B33 = -a1 / (omega a)
[FH-4] Cd  = -(a1 + B33 omega a) / ((4/(3 pi)) rho A_d omega^2 a^2)

F is the vertical fluid force *without* the still-water buoyancy (rho g V), i.e.
F = F_fluid - rho g V, so that its first harmonic is
F ~ -(K33 a + ... ) sin: b1 = -K33 a + omega^2 a A33 and a1 = -omega a (B33 + drag).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError


@dataclass(frozen=True)
class HarmonicFit:
    """First-harmonic coefficients per analysed period and their mean.

    b1, a1 : sine and cosine coefficients [N] ([FH-1]), per period
    periods : index of each analysed period (0 = first period of the record)
    """
    b1: np.ndarray
    a1: np.ndarray
    periods: np.ndarray


def _period_integral(t, y, t0, t1):
    """Trapezoidal integral of samples y(t) over [t0, t1], interpolating at the ends."""
    sel = (t > t0) & (t < t1)
    tt = np.concatenate([[t0], t[sel], [t1]])
    yy = np.concatenate([[np.interp(t0, t, y)], y[sel], [np.interp(t1, t, y)]])
    return np.trapezoid(yy, tt)


def fit_harmonics(time, force, omega, n_periods=3, *, trim=True) -> HarmonicFit:
    """[FH-1] over each of the last `n_periods` whole periods of the record.

    Parameters
    ----------
    time, force : array_like
        Samples (time increasing, not necessarily uniform) [s], [N].
    omega : float
        Forcing frequency [rad/s].
    n_periods : int
        Whole periods analysed, counted back from the last whole period in the record.
    trim : bool
        True: the record's end beyond the last whole period is dropped. False: a record
        that does not end on a whole period is an error.
    """
    t = np.asarray(time, float)
    f = np.asarray(force, float)
    if t.ndim != 1 or t.shape != f.shape or len(t) < 4:
        raise InputError("fit_harmonics: time and force must be 1-D arrays of the same length (>= 4)")
    if np.any(np.diff(t) <= 0):
        raise InputError("fit_harmonics: time must increase")
    period = 2 * np.pi / omega
    # SPH force samples sit at mid-steps, so a record may stop half a step short of a
    # period's end: a gap under 1 % of a period is bridged by the end value
    tol = 0.01 * period
    n_whole = int(np.floor((t[-1] + tol) / period))
    end = n_whole * period
    if not trim and abs(t[-1] - end) > tol:
        raise InputError(f"fit_harmonics: the record ends at t = {t[-1]:.6g} s, not on a whole period "
                         f"(T = {period:.6g} s); pass trim=True to drop the incomplete period")
    first = n_whole - n_periods
    if first < 0 or first * period < t[0] - tol:
        raise InputError(f"fit_harmonics: the record ({t[0]:.4g} to {t[-1]:.4g} s) holds fewer than "
                         f"{n_periods} whole periods of T = {period:.4g} s")
    b1, a1 = [], []
    for k in range(first, n_whole):
        t0, t1 = k * period, (k + 1) * period
        b1.append(2 / period * _period_integral(t, f * np.sin(omega * t), t0, t1))
        a1.append(2 / period * _period_integral(t, f * np.cos(omega * t), t0, t1))
    return HarmonicFit(np.array(b1), np.array(a1), np.arange(first, n_whole))


@dataclass(frozen=True)
class ForcedHeaveCoefficients:
    """Coefficients from a forced-heave record (mean over periods) and their per-period spread
    (half the range). added_mass [kg], radiation_damping [N s/m], drag_coefficient [-]."""
    added_mass: float
    radiation_damping: float
    drag_coefficient: float | None
    spread: dict
    per_period: dict


def coefficients(fit: HarmonicFit, *, omega, amplitude, density, gravity, area, radiation_damping=None):
    """[FH-2], [FH-3], and [FH-4] when a radiation damping is given (B33 from BEM or from an
    inviscid run). area: waterplane area A_d [m^2] (per unit length in 2D [m])."""
    w, a = omega, amplitude
    k33 = density * gravity * area
    am = (fit.b1 + k33 * a) / (w ** 2 * a)                    # [FH-2]
    b33 = -fit.a1 / (w * a)                                    # [FH-3]
    per = {"added_mass": am, "radiation_damping": b33}
    cd = None
    if radiation_damping is not None:
        cdp = -(fit.a1 + radiation_damping * w * a) / (4 / (3 * np.pi) * density * area * w ** 2 * a ** 2)   # [FH-4]
        per["drag_coefficient"] = cdp
        cd = float(np.mean(cdp))
    spread = {k: float(0.5 * (np.max(v) - np.min(v))) for k, v in per.items()}
    return ForcedHeaveCoefficients(float(np.mean(am)), float(np.mean(b33)), cd, spread,
                                   {k: v.tolist() for k, v in per.items()})


def reconstruct(time, fit: HarmonicFit, omega):
    """First-harmonic force b1 sin + a1 cos with the mean coefficients (for plots)."""
    t = np.asarray(time, float)
    return np.mean(fit.b1) * np.sin(omega * t) + np.mean(fit.a1) * np.cos(omega * t)
