// mDBC boundary (SPEC section 5; English et al. 2022, Comp. Part. Mech. 9, 1): each wall or
// body particle k has a ghost node r_g mirrored into the fluid. At the ghost node the density
// and its gradient come from a first-order consistent (corrected-kernel) interpolation over
// fluid neighbours,
//   [sum V W,      sum V (x_b - x_g)^T W    ] [rho_g     ]   [sum m W     ]
//   [sum V gradW,  sum V gradW (x_b - x_g)^T] [grad rho_g] = [sum m gradW ],
// a Shepard average when the system is ill-conditioned, rho0 with no fluid neighbours; k
// takes rho_g + (r_k - r_g) . grad rho_g, never below rho0. DBC is this pass not run.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "sph/search.hpp"

namespace wec::sph {

// Gaussian elimination with partial pivoting on a 4x4 system m, for nf right-hand sides
// rr[k] (k < nf <= 4) at once, rows scaled to unit max norm so the pivot test is
// dimensionless; sol[k] the solutions; false when (nearly) singular.
inline bool solve4_many(double mm[4][4], double rr[4][4], int nf, double sol[4][4]) {
    double a[4][8];
    for (int i = 0; i < 4; ++i) {
        double s = 0;
        for (int j = 0; j < 4; ++j) { a[i][j] = mm[i][j]; s = std::max(s, std::fabs(mm[i][j])); }
        if (s == 0) return false;
        for (int k = 0; k < nf; ++k) a[i][4 + k] = rr[k][i];
        for (int j = 0; j < 4 + nf; ++j) a[i][j] /= s;
    }
    for (int c = 0; c < 4; ++c) {
        int piv = c;
        for (int r = c + 1; r < 4; ++r) if (std::fabs(a[r][c]) > std::fabs(a[piv][c])) piv = r;
        if (std::fabs(a[piv][c]) < 1e-3) return false;   // ill-conditioned: Shepard instead
        if (piv != c) for (int j = 0; j < 4 + nf; ++j) std::swap(a[c][j], a[piv][j]);
        for (int r = c + 1; r < 4; ++r) {
            const double f = a[r][c] / a[c][c];
            for (int j = c; j < 4 + nf; ++j) a[r][j] -= f * a[c][j];
        }
    }
    for (int k = 0; k < nf; ++k)
        for (int c = 3; c >= 0; --c) {
            double v = a[c][4 + k];
            for (int j = c + 1; j < 4; ++j) v -= a[c][j] * sol[k][j];
            sol[k][c] = v / a[c][c];
        }
    return true;
}

// The same for one right-hand side.
inline bool solve4(double m[4][4], double* rhs, double* out) {
    double rr[4][4], sol[4][4];
    for (int i = 0; i < 4; ++i) rr[0][i] = rhs[i];
    if (!solve4_many(m, rr, 1, sol)) return false;
    for (int i = 0; i < 4; ++i) out[i] = sol[0][i];
    return true;
}

// The density of boundary particle k from the fluid neighbours of its ghost node:
// geometry(entry, b, dx, dy, dz, r2) gives each list entry's particle and separation
// r_g - r_b; pm, rho the pair masses and densities; (ogx, ogy, ogz) = r_g - r_k; w_c = alpha_D
// and fk_c = -5 alpha_D / h^2 the kernel's constants ([SPH-1] inline, 0 beyond 2h). Variable
// resolution (SPEC section 9): with hs, each pair takes them at the mean of hk (the wall
// particle's) and h_b.
template <class Geometry>
inline double mdbc_wall_density(const std::int64_t* entries, std::size_t ng, Geometry&& geometry, const double* pm,
                                const double* rho, double ogx, double ogy, double ogz, int dim, double rho0,
                                double inv_h, double w_c, double fk_c, const double* hs = nullptr, double hk = 0.0) {
    const double c_dim = kernel_c_dim(dim), d3 = dim == 3 ? 1.0 : 0.0;
    double m[4][4] = {{0}}, rhs[4] = {0, 0, 0, 0};   // in 2D the y row and column become identity
    double shep_num = 0, shep_den = 0;
    for (std::size_t k = 0; k < ng; ++k) {
        std::int64_t b;
        double dx, dy, dz, r2;
        geometry(entries[k], b, dx, dy, dz, r2);
        double ih = inv_h, wc = w_c, fc = fk_c;
        if (hs) {
            const PairScale sc = pair_scale(hk, hs[b], c_dim, d3);
            ih = sc.inv_h; wc = sc.w_c; fc = sc.fk_c;
        }
        const double q = std::sqrt(r2) * ih, t = std::max(0.0, 1.0 - 0.5 * q), t3 = t * t * t;
        const double w = wc * t3 * t * (2.0 * q + 1.0), fk = fc * t3;
        const double mb = pm[b], vb = mb / rho[b];
        const double e[4] = {1.0, -dx, -dy, -dz};               // (1, x_b - x_g)
        const double g[4] = {w, dx * fk, dy * fk, dz * fk};     // (W, grad_g W)
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) m[i][j] += vb * g[i] * e[j];
            rhs[i] += mb * g[i];
        }
        shep_num += mb * w;
        shep_den += vb * w;
    }
    double rho_g = rho0, grad[3] = {0, 0, 0};
    if (ng > 0 && shep_den > 0) {
        if (dim == 2) { m[2][0] = m[2][1] = m[2][3] = 0; m[0][2] = m[1][2] = m[3][2] = 0; m[2][2] = 1; rhs[2] = 0; }
        double sol[4];
        if (solve4(m, rhs, sol)) {
            rho_g = sol[0]; grad[0] = sol[1]; grad[1] = dim == 2 ? 0.0 : sol[2]; grad[2] = sol[3];
        } else {
            rho_g = shep_num / shep_den;
        }
    }
    const double rk = rho_g - (ogx * grad[0] + ogy * grad[1] + ogz * grad[2]);   // r_k - r_g = -offset
    return std::max(rk, rho0);
}

