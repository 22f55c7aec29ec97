"""Forced-heave analysis (SPEC section 6, [FH-1]..[FH-4]): the Fourier coefficients of the
recorded force and what they give, A33, B33, Cd and KC.
"""
from __future__ import annotations

from ..analysis import fourier
from ..cases import Case
from .experiment import ForcedHeaveRun


def analyse(run_: ForcedHeaveRun, case: Case, n_periods, radiation_damping=None):
    """[FH-1]..[FH-4] over the last n whole periods, KC = 2 pi a / D."""
    return analyse_series(case, run_.setup, {"time": run_.time, "force": run_.force}, n_periods,
                          radiation_damping)


def analyse_series(case: Case, fs, series, n_periods, radiation_damping=None):
    """[FH-1]..[FH-4] of a stored run's series (time, force) of the set-up fs."""
    fit = fourier.fit_harmonics(series["time"], series["force"], fs.omega, n_periods)
    co = fourier.coefficients(fit, omega=fs.omega, amplitude=fs.amplitude, density=case.water.density,
                              gravity=case.water.gravity, area=fs.waterplane, radiation_damping=radiation_damping)
    return fit, co
