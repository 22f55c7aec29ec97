// Weakly compressible SPH simulation (SPEC section 5): composes the units of cpp/sph/ into
// the symplectic step. The layers, each a header of its own:
//   Particles (particles.hpp)            structure of arrays, reorder by cell
//   NeighbourSearch (search.hpp)         cell grid, pairs and mirror images, Verlet lists
//   MdbcBoundary (mdbc.hpp)              ghost-node densities of walls and bodies
//   Interaction (interaction.hpp)        the pair loops of [SPH-2]..[SPH-5], [AX-1], [AX-2]
//   Simulation (this file)               set-up checks, the step, probes and tests' views
// with the free units params.hpp, kernel.hpp, equations.hpp, axisymmetric.hpp, bodies.hpp,
// zones.hpp, integrator.hpp and diagnostics.hpp.
//
// Geometry: dim = 3, dim = 2 in the vertical (x, z) plane (y unused), or the axisymmetric
// meridian plane (r, z) of SPEC section 5b (dim = 2, axisymmetric, x = r > 0). Gravity acts
// along -z.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sph/bodies.hpp"
#include "sph/diagnostics.hpp"
#include "sph/equations.hpp"
#include "sph/integrator.hpp"
#include "sph/interaction.hpp"
#include "sph/kernel.hpp"
#include "sph/params.hpp"
#include "sph/particles.hpp"
#include "sph/zones.hpp"

namespace wec::sph {

class Simulation : public Interaction {
public:
    double time = 0.0;
    double dt_last = 0.0;
    std::int64_t steps = 0;
    std::int64_t dt_warnings = 0;

    Simulation(const Params& params, std::vector<double> px, std::vector<double> py, std::vector<double> pz,
               std::vector<double> pvx, std::vector<double> pvy, std::vector<double> pvz, std::vector<double> prho,
               std::vector<double> pmass, std::vector<int> pkind, std::vector<int> pbody, int nbodies) {
        x = std::move(px); y = std::move(py); z = std::move(pz);
        vx = std::move(pvx); vy = std::move(pvy); vz = std::move(pvz);
        rho = std::move(prho); mass = std::move(pmass); kind = std::move(pkind); body = std::move(pbody);
        p = params;
        check_inputs(nbodies);
        const std::size_t n = x.size();
        bodies.resize(nbodies);
        for (std::size_t a = 0; a < n; ++a)
            if (kind[a] != MOVING) body[a] = -1;
        id.resize(n);
        for (std::size_t a = 0; a < n; ++a) id[a] = static_cast<std::int64_t>(a);
        x0 = x; y0 = y; z0 = z;
        gx.assign(n, 0.0); gy.assign(n, 0.0); gz.assign(n, 0.0);
        kernel = Kernel(p.h, p.dim);
        b_eos_ = p.c0 * p.c0 * p.rho0 / 7.0;
        eta2_ = 0.01 * p.h * p.h;
        skin_ = p.list_skin * p.h;
        // cells of h, up to three each side: rows are cut to the search radius (neighbours.hpp),
        // which may exceed 2h by the grid's staleness (grid_margin) and the list skin
        grid.setup(p.lo, p.hi, p.h, p.periodic, p.dim, 3);
        is_bound_.resize(n);
        rates_.resize(n);
        press_.resize(n);
        sort();
    }

    // Continue from a saved state: particle positions, velocities and densities given in
    // the original (id) order, with the time and step count at which they were saved.
    void restore(const std::vector<double>& px, const std::vector<double>& py, const std::vector<double>& pz,
                 const std::vector<double>& pvx, const std::vector<double>& pvy, const std::vector<double>& pvz,
                 const std::vector<double>& prho, double t, std::int64_t nsteps) {
        set_state(px, py, pz, pvx, pvy, pvz, prho);
        time = t;
        steps = nsteps;
        sort();
    }

