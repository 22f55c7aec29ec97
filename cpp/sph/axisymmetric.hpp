// Axisymmetric (r, z) terms (SPEC section 5b) that live outside the pair loops: the area
// masses mu_a = m_a / (2 pi r_a) the pair sums use, and the near-axis viscosity floor. The
// hoop terms of [AX-1] and [AX-2] are summed in the pair loops (interaction.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/particles.hpp"

namespace wec::sph {

// mu_a = m_a / (2 pi r_a) from the current radius, into `out` (the mirror image of a particle
// carries the same mu). Fluid radii are floored at dp/4: a ring carried nearer the axis would
// hold an area above 2 dp^2 and dominate its neighbours' sums. Boundary particles stay put.
inline void area_masses(const Particles& ps, double dp, std::vector<double>& out) {
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
    out.resize(n);
    const double floor_r = 0.25 * dp;
    constexpr double two_pi = 6.283185307179586;
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < n; ++a)
        out[a] = ps.mass[a] / (two_pi * (ps.kind[a] == FLUID ? std::max(std::fabs(ps.x[a]), floor_r) : std::fabs(ps.x[a])));
}

// Near-axis viscosity floor (Params::axis_alpha): alpha_ab = max(alpha, axa (1 - r_min / 2h)),
// r_min the nearer ring's radius, the same seen from either ring. Radial velocity noise of a
// ring near the axis becomes, through [AX-1]'s u/r, a fast density drop; the floor damps it.
// axa is 0 outside the axisymmetric mode, where this returns alpha.
inline double pair_alpha(double alpha, double axa, double inv_2h, double rmin) {
    return std::max(alpha, axa * std::max(0.0, 1.0 - rmin * inv_2h));
}

}  // namespace wec::sph
