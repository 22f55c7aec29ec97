"""The forced-heave experiment (SPEC section 6): the body heaves z(t) = a sin(omega t),
ramped in over the first period, and the run records the vertical fluid force on it;
checkpoints, resume and the axisymmetric ring remeshing happen inside the run.
"""
from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass

import numpy as np

from .. import sph
from ..sph import remesh
from .geometry import ForcedHeaveSetup

def motion_table(omega, amplitude, t_end, samples_per_period=2000):
    """z(t) = r(t) a sin(omega t) with r the half-cosine ramp over the first period, and v = z'."""
    period = 2 * math.pi / omega
    t = np.linspace(0.0, t_end, int(math.ceil(t_end / period * samples_per_period)) + 1)
    ramp = np.where(t < period, 0.5 * (1 - np.cos(np.pi * t / period)), 1.0)
    dramp = np.where(t < period, 0.5 * np.pi / period * np.sin(np.pi * t / period), 0.0)
    z = ramp * amplitude * np.sin(omega * t)
    v = dramp * amplitude * np.sin(omega * t) + ramp * amplitude * omega * np.cos(omega * t)
    return t, z, v


@dataclass
class ForcedHeaveRun:
    setup: ForcedHeaveSetup
    time: np.ndarray
    force: np.ndarray        # vertical fluid force on the full body [N] (2D: per unit length)
    heave: np.ndarray
    velocity: np.ndarray
    wall_time: float
    steps: int
    snapshot: dict | None
    interrupted: bool = False
    area_range: tuple = (1.0, 1.0)   # axisymmetric: extreme fluid particle areas V/dp^2 seen during the run
    split: int = 0                   # rings split (fs.remesh)
    merged: int = 0                  # ring pairs merged (fs.remesh)
    particles_end: int = 0           # particles at the end (differs from the set-up's after remeshing)


STATE_FIELDS = ("x", "y", "z", "vx", "vy", "vz", "rho")
REMESH_PER_PERIOD = 20   # splitting and merging passes per period (fs.remesh)


def _remeshed_set(setup_particles: sph.ParticleSet, st) -> sph.ParticleSet:
    """The ParticleSet of a state whose fluid rings were split and merged: the boundary
    particles are the set-up's, in its order and at its (rest) positions (the body's motion
    is prescribed from them; restore() then places everything), the fluid is the state's."""
    ps = setup_particles
    kind = np.asarray(st["kind"])
    bnd = ps.kind != sph.FLUID
    if int(np.sum(kind != sph.FLUID)) != int(np.sum(bnd)):
        raise ValueError("resume: the state's boundary particles are not this set-up's")
    n = len(kind)
    pos = np.column_stack([np.asarray(st[k], float) for k in ("x", "y", "z")])
    vel = np.column_stack([np.asarray(st[k], float) for k in ("vx", "vy", "vz")])
    sb = kind != sph.FLUID
    pos[sb] = ps.pos[bnd]
    body = np.full(n, -1, np.int32)
    body[sb] = ps.body[bnd]
    ghost = np.zeros((n, 3))
    if ps.ghost is not None:
        ghost[sb] = ps.ghost[bnd]
    mass = np.asarray(st["mass"], float).copy()
    return sph.ParticleSet(pos, vel, np.asarray(st["rho"], float).copy(), mass, kind.astype(np.int32), body,
                           ps.nbodies, ghost)


