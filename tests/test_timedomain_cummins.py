"""Time-domain Cummins model (SPEC section 4) against closed forms and [FD-1]."""
import math

import numpy as np
import pytest

from wecpipe import _core
from wecpipe.models import freqdomain as fd
from wecpipe.models import sweeps
from wecpipe.models import timedomain as td


def test_kernel_transforms_back_to_coefficients(cyl_case, cyl_coeffs):
    # K(t) from B33 transformed back gives B33 and A33 over the solved band within 1 %
    # (SPEC section 4); the error is the kernel truncation and the spline of B33.
    c = cyl_coeffs
    k = td.radiation_kernel(c, 1.2 / 200, cyl_case.time_domain.kernel_duration)
    b_back = td.cosine_transform(k.values, k.dt, c.omega)
    a_back = k.added_mass_inf - td.sine_transform(k.values, k.dt, c.omega) / c.omega
    np.testing.assert_allclose(b_back, c.radiation_damping, atol=0.01 * c.radiation_damping.max())
    np.testing.assert_allclose(a_back, c.added_mass, rtol=0.01)


@pytest.mark.parametrize("b_pto", [0.0, 35.0])
def test_linear_steady_state_matches_fd1(cyl_case, cyl_coeffs, b_pto):
    # Cd = 0, linear PTO: the steady first harmonic equals [FD-1] within 1 % in amplitude and
    # 1 degree in phase (SPEC / issue 4); Heun at 200 steps a period has O(1e-3) phase error.
    # Without PTO the body is lightly damped (decay time 2 (m + A) / B33 ~ 11 periods): run
    # 100 periods so the start-up transient has died to e^-8.
    w = 2 * np.pi / 1.2
    ts = td.simulate(cyl_case, cyl_coeffs, w, 0.15, 0.0, pto="linear", setting=b_pto, periods=100)
    x = td.first_harmonic(ts, ts.heave, 8)
    h = sweeps.hydro_at(cyl_case, cyl_coeffs, np.array([w]), 0.15, 0.0)
    xi = fd.solve_linear(h, b_pto).xi[0]
    np.testing.assert_allclose(abs(x), abs(xi), rtol=0.01)
    assert abs(np.degrees(np.angle(x / xi))) < 1.0


def test_drag_steady_state_close_to_fd5(cyl_case, cyl_coeffs):
    # with drag the describing function [FD-4] is an approximation; for a linear PTO the
    # motion stays nearly harmonic and the two agree within 2 % in amplitude
    w = 2 * np.pi / 1.2
    ts = td.simulate(cyl_case, cyl_coeffs, w, 0.15, 1.5, pto="linear", setting=35.0)
    x = td.first_harmonic(ts, ts.heave, 8)
    h = sweeps.hydro_at(cyl_case, cyl_coeffs, np.array([w]), 0.15, 1.5)
    np.testing.assert_allclose(abs(x), abs(fd.solve_drag(h, 35.0).xi[0]), rtol=0.02)


def test_coulomb_free_oscillator_closed_form():
    # m z'' + K z = -B_c sign(z'), from rest at z0: each half cycle the amplitude drops by
    # 2 B_c / K (4 B_c / K per cycle) and the body stops at the first turning point with
    # |z| <= B_c / K, where static friction holds it (true stick-slip).
    m, k, bc, z0 = 2.0, 50.0, 3.0, 1.0
    p = _core.PtoParams()
    p.friction = bc
    period = 2 * math.pi * math.sqrt(m / k)
    dt = period / 4000
    n = int(6 * period / dt)
    out = _core.cummins_run(m, k, dt, 0.0, p, z0, 0.0, np.zeros(n), np.zeros(n), np.zeros(0))
    z, v = out["z"], out["v"]
    # turning points: where the velocity is zero after moving
    turns = [i for i in range(1, n) if v[i] == 0.0 and v[i - 1] != 0.0]
    amps = np.abs(z[turns])
    expected = []
    a = z0
    while a > bc / k:
        a = a - 2 * bc / k
        expected.append(abs(a))
        if abs(a) <= bc / k:
            break
    # linear interpolation of the turning instant: amplitude error O(dt^2): 1e-4
    np.testing.assert_allclose(amps[:len(expected)], expected, atol=1e-4)
    # it stops for good at the last one and stays there
    stop = turns[len(expected) - 1]
    assert np.all(v[stop:] == 0.0)
    np.testing.assert_allclose(z[stop:], z[stop], atol=0)
    assert abs(z[stop]) <= bc / k + 1e-4


