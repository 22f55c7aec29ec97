// The symplectic integrator's pieces (SPEC section 5, [SPH-7]): the variable time step and
// the predictor and corrector updates. Simulation::step composes them with the neighbour
// search, the boundary pass and the interaction in the order DESIGN.md gives.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "sph/params.hpp"
#include "sph/particles.hpp"

namespace wec::sph {

// [SPH-7] with each particle's own h (variable resolution, SPEC section 9): the least over
// fluid particles of sqrt(h_a / |f_a|) and h_a / (max(c0, 10 |v_a|) + h_a mu_a), times CFL;
// low_dt is set when dt < 0.05 h_min / c0. One time step for all levels.
inline double cfl_time_step_variable(const Particles& ps, const Rates& r, const Params& p, bool& low_dt) {
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
    double dtmin = std::numeric_limits<double>::infinity(), hmin = p.h;
#pragma omp parallel for reduction(min : dtmin, hmin)
    for (std::int64_t a = 0; a < n; ++a) {
        if (ps.kind[a] != FLUID) continue;
        const double h = ps.hs[a], fz = r.az[a] + p.gravity;
        const double f = std::sqrt(r.ax[a] * r.ax[a] + r.ay[a] * r.ay[a] + fz * fz);
        const double v = std::sqrt(ps.vx[a] * ps.vx[a] + ps.vy[a] * ps.vy[a] + ps.vz[a] * ps.vz[a]);
        const double dtf = f > 0 ? std::sqrt(h / f) : std::numeric_limits<double>::infinity();
        dtmin = std::min(dtmin, std::min(dtf, h / (std::max(p.c0, 10.0 * v) + h * r.visc[a])));
        hmin = std::min(hmin, h);
    }
    const double dt = p.cfl * dtmin;
    low_dt = dt < 0.05 * hmin / p.c0;
    return dt;
}

// [SPH-7]: dt = CFL min( sqrt(h / max|f_a|), h / (max(c0, 10 max|v_a|) + h max mu_ab) ) over
// fluid particles, f_a without gravity. low_dt is set when dt < 0.05 h / c0.
inline double cfl_time_step(const Particles& ps, const Rates& r, const Params& p, bool& low_dt) {
    if (!ps.hs.empty()) return cfl_time_step_variable(ps, r, p, low_dt);
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
    double fmax = 0, vmax = 0, mumax = 0;
#pragma omp parallel for reduction(max : fmax, vmax, mumax)
    for (std::int64_t a = 0; a < n; ++a) {
        if (ps.kind[a] != FLUID) continue;
        double fz = r.az[a] + p.gravity;   // without gravity
        double f = std::sqrt(r.ax[a] * r.ax[a] + r.ay[a] * r.ay[a] + fz * fz);
        double v = std::sqrt(ps.vx[a] * ps.vx[a] + ps.vy[a] * ps.vy[a] + ps.vz[a] * ps.vz[a]);
        fmax = std::max(fmax, f); vmax = std::max(vmax, v); mumax = std::max(mumax, r.visc[a]);
    }
    double dtf = fmax > 0 ? std::sqrt(p.h / fmax) : std::numeric_limits<double>::infinity();
    double dtcv = p.h / (std::max(p.c0, 10.0 * vmax) + p.h * mumax);
    double dt = p.cfl * std::min(dtf, dtcv);
    low_dt = dt < 0.05 * p.h / p.c0;
    return dt;
}

// The state at t^n that the corrector starts from.
struct StepStart {
    std::vector<double> rho, vx, vy, vz;
};

// Predictor to t^n + dt/2 from the rates at t^n. Boundary particles keep their density
// under mDBC (the ghost nodes set it) and never drop below rho0 under DBC (no suction).
inline void predictor(Particles& ps, StepStart& s, const Rates& r, const Params& p, double half_dt) {
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
    const bool mdbc = p.boundary == 1;
    s.rho = ps.rho;
    s.vx = ps.vx; s.vy = ps.vy; s.vz = ps.vz;
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < n; ++a) {
        ps.rho[a] = s.rho[a] + half_dt * r.drho[a];
        if (ps.kind[a] == FLUID) {
            ps.x[a] += half_dt * ps.vx[a]; ps.y[a] += half_dt * ps.vy[a]; ps.z[a] += half_dt * ps.vz[a];
            ps.vx[a] += half_dt * r.ax[a]; ps.vy[a] += half_dt * r.ay[a]; ps.vz[a] += half_dt * r.az[a];
        } else {
            ps.rho[a] = mdbc ? s.rho[a] : std::max(ps.rho[a], p.rho0);
        }
    }
}

// Corrector from the rates at t^n + dt/2: velocities from t^n over dt, positions over the
// second half step, density rho^(n+1) = rho^n (2 - eps)/(2 + eps), eps = -(drho/dt) dt / rho.
inline void corrector(Particles& ps, const StepStart& s, const Rates& r, const Params& p, double dt) {
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
    const bool mdbc = p.boundary == 1;
    const double half_dt = 0.5 * dt;
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < n; ++a) {
        double eps = -r.drho[a] / ps.rho[a] * dt;
        if (ps.kind[a] == FLUID || !mdbc) ps.rho[a] = s.rho[a] * (2.0 - eps) / (2.0 + eps);
        if (ps.kind[a] == FLUID) {
            ps.vx[a] = s.vx[a] + dt * r.ax[a];
            ps.vy[a] = s.vy[a] + dt * r.ay[a];
            ps.vz[a] = s.vz[a] + dt * r.az[a];
            ps.x[a] += half_dt * ps.vx[a]; ps.y[a] += half_dt * ps.vy[a]; ps.z[a] += half_dt * ps.vz[a];
        } else {
            ps.rho[a] = std::max(ps.rho[a], p.rho0);
        }
    }
}

}  // namespace wec::sph
