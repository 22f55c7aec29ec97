"""Shared fixtures: coarse BEM solves (seconds), cached in a per-session folder."""
import os

# Run by pytest-xdist (-n N), each worker process runs its SPH on one OpenMP thread: N small runs
# side by side use the cores better than one run on N threads. Set before the core loads.
if "PYTEST_XDIST_WORKER" in os.environ:
    os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np
import pytest

from wecpipe.cases import parse_case

# The files of a few minutes of SPH each, longest first: with --dist loadfile the workers take
# whole files in collection order, and a long file collected last leaves the other worker idle
LONG_FILES = ("test_waves.py", "test_floating.py", "test_axisymmetric_body.py", "test_forced_heave_physics.py",
              "test_runs.py", "test_remesh.py", "test_forced_heave.py", "test_axisymmetric.py", "test_fuzz_options.py")


def pytest_collection_modifyitems(items):
    rank = {name: i for i, name in enumerate(LONG_FILES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(LONG_FILES)))   # stable within a file

COARSE_CYLINDER = """
name = "coarse_cylinder"
[body]
shape = "cylinder"
diameter = 0.3
draft = 0.28
drag_coefficient = 1.5
[water]
depth = "inf"
[bem]
panel_size = 0.05
omega_min = 1.0
omega_max = 16.0
n_omega = 30
[waves]
height = 0.15
period = 1.2
rao_period_start = 0.6
rao_period_stop = 3.0
rao_n = 30
[pto]
damping = 35.0
linear_stop = 300.0
coulomb_stop = 16.0
n = 101
[time_domain]
periods = 30
ramp_periods = 5
"""


@pytest.fixture(scope="session", autouse=True)
def _cache(tmp_path_factory):
    d = tmp_path_factory.mktemp("bem_cache")
    os.environ["WECPIPE_CACHE"] = str(d)
    yield d


@pytest.fixture(scope="session")
def cyl_case():
    return parse_case(COARSE_CYLINDER, "coarse_cylinder.toml")


@pytest.fixture(scope="session")
def cyl_coeffs(cyl_case):
    from wecpipe.bem import hydro
    coeffs, _ = hydro.bem(cyl_case)
    return coeffs


@pytest.fixture(scope="session")
def cyl_nc(cyl_case, cyl_coeffs, tmp_path_factory):
    """The cached Capytaine NetCDF of the coarse cylinder."""
    from wecpipe.bem import hydro
    return hydro.bem(cyl_case)[1]["path"]


def synthetic_hydro(omega, cd=0.0, height=0.15, waves=True):
    """A Hydro with smooth made-up coefficients of cylinder2's size (no BEM)."""
    from wecpipe.models import freqdomain as fd
    omega = np.asarray(omega, float)
    m = 19.79
    a = 6.0 + 2.0 / (1 + omega ** 2)
    b = 4.0 * omega ** 2 / (1 + 0.05 * omega ** 4)
    k33 = 693.4
    fe = (k33 - omega ** 2 * 3.0) * np.exp(-0.05j * omega) * 0.5 * height
    v0 = fd.wave_vertical_velocity(omega, height, np.inf, 0.14) if waves else 0 * omega
    return fd.Hydro(omega=omega, mass=m, added_mass=a, radiation_damping=b, stiffness=k33, excitation=fe,
                    wave_velocity=v0, drag_factor=fd.drag_factor(1000.0, np.pi * 0.15 ** 2, cd))