    // Variable resolution (SPEC section 9): each particle's smoothing length, given in id order,
    // every one in (0, Params::h]: Params::h, the largest, sets the grid's cells and the lists'
    // reach, and pairs take the kernel at h_ab = (h_a + h_b) / 2 (kernel.hpp, pair_scale).
    void set_smoothing(const std::vector<double>& h_by_id) {
        if (h_by_id.size() != size()) throw std::invalid_argument("set_smoothing: one smoothing length per particle");
        for (double h : h_by_id)
            if (!(h > 0.0) || h > p.h * (1.0 + 1e-12))
                throw std::invalid_argument("set_smoothing: every smoothing length must be in (0, Params::h]");
        hs.resize(size());
        for (std::size_t a = 0; a < size(); ++a) hs[a] = h_by_id[id[a]];
        skin_scale_ = *std::min_element(hs.begin(), hs.end()) / p.h;
        sort();
    }
    // Two resolution levels (levels.hpp): each particle's level (0 coarse, 1 fine) in id order,
    // fine particles active inside the box [lo, hi] (y ignored in 2D).
    void set_levels(const std::vector<int>& level_by_id, const std::vector<double>& lo, const std::vector<double>& hi) {
        if (level_by_id.size() != size() || lo.size() != 3 || hi.size() != 3)
            throw std::invalid_argument("set_levels: one level per particle and a box of 3 + 3 bounds");
        level.resize(size());
        for (std::size_t a = 0; a < size(); ++a) {
            const int l = level_by_id[id[a]];
            if (l != 0 && l != 1) throw std::invalid_argument("set_levels: a level is 0 (coarse) or 1 (fine)");
            level[a] = l;
        }
        for (int d = 0; d < 3; ++d) {
            p.refine_lo[d] = p.refine_in_lo[d] = lo[d];
            p.refine_hi[d] = p.refine_in_hi[d] = hi[d];
        }
        p.refine_on = true;
        sort();
        interpolate_passive();
    }
    // the box inside which coarse particles are passive (levels.hpp; within the refinement box)
    void set_level_overlap(const std::vector<double>& lo, const std::vector<double>& hi) {
        if (lo.size() != 3 || hi.size() != 3) throw std::invalid_argument("set_level_overlap: a box of 3 + 3 bounds");
        for (int d = 0; d < 3; ++d) {
            if (lo[d] < p.refine_lo[d] || hi[d] > p.refine_hi[d] || lo[d] > hi[d])
                throw std::invalid_argument("set_level_overlap: the inner box must lie within the refinement box");
            p.refine_in_lo[d] = lo[d]; p.refine_in_hi[d] = hi[d];
        }
        interpolate_passive();
    }
    std::vector<int> passive() {
        update_passive();
        return passive_.empty() ? std::vector<int>(size(), 0) : passive_;
    }

    // each particle's smoothing length in the current order (Params::h for all when uniform)
    std::vector<double> smoothing() const { return hs.empty() ? std::vector<double>(size(), p.h) : hs; }

    // One symplectic step (SPEC section 5): rates at t^n, predictor to t^n + dt/2, rates
    // there (the body force recorded), corrector; then bodies, damping zones, symmetry and
    // periodic images, the state check. The neighbour lists (and cell order) of an earlier
    // stage serve while every particle is within half the skin of where they were gathered.
    double step(double t_stop = std::numeric_limits<double>::infinity()) {
        const bool mdbc = p.boundary == 1;
        const bool reuse0 = lists_reusable();
        if (reuse0) ++list_reuses;
        else { choose_skin(); sort(); }
        update_passive();
        if (mdbc) boundary_pass(reuse0);
        const bool floating = any_floating(bodies);   // their predictor needs the force at t^n
        interact(floating, reuse0);
        double dt = time_step();
        const bool last = time + dt >= t_stop;   // no step crosses the run's end
        if (last) dt = t_stop - time;
        dt_last = dt;
        const double h2 = 0.5 * dt;
        predictor(*this, start_, rates_, p, h2);
        if (floating) advance_floating(bodies, body_f_, time, p.gravity, dt, 0);
        place_bodies(*this, bodies, time + h2);
        stale_margin_ = grid_margin();
        const bool reuse = lists_reusable();
        if (reuse) { refresh_pair_mass(); ++list_reuses; }
        else { choose_skin(); sort(); }
        update_passive();   // (the passive particles keep the state interpolated at t^n)
        if (mdbc) boundary_pass(reuse);
        interact(true, reuse);
        record_body_forces(bodies, body_f_, time + h2);
        corrector(*this, start_, rates_, p, dt);
        if (floating) advance_floating(bodies, body_f_, time, p.gravity, dt, 1);
        time = last ? t_stop : time + dt;
        place_bodies(*this, bodies, time);
        apply_damping(*this, p, time, dt);
        wrap_periodic(*this, p);
        refresh_pair_mass();
        stale_margin_ = grid_margin();
        if (two_levels()) {
            // the passive particles' state for the next step, from this one's end (levels.hpp);
            // their shifting moves them, which the lists' drift check must see
            interpolate_passive();
            stale_margin_ = grid_margin();
        }
        ++steps;
        check_state(*this, p, steps, time);
        return dt;
    }

