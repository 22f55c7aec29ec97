"""wecpipe: heaving wave-energy converters with drag and real PTOs.

BEM (Capytaine) coefficients, the drag-corrected frequency-domain model, a
Cummins time-domain model and a weakly compressible SPH solver, tied together.
"""
import os as _os

__version__ = "0.1.0"

# OpenMP threads that wait by sleeping, not spinning: libgomp's default spin-wait made a run
# beside one other busy process 2 to 3 times slower, passive waiting costs about 6 % alone
# (benchmarks/omp_sharing.py). Set before the C++ core loads libgomp; OMP_WAIT_POLICY=active
# in the environment keeps the spinning for a machine of one's own.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