def run(fs: ForcedHeaveSetup, periods: int, *, progress=None, snapshot=True, every=None,
        callback=None, resume=None, checkpoint=None, checkpoint_every=600.0) -> ForcedHeaveRun:
    """Run the forced-heave test for `periods` wave periods; callback(sim) is called whenever
    the simulated time passes a multiple of `every` (a probe, e.g. wave gauges).

    Checkpoints: checkpoint(state) is called about every `checkpoint_every` seconds of wall
    time and once more when the run is interrupted (Ctrl-C), with `state` a dict of numpy
    arrays and numbers (particle fields in id order, time, steps, the force history so far,
    wall time, area range); run(..., resume=state) continues from it. The particle state
    between two steps is all the solver carries (the time step is recomputed from it), so a
    resumed run follows the uninterrupted one to round-off (summation order after the re-sort).
    """
    # damping over the outer band of the tank (a square band in 3D), rate 3 omega: a wave
    # crossing the zone (about one period) is attenuated by exp(-3 omega T / 3) ~ e^-6
    inner = fs.half_width - fs.damping_length
    # axisymmetric: the square lattice is not the discrete equilibrium at h = 1.2 sqrt(2) dp; it
    # settles during a start-up relaxation over the first quarter period, while the ramped body
    # has barely moved (SPEC section 5b)
    period = 2 * math.pi / fs.omega
    relax = (0.25 * period, 12.0 / period) if fs.axisymmetric else ()
    st = sph.SolverSettings(**{**fs.settings.__dict__, "damping_box": (0.0, 0.0, inner, inner, fs.damping_length),
                               "damping_rate": 3.0 * fs.omega, "relax": relax})
    t_end = periods * 2 * math.pi / fs.omega
    t, z, v = motion_table(fs.omega, fs.amplitude, t_end + 1.0)
    zeros = np.zeros_like(t)

    def new_sim(particles):
        s_ = sph.make_simulation(st, particles)
        s_.set_motion(0, t, zeros, zeros, z, zeros, zeros, v, [0.0, 0.0, 0.0])
        return s_
    area = [math.inf, -math.inf]
    prev_t, prev_f, prev_wall = np.zeros(0), np.zeros(0), 0.0
    remeshed = {"split": 0, "merged": 0}
    if resume is not None:
        ps = fs.particles
        if "mass" in resume:   # a run that split and merged rings: its own particle set
            ps = _remeshed_set(fs.particles, resume)
        elif len(resume["x"]) != fs.particles.n:
            raise ValueError(f"resume: the state has {len(resume['x'])} particles, this setup {fs.particles.n}")
        sim = new_sim(ps)
        sim.restore(*(np.asarray(resume[k], dtype=float) for k in STATE_FIELDS), float(resume["time"]),
                    int(resume["steps"]))
        prev_t, prev_f = np.asarray(resume["force_time"], float), np.asarray(resume["force"], float)
        prev_wall = float(resume["wall_time"])
        area = [float(resume["area_range"][0]), float(resume["area_range"][1])]
        remeshed = {"split": int(resume.get("split", 0)), "merged": int(resume.get("merged", 0))}
    else:
        sim = new_sim(fs.particles)
    t0 = _time.perf_counter()
    cur = {"sim": sim, "prev_t": prev_t, "prev_f": prev_f}

    def history(s):
        bf = s.body_forces(0)
        return (np.concatenate([cur["prev_t"], np.asarray(bf["time"])]),
                np.concatenate([cur["prev_f"], np.asarray(bf["fz"]) * fs.symmetry_factor]))

    def state(s):
        arr = s.arrays()
        order = np.argsort(arr["id"])
        ft, ff = history(s)
        lo_, hi_, _n = s.area_monitor()
        st_ = {**{k: np.asarray(arr[k])[order] for k in STATE_FIELDS}, "time": s.time, "steps": s.steps,
               "force_time": ft, "force": ff, "wall_time": prev_wall + _time.perf_counter() - t0,
               "area_range": (min(area[0], lo_), max(area[1], hi_))}
        if fs.remesh:   # the particle set changes: the state carries it (ring masses, kinds)
            st_.update(mass=np.asarray(arr["mass"])[order], kind=np.asarray(arr["kind"])[order],
                       split=remeshed["split"], merged=remeshed["merged"], next_remesh=remeshed["next"])
        return st_
    last_ckpt = [_time.perf_counter()]

    def monitor(s, rate, eta):
        # SPEC section 5b: the particle area drifts as 1/r; tracked about once a second
        lo_, hi_, _n = s.area_monitor()
        area[0], area[1] = min(area[0], lo_), max(area[1], hi_)
        if progress:
            progress(s, rate, eta)
        if checkpoint is not None and _time.perf_counter() - last_ckpt[0] >= checkpoint_every:
            checkpoint(state(s))
            last_ckpt[0] = _time.perf_counter()

    def _remesh_pass(sim):
        """One splitting and merging pass (remesh.py) between two steps: the simulation is
        rebuilt from the state when the particle set changed."""
        remeshed["next"] += seg
        lo_, hi_, _n = sim.area_monitor()
        area[0], area[1] = min(area[0], lo_), max(area[1], hi_)
        arr = sim.arrays()
        order = np.argsort(arr["id"])
        pos = np.column_stack([np.asarray(arr[k])[order] for k in ("x", "y", "z")])
        vel = np.column_stack([np.asarray(arr[k])[order] for k in ("vx", "vy", "vz")])
        res = remesh.split_merge(pos, vel, np.asarray(arr["rho"])[order], np.asarray(arr["mass"])[order],
                                 np.asarray(arr["kind"])[order], fs.dp)
        if res.split == 0 and res.merged == 0:
            return
        new_state = {"x": res.pos[:, 0], "y": res.pos[:, 1], "z": res.pos[:, 2], "vx": res.vel[:, 0],
                     "vy": res.vel[:, 1], "vz": res.vel[:, 2], "rho": res.rho, "mass": res.mass, "kind": res.kind}
        nsim = new_sim(_remeshed_set(fs.particles, new_state))
        nsim.restore(*(np.asarray(new_state[k], dtype=float) for k in STATE_FIELDS), sim.time, sim.steps)
        # only now, with the new simulation built, does the run take it on
        cur["prev_t"], cur["prev_f"] = history(sim)
        remeshed["split"] += res.split
        remeshed["merged"] += res.merged
        cur["sim"] = nsim

    # splitting and merging (axisymmetric, fs.remesh) between segments of REMESH_PER_PERIOD per
    # period, from the end of the start-up relaxation on; without it, one segment. A resumed run
    # takes the next pass's time from its state (one saved at a pass's time, before the pass,
    # would otherwise skip it).
    seg = period / REMESH_PER_PERIOD
    if not fs.remesh:
        remeshed["next"] = math.inf
    elif resume is None or "next_remesh" not in resume:
        remeshed["next"] = (max(relax[0] if relax else 0.0, sim.time) // seg + 1) * seg
    else:
        remeshed["next"] = float(resume["next_remesh"])
    while True:
        sim = cur["sim"]
        stats = sph.run(sim, min(t_end, remeshed["next"]), progress=monitor, every=every, callback=callback,
                        report_every=min(1.0, checkpoint_every) if checkpoint is not None else 1.0)
        if stats.interrupted or sim.time >= t_end - 1e-12:
            break
        try:
            _remesh_pass(sim)
        except KeyboardInterrupt:   # Ctrl-C during a pass: the state from before it is saved below
            remeshed["next"] -= seg
            stats.interrupted = True
            break
    sim = cur["sim"]
    if stats.interrupted and checkpoint is not None:
        checkpoint(state(sim))
    wall = prev_wall + _time.perf_counter() - t0
    lo_, hi_, _n = sim.area_monitor()
    area = (min(area[0], lo_), max(area[1], hi_))
    tt, fz = history(sim)
    snap = None
    if snapshot:
        arr = sim.arrays()
        arr["vorticity"] = sim.vorticity()
        snap = arr
    return ForcedHeaveRun(fs, tt, fz, np.interp(tt, t, z), np.interp(tt, t, v), wall, sim.steps, snap,
                          stats.interrupted, area, remeshed["split"], remeshed["merged"], sim.size)


def column_elevation(arrays, gauges, fs: ForcedHeaveSetup):
    """Surface elevation at the horizontal positions `gauges` (x, or r in the axisymmetric mode)
    from particle arrays: the water column height from the particle areas m / rho (rings:
    m / (2 pi r rho)), Gaussian-weighted over 1.5 dp (integral 1), less the tank depth. Mass
    conservation in a strip, smooth in time (the wave gauges of the energy budgets)."""
    fl = arrays["kind"] == sph.FLUID
    x = arrays["x"][fl]
    area = arrays["mass"][fl] / arrays["rho"][fl]
    if fs.axisymmetric:
        area = area / (2 * math.pi * np.maximum(x, 0.25 * fs.dp))
    s = 1.5 * fs.dp
    w = np.exp(-0.5 * ((x[None, :] - np.asarray(gauges)[:, None]) / s) ** 2) / (math.sqrt(2 * math.pi) * s)
    return w @ area - fs.depth


def gauged_run(fs: ForcedHeaveSetup, periods: int, gauges, every):
    """run() with wave gauges: the surface elevation at `gauges` (column_elevation) every
    `every` seconds. Returns (run, times, elevations (n_times, n_gauges), wall time [s])."""
    times, etas = [], []

    def gauge(sim):
        times.append(sim.time)
        etas.append(column_elevation(sim.arrays(), gauges, fs))

    t0 = _time.perf_counter()
    result = run(fs, periods, snapshot=False, every=every, callback=gauge)
    return result, np.asarray(times), np.asarray(etas), _time.perf_counter() - t0