def test_coulomb_latches_briefly_and_locks_above_threshold(cyl_case, cyl_coeffs):
    # below the locking force the body is held at rest for a short part of each turn;
    # far above it the body never moves
    w = 2 * np.pi / 1.2
    ts = td.simulate(cyl_case, cyl_coeffs, w, 0.15, 1.5, pto="coulomb", setting=8.0)
    sl = ts.last_periods(8)
    frac = np.mean(ts.velocity[sl] == 0.0)
    assert 0.0 < frac < 0.2
    ts2 = td.simulate(cyl_case, cyl_coeffs, w, 0.15, 1.5, pto="coulomb", setting=200.0)
    assert np.all(ts2.velocity == 0.0)


@pytest.mark.parametrize("pto,setting", [("linear", 30.0), ("coulomb", 8.0)])
def test_energy_balance(cyl_case, cyl_coeffs, pto, setting):
    # over whole steady periods: wave work in = radiated + drag + PTO, within 1 %
    # (inertia and stiffness terms integrate to zero over a period)
    w = 2 * np.pi / 1.2
    ts = td.simulate(cyl_case, cyl_coeffs, w, 0.15, 1.5, pto=pto, setting=setting)
    sl = ts.last_periods(8)
    v = ts.velocity[sl]
    t = ts.time[sl]
    e_in = np.trapezoid(ts.excitation[sl] * v, t)
    e_rad = -np.trapezoid(ts.radiation[sl] * v, t)
    e_drag = -np.trapezoid(ts.drag[sl] * v, t)
    e_pto = -np.trapezoid(ts.pto_force[sl] * v, t)
    np.testing.assert_allclose(e_rad + e_drag + e_pto, e_in, rtol=0.01)
    assert e_rad > 0 and e_drag > 0 and e_pto > 0


def test_invalid_arguments_raise_value_error():
    p = _core.PtoParams()
    with pytest.raises(ValueError, match="inertia"):
        _core.cummins_run(0.0, 1.0, 0.01, 0.0, p, 0.0, 0.0, np.zeros(3), np.zeros(3), np.zeros(1))
    p.friction = -1.0
    with pytest.raises(ValueError, match="PTO"):
        _core.cummins_run(1.0, 1.0, 0.01, 0.0, p, 0.0, 0.0, np.zeros(3), np.zeros(3), np.zeros(1))


def test_end_stops_limit_the_stroke():
    # a resonant oscillator driven hard: without stops it swings to F/(omega B) = 1 m; stiff end
    # stops at +-0.2 m (penalty 1e5 N/m, 1e3 times K) keep it within 0.2 m plus the penalty
    # penetration sqrt(m v^2 / k_stop) < 1 cm (v < 2 m/s at the stop)
    m, k = 1.0, 100.0
    w = 10.0
    dt = 2 * math.pi / w / 400
    n = 400 * 60
    t = np.arange(n) * dt
    f = 10.0 * np.sin(w * t)
    p = _core.PtoParams()
    p.damping = 1.0
    free = _core.cummins_run(m, k, dt, 0.0, p, 0.0, 0.0, f, np.zeros(n), np.zeros(0))
    assert np.abs(free["z"]).max() > 0.9
    p.stop_low, p.stop_high, p.stop_stiffness, p.stop_damping = -0.2, 0.2, 1e5, 50.0
    held = _core.cummins_run(m, k, dt, 0.0, p, 0.0, 0.0, f, np.zeros(n), np.zeros(0))
    assert 0.19 < np.abs(held["z"]).max() < 0.21
    # a stop too stiff for the step is refused, not integrated into a blow-up
    p.stop_stiffness = 1e7
    with pytest.raises(ValueError, match="too high for the time step"):
        _core.cummins_run(m, k, dt, 0.0, p, 0.0, 0.0, f, np.zeros(n), np.zeros(0))
