"""Frequency-domain heave model, SPEC section 3 ([FD-1] to [FD-9]).

Pure functions on numpy arrays, broadcast over frequencies and PTO settings.
Time convention x(t) = Re{x_hat exp(+i omega t)}; the incident elevation at the
body axis is eta(t) = (H/2) cos(omega t).

The drag-corrected equations [FD-4]/[FD-5] are not solved by a plain fixed
point (which oscillates near resonance) but by an exact reduction to one
monotone scalar equation per point (see :func:`solve_drag`), so every point
converges in a handful of Newton steps. The Coulomb PTO adds an outer
bracketed root find on |v| (see :func:`solve_coulomb`), which neither
crawls near the locking threshold nor misses it.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ConvergenceError

DESCRIBING_FACTOR = 8.0 / (3.0 * np.pi)   # first harmonic of v|v| for v = V cos(wt): (8/3pi) V^2
TOL = 1e-10                               # SPEC: relative tolerance on |xi_hat|


def wavenumber(omega, depth, gravity=9.81):
    """Wave number k from the dispersion relation omega^2 = g k tanh(k d).

    Parameters
    ----------
    omega : array_like
        Angular frequency [rad/s], > 0.
    depth : float
        Water depth [m]; ``inf`` for deep water.
    gravity : float
        [m/s^2].
    """
    omega = np.asarray(omega, dtype=float)
    k_deep = omega ** 2 / gravity
    if not np.isfinite(depth):
        return k_deep
    # Newton on f(k) = k tanh(kd) - k_deep, started from the shallow/deep blend
    k = np.where(k_deep * depth < 1, omega / np.sqrt(gravity * depth), k_deep)
    for _ in range(100):
        t = np.tanh(k * depth)
        f = k * t - k_deep
        df = t + k * depth * (1 - t ** 2)
        dk = f / df
        k = k - dk
        if np.all(np.abs(dk) <= 1e-14 * np.abs(k)):
            break
    return k


def wave_vertical_velocity(omega, height, depth, z_b, gravity=9.81):
    """Complex amplitude of the incident wave's vertical velocity at depth z_b.

    v0_hat = i omega (H/2) exp(-k z_b) in deep water and
    i omega (H/2) sinh(k (d - z_b)) / sinh(k d) at finite depth ([FD-4]).
    z_b : depth below still water [m] (positive down).
    """
    omega = np.asarray(omega, dtype=float)
    k = wavenumber(omega, depth, gravity)
    if np.isfinite(depth):
        shape = np.sinh(k * (depth - z_b)) / np.sinh(k * depth)
    else:
        shape = np.exp(-k * z_b)
    return 1j * omega * (0.5 * height) * shape


@dataclass(frozen=True)
class Hydro:
    """Heave hydrodynamics at the frequencies of interest (arrays broadcast together).

    omega [rad/s], mass [kg], added_mass A33 [kg], radiation_damping B33 [N s/m],
    stiffness K33 [N/m], excitation Fe_hat [N] for the wave of the run (not per
    unit amplitude), wave_velocity v0_hat [m/s], drag_factor
    kappa = (4/(3 pi)) rho A_d Cd [kg/m]. With a Cd(KC) table ([DC-2], models.drag.DragTable)
    drag_factor is kappa per unit Cd and Cd is read at KC = 2 pi |v'| / (omega D), D = diameter.
    """
    omega: np.ndarray
    mass: float
    added_mass: np.ndarray
    radiation_damping: np.ndarray
    stiffness: float
    excitation: np.ndarray
    wave_velocity: np.ndarray
    drag_factor: float
    drag_table: Any = None
    diameter: float = float("nan")

    @property
    def has_drag(self):
        return self.drag_factor > 0 and (self.drag_table is None or max(self.drag_table.cd) > 0)

    def kc_of(self, s, omega=None):
        """KC = 2 pi |xi'| / D of a relative-velocity amplitude s = |v'| ([DC-2]); omega (default
        self.omega) may carry extra axes to broadcast against s."""
        w = self.omega if omega is None else omega
        return 2 * np.pi * np.asarray(s, float) / (w * self.diameter)

    def cd_of(self, s, omega=None):
        """Cd at relative-velocity amplitude s: the table's at its KC, or None for a constant Cd."""
        if self.drag_table is None:
            return None
        w = self.omega if omega is None else omega
        return self.drag_table.cd_at(self.kc_of(s, w), 2 * np.pi / w)

    def kappa(self, s, omega=None):
        """kappa of [FD-4] at relative-velocity amplitude s (constant without a table)."""
        if self.drag_table is None:
            return self.drag_factor
        return self.drag_factor * self.cd_of(s, omega)

    def reactance(self):
        """X = omega (m + A33) - K33 / omega [N s/m]."""
        return self.omega * (self.mass + self.added_mass) - self.stiffness / self.omega


