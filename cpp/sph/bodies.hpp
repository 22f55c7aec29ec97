// Rigid bodies of the SPH core (SPEC section 5, "Bodies"): a body is the set of its MOVING
// boundary particles plus a motion law; the fluid force on it is recorded at the corrector
// stage of each step. Prescribed motion only; floating bodies get their own law here.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "sph/particles.hpp"

namespace wec::sph {

// Prescribed rigid-body translation: displacement and velocity tabulated in time (linear
// interpolation; held at the ends of the table).
struct Motion {
    std::vector<double> t, dx, dy, dz, vx, vy, vz;
    void at(double time, double* d, double* v) const {
        if (t.empty()) { d[0] = d[1] = d[2] = v[0] = v[1] = v[2] = 0; return; }
        if (time <= t.front()) { d[0] = dx[0]; d[1] = dy[0]; d[2] = dz[0]; v[0] = vx[0]; v[1] = vy[0]; v[2] = vz[0]; return; }
        if (time >= t.back()) {
            std::size_t e = t.size() - 1;
            d[0] = dx[e]; d[1] = dy[e]; d[2] = dz[e]; v[0] = vx[e]; v[1] = vy[e]; v[2] = vz[e]; return;
        }
        std::size_t i = std::upper_bound(t.begin(), t.end(), time) - t.begin() - 1;
        double s = (time - t[i]) / (t[i + 1] - t[i]);
        auto li = [&](const std::vector<double>& a) { return a[i] + s * (a[i + 1] - a[i]); };
        d[0] = li(dx); d[1] = li(dy); d[2] = li(dz); v[0] = li(vx); v[1] = li(vy); v[2] = li(vz);
    }
};

struct Body {
    Motion motion;
    double ref[3] = {0, 0, 0};   // reference point of the moment (at zero displacement)
    // fluid force and moment on the body at the corrector stage of each step, and its time
    std::vector<double> time, fx, fy, fz, mx, my, mz;
};

// Move every body's particles to their rest position plus the body's displacement at t,
// with the body's velocity.
inline void place_bodies(Particles& ps, const std::vector<Body>& bodies, double t) {
    if (bodies.empty()) return;
    std::vector<double> d(3 * bodies.size()), v(3 * bodies.size());
    for (std::size_t k = 0; k < bodies.size(); ++k) bodies[k].motion.at(t, &d[3 * k], &v[3 * k]);
    const std::int64_t n = static_cast<std::int64_t>(ps.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t a = 0; a < n; ++a) {
        if (ps.kind[a] != MOVING) continue;
        const int k = ps.body[a];
        ps.x[a] = ps.x0[a] + d[3 * k]; ps.y[a] = ps.y0[a] + d[3 * k + 1]; ps.z[a] = ps.z0[a] + d[3 * k + 2];
        ps.vx[a] = v[3 * k]; ps.vy[a] = v[3 * k + 1]; ps.vz[a] = v[3 * k + 2];
    }
}

// Append the forces and moments of one pass (6 per body: fx, fy, fz, mx, my, mz) at time t.
inline void record_body_forces(std::vector<Body>& bodies, const std::vector<double>& f, double t) {
    for (std::size_t k = 0; k < bodies.size(); ++k) {
        Body& b = bodies[k];
        b.time.push_back(t);
        b.fx.push_back(f[6 * k]); b.fy.push_back(f[6 * k + 1]); b.fz.push_back(f[6 * k + 2]);
        b.mx.push_back(f[6 * k + 3]); b.my.push_back(f[6 * k + 4]); b.mz.push_back(f[6 * k + 5]);
    }
}

}  // namespace wec::sph
