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


def _settings_and_motion(fs: ForcedHeaveSetup, periods):
    """The run's solver settings (damping band, start-up relaxation), its end time and the
    motion table (t, z, v)."""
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
    return st, t_end, (t, z, v)


class _Runner:
    """One forced-heave run in segments: the simulation (rebuilt when rings are split and
    merged), the force history of earlier simulations, the area range and the checkpoints."""

    def __init__(self, fs, settings, motion, checkpoint, checkpoint_every, progress):
        self.fs, self.st, self.motion = fs, settings, motion
        self.checkpoint, self.checkpoint_every, self.progress = checkpoint, checkpoint_every, progress
        self.area = [math.inf, -math.inf]
        self.prev_t, self.prev_f, self.prev_wall = np.zeros(0), np.zeros(0), 0.0
        self.remeshed = {"split": 0, "merged": 0}
        self.sim = None
        self.t0 = self.last_ckpt = None   # the wall clock from the end of start()

    def new_sim(self, particles):
        t, z, v = self.motion
        zeros = np.zeros_like(t)
        s_ = sph.make_simulation(self.st, particles)
        s_.set_motion(0, t, zeros, zeros, z, zeros, zeros, v, [0.0, 0.0, 0.0])
        return s_

    def start(self, resume):
        """The simulation at t = 0, or restored from a checkpoint's state; the wall clock (for
        the run's wall time and the checkpoints' spacing) starts once it is built."""
        self._restore(resume)
        self.t0 = self.last_ckpt = _time.perf_counter()

    def _restore(self, resume):
        fs = self.fs
        if resume is None:
            self.sim = self.new_sim(fs.particles)
            return
        ps = fs.particles
        if "mass" in resume:   # a run that split and merged rings: its own particle set
            ps = _remeshed_set(fs.particles, resume)
        elif len(resume["x"]) != fs.particles.n:
            raise ValueError(f"resume: the state has {len(resume['x'])} particles, this setup {fs.particles.n}")
        self.sim = self.new_sim(ps)
        self.sim.restore(*(np.asarray(resume[k], dtype=float) for k in STATE_FIELDS), float(resume["time"]),
                         int(resume["steps"]))
        self.prev_t, self.prev_f = np.asarray(resume["force_time"], float), np.asarray(resume["force"], float)
        self.prev_wall = float(resume["wall_time"])
        self.area = [float(resume["area_range"][0]), float(resume["area_range"][1])]
        self.remeshed = {"split": int(resume.get("split", 0)), "merged": int(resume.get("merged", 0))}

    def history(self, s):
        """The force history so far: earlier simulations' and this one's."""
        bf = s.body_forces(0)
        return (np.concatenate([self.prev_t, np.asarray(bf["time"])]),
                np.concatenate([self.prev_f, np.asarray(bf["fz"]) * self.fs.symmetry_factor]))

    def watch_area(self, s):
        lo_, hi_, _n = s.area_monitor()
        self.area[0], self.area[1] = min(self.area[0], lo_), max(self.area[1], hi_)

    def state(self, s):
        """The checkpoint state (see run)."""
        arr = s.arrays()
        order = np.argsort(arr["id"])
        ft, ff = self.history(s)
        lo_, hi_, _n = s.area_monitor()
        st_ = {**{k: np.asarray(arr[k])[order] for k in STATE_FIELDS}, "time": s.time, "steps": s.steps,
               "force_time": ft, "force": ff, "wall_time": self.prev_wall + _time.perf_counter() - self.t0,
               "area_range": (min(self.area[0], lo_), max(self.area[1], hi_))}
        if self.fs.remesh:   # the particle set changes: the state carries it (ring masses, kinds)
            r = self.remeshed
            st_.update(mass=np.asarray(arr["mass"])[order], kind=np.asarray(arr["kind"])[order],
                       split=r["split"], merged=r["merged"], next_remesh=r["next"])
        return st_

    def monitor(self, s, rate, eta):
        # SPEC section 5b: the particle area drifts as 1/r; tracked about once a second
        self.watch_area(s)
        if self.progress:
            self.progress(s, rate, eta)
        if self.checkpoint is not None and _time.perf_counter() - self.last_ckpt >= self.checkpoint_every:
            self.checkpoint(self.state(s))
            self.last_ckpt = _time.perf_counter()

    def remesh_pass(self, seg):
        """One splitting and merging pass (remesh.py) between two steps: the simulation is
        rebuilt from the state when the particle set changed."""
        sim, fs = self.sim, self.fs
        self.remeshed["next"] += seg
        self.watch_area(sim)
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
        nsim = self.new_sim(_remeshed_set(fs.particles, new_state))
        nsim.restore(*(np.asarray(new_state[k], dtype=float) for k in STATE_FIELDS), sim.time, sim.steps)
        # only now, with the new simulation built, does the run take it on
        self.prev_t, self.prev_f = self.history(sim)
        self.remeshed["split"] += res.split
        self.remeshed["merged"] += res.merged
        self.sim = nsim

    def segments(self, t_end, resume, every, callback):
        """Run to t_end: splitting and merging (axisymmetric, fs.remesh) between segments of
        REMESH_PER_PERIOD per period, from the end of the start-up relaxation on; without it,
        one segment. A resumed run takes the next pass's time from its state (one saved at a
        pass's time, before the pass, would otherwise skip it). Returns the last run's stats."""
        seg = 2 * math.pi / self.fs.omega / REMESH_PER_PERIOD
        relax = self.st.relax
        if not self.fs.remesh:
            self.remeshed["next"] = math.inf
        elif resume is None or "next_remesh" not in resume:
            self.remeshed["next"] = (max(relax[0] if relax else 0.0, self.sim.time) // seg + 1) * seg
        else:
            self.remeshed["next"] = float(resume["next_remesh"])
        report = min(1.0, self.checkpoint_every) if self.checkpoint is not None else 1.0
        while True:
            sim = self.sim
            stats = sph.run(sim, min(t_end, self.remeshed["next"]), progress=self.monitor, every=every,
                            callback=callback, report_every=report)
            if stats.interrupted or sim.time >= t_end - 1e-12:
                return stats
            try:
                self.remesh_pass(seg)
            except KeyboardInterrupt:   # Ctrl-C during a pass: the state from before it is saved
                self.remeshed["next"] -= seg
                stats.interrupted = True
                return stats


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
    st, t_end, motion = _settings_and_motion(fs, periods)
    r = _Runner(fs, st, motion, checkpoint, checkpoint_every, progress)
    r.start(resume)
    stats = r.segments(t_end, resume, every, callback)
    sim = r.sim
    if stats.interrupted and checkpoint is not None:
        checkpoint(r.state(sim))
    wall = r.prev_wall + _time.perf_counter() - r.t0
    lo_, hi_, _n = sim.area_monitor()
    area = (min(r.area[0], lo_), max(r.area[1], hi_))
    tt, fz = r.history(sim)
    snap = None
    if snapshot:
        snap = sim.arrays()
        snap["vorticity"] = sim.vorticity()
    t, z, v = motion
    return ForcedHeaveRun(fs, tt, fz, np.interp(tt, t, z), np.interp(tt, t, v), wall, sim.steps, snap,
                          stats.interrupted, area, r.remeshed["split"], r.remeshed["merged"], sim.size)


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
