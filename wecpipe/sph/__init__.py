"""SPH of the body and its tank: particle sets (particles), solver settings and the C++
Simulation (settings), the run loop (runner), general SPH cases (simulate), axisymmetric ring
split and merge (remesh) and the axisymmetric mode's checks (axiverify).
"""
from .particles import (AXI_COEFH, FLUID, MOVING, WALL, ParticleSet, assemble, box_wall_ghosts, box_walls,
                        hydrostatic_density, lattice, smoothing_length, solid_box, solid_box_ghosts, wall_layers)
from .runner import RunStats, run, run_saving
from .settings import AXI_MOMENTUM, DIFFUSION, LIST_SKIN_AUTO, WALL_FORCE, SolverSettings, make_simulation

__all__ = ["AXI_COEFH", "FLUID", "MOVING", "WALL", "ParticleSet", "assemble", "box_wall_ghosts", "box_walls",
           "hydrostatic_density", "lattice", "smoothing_length", "solid_box", "solid_box_ghosts", "wall_layers",
           "RunStats", "run", "run_saving", "AXI_MOMENTUM", "DIFFUSION", "LIST_SKIN_AUTO", "WALL_FORCE", "SolverSettings",
           "make_simulation"]