    // Bodies placed at the current time (after a floating body's state was set).
    void place() { place_bodies(*this, bodies, time); }

    // Advance until time >= t_end or max_steps steps, no step crossing t_stop (the end of the
    // whole run, which the last step then meets exactly). Returns steps taken.
    std::int64_t run_until(double t_end, std::int64_t max_steps,
                           double t_stop = std::numeric_limits<double>::infinity()) {
        std::int64_t k = 0;
        while (time < t_end && time < t_stop && k < max_steps) { step(t_stop); ++k; }
        return k;
    }

    std::vector<double> pressures() const {
        std::vector<double> out(size());
        for (std::size_t a = 0; a < size(); ++a) out[a] = pressure(rho[a], p.rho0, b_eos_);
        return out;
    }

    // Shepard-interpolated fluid pressure at points (gauges). NaN where no fluid is in reach.
    std::vector<double> probe_pressure(const std::vector<double>& px, const std::vector<double>& py,
                                       const std::vector<double>& pz) {
        std::vector<double> out(px.size(), std::numeric_limits<double>::quiet_NaN());
        update_passive();   // two levels: the active particles only (each place is one level's)
        for (std::size_t g = 0; g < px.size(); ++g) {
            double num = 0, den = 0;
            for_point_neighbours(px[g], py[g], pz[g], -1, true,
                                 [&](std::int64_t b, double, double, double, double r2, double, double, double) {
                if (is_passive(b)) return;
                double w = kernel_w_of(b, r2) * pm_[b] / rho[b];
                num += w * pressure(rho[b], p.rho0, b_eos_);
                den += w;
            });
            if (den > 0.1) out[g] = num / den;   // enough fluid around the gauge
        }
        return out;
    }

    // Free-surface elevation at gauges (x, y) [WV-3]: scanning up from z_bottom in steps of
    // dp/4 to the first z where the fluid's Shepard sum sum_b (m_b/rho_b) W drops under 0.5
    // (spray above the surface does not count), the level where the sum is 0.5 interpolated
    // linearly within that step (the step alone would quantise the record). NaN where dry.
    std::vector<double> surface_elevation(const std::vector<double>& gx_, const std::vector<double>& gy_,
                                          double z_bottom, double z_top) {
        std::vector<double> out(gx_.size(), std::numeric_limits<double>::quiet_NaN());
        const double step = 0.25 * p.dp;
        update_passive();   // two levels: the active particles only
#pragma omp parallel for schedule(dynamic, 1)
        for (std::int64_t g = 0; g < static_cast<std::int64_t>(gx_.size()); ++g) {
            bool wet = false;
            double prev = 0.0;
            for (double zq = z_bottom; zq <= z_top; zq += step) {
                double sum = 0.0;
                for_point_neighbours(gx_[g], gy_[g], zq, -1, true,
                                     [&](std::int64_t b, double, double, double, double r2, double, double, double) {
                    if (is_passive(b)) return;
                    sum += kernel_w_of(b, r2) * pm_[b] / rho[b];
                });
                if (sum >= 0.5) { wet = true; out[g] = zq; prev = sum; }
                else if (wet) { out[g] += step * (prev - 0.5) / (prev - sum); break; }
            }
        }
        return out;
    }

    // Vorticity (SPH curl of the velocity) of fluid particles: (wx, wy, wz) per particle.
    std::vector<double> vorticity() {
        std::size_t n = size();
        std::vector<double> out(3 * n, 0.0);
#pragma omp parallel for schedule(dynamic, 64)
        for (std::int64_t a = 0; a < static_cast<std::int64_t>(n); ++a) {
            if (kind[a] != FLUID) continue;
            double w[3] = {0, 0, 0};
            for_neighbours(a, [&](std::int64_t b, double dx, double dy, double dz, double r2, double fk, double sx, double sy) {
                if (!hs.empty()) fk = Kernel(0.5 * (hs[a] + hs[b]), p.dim).f(std::sqrt(r2));   // at h_ab
                double vol = pm_[b] / rho[b];
                double ux = sx * vx[b] - vx[a], uy = sy * vy[b] - vy[a], uz = vz[b] - vz[a];   // v_ba
                // curl v ~ sum V_b v_ba x grad_a W_ab
                double gx = dx * fk, gy = dy * fk, gz = dz * fk;
                w[0] += vol * (uy * gz - uz * gy);
                w[1] += vol * (uz * gx - ux * gz);
                w[2] += vol * (ux * gy - uy * gx);
            });
            out[3 * a] = -w[0]; out[3 * a + 1] = -w[1]; out[3 * a + 2] = -w[2];
        }
        return out;
    }