def drag_factor(density, area, cd):
    """kappa = (4/(3 pi)) rho A_d Cd, so that the first harmonic of the Morison
    force is -kappa |v'| v' ([FD-4]) [kg/m]."""
    return 0.5 * density * area * cd * DESCRIBING_FACTOR


@dataclass(frozen=True)
class FDSolution:
    """Converged frequency-domain motion.

    xi : complex heave amplitude [m]; velocity : i omega xi [m/s];
    cf : complex drag damping c_f of [FD-4] [N s/m]; pto_damping : linear or
    equivalent PTO damping used in [FD-5] [N s/m]; power : mean absorbed
    power [W]; stuck : True where a Coulomb PTO locks the body;
    iterations : iterations used (max over points); kc : KC of the relative motion
    ([DC-2]); cd : the Cd used at each point; solutions : how many self-consistent
    motions a point has (1 with a constant Cd; more where a Cd(KC) table falls faster
    than 1/KC, and the smallest is the one returned).
    """
    xi: np.ndarray
    velocity: np.ndarray
    cf: np.ndarray
    pto_damping: np.ndarray
    power: np.ndarray
    stuck: np.ndarray
    iterations: int
    kc: Any = None
    cd: Any = None
    solutions: Any = None


def _name(point_label, i):
    return point_label(i) if callable(point_label) else str(point_label)


def _drag_velocity(hydro: Hydro, b_pto, point_label):
    """Solve Zv v + kappa |v - v0| (v - v0) = Fe for the complex velocity v.

    With Zv = (B33 + b_pto) + i X and v' = v - v0 this is
    (Zv + kappa s) v' = G,  G = Fe - Zv v0,  s = |v'|,
    so s^2 ((a + kappa s)^2 + X^2) = |G|^2 with a = B33 + b_pto >= 0: a
    convex increasing quartic in s >= 0 with exactly one root. Newton from the
    linear solution |G|/|Zv| (an upper bound) converges monotonically. This is
    [FD-4]/[FD-5] solved exactly rather than by a relaxed fixed point.
    """
    if hydro.drag_table is not None:
        return _drag_velocity_table(hydro, b_pto, point_label)
    a = hydro.radiation_damping + b_pto
    x = hydro.reactance()
    kappa = hydro.drag_factor
    zv = a + 1j * x
    v0 = hydro.wave_velocity
    g = hydro.excitation - zv * v0
    gabs2 = np.abs(g) ** 2
    zabs = np.abs(zv)
    a, x, zabs, gabs2 = np.broadcast_arrays(a, x, zabs, gabs2)
    if np.any(zabs == 0) and kappa == 0:
        raise ConvergenceError(f"{_name(point_label, int(np.argmax(zabs.ravel() == 0)))}: "
                               "no damping at all at resonance: the amplitude is unbounded")
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        s = np.where(zabs > 0, np.sqrt(gabs2) / np.where(zabs > 0, zabs, 1), np.sqrt(np.sqrt(gabs2) / max(kappa, 1e-300)))
    it = 0
    if kappa > 0:
        for it in range(1, 200):
            p = a + kappa * s
            f = s * s * (p * p + x * x) - gabs2
            df = 2 * s * (p * p + x * x) + 2 * s * s * p * kappa
            step = np.where(df > 0, f / np.where(df > 0, df, 1), 0.0)
            s_new = np.maximum(s - step, 0.0)
            done = np.abs(s_new - s) <= 1e-14 * np.maximum(s_new, 1e-300)
            s = s_new
            if np.all(done):
                break
        else:
            bad = np.argmax(~done.ravel())
            raise ConvergenceError(f"{_name(point_label, int(bad))}: "
                                   "drag iteration did not converge in 200 Newton steps")
    # v = v' + v0 = (Fe + kappa s v0) / (Zv + kappa s): no cancellation when Zv is large
    v = (hydro.excitation + kappa * s * v0) / (zv + kappa * s)
    vrel = v - v0
    return v, vrel, it, np.ones(np.shape(v), int)


