"""Wave-maker theory and wave analysis (SPEC section 8): the piston's first-order transfer
function [WV-1], the ramp, the first-harmonic fit of a gauge record and the separation of
incident and reflected waves from three gauges [WV-4].
"""
from __future__ import annotations

import math

import numpy as np

from ..models.freqdomain import wavenumber


def biesel_ratio(k, depth):
    """H/S of a piston wave maker, first order (Biesel): 2 (cosh 2kd - 1) / (sinh 2kd + 2kd)."""
    kd2 = 2 * k * depth
    if kd2 > 700:   # deep water: the ratio tends to 2
        return 2.0
    return 2 * (math.cosh(kd2) - 1) / (math.sinh(kd2) + kd2)


def ramp(t, t_ramp):
    """Half-cosine ramp r(t) from 0 to 1 over t_ramp, and its derivative."""
    t = np.asarray(t, float)
    on = t < t_ramp
    r = np.where(on, 0.5 * (1 - np.cos(np.pi * t / t_ramp)), 1.0)
    dr = np.where(on, 0.5 * np.pi / t_ramp * np.sin(np.pi * t / t_ramp), 0.0)
    return r, dr


def piston_motion(height, period, depth, gravity, t_end, ramp_periods=2.0, samples_per_period=400):
    """[WV-1]: the piston's stroke S for a wave of height H, and the table of its displacement
    x_p(t) = (S/2) r(t) sin(omega t) and velocity, r ramping in over ramp_periods."""
    omega = 2 * math.pi / period
    k = float(wavenumber(np.array([omega]), depth, gravity)[0])
    stroke = height / biesel_ratio(k, depth)
    t = np.linspace(0.0, t_end, int(math.ceil(t_end / period * samples_per_period)) + 1)
    r, dr = ramp(t, ramp_periods * period)
    x = 0.5 * stroke * r * np.sin(omega * t)
    v = 0.5 * stroke * (dr * np.sin(omega * t) + r * omega * np.cos(omega * t))
    return stroke, k, t, x, v


def harmonic(t, eta, omega):
    """Least-squares fit eta = c + a cos(omega t) + b sin(omega t): the complex amplitude
    a - i b (eta = Re[A exp(i omega t)]) and the mean c."""
    m = np.column_stack([np.ones_like(t), np.cos(omega * t), np.sin(omega * t)])
    (c, a, b), *_ = np.linalg.lstsq(m, eta, rcond=None)
    return complex(a, -b), float(c)


def zero_up_crossing(t, eta):
    """Mean zero-up-crossing period and wave height of a record about its mean (NaN with fewer
    than two whole waves)."""
    e = eta - np.mean(eta)
    up = np.flatnonzero((e[:-1] < 0) & (e[1:] >= 0))
    if len(up) < 3:
        return math.nan, math.nan
    tc = t[up] - e[up] * (t[up + 1] - t[up]) / (e[up + 1] - e[up])
    heights = [np.max(e[i:j + 1]) - np.min(e[i:j + 1]) for i, j in zip(up[:-1], up[1:])]
    return float(np.mean(np.diff(tc))), float(np.mean(heights))


def mansard_funke(x, amplitudes, k):
    """[WV-4] (Mansard and Funke 1980) for one frequency: the complex amplitudes B_p at gauges
    x_p fitted by B_p = A_i exp(-i k x_p) + A_r exp(+i k x_p) (waves travelling to +x and -x,
    eta = Re[B exp(i omega t)]) in least squares. Returns (|A_i|, |A_r|, K_r = |A_r| / |A_i|)."""
    x = np.asarray(x, float)
    m = np.column_stack([np.exp(-1j * k * x), np.exp(1j * k * x)])
    (ai, ar), *_ = np.linalg.lstsq(m, np.asarray(amplitudes, complex), rcond=None)
    return abs(ai), abs(ar), abs(ar) / abs(ai)
