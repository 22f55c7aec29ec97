"""The floating body's response in the flume (SPEC section 8): heave amplitude and mean
absorbed power over whole wave periods once the body's motion has settled, and the heave RAO
normalised by the wave height measured at the body's position in the empty tank at the same
resolution.
"""
from __future__ import annotations

import numpy as np

from . import flume, tank, theory

SETTLE_PERIODS = 2.0   # after the wave's arrival, before the body's amplitude is judged settled
SETTLED = 0.02         # successive periods' heave amplitudes within this fraction


def per_period_amplitude(t, z, period, t_from):
    """(start, amplitude) of each whole period of z after t_from: half the range in it [m]."""
    out = []
    n = int((t[-1] - t_from) / period + 1e-9)
    for i in range(n):
        a, b = t_from + i * period, t_from + (i + 1) * period
        sel = (t >= a) & (t < b)
        if np.sum(sel) > 4:
            out.append((a, 0.5 * (np.max(z[sel]) - np.min(z[sel]))))
    return np.asarray(out, float).reshape(-1, 2)


def settled_start(amps, min_periods=3):
    """Start of the settled record: the first period from which every successive pair of
    per-period amplitudes to the end is within SETTLED, over at least min_periods periods; None
    when there is none (one pair that happens to agree is not a settled motion)."""
    start = None
    for i in range(len(amps) - 1, 0, -1):
        if abs(amps[i, 1] - amps[i - 1, 1]) > SETTLED * max(amps[i, 1], 1e-300):
            break
        start = i - 1
    if start is None or len(amps) - start < min_periods:
        return None
    return float(amps[start, 0])


def analyse(fl: tank.Flume, run: flume.FlumeRun, *, height_at_body=None):
    """The body's heave amplitude (first harmonic at the wave frequency) and mean absorbed
    power [W/m] over the whole periods from the first settled one (every successive pair of
    per-period amplitudes from there to the end within SETTLED) to the end; the RAO |xi| / (H/2) with H the empty tank's height at
    the body (height_at_body) or, without it, the target. None entries where the record is too
    short."""
    s = run.body
    t, z, p = s["time"], s["heave"], s["power"]
    t_on = flume.arrival(fl, fl.x_body) + SETTLE_PERIODS * fl.period
    amps = per_period_amplitude(t, z, fl.period, t_on)
    start = settled_start(amps)
    h_ref = fl.height if height_at_body is None else float(height_at_body)
    out = {"t_on": t_on, "settled_from": start, "periods": None, "heave_amplitude": None, "rao": None,
           "mean_power": None, "period_amplitudes": amps[:, 1].tolist(), "height_reference": h_ref,
           "height_reference_from": "target" if height_at_body is None else "empty tank"}
    if start is None:
        return out
    n = int((t[-1] - start) / fl.period + 1e-9)
    sel = (t >= start) & (t < start + n * fl.period)
    a, _ = theory.harmonic(t[sel], z[sel], fl.omega)
    # the power is recorded every step: its mean over whole periods, weighted by the step
    dt = np.diff(t[sel], prepend=t[sel][0] - (t[1] - t[0]))
    out.update(periods=n, heave_amplitude=abs(a), rao=abs(a) / (0.5 * h_ref),
               heave_phase=float(np.angle(a)), mean_power=float(np.sum(p[sel] * dt) / np.sum(dt)))
    return out