SCAN_PER_DECADE = 20    # grid of the root scan with a Cd(KC) table, plus the table's own knots
SCAN_DECADES = 14


def _drag_velocity_table(hydro: Hydro, b_pto, point_label):
    """[FD-4]/[FD-5] with Cd from a table at the KC of the point's own relative motion ([DC-2]).

    The scalar equation of _drag_velocity becomes g(s) = s |Zv + kappa(s) s| - |G| = 0 with
    kappa(s) = kappa_1 Cd(KC(s)). g(0) < 0 and g >= 0 at the linear bound |G|/|Zv|, so a root
    exists; it is unique while Cd s grows with s, but a table that falls faster than 1/KC can
    give several. All are found by a scan of g over 14 decades below the bound (20 points a
    decade and the table's knots, between which Cd is smooth) and the smallest is refined by
    bisection to round-off; the count is returned so callers can report the point.
    """
    a = np.asarray(hydro.radiation_damping + b_pto, float)
    x = hydro.reactance()
    zv = a + 1j * x
    v0 = hydro.wave_velocity
    g_abs = np.abs(hydro.excitation - zv * v0)
    zv, v0, g_abs, w = np.broadcast_arrays(zv, v0, g_abs, hydro.omega)
    k_min = hydro.drag_factor * min(hydro.drag_table.cd)
    zabs = np.abs(zv)
    if np.any((zabs == 0) & (k_min == 0)):
        raise ConvergenceError(f"{_name(point_label, int(np.argmax(zabs.ravel() == 0)))}: "
                               "no damping at resonance and a zero Cd in the table: the amplitude is unbounded")
    with np.errstate(divide="ignore"):
        s_up = np.minimum(np.where(zabs > 0, g_abs / np.where(zabs > 0, zabs, 1), np.inf),
                          np.sqrt(g_abs / k_min) if k_min > 0 else np.inf)
    s_up = np.maximum(s_up, 1e-300) * (1 + 1e-12)

    def g(s, zz=zv, gg=g_abs, ww=w):
        return s * np.abs(zz + hydro.kappa(s, ww) * s) - gg

    n_grid = SCAN_PER_DECADE * SCAN_DECADES + 1
    grid = s_up[..., None] * np.logspace(-SCAN_DECADES, 0, n_grid)
    knots = np.asarray(hydro.drag_table.kc)[None, :] * (w.reshape(-1, 1) * hydro.diameter / (2 * np.pi))
    knots = knots.reshape(w.shape + (-1,))
    grid = np.sort(np.concatenate([grid, np.clip(knots, grid[..., :1], grid[..., -1:])], axis=-1), axis=-1)
    ge = g(grid, zv[..., None], g_abs[..., None], w[..., None]) >= 0
    change = ~ge[..., :-1] & ge[..., 1:]
    n_sol = np.maximum((ge[..., 1:] != ge[..., :-1]).sum(axis=-1), 1)
    first = np.argmax(change, axis=-1)
    lo = np.take_along_axis(grid, first[..., None], -1)[..., 0]
    hi = np.take_along_axis(grid, first[..., None] + 1, -1)[..., 0]
    lo = np.where(ge[..., 0], 0.0, lo)          # g >= 0 already at the grid's start: s ~ 0
    hi = np.where(ge[..., 0], grid[..., 0], hi)
    it = 0
    for it in range(1, 200):   # bisection: the bracket halves each step, 1.12 -> 1e-16 in ~50
        mid = 0.5 * (lo + hi)
        up = g(mid) >= 0
        hi = np.where(up, mid, hi)
        lo = np.where(up, lo, mid)
        if np.all(hi - lo <= 1e-16 * hi):
            break
    s = hi
    kap = hydro.kappa(s, w)
    v = (hydro.excitation + kap * s * v0) / (zv + kap * s)
    return v, v - v0, it, n_sol


