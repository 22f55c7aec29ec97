// Weakly compressible SPH terms, one small function each (SPEC section 5).
#pragma once

#include <cmath>

namespace wec::sph {

// [SPH-6] Tait equation of state: P = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma, gamma = 7.
// (All terms are templates on the floating-point type: the solver uses double; the
// precision study evaluates them in float.)
template <class T>
inline T pressure(T rho, T rho0, T b) {
    T r = rho / rho0;
    T r2 = r * r, r4 = r2 * r2;
    return b * (r4 * r2 * r - T(1));
}

// [SPH-3] Monaghan artificial viscosity Pi_ab (only for approaching pairs, v_ab . r_ab < 0):
// Pi_ab = -alpha cbar mu_ab / rhobar, mu_ab = h v_ab.r_ab / (r^2 + eta^2). Monaghan (1992).
template <class T>
inline T artificial_viscosity(T vr, T r2, T h, T eta2, T alpha, T cbar, T rhobar) {
    if (vr >= T(0) || alpha == T(0)) return T(0);
    T mu = h * vr / (r2 + eta2);
    return -alpha * cbar * mu / rhobar;
}

// [SPH-5] density-diffusion pair term (without the 2 delta h c0 factor and with
// dynamic densities for Fourtakas et al. 2019):
//   (rhoD_b - rhoD_a) (r_ba . grad_a W_ab) / (r^2 + eta^2) (m_b / rho_b).
// With grad_a W_ab = r_ab F (F < 0), r_ba . grad_a W_ab = -r^2 F > 0: a particle
// denser than its neighbours loses density.
template <class T>
inline T diffusion_term(T drho_dyn, T r2, T fk, T eta2, T mb, T rhob) {
    return drho_dyn * (-r2 * fk) / (r2 + eta2) * (mb / rhob);
}

// Hydrostatic density difference rhoH_b - rhoH_a for Fourtakas et al. (2019):
// rho0 ((1 + rho0 g (z_a - z_b) / B)^(1/gamma) - 1).
// x = rho0 g dz / B is about 1e-3 for neighbours (dz < 2h, c0 >= 10 sqrt(g d)), so the
// binomial series to third order (relative error 2e-5 at |x| = 0.05, 4e-10 at 1e-3)
// replaces std::pow on the hot path; larger |x| falls back to pow.
// The series alone, rho0 ((1 + x)^(1/7) - 1) to third order in x (the pair loop calls it
// without branches and puts the rare |x| > 0.05 right afterwards).
template <class T>
inline T hydrostatic_series(T x, T rho0) {
    return rho0 * x * (T(1) / T(7) + x * (T(-3) / T(49) + x * (T(13) / T(343))));
}

template <class T>
inline T hydrostatic_density_difference(T za, T zb, T rho0, T g, T b) {
    const T x = rho0 * g * (za - zb) / b;
    if (std::fabs(x) > T(0.05)) return rho0 * (std::pow(T(1) + x, T(1) / T(7)) - T(1));
    return hydrostatic_series(x, rho0);
}

}  // namespace wec::sph
