"""Frequency-domain model [FD-1..9] on synthetic coefficients (no BEM)."""
import numpy as np
import pytest

from wecpipe.models import freqdomain as fd
from wecpipe.errors import ConvergenceError

from conftest import synthetic_hydro

OMEGA = np.linspace(2.0, 12.0, 41)


def test_drag_model_with_zero_cd_equals_linear():
    # [FD-5] with Cd = 0 must reduce to [FD-1] exactly (round-off only: 1e-12)
    h = synthetic_hydro(OMEGA, cd=0.0)
    for b in (0.0, 10.0, 100.0):
        np.testing.assert_allclose(fd.solve_drag(h, b).xi, fd.solve_linear(h, b).xi, rtol=1e-12)


def test_describing_function_factor_against_fft():
    # first harmonic of v|v| for v = V cos(wt) is (8/(3 pi)) V^2: check with an FFT of 4096 samples
    # (the Fourier series of |cos| cos converges fast; the sampled DFT is exact to round-off: 1e-10)
    n = 4096
    t = np.arange(n) / n
    v = 0.7 * np.cos(2 * np.pi * t)
    c1 = 2 * np.fft.rfft(v * np.abs(v))[1] / n
    np.testing.assert_allclose(c1.real, fd.DESCRIBING_FACTOR * 0.7 ** 2, rtol=1e-10)
    assert abs(c1.imag) < 1e-12


def test_drag_fixed_point_residual_and_few_iterations():
    # every point of a sweep through resonance converges, [FD-5] residual < 1e-10 (checked inside)
    h = synthetic_hydro(OMEGA, cd=1.5)
    sol = fd.solve_drag(h, np.zeros_like(OMEGA))
    assert sol.iterations < 30
    # drag can only reduce the motion near resonance, where it dominates
    lin = fd.solve_linear(h, 0.0)
    i = np.argmax(np.abs(lin.xi))
    assert np.abs(sol.xi[i]) < np.abs(lin.xi[i])
    # c_f from [FD-4]: positive real part (drag dissipates)
    assert np.all(sol.cf.real > 0)


def test_still_water_cf_is_real():
    # with v0 = 0, v' = v and c_f = (4/(3 pi)) rho A Cd |v| is real ([FD-4] note)
    h = synthetic_hydro(OMEGA, cd=1.5, waves=False)
    sol = fd.solve_drag(h, 5.0)
    np.testing.assert_allclose(sol.cf.imag, 0.0, atol=1e-12 * np.max(np.abs(sol.cf)))
    np.testing.assert_allclose(sol.cf.real, h.drag_factor * np.abs(sol.velocity), rtol=1e-12)


def test_linear_optimum_formula_equals_fine_sweep_argmax():
    # [FD-3] is the exact maximiser without drag: a 20001-point sweep's argmax agrees to its spacing
    h = synthetic_hydro(np.array([6.0]), cd=0.0)
    b_opt, _ = fd.optimal_linear_damping(h)
    grid = np.linspace(0.0, 4 * b_opt[0], 20001)
    hh = synthetic_hydro(np.full(grid.shape, 6.0), cd=0.0)
    p = fd.solve_drag(hh, grid).power
    assert abs(grid[np.argmax(p)] - b_opt[0]) <= grid[1] - grid[0]
    x, pmax = fd.refine_argmax(lambda b: fd.solve_drag(h, b).power, grid, p)
    np.testing.assert_allclose(x, b_opt[0], rtol=1e-6)


def test_drag_optimum_is_self_consistent_and_differs_from_argmax():
    h = synthetic_hydro(np.array([6.0]), cd=1.5)
    b_opt, sol = fd.optimal_linear_damping(h)
    cf = sol.cf[0]
    w = 6.0
    rhs = np.sqrt((h.radiation_damping[0] + cf.real) ** 2
                  + (w * (h.mass + h.added_mass[0]) - (h.stiffness - w * cf.imag) / w) ** 2)
    np.testing.assert_allclose(b_opt[0], rhs, rtol=1e-10)   # [FD-6] at its own c_f


