"""Reflection from the damping zone of the forced-heave tank in a one-dimensional linear model.

The SPH damping zone relaxes velocities towards zero at the rate sigma(x) = sigma_max s^2,
s = (x - x0) / L rising from 0 to 1 over the zone of length L, with the tank wall behind it
(cpp/sph/zones.hpp, apply_damping; sigma_max = 3 omega in the forced-heave tank). For a
time-harmonic long wave (exp(-i omega t)) in a channel the linear equations with that damping are

    -i omega eta + h u' = 0,     -i omega u + g eta' + sigma(x) u = 0,

integrated here from the wall (u = 0) back through the zone to the undamped water, where the
solution is split into the incident and reflected waves; |R| is the ratio of their amplitudes.
Units: wavelength 1, phase speed 1 (g h = 1). This is a guide to how the reflection depends on
the zone's length and rate, not the SPH figure: the model has no depth dependence and no
particles (docs/validation.md, 'Tank size').

    python studies/damping_zone_1d.py

Writes studies/damping_zone_1d.json.
"""
from __future__ import annotations

import math

import numpy as np
import _study  # noqa: F401  (first: the benchmarks' helpers on the path)
from _common import write
from scipy.integrate import solve_ivp


def reflection(length, rate, behind=0.0):
    """|R| of a zone `length` wavelengths long, peak rate `rate` x omega, wall `behind` beyond it."""
    om = 2 * math.pi     # omega for wavelength 1 and phase speed 1; k = omega

    def sigma(x):
        s = min(max(x / length, 0.0), 1.0)
        return rate * om * s * s

    def rhs(x, y):
        eta, u = y[0] + 1j * y[1], y[2] + 1j * y[3]
        du = 1j * om * eta
        deta = (1j * om - sigma(x)) * u
        return [deta.real, deta.imag, du.real, du.imag]

    x0 = -0.5
    sol = solve_ivp(rhs, [length + behind, x0], [1.0, 0.0, 0.0, 0.0], rtol=1e-10, atol=1e-12)
    eta = sol.y[0, -1] + 1j * sol.y[1, -1]
    u = sol.y[2, -1] + 1j * sol.y[3, -1]
    incident = 0.5 * (eta + u) / np.exp(1j * om * x0)
    reflected = 0.5 * (eta - u) / np.exp(-1j * om * x0)
    return float(abs(reflected / incident))


def main():
    rows = [{"zone_wavelengths": L, "rate_over_omega": s, "reflection": reflection(L, s)}
            for s in (1.5, 3.0) for L in (0.5, 1.0, 2.0)]
    for r in rows:
        print(f"zone {r['zone_wavelengths']:.1f} wavelengths, rate {r['rate_over_omega']:.1f} omega: "
              f"|R| = {r['reflection']:.3f}")
    write("damping_zone_1d", {"rows": rows})


if __name__ == "__main__":
    main()
