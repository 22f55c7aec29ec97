"""Fourier analysis of forced-heave records ([FH-1]..[FH-4]) on synthetic forces."""
import numpy as np
import pytest

from wecpipe.analysis import fourier
from wecpipe.errors import InputError

W, A, RHO, G, AREA = 2 * np.pi / 1.2, 0.1, 1000.0, 9.81, np.pi * 0.15 ** 2


def synthetic(t, added_mass=6.1, damping=4.0, cd=1.5, noise=0.0, seed=0):
    """F = -K33 z - A33 z'' - B33 z' - 0.5 rho A_d Cd |z'| z' + buoyancy + higher harmonics."""
    z = A * np.sin(W * t)
    v = A * W * np.cos(W * t)
    acc = -A * W ** 2 * np.sin(W * t)
    f = (RHO * G * AREA * 0.28 - RHO * G * AREA * z - added_mass * acc - damping * v
         - 0.5 * RHO * AREA * cd * np.abs(v) * v)
    # second and fourth harmonics (orthogonal to the first over whole periods)
    f += 3.0 * np.sin(2 * W * t + 0.3) + 1.0 * np.cos(4 * W * t)
    if noise:
        f += noise * np.random.default_rng(seed).normal(size=t.shape)
    return f


def test_recovers_known_coefficients_to_1e8():
    # exact on a fine uniform grid: the drag term v|v| has odd harmonics; its first one is
    # (8/(3 pi)) V^2, exactly what [FH-4] inverts. Trapezoid over whole periods of a smooth
    # periodic signal converges spectrally; v|v| has a kink, so 200001 samples per period are
    # used to reach 1e-8. A noise of 1e-9 N is invisible at that level.
    n_per = 200000
    t = np.arange(0, 6 * n_per + 1) * (2 * np.pi / W) / n_per
    f = synthetic(t, noise=1e-9)
    fit = fourier.fit_harmonics(t, f, W, 3)
    co = fourier.coefficients(fit, omega=W, amplitude=A, density=RHO, gravity=G, area=AREA, radiation_damping=4.0)
    np.testing.assert_allclose(co.added_mass, 6.1, rtol=1e-8)
    np.testing.assert_allclose(co.drag_coefficient, 1.5, rtol=1e-8)
    # without drag, [FH-3] gives B33
    co0 = fourier.coefficients(fourier.fit_harmonics(t, synthetic(t, cd=0.0), W, 3), omega=W, amplitude=A,
                               density=RHO, gravity=G, area=AREA)
    np.testing.assert_allclose(co0.radiation_damping, 4.0, rtol=1e-8)
    assert co.spread["added_mass"] < 1e-8 * 6.1


def test_noisy_record_spread_reports_uncertainty():
    t = np.linspace(0, 6 * 1.2, 6 * 2000 + 1)
    co = fourier.coefficients(fourier.fit_harmonics(t, synthetic(t, noise=0.5), W, 3), omega=W, amplitude=A,
                              density=RHO, gravity=G, area=AREA, radiation_damping=4.0)
    # noise of 0.5 N against a drag first harmonic of ~2.7 N: Cd within 5 %, a non-zero spread
    np.testing.assert_allclose(co.drag_coefficient, 1.5, rtol=0.05)
    assert 0 < co.spread["drag_coefficient"] < 0.1


def test_partial_period_is_trimmed_or_rejected():
    t = np.linspace(0, 3.5 * 1.2, 7001)
    f = synthetic(t)
    fit = fourier.fit_harmonics(t, f, W, 3)          # trims the last half period
    assert list(fit.periods) == [0, 1, 2]
    with pytest.raises(InputError, match="not on a whole period"):
        fourier.fit_harmonics(t, f, W, 3, trim=False)
    with pytest.raises(InputError, match="fewer than 4 whole periods"):
        fourier.fit_harmonics(t, f, W, 4)