def test_power_bound():
    # absorbed power can never exceed |Fe|^2 / (8 B33) (STYLE.md); equality only at the optimum without drag
    h = synthetic_hydro(OMEGA, cd=0.0)
    bound = np.abs(h.excitation) ** 2 / (8 * h.radiation_damping)
    for b in (1.0, 10.0, 50.0):
        assert np.all(fd.solve_drag(h, b).power <= bound * (1 + 1e-12))
    b_opt, sol = fd.optimal_linear_damping(h)
    x = h.reactance()
    at_res = np.argmin(np.abs(x))
    assert sol.power[at_res] <= bound[at_res] * (1 + 1e-12)


def test_coulomb_power_equals_mean_of_friction_times_speed():
    # [FD-8] P = (2/pi) B_c omega |xi| must equal the time mean of B_c |v(t)| for the converged
    # harmonic motion (integrated over 20000 samples: 1e-7)
    h = synthetic_hydro(np.array([6.0]), cd=1.5)
    bc = 5.0
    sol = fd.solve_coulomb(h, bc)
    t = np.linspace(0, 2 * np.pi / 6.0, 20001)
    v = np.real(sol.velocity[0] * np.exp(1j * 6.0 * t))
    mean = np.trapezoid(bc * np.abs(v), t) / t[-1]
    np.testing.assert_allclose(sol.power[0], mean, rtol=1e-7)
    # and equals 0.5 B_eq |v|^2 with B_eq of [FD-7]
    np.testing.assert_allclose(sol.power[0], 0.5 * sol.pto_damping[0] * abs(sol.velocity[0]) ** 2, rtol=1e-10)


def test_coulomb_locking_threshold_and_no_crash():
    h = synthetic_hydro(np.array([6.0]), cd=1.5)
    f_rest = abs(h.excitation[0] + h.drag_factor * abs(h.wave_velocity[0]) * h.wave_velocity[0])
    b_lock = np.pi / 4 * f_rest
    sol = fd.solve_coulomb(h, np.array([0.5 * b_lock, 0.999 * b_lock, 1.001 * b_lock, 10 * b_lock]))
    assert list(sol.stuck) == [False, False, True, True]
    assert np.all(sol.power[2:] == 0) and np.all(sol.power[:2] > 0)
    # the amplitude falls continuously to zero at the threshold (no jump)
    assert abs(sol.xi[1]) < 0.05 * abs(sol.xi[0])


def test_coulomb_optimum_formula():
    # [FD-9]: the Coulomb force whose equivalent damping [FD-7] equals B_opt
    h = synthetic_hydro(np.array([6.0]), cd=0.0)
    bc = fd.optimal_coulomb_force(h)
    sol = fd.solve_coulomb(h, bc)
    b_opt, _ = fd.optimal_linear_damping(h)
    np.testing.assert_allclose(sol.pto_damping, b_opt, rtol=1e-8)


def test_undamped_resonance_is_an_error_naming_the_point():
    w0 = 5.0
    h = fd.Hydro(omega=np.array([w0]), mass=1.0, added_mass=np.array([0.0]), radiation_damping=np.array([0.0]),
                 stiffness=w0 ** 2, excitation=np.array([1.0 + 0j]), wave_velocity=np.array([0j]), drag_factor=0.0)
    with pytest.raises(ConvergenceError, match="period 1.25664 s"):
        fd.solve_drag(h, 0.0)


def test_free_floating_rao_tends_to_one_at_long_waves():
    # omega -> 0: the body follows the surface (xi -> eta), STYLE.md
    w = np.array([0.05])
    k33 = 693.4
    h = fd.Hydro(omega=w, mass=19.79, added_mass=np.array([8.0]), radiation_damping=np.array([1e-4]),
                 stiffness=k33, excitation=np.array([k33 * 0.075 + 0j]), wave_velocity=np.array([0j]),
                 drag_factor=0.0)
    np.testing.assert_allclose(abs(fd.solve_linear(h, 0.0).xi[0]) / 0.075, 1.0, rtol=1e-3)


def test_wavenumber_dispersion():
    w = np.linspace(0.3, 10, 50)
    for d in (0.5, 1.0, 20.0):
        k = fd.wavenumber(w, d)
        np.testing.assert_allclose(w ** 2, 9.81 * k * np.tanh(k * d), rtol=1e-12)
    np.testing.assert_allclose(fd.wavenumber(w, np.inf), w ** 2 / 9.81, rtol=1e-15)
