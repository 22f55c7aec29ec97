"""Active absorption at the piston wave maker [WV-2] (Schaffer and Klopman 2000; DualSPHysics'
AWAS, Altomare et al. 2017), for regular waves.

A piston's velocity u_p and the waves at its face obey, to first order for one frequency,
u_p = G (eta_out - eta_in) with G = omega / F(kd), F = H/S the Biesel ratio of [WV-1] (G tends
to sqrt(g/d) in shallow water, the gain written in [WV-2]). To send out only the target wave
the paddle adds u_c = -G eta_in(0, t) to the target's velocity. eta_in at the face is estimated
from a gauge at x_g = lambda (past the paddle's evanescent modes) and the paddle's own
velocity: eta_m(x_g, t) = eta_out(0, t - tau) + eta_in(0, t + tau) with tau = x_g / c and
eta_out(0, t) = u_p(t)/G + eta_in(0, t), so for one frequency
eta_in(0, t) = (eta_m(x_g, t) - u_p(t - tau)/G) / (2 cos(k x_g)). Unlike eta_m - eta_target,
this counts the paddle's correction waves as outgoing, so it holds through start-up transients.
At another frequency w' the estimate is cos(w' tau) / cos(w tau) times the incoming wave: at
x_g = lambda that is 1 at w' = 0 and 2w (the mean level and the second harmonic are absorbed,
not amplified); at lambda/2 it would be -1 there.
The correction is held between gauge samples; a drift term -x_c / (DRIFT_PERIODS T) keeps the
paddle's mean position at its target, and the gauge's mean over the last period is removed
(the set-down and the [WV-3] level's own offset would otherwise push the paddle steadily).
"""
from __future__ import annotations

import math

import numpy as np

from .theory import biesel_ratio

DRIFT_PERIODS = 10.0   # the drift term's time constant, in wave periods (1.6 % of G at the wave's frequency)
HORIZON_PERIODS = 1.0  # the motion table set at each update reaches this far ahead


def gauge_position(wavelength):
    """Where the absorber reads the surface: one wavelength from the paddle (cos(k x_g) = 1)."""
    return float(wavelength)


class Absorber:
    """The corrected piston motion of body `body`: target table (t, x, v) plus the correction.

    update(sim, t, eta) at every gauge sample sets the body's motion from t on; state() and
    restore() carry it through a checkpoint."""

    def __init__(self, *, omega, k, depth, x_gauge, target=None, body=0):
        self.omega, self.k = float(omega), float(k)
        self.gain = self.omega / biesel_ratio(self.k, depth)
        self.delay = x_gauge * self.k / self.omega
        self.two_cos = 2.0 * math.cos(self.k * x_gauge)
        if abs(self.two_cos) < 0.5:
            raise ValueError(f"absorption gauge at k x = {self.k * x_gauge:.3g}: too close to a quarter wavelength")
        self.period = 2 * math.pi / self.omega
        self.body = body
        if target is None:
            t = np.array([0.0, 1.0])
            target = (t, np.zeros(2), np.zeros(2))
        self.target = tuple(np.asarray(a, float) for a in target)
        self.x_c = 0.0
        self.t_last = 0.0
        self.hist_t = [0.0]      # update times and the correction u_c held from each
        self.hist_u = [0.0]
        self.eta_t, self.eta = [], []

    def _target_velocity(self, t):
        tt, _, vv = self.target
        return np.interp(t, tt, vv, left=0.0, right=0.0)

    def paddle_velocity(self, t):
        """The paddle's velocity at time t (target plus the correction held since the last update before t)."""
        i = int(np.searchsorted(self.hist_t, t, side="right")) - 1
        return float(self._target_velocity(t)) + (self.hist_u[i] if i >= 0 else 0.0)

    def update(self, sim, t, eta_m):
        """New correction from the gauge's elevation eta_m at time t; the body's motion set from t on."""
        self.x_c += self.hist_u[-1] * (t - self.t_last)
        self.eta_t.append(t)
        self.eta.append(eta_m)
        window = np.asarray(self.eta_t) >= t - self.period
        mean = float(np.mean(np.asarray(self.eta)[window]))
        d = self.paddle_velocity(t - self.delay) / self.gain
        eta_in = ((eta_m - mean) - d) / self.two_cos          # the incoming wave at the face, [WV-2]
        u_c = -self.gain * eta_in - self.x_c / (DRIFT_PERIODS * self.period)
        self.t_last = t
        self.hist_t.append(t)
        self.hist_u.append(u_c)
        self._set_motion(sim, t, u_c)

    def _set_motion(self, sim, t, u_c):
        tt, xx, vv = self.target
        ahead = tt[(tt > t) & (tt < t + HORIZON_PERIODS * self.period)]
        ts = np.concatenate([[t], ahead, [t + HORIZON_PERIODS * self.period]])
        x = np.interp(ts, tt, xx, left=0.0, right=float(xx[-1])) + self.x_c + u_c * (ts - t)
        v = np.interp(ts, tt, vv, left=0.0, right=0.0) + u_c
        z = np.zeros_like(ts)
        sim.set_motion(self.body, ts, x, z, z, v, z, z, [0.0, 0.0, 0.0])

    def state(self):
        return {"x_c": self.x_c, "t_last": self.t_last, "hist_t": np.asarray(self.hist_t),
                "hist_u": np.asarray(self.hist_u), "eta_t": np.asarray(self.eta_t), "eta": np.asarray(self.eta)}

    def restore(self, sim, st):
        self.x_c, self.t_last = float(st["x_c"]), float(st["t_last"])
        self.hist_t, self.hist_u = list(np.asarray(st["hist_t"])), list(np.asarray(st["hist_u"]))
        self.eta_t, self.eta = list(np.asarray(st["eta_t"])), list(np.asarray(st["eta"]))
        self._set_motion(sim, self.t_last, self.hist_u[-1])

    @property
    def correction(self):
        """(times, u_c) of the corrections so far [s], [m/s]."""
        return np.asarray(self.hist_t), np.asarray(self.hist_u)