    // Brute-force O(N^2) neighbour count per particle: for tests of the cell list only.
    std::vector<std::int64_t> neighbour_counts(bool brute) {
        std::size_t n = size();
        std::vector<std::int64_t> out(n, 0);
        for (std::size_t a = 0; a < n; ++a) {
            if (brute) {
                for (std::size_t b = 0; b < n; ++b) {
                    if (a == b) continue;
                    double dx = grid.wrap(x[a] - x[b], 0), dy = grid.wrap(y[a] - y[b], 1), dz = grid.wrap(z[a] - z[b], 2);
                    if (dx * dx + dy * dy + dz * dz < kernel.support2) ++out[a];
                }
            } else {
                for_neighbours(a, [&](std::int64_t, double, double, double, double, double, double, double) { ++out[a]; });
            }
        }
        return out;
    }

    // Total linear momentum of the fluid (tests).
    std::vector<double> fluid_momentum() const {
        double m[3] = {0, 0, 0};
        for (std::size_t a = 0; a < size(); ++a)
            if (kind[a] == FLUID) { m[0] += mass[a] * vx[a]; m[1] += mass[a] * vy[a]; m[2] += mass[a] * vz[a]; }
        return {m[0], m[1], m[2]};
    }

    // Accelerations and density rates of the last interaction (tests).
    std::vector<double> last_acceleration() const {
        std::vector<double> out(3 * size());
        for (std::size_t a = 0; a < size(); ++a) { out[3 * a] = rates_.ax[a]; out[3 * a + 1] = rates_.ay[a]; out[3 * a + 2] = rates_.az[a]; }
        return out;
    }
    std::vector<double> last_density_rate() const { return rates_.drho; }


    // SPEC section 5b area monitor: {min, max, count outside [0.5, 2]} of V_a / dp^2.
    std::vector<double> area_monitor() const { return wec::sph::area_monitor(*this, p, pm_); }
    void compute_rates() { sort(); interact(false); }

    // Precision study: the fluid rates of [SPH-2]..[SPH-5] at the current state in
    // double (the solver's pass) and again with every pair term in float (positions kept in
    // double, separations rounded to float, as DualSPHysics does). Returns, per particle in the
    // current order, acceleration (3 values) and density rate in double then in float:
    // {acc_d (3n), drho_d (n), acc_f (3n), drho_f (n)}; boundary particles carry zeros.
    std::vector<std::vector<double>> precision_study() {
        if (!hs.empty()) throw std::logic_error("precision_study: uniform resolution only");
        sort();
        if (p.boundary == 1) boundary_pass();
        interact(false);
        const std::int64_t n = static_cast<std::int64_t>(size());
        std::vector<double> acc_d(3 * n), drho_d(n), acc_f(3 * n, 0.0), drho_f(n, 0.0);
        for (std::int64_t a = 0; a < n; ++a) {
            const bool fl = kind[a] == FLUID;
            acc_d[3 * a] = fl ? rates_.ax[a] : 0.0; acc_d[3 * a + 1] = fl ? rates_.ay[a] : 0.0;
            acc_d[3 * a + 2] = fl ? rates_.az[a] : 0.0; drho_d[a] = fl ? rates_.drho[a] : 0.0;
        }
        using F = float;
        const F rho0 = F(p.rho0), beos = F(b_eos_), h = F(p.h), c0 = F(p.c0), eta2 = F(eta2_), g = F(p.gravity);
        const F alpha = F(p.alpha), dcoef = F(2.0 * p.delta * p.h * p.c0);
        const bool fourtakas = p.diffusion == static_cast<int>(Diffusion::FOURTAKAS);
        const bool diffuse = p.diffusion != static_cast<int>(Diffusion::NONE) && p.delta > 0;
        std::vector<F> pf(n);
        for (std::int64_t a = 0; a < n; ++a) pf[a] = pressure(F(rho[a]), rho0, beos);
#pragma omp parallel for schedule(dynamic, 64)
        for (std::int64_t a = 0; a < n; ++a) {
            if (kind[a] != FLUID) continue;
            F ax = 0, ay = 0, az = 0, ar = 0;
            const F rhoa = F(rho[a]), pa = pf[a];
            for_neighbours(a, false, [&](std::int64_t b, double dxd, double dyd, double dzd, double, double, double sx, double sy) {
                const F dx = F(dxd), dy = F(dyd), dz = F(dzd);
                const F r2 = dx * dx + dy * dy + dz * dz;
                const F fk = kernel.f_as<F>(std::sqrt(r2));
                const F ux = F(vx[a]) - F(sx) * F(vx[b]), uy = F(vy[a]) - F(sy) * F(vy[b]), uz = F(vz[a]) - F(vz[b]);
                const F vr = ux * dx + uy * dy + uz * dz;
                const F mb = F(pm_[b]), rhob = F(rho[b]);
                const F inv_r2e = F(1) / (r2 + eta2);
                F drho = 0, kd = 0;
                if (diffuse && kind[b] == FLUID) {
                    drho = rhob - rhoa;
                    if (fourtakas) drho -= hydrostatic_density_difference(F(z[a]), F(z[b]), rho0, g, beos);
                    kd = diffusion_factor(dcoef, r2, fk, inv_r2e);
                }
                ar += continuity_pair(mb, vr, fk, kd, drho, mb / rhob);
                const F pib = viscosity_pi(vr, viscosity_mu(h, vr, inv_r2e), F(-2) * c0 * alpha, rhoa + rhob);
                const F s = area_momentum_pair(mb, area_pressure(pa, pf[b], F(1) / rhoa, F(1) / rhob), pib, fk);
                ax += s * dx; ay += s * dy; az += s * dz;
            });
            acc_f[3 * a] = ax; acc_f[3 * a + 1] = ay; acc_f[3 * a + 2] = double(az) - p.gravity;
            drho_f[a] = ar;
        }
        return {acc_d, drho_d, acc_f, drho_f};
    }

private:
    StepStart start_;   // the state at t^n (integrator.hpp)

