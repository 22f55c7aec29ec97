"""Runs at scale: sweeps of independent runs in this process or on Dask workers (sweep.py)."""
from .sweep import Outcome, Point, SweepSettings, mapper, parse_workers, run_points, threads_per_run

__all__ = ["Outcome", "Point", "SweepSettings", "mapper", "parse_workers", "run_points", "threads_per_run"]
