"""The SPH forced-heave test (SPEC section 6): set-up (geometry), run (experiment), Fourier
analysis (analysis), warnings (checks), the run store (store), files (output) and the study
over resolutions behind `wecpipe forced-heave` (study).
"""
from .analysis import analyse, analyse_series
from .experiment import (REMESH_PER_PERIOD, STATE_FIELDS, ForcedHeaveRun, column_elevation, gauged_run,
                         motion_table, run)
from .geometry import (MAX_PARTICLES, ForcedHeaveSetup, group_velocity, lattice_offsets, return_times, setup,
                       tank_size)

__all__ = ["analyse", "analyse_series", "REMESH_PER_PERIOD", "STATE_FIELDS", "ForcedHeaveRun", "column_elevation",
           "gauged_run", "motion_table", "run", "MAX_PARTICLES", "ForcedHeaveSetup", "group_velocity",
           "lattice_offsets", "return_times", "setup", "tank_size"]