def solve_linear(hydro: Hydro, pto_damping) -> FDSolution:
    """[FD-1]/[FD-2] (drag ignored whatever hydro.drag_factor says).

    xi = Fe / (-omega^2 (m + A33) + K33 + i omega (B33 + B_pto)).
    """
    w = hydro.omega
    z = -w ** 2 * (hydro.mass + hydro.added_mass) + hydro.stiffness + 1j * w * (hydro.radiation_damping + pto_damping)  # [FD-1]
    xi = hydro.excitation / z
    v = 1j * w * xi
    power = 0.5 * pto_damping * w ** 2 * np.abs(xi) ** 2   # [FD-2]
    zero = np.zeros(np.broadcast(xi, pto_damping).shape)
    return FDSolution(xi, v, zero + 0j, np.broadcast_to(pto_damping, xi.shape).astype(float),
                      power, zero.astype(bool), 1)


def _label(hydro, b_pto, what):
    w = np.broadcast_to(hydro.omega, np.broadcast(hydro.omega, b_pto).shape).ravel()
    b = np.broadcast_to(b_pto, w.shape).ravel() if np.ndim(b_pto) else np.full(w.shape, b_pto)

    def f(i):
        return f"{what} at period {2 * np.pi / w[i]:.6g} s, PTO setting {b[i]:.6g}"
    return f


def cf_of(hydro: Hydro, v, vrel):
    """[FD-4]: c_f = (4/(3 pi)) rho A_d Cd |v'| v'/v (complex) [N s/m]."""
    with np.errstate(divide="ignore", invalid="ignore"):
        cf = hydro.kappa(np.abs(vrel)) * np.abs(vrel) * np.where(np.abs(v) > 0, vrel / np.where(np.abs(v) > 0, v, 1), 1.0)
    return cf


def solve_drag(hydro: Hydro, pto_damping) -> FDSolution:
    """Drag-corrected model [FD-4]/[FD-5] with a linear PTO, and power [FD-2].

    Parameters
    ----------
    hydro : Hydro
        Coefficients and wave (hydro.drag_factor = 0 reduces it to [FD-1]).
    pto_damping : array_like
        Linear PTO damping B_pto [N s/m], broadcast against hydro.omega.
    """
    pto_damping = np.asarray(pto_damping, dtype=float)
    v, vrel, it, n_sol = _drag_velocity(hydro, pto_damping, _label(hydro, pto_damping, "drag-corrected model"))
    w = hydro.omega
    xi = v / (1j * w)
    cf = cf_of(hydro, v, vrel)
    _check_fixed_point(hydro, xi, cf, pto_damping, "drag-corrected model")
    power = 0.5 * pto_damping * w ** 2 * np.abs(xi) ** 2   # [FD-2]
    return FDSolution(xi, v, cf, np.broadcast_to(pto_damping, xi.shape).astype(float), power,
                      np.zeros(xi.shape, bool), it, *_kc_cd(hydro, vrel), n_sol)


def _kc_cd(hydro, vrel):
    """KC of the relative motion and the Cd used there ([DC-2]; a constant Cd's is nan)."""
    s = np.abs(vrel)
    kc = hydro.kc_of(s) if np.isfinite(hydro.diameter) else np.full(np.shape(s), np.nan)
    cd = hydro.cd_of(s)
    return kc, (np.full(np.shape(s), np.nan) if cd is None else np.broadcast_to(cd, np.shape(s)))


def _check_fixed_point(hydro, xi, cf, b_pto, what):
    """Residual of [FD-5] with c_f from [FD-4]: the SPEC's 1e-10 on |xi|."""
    w = hydro.omega
    den = (-w ** 2 * (hydro.mass + hydro.added_mass) + hydro.stiffness - w * cf.imag
           + 1j * w * (hydro.radiation_damping + b_pto + cf.real))   # [FD-5]
    with np.errstate(divide="ignore", invalid="ignore"):
        xi2 = np.where(den != 0, hydro.excitation / np.where(den != 0, den, 1), 0)
    err = np.abs(xi2 - xi) / np.maximum(np.abs(xi), 1e-300)
    err = np.where(np.abs(xi) == 0, 0, err)
    if np.any(err > TOL):
        i = int(np.argmax(err))
        lab = _label(hydro, b_pto, what)(i)
        raise ConvergenceError(f"{lab}: [FD-5] residual {err.ravel()[i]:.2e} > {TOL:g}")


