"""Verification cases of the axisymmetric (r, z) SPH mode (SPEC section 5b, issue ladder a, b).

Each function builds a cylindrical tank in the meridian plane, runs it and
returns plain figures, so a CI test (coarse) and a benchmark (fine) share one
implementation.

- still_tank: the bottom pressure against rho g d, the spurious radial velocity
  against sqrt(g d), the density noise near the axis against the rest, and the
  particle area monitor.
- standing_wave: the axisymmetric sloshing mode eta = A J0(k r) sin(omega t) of a
  tank of radius R (k R = 3.8317, the first zero of J1, so the wall is a node of
  the radial velocity), started from the linear velocity field at eta = 0; its
  period against omega^2 = g k tanh(k d).
"""
from __future__ import annotations

import dataclasses
import math
import time as _time
from dataclasses import dataclass

import numpy as np
from scipy import special

from .. import sph

J1_ZERO = 3.8317059702075125   # first positive zero of J1 (= J0')


@dataclass(frozen=True)
class Tank:
    radius: float
    depth: float
    dp: float
    settings: sph.SolverSettings
    particles: sph.ParticleSet


COEFH = sph.AXI_COEFH


def cylindrical_tank(radius, depth, dp, *, boundary="mdbc", coefsound=10.0, alpha=0.01, rho0=1000.0,
                     gravity=9.81, axisymmetric=True, freeboard=None, coefh=COEFH, axi_momentum="ring"):
    """Water r in (0, radius), z in (-depth, 0) with a floor and an outer wall (no wall on the axis).

    axisymmetric=False gives the planar 2D tank of the same section with a mirror plane at x = 0,
    for side-by-side comparisons.
    """
    freeboard = max(4 * dp, 0.3 * depth) if freeboard is None else freeboard
    lo, hi = (0.0, 0.0, -depth), (radius, 0.0, freeboard)
    water = sph.lattice((0.0, 0.0, -depth), (radius, 0.0, 0.0), dp, 2)
    walls = sph.box_walls(lo, hi, dp, 2, sph.wall_layers(dp, 2, coefh))
    walls = walls[walls[:, 0] > 0.0]                     # the axis is a mirror, not a wall
    ghost = sph.box_wall_ghosts(walls, lo, hi, 2)
    st = sph.SolverSettings(dim=2, dp=dp, c0=coefsound * math.sqrt(gravity * depth), coefh=coefh, rho0=rho0,
                            gravity=gravity,
                            alpha=alpha, boundary=boundary, lo=lo, hi=hi, axisymmetric=axisymmetric,
                            axi_momentum=axi_momentum, symmetry=(None if axisymmetric else 0.0, None))
    ps = sph.assemble([(water, sph.FLUID, -1), (walls, sph.WALL, -1, ghost)], dp, 2, rho0, gravity, st.eos_b, 0.0,
                      axisymmetric=axisymmetric)
    return Tank(radius, depth, dp, st, ps)


def still_tank(radius=0.3, depth=0.3, dp=0.01, *, t_end=4.0, settle=2.0, boundary="mdbc", axisymmetric=True,
               coefh=COEFH, relax=1.0, axi_momentum="ring"):
    """Run the still tank to t_end; statistics are averaged over the samples after `settle` seconds.

    relax: seconds of start-up relaxation (velocities damped at 10/s) in which the lattice settles
    into the discrete equilibrium (at h = 1.2 sqrt(2) dp the square lattice is not one, in the
    planar twin too); the statistics start after it."""
    tank = cylindrical_tank(radius, depth, dp, boundary=boundary, axisymmetric=axisymmetric, coefh=coefh,
                            axi_momentum=axi_momentum)
    st = dataclasses.replace(tank.settings, relax=(relax, 10.0)) if relax > 0 else tank.settings
    sim = sph.make_simulation(st, tank.particles)
    g, rho0 = tank.settings.gravity, tank.settings.rho0
    scale = math.sqrt(g * depth)
    probes_r = np.array([0.5 * dp, 0.5 * radius, radius - 2.0 * dp])
    samples = np.linspace(settle, t_end, 9)
    p_bot, u_rms, u_max, area_lo, area_hi = [], [], [], [], []
    t0 = _time.perf_counter()
    for ts in samples:
        sim.run_until(ts, 10 ** 9)
        p = sim.probe_pressure(probes_r, np.zeros(3), np.full(3, -depth + 0.5 * dp))
        p_bot.append(p / (rho0 * g * depth))
        a = sim.arrays()
        f = a["kind"] == sph.FLUID
        u = a["vx"][f]
        u_rms.append(float(np.sqrt(np.mean(u ** 2))) / scale)
        u_max.append(float(np.max(np.abs(u))) / scale)
        lo_, hi_, _n = sim.area_monitor()
        area_lo.append(lo_)
        area_hi.append(hi_)
    wall = _time.perf_counter() - t0
    # density noise: deviation from the hydrostatic density, near the axis (r < 2h) and elsewhere
    r, z, rho = a["x"][f], a["z"][f], a["rho"][f]
    dev = rho - sph.hydrostatic_density(z, 0.0, rho0, g, tank.settings.eos_b)
    near = r < 2.0 * tank.settings.h
    p_bot = np.array(p_bot)
    return {"radius": radius, "depth": depth, "dp": dp, "boundary": boundary, "axisymmetric": axisymmetric,
            "coefh": coefh, "relax": relax,
            "particles": tank.particles.n, "t_end": t_end, "settle": settle, "wall_time_s": wall, "steps": sim.steps,
            "probe_r": probes_r.tolist(),
            "bottom_pressure_ratio": p_bot.mean(axis=0).tolist(),          # time mean per probe
            "bottom_pressure_ratio_range": [float(p_bot.min()), float(p_bot.max())],
            "radial_velocity_rms": float(np.mean(u_rms)), "radial_velocity_max": float(np.max(u_max)),
            "density_noise_axis": float(np.sqrt(np.mean(dev[near] ** 2)) / rho0),
            "density_noise_rest": float(np.sqrt(np.mean(dev[~near] ** 2)) / rho0),
            "area_range": [float(min(area_lo)), float(max(area_hi))]}


