// Two resolution levels coupled through passive particles (SPEC section 9; adaptive particle
// refinement, Barcarolo et al. 2014, JCP 273; Chiron et al. 2018, JCP 354). Level 1 (fine,
// h_1) fills the refinement box and a guard band around it; level 0 (coarse, h_0) fills the
// whole domain. A particle interacts with particles of its own level only, so every sum is a
// uniform-resolution SPH sum (a kernel that changes h within its support breaks the pressure
// term's zeroth-order consistency: studies/refine_hydrostatic.py measures that scheme).
// Fine particles are active inside the box and coarse ones outside it (or outside an inner
// box, Params::refine_in_lo/hi: in the band between, both levels are active); the others are
// passive: their density (to first order: moving least squares on the other level's active
// particles, exact for linear fields, so hydrostatic pressure crosses the box edge
// undisturbed) and velocity are interpolated once per step, at its end, and they move with it.
// The body lies inside the box: its force is the exact reaction of the fine fluid.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/mdbc.hpp"

namespace wec::sph {

// Moving least squares at a point from neighbours: the value and gradient of rho, vx, vy, vz
// fitted to first order with kernel weights (the moment matrix of mdbc_wall_density); the
// Shepard average where the matrix is singular, and for the velocity unless
// Params::refine_mls_velocity (first order there made a standing wave through the box's edges
// grow, the Shepard average keeps it bounded: benchmarks/refine_standing_wave.py, docs/refinement.md).
// add(vol, w, fk, dx, dy, dz, f) is called per pair.
struct MlsFit {
    double m[4][4] = {{0}}, rhs[4][4] = {{0}};   // rhs[field][row]
    double shep[4] = {0, 0, 0, 0}, den = 0.0;
    bool shep_vel = false;   // the velocity's Shepard average (Params::refine_mls_velocity off)
    void add(double vol, double w, double fk, double dx, double dy, double dz, const double f[4]) {
        const double e[4] = {1.0, -dx, -dy, -dz};
        const double g[4] = {w, dx * fk, dy * fk, dz * fk};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) m[i][j] += vol * g[i] * e[j];
            for (int k = 0; k < (shep_vel ? 1 : 4); ++k) rhs[k][i] += vol * f[k] * g[i];
        }
        for (int k = 0; k < 4; ++k) shep[k] += vol * w * f[k];
        den += vol * w;
    }
    // the fitted values at the point; false when nothing was in reach
    bool solve(int dim, double out[4]) {
        if (!(den > 0.0)) return false;
        if (dim == 2) { m[2][0] = m[2][1] = m[2][3] = 0; m[0][2] = m[1][2] = m[3][2] = 0; m[2][2] = 1; }
        const int nf = shep_vel ? 1 : 4;   // the fields fitted to first order
        if (dim == 2)
            for (int k = 0; k < nf; ++k) rhs[k][2] = 0.0;
        double sol[4][4];
        const bool ok = solve4_many(m, rhs, nf, sol);
        for (int k = 0; k < 4; ++k) out[k] = ok && k < nf ? sol[k][0] : shep[k] / den;
        return true;
    }

};

class Levels : public MdbcBoundary {
protected:
    std::vector<int> passive_;   // per particle in the current order: 1 passive, 0 active (empty: one level)
    std::vector<double> shift_;  // the passive particles' shifting displacements of this step

    bool two_levels() const { return p.refine_on && level.size() == size() && !level.empty(); }

    bool in_box(std::int64_t a, const double* lo, const double* hi) const {
        const double c[3] = {x[a], y[a], z[a]};
        for (int d = 0; d < 3; ++d) {
            if (p.dim == 2 && d == 1) continue;
            if (c[d] < lo[d] || c[d] > hi[d]) return false;
        }
        return true;
    }
    bool in_refine_box(std::int64_t a) const { return in_box(a, p.refine_lo, p.refine_hi); }

    bool is_passive(std::int64_t a) const { return !passive_.empty() && passive_[a]; }

    // Which fluid particles are passive now: fine outside the box, coarse inside it (with one
    // level none, and nothing is filled in: uniform runs pay no pass).
    void update_passive() {
        if (!two_levels()) { passive_.clear(); return; }
        const std::int64_t n = static_cast<std::int64_t>(size());
        passive_.assign(n, 0);
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a)
            if (kind[a] == FLUID)
                passive_[a] = level[a] == 1 ? !in_refine_box(a) : in_box(a, p.refine_in_lo, p.refine_in_hi);
    }

    // The passive particles' density and velocity from the other level's active particles
    // within 2 h_0 (the coarse kernel, which both levels sample well).
    void interpolate_passive() {
        update_passive();
        if (!two_levels()) return;
        const std::int64_t n = static_cast<std::int64_t>(size());
        const Kernel k0(p.h, p.dim);
        std::vector<double> out(4 * static_cast<std::size_t>(n));
        shift_.assign(3 * static_cast<std::size_t>(n), 0.0);
#pragma omp parallel for schedule(dynamic, 64)
        for (std::int64_t a = 0; a < n; ++a) {
            if (!passive_[a]) continue;
            MlsFit fit;
            fit.shep_vel = !p.refine_mls_velocity;
            // shifting (Lind et al. 2012) of the passive particle within its own level: the
            // gradient of its level's kernel sum, so passive and active particles of one level
            // stay evenly spaced where their velocities differ (off near a free surface)
            const bool shift = p.refine_shift > 0.0;
            const Kernel ka(hs.empty() ? p.h : hs[a], p.dim);
            double cs = ka.w(0.0) * pm_[a] / rho[a], gx_ = 0, gy_ = 0, gz_ = 0;
            for_point_pairs(x[a], y[a], z[a], a, true,
                            [&](std::int64_t b, double dx, double dy, double dz, double r2, double sx, double sy) {
                const double r = std::sqrt(r2);
                if (level[b] == level[a]) {
                    if (!shift) return;
                    const double vb = pm_[b] / rho[b], fk = ka.f(r);
                    cs += vb * ka.w(r); gx_ += vb * fk * dx; gy_ += vb * fk * dy; gz_ += vb * fk * dz;
                    return;
                }
                if (passive_[b]) return;
                const double f[4] = {rho[b], sx * vx[b], sy * vy[b], vz[b]};
                fit.add(pm_[b] / rho[b], k0.w(r), k0.f(r), dx, dy, dz, f);
            });
            if (shift && cs > 0.9) {
                const double hh = hs.empty() ? p.h : hs[a], c = p.refine_shift * hh * hh;
                shift_[3 * a] = -c * gx_; shift_[3 * a + 1] = p.dim == 3 ? -c * gy_ : 0.0; shift_[3 * a + 2] = -c * gz_;
            }
            double v[4];
            if (fit.solve(p.dim, v)) {
                for (int c = 0; c < 4; ++c) out[4 * a + c] = v[c];
            } else {
                out[4 * a] = rho[a]; out[4 * a + 1] = vx[a]; out[4 * a + 2] = vy[a]; out[4 * a + 3] = vz[a];
            }
        }
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) {
            if (!passive_[a]) continue;
            rho[a] = out[4 * a]; vx[a] = out[4 * a + 1]; vy[a] = out[4 * a + 2]; vz[a] = out[4 * a + 3];
            x[a] += shift_[3 * a]; y[a] += shift_[3 * a + 1]; z[a] += shift_[3 * a + 2];
        }
    }
};

}  // namespace wec::sph