def _illinois(h, lo, hi, h_lo, h_hi, active, logu, label):
    """Illinois regula falsi on h(log u), vectorised, where `active`, over the bracket [lo, hi]
    with h_lo > 0 > h_hi; returns (log u, iterations). Elsewhere logu is returned as given."""
    a, b, fa, fb = lo.copy(), hi.copy(), h_lo.copy(), h_hi.copy()
    side = np.zeros(np.shape(lo), int)
    it = 0
    for it in range(1, 300):
        c = np.where(active, (a * fb - b * fa) / np.where(fb - fa != 0, fb - fa, 1), a)
        fc = h(c)
        left = fc * fb > 0        # root between a and c
        a_new = np.where(left, a, c)
        fa_new = np.where(left, fa, fc)
        b_new = np.where(left, c, b)
        fb_new = np.where(left, fc, fb)
        # Illinois: halve the stale end's value when the same side is kept twice
        fa_new = np.where(left & (side == -1), fa_new * 0.5, fa_new)
        fb_new = np.where(~left & (side == 1), fb_new * 0.5, fb_new)
        side = np.where(left, -1, 1)
        a, fa = np.where(active, a_new, a), np.where(active, fa_new, fa)
        b, fb = np.where(active, b_new, b), np.where(active, fb_new, fb)
        logu = np.where(active, c, logu)
        # log-space tolerances: 1e-12 on log|v| is 1e-12 relative on |xi|, well inside the SPEC's 1e-10
        conv = np.abs(fc) < 1e-12
        active = active & ~conv & (np.abs(b - a) > 1e-12)
        if not np.any(active):
            return logu, it
    i = int(np.argmax(active.ravel()))
    raise ConvergenceError(f"{label(i)}: equivalent-damping iteration did not converge")


def solve_coulomb(hydro: Hydro, friction) -> FDSolution:
    """Coulomb PTO F = -B_c sign(v) through its equivalent damping [FD-7], with drag.

    B_eq = 4 B_c / (pi omega |xi|) is used as B_pto in [FD-5]. With u = |v|
    the problem is h(u) = |v(B_eq(u))| - u = 0: h ~ u (|F_eff|/(4 B_c/pi) - 1)
    as u -> 0 and h < 0 for large u. Where h(0+) <= 0 the PTO force exceeds
    what the wave can supply and the body sticks (xi = 0, P = 0, stuck = True).
    Otherwise the root is bracketed and found by the Illinois method in log u.
    Locking is decided exactly from the limit u -> 0: the body moves iff
    |Fe + kappa |v0| v0| > 4 B_c / pi.
    Power [FD-8]: P = (2/pi) B_c omega |xi|.

    Parameters
    ----------
    friction : array_like
        Coulomb force B_c [N], broadcast against hydro.omega.
    """
    bc = np.asarray(friction, dtype=float)
    shape = np.broadcast(hydro.omega, bc).shape
    bc = np.broadcast_to(bc, shape)
    label = _label(hydro, bc, "Coulomb PTO")
    beta = 4.0 * bc / np.pi

    def h(logu):
        u = np.exp(logu)
        v = _drag_velocity(hydro, beta / u, label)[0]
        return np.log(np.maximum(np.abs(v), 1e-300)) - logu

    v_free = _drag_velocity(hydro, np.zeros(shape), label)[0]
    u_hi = np.maximum(np.abs(v_free), 1e-300)
    lo = np.log(u_hi) - 40.0   # 1e-17 of the free motion
    hi = np.log(u_hi) + 1e-9
    # Locking: as u -> 0, v -> u (Fe + kappa |v0| v0) / beta, so the body moves
    # iff the first-harmonic wave force on the body at rest exceeds 4 B_c / pi.
    v0_abs = np.abs(hydro.wave_velocity)
    f_rest = np.abs(hydro.excitation + hydro.kappa(v0_abs) * v0_abs * hydro.wave_velocity)
    moving = (bc == 0) | (np.broadcast_to(f_rest, shape) > beta)
    h_lo = np.where(moving, h(lo), 1.0)
    h_hi = h(hi)
    logu = np.where(bc == 0, np.log(u_hi), hi)
    active = moving & (bc > 0)
    logu, it = _illinois(h, lo, hi, h_lo, h_hi, active, logu, label)
    u = np.exp(logu)
    with np.errstate(divide="ignore"):
        b_eq = np.where(moving & (bc > 0), beta / u, np.where(bc == 0, 0.0, np.inf))   # [FD-7]
    v, vrel, _, n_sol = _drag_velocity(hydro, np.where(np.isfinite(b_eq), b_eq, 0.0), label)
    v = np.where(moving, v, 0)
    vrel = np.where(moving, vrel, -hydro.wave_velocity)
    w = hydro.omega
    xi = v / (1j * w)
    cf = np.where(moving, cf_of(hydro, v, vrel), 0)
    if np.any(moving):
        _check_fixed_point(hydro, np.where(moving, xi, 0), cf, np.where(moving & np.isfinite(b_eq), b_eq, 0), "Coulomb PTO")
    power = 2.0 / np.pi * bc * w * np.abs(xi)   # [FD-8]
    return FDSolution(xi, v, cf, b_eq, power, ~moving, it, *_kc_cd(hydro, vrel), np.where(moving, n_sol, 1))


