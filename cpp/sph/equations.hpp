// Weakly compressible SPH terms (SPEC section 5), each written once as an inline template
// on the floating-point type: the solver's loops (the SIMD gather loop, the half-pair pass,
// the boundary pairs) call them in double, the precision study in float. Names: a, b the
// pair's particles; r2 = |r_ab|^2; F the kernel factor of [SPH-1] (grad_a W_ab = r_ab F);
// vr = v_ab . r_ab; inv_r2e = 1 / (r2 + eta^2).
#pragma once

#include <cmath>

namespace wec::sph {

// [SPH-6] Tait equation of state: P = B ((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma, gamma = 7.
template <class T>
inline T pressure(T rho, T rho0, T b) {
    T r = rho / rho0;
    T r2 = r * r, r4 = r2 * r2;
    return b * (r4 * r2 * r - T(1));
}

// [SPH-3] mu_ab = h v_ab . r_ab / (r^2 + eta^2) (Monaghan 1992).
template <class T>
inline T viscosity_mu(T h, T vr, T inv_r2e) {
    return h * vr * inv_r2e;
}

// The same where no other term of the pair shares 1 / (r^2 + eta^2) (the boundary pairs).
template <class T>
inline T viscosity_mu(T h, T vr, T r2, T eta2) {
    return h * vr / (r2 + eta2);
}

// [SPH-3] Pi_ab = -alpha_ab c0 mu_ab / rhobar for approaching pairs (vr < 0), 0 otherwise,
// written as avc mu_ab / (rho_a + rho_b) with avc = -2 c0 alpha_ab (Monaghan 1992).
template <class T>
inline T viscosity_pi(T vr, T mu, T avc, T rho_sum) {
    return vr < T(0) ? avc * mu / rho_sum : T(0);
}

// [SPH-5]'s pair factor 2 delta h c0 (r_ba . grad_a W_ab) / (r^2 + eta^2) = dif (-r2 F) inv_r2e,
// symmetric in a and b; positive (F < 0), so a particle denser than its neighbours loses density.
template <class T>
inline T diffusion_factor(T dif, T r2, T fk, T inv_r2e) {
    return dif * (-r2 * fk) * inv_r2e;
}

// [SPH-4], one pair's share of drho_a/dt in the m_b form: m_b v_ab . grad_a W_ab.
template <class T>
inline T mass_flux(T mb, T vr, T fk) {
    return mb * vr * fk;
}

// [SPH-4] with [SPH-5]: the mass flux plus the diffusion factor times the dynamic density
// difference rhoD_b - rhoD_a times V_b = m_b / rho_b.
template <class T>
inline T continuity_pair(T mb, T vr, T fk, T kd, T drho_dyn, T vol_b) {
    return mass_flux(mb, vr, fk) + kd * drho_dyn * vol_b;
}

// [SPH-2] area form of the pressure term: (P_a + P_b) / (rho_a rho_b).
template <class T>
inline T area_pressure(T pa, T pb, T inv_rhoa, T inv_rhob) {
    return (pa + pb) * inv_rhoa * inv_rhob;
}

// [AX-2] ring form of the pressure term: P_a/rho_a^2 + (r_b / r_a) P_b/rho_b^2 (r_b signed
// for a mirror image; fa = P_a/rho_a^2, fb likewise).
template <class T>
inline T ring_pressure(T fa, T fb, T rb, T inv_ra) {
    return fa + rb * inv_ra * fb;
}

// [SPH-2] / [AX-2]: the factor s of a's acceleration s r_ab from b,
// s = -m_b (w_ring ring + w_area area + Pi_ab) F; the weights select or blend the forms.
template <class T>
inline T momentum_pair(T mb, T ring, T area, T w_ring, T w_area, T pib, T fk) {
    return -mb * (w_ring * ring + w_area * area + pib) * fk;
}

// [SPH-2] in the area form alone (fluid-boundary pairs): s = -m_b (area + Pi_ab) F.
template <class T>
inline T area_momentum_pair(T mb, T area, T pib, T fk) {
    return -mb * (area + pib) * fk;
}

// [AX-1]/[AX-2] hoop vector Q_a = sum_b mu_b (r_b - r_a) grad_a W_ab: one pair's component
// along d (d = dx for Q_r, dz for Q_z), with its sign flipped (the sums subtract it);
// axf is 1 in the axisymmetric mode and 0 otherwise.
template <class T>
inline T hoop_pair(T axf, T mb, T dx, T d, T fk) {
    return axf * mb * dx * d * fk;
}

// Hydrostatic density difference rhoH_b - rhoH_a of Fourtakas et al. (2019):
// rho0 ((1 + x)^(1/gamma) - 1), x = rho0 g (z_a - z_b) / B. For neighbours |x| is about 1e-3
// (dz < 2h, c0 >= 10 sqrt(g d)): the binomial series to third order (relative error 2e-5 at
// |x| = 0.05) serves the hot loops without branches; larger |x| takes pow.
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
