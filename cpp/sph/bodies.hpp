// Rigid bodies of the SPH core (SPEC section 5, "Bodies"): a body is the set of its MOVING
// boundary particles plus a motion law, prescribed (a table) or floating (heave moved by the
// fluid force and the PTO of cpp/body/pto.hpp, the same terms as the Cummins model's). The
// fluid force on every body is recorded at the corrector stage of each step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "body/pto.hpp"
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

// Velocity update of a heaving body of mass m over dt under f_ext (fluid force and weight,
// held over the step) and its PTO (SPEC section 5, "Bodies"). The linear damper is taken at
// the step's mean velocity (implicit, stable for any damping), spring and end stops at the
// mid-step heave z_mid; a Coulomb damper sticks and slips as in the Cummins model. Returns
// the new velocity and the PTO force that produced it, m (w1 - w0) / dt - f_ext, so the
// work books close exactly: f_pto (w0 + w1) dt / 2 is the PTO's work over the step.
struct HeaveUpdate { double w1, f_pto; };
inline HeaveUpdate heave_velocity(const PtoParams& pto, CoulombState& cs, double m, double z_mid, double w0,
                                  double f_ext, double dt) {
    PtoParams springs = pto;
    springs.damping = 0.0;
    const double other = f_ext + pto_smooth_force(springs, z_mid, w0);
    double fc = 0.0;
    if (pto.friction > 0.0) {
        fc = coulomb_force(pto, cs, w0, other);
        if (cs.stuck) return {0.0, -f_ext};   // static friction holds the body at rest
    }
    const double b = pto.damping;
    double w1 = (m * w0 + dt * (other + fc - 0.5 * b * w0)) / (m + 0.5 * dt * b);
    if (pto.friction > 0.0 && coulomb_reversal(cs, w1)) w1 = 0.0;   // came to rest within the step
    return {w1, m * (w1 - w0) / dt - f_ext};
}

// A floating body, heave only (the paper's prismatic joint): its particles sit at their rest
// positions x0 plus (0, 0, z). The heave from equilibrium is origin + z (a decay starts with
// the particles built at its offset). Symplectic in step with the fluid: the predictor
// takes the force at t^n, the corrector the force at t^n+1/2, z^n+1 = z^n + dt (w^n + w^n+1)/2.
struct Floating {
    bool on = false;
    double mass = 0.0;      // the full body's [kg] (2D: per unit length)
    double scale = 1.0;     // the full body's force over the simulated part's (symmetry planes)
    double origin = 0.0;    // heave of the rest positions from equilibrium [m]
    double release = 0.0;   // held at its start until this time [s]
    PtoParams pto;
    CoulombState cs;
    double z = 0.0, w = 0.0, z_n = 0.0, w_n = 0.0;   // now and at the start of the step
    // per step, at its end: time, heave from equilibrium, velocity, the fluid force at
    // mid-step (full body), the PTO force, the PTO's absorbed power over the step
    std::vector<double> t, heave, velocity, f_fluid, f_pto, power;

    bool held(double time) const { return time < release; }

    // predictor to t^n + dt/2 from the fluid force f (full body) at t^n
    void predict(double time, double f, double gravity, double half_dt) {
        z_n = z; w_n = w;
        if (held(time)) return;
        CoulombState trial = cs;   // the stick-slip state is committed by the corrector only
        w = heave_velocity(pto, trial, mass, origin + z_n, w_n, f - mass * gravity, half_dt).w1;
        z = z_n + half_dt * w_n;
    }

    // corrector to t^n+1 from the fluid force f at t^n + dt/2, and the step's record
    void correct(double time, double f, double gravity, double dt) {
        double fp = 0.0;
        if (held(time)) { z = z_n; w = w_n; }
        else {
            const HeaveUpdate u = heave_velocity(pto, cs, mass, origin + z, w_n, f - mass * gravity, dt);
            w = u.w1; fp = u.f_pto;
            z = z_n + 0.5 * dt * (w_n + w);
        }
        t.push_back(time + dt); heave.push_back(origin + z); velocity.push_back(w);
        f_fluid.push_back(f); f_pto.push_back(fp); power.push_back(-fp * 0.5 * (w_n + w));
    }
};

struct Body {
    Motion motion;
    Floating floating;
    double ref[3] = {0, 0, 0};   // reference point of the moment (at zero displacement)
    // fluid force and moment on the body at the corrector stage of each step, and its time
    std::vector<double> time, fx, fy, fz, mx, my, mz;
};

// Move every body's particles to their rest position plus the body's displacement at t,
// with the body's velocity.
inline void place_bodies(Particles& ps, const std::vector<Body>& bodies, double t) {
    if (bodies.empty()) return;
    std::vector<double> d(3 * bodies.size()), v(3 * bodies.size());
    for (std::size_t k = 0; k < bodies.size(); ++k) {
        const Floating& f = bodies[k].floating;
        if (!f.on) { bodies[k].motion.at(t, &d[3 * k], &v[3 * k]); continue; }
        d[3 * k] = d[3 * k + 1] = v[3 * k] = v[3 * k + 1] = 0.0;
        d[3 * k + 2] = f.z; v[3 * k + 2] = f.w;
    }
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

inline bool any_floating(const std::vector<Body>& bodies) {
    for (const Body& b : bodies) if (b.floating.on) return true;
    return false;
}

// The floating bodies' predictor (at = 0) or corrector (at = 1) from the last pass's forces f.
inline void advance_floating(std::vector<Body>& bodies, const std::vector<double>& f, double time,
                             double gravity, double dt, int at) {
    for (std::size_t k = 0; k < bodies.size(); ++k) {
        Floating& fb = bodies[k].floating;
        if (!fb.on) continue;
        const double fz = fb.scale * f[6 * k + 2];
        if (at == 0) fb.predict(time, fz, gravity, 0.5 * dt);
        else fb.correct(time, fz, gravity, dt);
    }
}

}  // namespace wec::sph