def optimal_linear_damping(hydro: Hydro, max_iter=500):
    """[FD-6] (reduces to [FD-3] without drag), iterated to self-consistency.

    B_opt = sqrt((B33 + Re c_f)^2 + (omega (m + A33) - (K33 - omega Im c_f)/omega)^2)
    with c_f from the motion at B_pto = B_opt. Returns (B_opt, solution at B_opt).
    """
    x0 = hydro.reactance()
    b = np.sqrt(hydro.radiation_damping ** 2 + x0 ** 2)    # [FD-3]
    sol = solve_drag(hydro, b)
    if not hydro.has_drag:
        return b, sol
    for i in range(max_iter):
        cf = sol.cf
        b_new = np.sqrt((hydro.radiation_damping + cf.real) ** 2
                        + (hydro.omega * (hydro.mass + hydro.added_mass)
                           - (hydro.stiffness - hydro.omega * cf.imag) / hydro.omega) ** 2)   # [FD-6]
        b_new = 0.5 * (b + b_new)    # relaxed: the plain map can oscillate
        done = np.all(np.abs(b_new - b) <= 1e-12 * np.abs(b_new))
        b = b_new
        sol = solve_drag(hydro, b)
        if done:
            return b, sol
    raise ConvergenceError("optimal damping [FD-6] did not reach self-consistency in "
                           f"{max_iter} iterations at period(s) {np.atleast_1d(2 * np.pi / hydro.omega)}")


def optimal_coulomb_force(hydro: Hydro):
    """[FD-9]: B_c,opt = (pi/4) omega |xi| B_opt, with B_opt and xi from [FD-6]."""
    b_opt, sol = optimal_linear_damping(hydro)
    return np.pi / 4.0 * hydro.omega * np.abs(sol.xi) * b_opt


def refine_argmax(func, grid, values, passes=4, points=65):
    """Maximum of a sampled curve, refined by zooming: `passes` vectorised evaluations of
    `points` values between the neighbours of the current best point (each pass shrinks
    the bracket by points/2). `func` maps an array of settings to an array of values.
    Returns (x_max, f_max)."""
    values = np.asarray(values, float)
    i = int(np.nanargmax(values))
    best_x, best_f = float(grid[i]), float(values[i])
    lo = grid[max(i - 1, 0)]
    hi = grid[min(i + 1, len(grid) - 1)]
    for _ in range(passes):
        if not hi > lo:
            break
        xs = np.linspace(lo, hi, points)
        fs = np.asarray(func(xs), float)
        j = int(np.nanargmax(fs))
        if fs[j] >= best_f:
            best_x, best_f = float(xs[j]), float(fs[j])
        lo, hi = xs[max(j - 1, 0)], xs[min(j + 1, points - 1)]
    return best_x, best_f