// The pass over boundary particles, run before each interaction when Params::boundary = 1.
class MdbcBoundary : public NeighbourSearch {
protected:
    // reuse: the ghost nodes' lists stored by an earlier pass (lists_reusable()); otherwise
    // they are gathered (to 2h + skin) and stored.
    void boundary_pass(bool reuse = false) {
        const std::int64_t n = static_cast<std::int64_t>(size());
        const bool wrap = grid.periodic[0] || grid.periodic[1] || grid.periodic[2];
        const double inv_h = 1.0 / p.h, fk_c = -5.0 * kernel.alpha / (p.h * p.h), w_c = kernel.alpha;
        const double margin = stale_margin_;   // the grid may be a stage old
        const double cut = 2.0 * p.h + list_skin();
        const int nthreads = omp_get_max_threads();
        const double* hsp = smoothing_lengths();
        if (static_cast<int>(fluid_pairs_.size()) < nthreads) { fluid_pairs_.resize(nthreads); bound_pairs_.resize(nthreads); }
        if (reuse && !ghost_lists_.valid) throw std::logic_error("boundary_pass: no stored ghost lists to reuse");
        const bool store = !reuse && p.reuse_lists;
        if (store) ghost_lists_.reset(n, nthreads);
#pragma omp parallel
        {
            const int tid = omp_get_thread_num();
            PairList& fl = fluid_pairs_[tid];
            PairList& unused = bound_pairs_[tid];
#pragma omp for schedule(dynamic, 64)
            for (std::int64_t a = 0; a < n; ++a) {
                if (kind[a] == FLUID) continue;
                if (gx[a] == 0.0 && gy[a] == 0.0 && gz[a] == 0.0) continue;   // no ghost: plain DBC
                const double xg = x[a] + gx[a], yg = y[a] + gy[a], zg = z[a] + gz[a];
                const std::int64_t* ge;
                std::size_t ng;
                if (reuse) {
                    ge = ghost_lists_.fluid(a); ng = static_cast<std::size_t>(ghost_lists_.nf[a]);
                } else {
                    fl.clear(); unused.clear();   // a ghost's search takes fluid only: unused stays empty
                    gather_pairs_at(xg, yg, zg, -1, true, hsp ? list_cut(a) : cut, margin, fl, unused,
                                    level.empty() ? -1 : level[a]);
                    if (store) ghost_lists_.put(tid, a, fl, unused);
                    ge = fl.e.data(); ng = fl.n;
                }
                auto geometry = [&](std::int64_t e, std::int64_t& b, double& dx, double& dy, double& dz, double& r2) {
                    double sx, sy;
                    pair_geometry(xg, yg, zg, e, wrap, b, dx, dy, dz, r2, sx, sy);
                };
                rho[a] = mdbc_wall_density(ge, ng, geometry, pm_, rho.data(), gx[a], gy[a], gz[a], p.dim, p.rho0,
                                           inv_h, w_c, fk_c, hsp, hsp ? hsp[a] : 0.0);
            }
        }
    }
};

}  // namespace wec::sph
