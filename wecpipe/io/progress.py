"""The progress display of a run: simulated time against the end time, steps per second and
the ETA from the simulated rate, on stderr. A terminal gets a rich progress bar redrawn in
place; a log (stderr not a terminal) gets a plain line at the start and then at most every
LOG_EVERY seconds, so that a batch job's log stays readable.
"""
from __future__ import annotations

import sys
import time as _time

import click

LOG_EVERY = 30.0   # seconds of wall time between the plain lines of a log


class RunProgress:
    """A progress callback for sph.run, progress(sim, rate, eta), and finish() once the run
    stopped (however it stopped). label names the run; t_start is where a resumed run began
    (the ETA counts the rate since then)."""

    def __init__(self, t_end, t_start=0.0, label="", tty=None):
        self.t_end, self.t_start, self.label = float(t_end), float(t_start), label
        self.tty = sys.stderr.isatty() if tty is None else tty
        self.t0 = _time.perf_counter()
        self.last_line = -float("inf")
        self.bar = self.task = None

    def eta(self, sim_time):
        elapsed = _time.perf_counter() - self.t0
        return (self.t_end - sim_time) * elapsed / max(sim_time - self.t_start, 1e-12)

    def text(self, sim_time, rate):
        head = f"{self.label}: " if self.label else ""
        return (f"  {head}t = {sim_time:.4g} / {self.t_end:.4g} s, {rate:.0f} steps/s, "
                f"ETA {self.eta(sim_time):.0f} s")

    def __call__(self, sim, rate, _eta=None):
        if self.tty:
            self._draw(sim.time, rate)
        elif _time.perf_counter() - self.last_line >= LOG_EVERY:
            click.echo(self.text(sim.time, rate), err=True)
            self.last_line = _time.perf_counter()

    def _draw(self, sim_time, rate):
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn
        if self.bar is None:
            self.bar = Progress(TextColumn("  {task.description}"), BarColumn(),
                                TextColumn("t = {task.completed:.4g} / {task.total:.4g} s, {task.fields[info]}"),
                                console=Console(stderr=True), transient=False)
            self.task = self.bar.add_task(self.label or "run", total=self.t_end, completed=self.t_start, info="")
            self.bar.start()
        self.bar.update(self.task, completed=min(sim_time, self.t_end),
                        info=f"{rate:.0f} steps/s, ETA {self.eta(sim_time):.0f} s")

    def finish(self):
        if self.bar is not None:
            self.bar.stop()
            self.bar = None
