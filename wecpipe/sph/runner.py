"""The SPH run loop: advance a Simulation in chunks inside C++ (GIL released), with callbacks
at output times, progress with an ETA, and a clean stop on Ctrl-C.
"""
from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass


@dataclass
class RunStats:
    steps: int = 0
    wall_time: float = 0.0
    particle_steps_per_s: float = 0.0
    dt_warnings: int = 0
    interrupted: bool = False


CHUNK_WALL = 0.25   # seconds of wall time a chunk of steps aims at (the Ctrl-C latency)


def _next_chunk(steps, wall):
    """The next chunk's steps: this one's scaled to CHUNK_WALL, at most doubling, 1 to 10,000."""
    return max(1, min(10_000, 2 * steps, int(steps * CHUNK_WALL / max(wall, 1e-9))))


def run(sim, t_end, *, every=None, callback=None, progress=None, chunk_steps=1, report_every=1.0):
    """Advance `sim` to t_end, calling callback(sim) whenever simulated time passes a
    multiple of `every` and progress(sim, steps_per_s, eta_s) about every `report_every`
    seconds of wall time (after each chunk when 0).

    Steps are taken in chunks inside C++ (GIL released), the first of chunk_steps steps, then
    sized (doubling at most) to last about CHUNK_WALL seconds, so a Ctrl-C is seen as soon in a
    run of millions of particles as in a small one. A KeyboardInterrupt stops the loop cleanly after the current
    chunk (stats.interrupted = True); whatever the callbacks wrote stays. The chunks do not
    change the steps taken.
    """
    stats = RunStats()
    t0 = _time.perf_counter()
    last_report = t0
    next_out = (math.floor(sim.time / every + 1e-9) + 1) * every if every else math.inf
    n = sim.size
    steps0 = sim.steps
    try:
        while sim.time < t_end - 1e-12:
            target = min(t_end, next_out)
            while sim.time < target - 1e-12:
                began = _time.perf_counter()
                taken = sim.run_until(target, chunk_steps, t_end)   # the last step meets t_end
                now = _time.perf_counter()
                if taken == chunk_steps:   # (a chunk cut short by its target says less)
                    chunk_steps = _next_chunk(chunk_steps, now - began)
                if progress and now - last_report >= report_every:
                    rate = (sim.steps - steps0) / max(now - t0, 1e-9)
                    sim_rate = sim.time / max(now - t0, 1e-9)
                    eta = (t_end - sim.time) / sim_rate if sim_rate > 0 else math.inf
                    progress(sim, rate, eta)
                    last_report = now
            if sim.time >= next_out - 1e-12:
                if callback:
                    callback(sim)
                next_out += every
    except KeyboardInterrupt:
        stats.interrupted = True
    stats.wall_time = _time.perf_counter() - t0
    stats.steps = sim.steps - steps0
    stats.particle_steps_per_s = stats.steps * n / max(stats.wall_time, 1e-12)
    stats.dt_warnings = sim.dt_warnings
    return stats


def run_saving(sim, t_end, state, *, progress=None, checkpoint=None, checkpoint_every=600.0, **kw):
    """sph.run to t_end with checkpoint(state(sim)) about every checkpoint_every seconds of wall
    time and once more when interrupted; kw go to sph.run (every, callback). Returns its stats."""
    last = [_time.perf_counter()]

    def monitor(s, rate, eta):
        if progress:
            progress(s, rate, eta)
        if checkpoint is not None and _time.perf_counter() - last[0] >= checkpoint_every:
            checkpoint(state(s))
            last[0] = _time.perf_counter()
    stats = run(sim, t_end, progress=monitor, report_every=min(1.0, checkpoint_every), **kw)
    if stats.interrupted and checkpoint is not None:
        checkpoint(state(sim))
    return stats
