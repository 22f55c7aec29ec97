// Checks and monitors of the SPH state (SPEC section 5 and 5b): instability stops the run
// with the step, particle and cause; the axisymmetric area monitor.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sph/params.hpp"
#include "sph/particles.hpp"

namespace wec::sph {

// SPEC section 5: a fluid density outside [0.7, 1.3] rho0, any NaN, or a particle leaving
// the domain throws, naming the step, time, particle id and cause.
inline void check_state(const Particles& ps, const Params& p, std::int64_t steps, double time) {
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
    for (std::int64_t a = 0; a < n; ++a) {
        if (ps.kind[a] != FLUID) continue;
        const char* cause = nullptr;
        if (!std::isfinite(ps.rho[a]) || !std::isfinite(ps.x[a]) || !std::isfinite(ps.z[a]) || !std::isfinite(ps.vz[a]))
            cause = "NaN or infinite state";
        else if (ps.rho[a] < 0.7 * p.rho0 || ps.rho[a] > 1.3 * p.rho0)
            cause = "density outside [0.7, 1.3] rho0";
        else {
            for (int d = 0; d < 3; ++d) {
                if (d == 1 && p.dim == 2) continue;
                const double c = d == 0 ? ps.x[a] : (d == 1 ? ps.y[a] : ps.z[a]);
                if (!p.periodic[d] && (c < p.lo[d] || c > p.hi[d])) cause = "particle left the domain";
            }
        }
        if (cause) {
            std::ostringstream s;
            s << "SPH instability at step " << steps << " (t = " << time << " s): particle " << ps.id[a] << ": "
              << cause << " (rho = " << ps.rho[a] << ", x = " << ps.x[a] << ", y = " << ps.y[a] << ", z = " << ps.z[a]
              << ")";
            throw std::runtime_error(s.str());
        }
    }
}

// SPEC section 5b: fluid particle area V_a / dp^2 = mu_a / (rho_a dp^2) as {min, max,
// number outside [0.5, 2]}; {1, 1, 0} outside the axisymmetric mode. pm: the pair masses.
inline std::vector<double> area_monitor(const Particles& ps, const Params& p, const double* pm) {
    if (!p.axisymmetric) return {1.0, 1.0, 0.0};
    double lo = std::numeric_limits<double>::infinity(), hi = 0.0, out = 0.0;
    const double dp2 = p.dp * p.dp;
    for (std::size_t a = 0; a < ps.size(); ++a) {
        if (ps.kind[a] != FLUID) continue;
        const double v = pm[a] / (ps.rho[a] * dp2);
        lo = std::min(lo, v); hi = std::max(hi, v);
        if (v < 0.5 || v > 2.0) out += 1.0;
    }
    return {lo, hi, out};
}

}  // namespace wec::sph