    // W(r) at particle b's own h (probes: the Shepard sums normalise the mix of levels)
    double kernel_w_of(std::int64_t b, double r2) const {
        return hs.empty() ? kernel.w(std::sqrt(r2)) : Kernel(hs[b], p.dim).w(std::sqrt(r2));
    }

    void sort() { sort_by_cell({&start_.rho, &start_.vx, &start_.vy, &start_.vz}); }

    // [SPH-7] from the rates at t^n, which step() has computed before it asks, the first
    // step's included (at rest: the acoustic limit CFL h / c0 or the pressure force's)
    double time_step() {
        bool low = false;
        const double dt = cfl_time_step(*this, rates_, p, low);
        if (low) ++dt_warnings;
        return dt;
    }

    // Invariants of the arrays and parameters (Python validates user input; SPEC section 5b for
    // the axisymmetric mode, whose axis becomes the x mirror plane).
    void check_inputs(int nbodies) {
        const std::size_t n = x.size();
        for (auto* v : {&y, &z, &vx, &vy, &vz, &rho, &mass})
            if (v->size() != n) throw std::invalid_argument("Simulation: particle arrays differ in length");
        if (kind.size() != n || body.size() != n) throw std::invalid_argument("Simulation: kind/body length");
        if (p.dim != 2 && p.dim != 3) throw std::invalid_argument("Simulation: dim must be 2 or 3");
        if (p.axisymmetric) {
            if (p.dim != 2) throw std::invalid_argument("Simulation: the axisymmetric geometry needs dim = 2 (r, z)");
            if (p.periodic[0]) throw std::invalid_argument("Simulation: the radius cannot be periodic");
            if (p.sym_x_on) throw std::invalid_argument("Simulation: axisymmetric: the x mirror plane is the axis r = 0");
            for (std::size_t a = 0; a < n; ++a)
                if (!(x[a] > 0.0)) throw std::invalid_argument("Simulation: axisymmetric: every particle needs r = x > 0");
            p.sym_x_on = true;   // the axis: mirror neighbours at (-r, z), radial velocity reversed
            p.sym_x = 0.0;
        }
        if (!(p.h > 0) || !(p.c0 > 0) || !(p.rho0 > 0) || !(p.dp > 0)) throw std::invalid_argument("Simulation: h, c0, rho0, dp must be > 0");
        if (nbodies < 0) throw std::invalid_argument("Simulation: nbodies < 0");
        for (std::size_t a = 0; a < n; ++a) {
            if (kind[a] < 0 || kind[a] > 2) throw std::invalid_argument("Simulation: unknown particle kind");
            if (kind[a] == MOVING && (body[a] < 0 || body[a] >= nbodies)) throw std::invalid_argument("Simulation: moving particle without a valid body");
        }
    }
};

}  // namespace wec::sph