def standing_wave(radius=0.5, depth=0.25, dp=0.0125, *, amplitude_ratio=0.02, periods=3.0, boundary="mdbc",
                  coefsound=20.0, alpha=0.01, axisymmetric=True, coefh=COEFH):
    """Period of the J0 sloshing mode against linear theory; amplitude A = amplitude_ratio x depth.

    axisymmetric=False: the planar mode cos(k x), k = pi / radius, of the 2D tank of the same section
    (the same code without the ring terms), for comparison.
    """
    tank = cylindrical_tank(radius, depth, dp, boundary=boundary, coefsound=coefsound, alpha=alpha,
                            axisymmetric=axisymmetric, coefh=coefh)
    g = tank.settings.gravity
    k = (J1_ZERO if axisymmetric else math.pi) / radius
    f0, f1 = (special.j0, special.j1) if axisymmetric else (np.cos, np.sin)
    omega = math.sqrt(g * k * math.tanh(k * depth))
    period = 2 * math.pi / omega
    amp = amplitude_ratio * depth
    ps = tank.particles
    fluid = ps.kind == sph.FLUID
    r, z = ps.pos[fluid, 0], ps.pos[fluid, 2]
    # phi = C J0(k r) cosh(k (z + d)) cos(omega t), C = A omega / (k sinh(k d)): eta = A J0 sin(omega t)
    c = amp * omega / (k * math.sinh(k * depth))
    vel = ps.vel.copy()
    vel[fluid, 0] = -c * k * f1(k * r) * np.cosh(k * (z + depth))
    vel[fluid, 2] = c * k * f0(k * r) * np.sinh(k * (z + depth))
    sim = sph.make_simulation(tank.settings, dataclasses.replace(ps, vel=vel))
    # modal velocity q(t): the fluid's velocity projected on the mode's (ring-mass weighted)
    def modal(s):
        a = s.arrays()
        f = a["kind"] == sph.FLUID
        rr, zz = a["x"][f], a["z"][f]
        ur = -f1(k * rr) * np.cosh(k * (zz + depth))
        uz = f0(k * rr) * np.sinh(k * (zz + depth))
        m = a["mass"][f]
        return float(np.sum(m * (a["vx"][f] * ur + a["vz"][f] * uz)) / np.sum(m * (ur ** 2 + uz ** 2)))
    t_end = periods * period
    ts, qs = [0.0], [modal(sim)]
    n_samples = int(periods * 40)
    t0 = _time.perf_counter()
    for ti in np.linspace(t_end / n_samples, t_end, n_samples):
        sim.run_until(ti, 10 ** 9)
        ts.append(sim.time)
        qs.append(modal(sim))
    wall = _time.perf_counter() - t0
    ts, qs = np.array(ts), np.array(qs)
    measured = _period_from_zero_crossings(ts, qs)
    return {"radius": radius, "depth": depth, "dp": dp, "axisymmetric": axisymmetric, "kR": k * radius, "kd": k * depth, "amplitude": amp,
            "particles": ps.n, "period_theory": period, "period_sph": measured,
            "period_error": measured / period - 1.0, "decay_per_period": _decay(ts, qs, measured),
            "wall_time_s": wall, "time": ts.tolist(), "modal_velocity": qs.tolist()}


def _period_from_zero_crossings(t, q):
    """Mean period from the linearly interpolated zero crossings of q (every second crossing)."""
    s = np.sign(q)
    idx = np.where(s[:-1] * s[1:] < 0)[0]
    if len(idx) < 3:
        raise RuntimeError("standing wave: fewer than three zero crossings; run more periods")
    tc = t[idx] - q[idx] * (t[idx + 1] - t[idx]) / (q[idx + 1] - q[idx])
    return float(2.0 * (tc[-1] - tc[0]) / (len(tc) - 1))


def _decay(t, q, period):
    """Ratio of the modal amplitude over the last period to that over the first."""
    first = np.abs(q[t <= period]).max()
    last = np.abs(q[t >= t[-1] - period]).max()
    return float(last / first)
