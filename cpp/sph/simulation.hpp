// Weakly compressible SPH simulation (SPEC section 5): particles as a
// structure of arrays, cell-linked-list neighbours, the interaction pass
// ([SPH-2]..[SPH-5]), the symplectic integrator ([SPH-7]), DBC walls, rigid
// bodies with prescribed motion, damping zones and periodic axes.
//
// Geometry: dim = 3, dim = 2 in the vertical (x, z) plane (y unused), or the
// axisymmetric meridian plane (r, z) of SPEC section 5b (dim = 2, axisymmetric,
// x = r >= 0): the same loops with area masses, a mirror across the axis and the
// hoop terms of [AX-1] and [AX-2]. Gravity acts along -z.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "sph/equations.hpp"
#include "sph/kernel.hpp"
#include "sph/neighbours.hpp"

namespace wec::sph {

enum Kind : int { FLUID = 0, WALL = 1, MOVING = 2 };
enum class Diffusion { NONE = 0, MOLTENI = 1, FOURTAKAS = 2 };

struct Params {
    int dim = 2;
    double dp = 0.01;
    double h = 0.0;              // smoothing length (coefh sqrt(dim) dp)
    double rho0 = 1000.0;
    double c0 = 0.0;             // reference speed of sound [m/s]
    double gravity = 9.81;       // along -z
    double alpha = 0.01;         // artificial viscosity [SPH-3]
    // axisymmetric: the artificial viscosity of a pair whose nearer ring is within 2h of the
    // axis is at least axis_alpha (1 - r_min / 2h), r_min = min(r_a, |r_b|) (see interact())
    double axis_alpha = 0.0;
    double delta = 0.1;          // density diffusion [SPH-5]
    int diffusion = 2;           // Diffusion
    int boundary = 0;            // 0: DBC, 1: mDBC (ghost nodes, English et al. 2022)
    double cfl = 0.2;
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};   // domain (particles leaving it stop the run)
    bool periodic[3] = {false, false, false};
    // damping zone along x: velocities relaxed to zero, weight ((x - x0)/(x1 - x0))^2, rate [1/s]
    double damping_x0 = 0.0, damping_x1 = 0.0, damping_rate = 0.0;
    double damping2_x0 = 0.0, damping2_x1 = 0.0;   // a second zone (x0 > x1: weight grows towards -x)
    // box damping zone: weight ((max(|x - cx| - ax, |y - cy| - ay, 0)) / length)^2 (y ignored in 2D)
    double damping_box_cx = 0.0, damping_box_cy = 0.0, damping_box_ax = 0.0, damping_box_ay = 0.0,
           damping_box_length = 0.0;
    // symmetry planes (mirror particles, SPEC section 5): x = sym_x (fluid on x > sym_x), y = sym_y
    bool sym_x_on = false, sym_y_on = false;
    double sym_x = 0.0, sym_y = 0.0;
    // SPEC section 5b: x is the radius r >= 0, `mass` holds ring masses m_a = rho0 2 pi r_a0 dp^2;
    // the axis r = 0 is a mirror plane (set by the constructor)
    bool axisymmetric = false;
    // start-up relaxation: until relax_until [s] every fluid velocity is relaxed towards zero at
    // relax_rate [1/s], so the lattice settles into the discrete equilibrium before the test starts
    double relax_until = 0.0, relax_rate = 0.0;
    // SPEC section 5b, [AX-2] (see interact()): 0 the corrected ring form (the default);
    // 1 near-axis blend of the uncorrected ring form: pairs of a particle within 2h of the axis
    // blend from it (weight 1 - beta) to the area form (beta = 1 - r_a / 2h), the hoop term
    // with 1 - beta; 2 the area form everywhere (beta = 1, no hoop term in the momentum;
    // [AX-1] with rho_a); 3 the uncorrected ring form (radial hoop term only, no boundary part).
    // Replacing [AX-1]'s u/r by the SPH du/dr near the axis made the near-axis jet of the
    // uncorrected form worse (issue 6 note)
    int axi_momentum = 0;
    // mDBC, the pressure part of a fluid-wall pair's force: 0 along the pair line as in
    // DualSPHysics (the default); 1 along the wall particle's normal, taken as its ghost
    // offset's direction (experimental). A wall of particles seen along pair lines is rough on
    // the scale of dp: fluid sliding along it (a heaving body's sides) feels a Coulomb-like
    // friction, which in the inviscid forced heave of a half-immersed circle took about 40 % of
    // the power the body put in, and the force counted it as radiation damping. Along the normal
    // an inviscid wall pushes normally; in one run at D/dp 26 the radiated flux then matched the
    // power put in (benchmarks/energy_budget_2d.py), but at D/dp 16 that gain moved with the
    // rounding of the sums (README, "Wall roughness"): unproven. The viscous part of the pair
    // force ([SPH-3]) and the axisymmetric ring form's wall correction stay along the pair line. Not the default: it
    // is not consistent. A wall's pair forces also carry, tangentially, its share of the
    // hydrostatic gradient along a vertical face, and near an edge a push that is along no face
    // normal; without them fluid entered flat-bottomed sections and the axisymmetric hemisphere
    // went unstable near the axis. The default cure for the roughness is a finer body lattice
    // (forced_heave.body_refine; README, "Wall roughness").
    int wall_force = 0;
    // neighbour lists gathered to 2h + skin serve the following stages and steps (Verlet lists)
    // while no particle has drifted by more than half the skin since they were gathered (off:
    // every stage sorts and gathers afresh; the results are the same, the tests compare them)
    bool reuse_lists = true;
    double list_skin = 0.05;   // the skin, in units of h (measured: benchmarks/bench_sph_throughput.py --skins)
    // choose the skin again at each gather, in [list_skin, list_skin_max] h, from the drift rate
    // the last lists saw (Simulation::choose_skin); off: list_skin throughout
    bool list_skin_auto = false;
    double list_skin_max = 0.3;
    // fluid-fluid pairs once each (half lists, b > a, and a particle's own mirror image): the
    // pair's terms for both ends from one evaluation, b's end into per-thread sums (interact).
    // Off: every pair twice, once from each end, in the SIMD gather loop. Only the order of the
    // sums differs; the near-axis blend and area forms of [AX-2] (axi_momentum 1, 2) always
    // gather. On (the default): cylinder2's forced heave (axisymmetric D/dp 30 and 50, 2D D/dp 30,
    // 3D D/dp 8) ran 1.04-1.31x as fast by the median of alternate ten-step blocks and
    // 1.20-1.30x by the fastest, on one thread and on two (benchmarks/bench_half_pairs.py)
    bool half_pairs = true;
};

// Prescribed rigid-body motion: displacement and velocity tabulated in time (linear interpolation).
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
    double ref[3] = {0, 0, 0};   // reference point for the moment (at zero displacement)
    // fluid force and moment on the body at the corrector stage of each step, and the time of evaluation
    std::vector<double> time, fx, fy, fz, mx, my, mz;
};

class Simulation {
public:
    // Particle arrays (structure of arrays), in cell order after each step; `id` is stable.
    std::vector<double> x, y, z, vx, vy, vz, rho, mass;
    std::vector<double> x0, y0, z0;   // rest positions of body particles
    std::vector<double> gx, gy, gz;   // mDBC: ghost node offset r_ghost - r_k of each boundary particle (0: none)
    std::vector<int> kind, body;
    std::vector<std::int64_t> id;
    std::vector<Body> bodies;
    Params p;
    Kernel kernel;
    Grid grid;
    double time = 0.0;
    double dt_last = 0.0;
    std::int64_t steps = 0;
    std::int64_t dt_warnings = 0;

    Simulation(const Params& params, std::vector<double> px, std::vector<double> py, std::vector<double> pz,
               std::vector<double> pvx, std::vector<double> pvy, std::vector<double> pvz, std::vector<double> prho,
               std::vector<double> pmass, std::vector<int> pkind, std::vector<int> pbody, int nbodies)
        : x(std::move(px)), y(std::move(py)), z(std::move(pz)), vx(std::move(pvx)), vy(std::move(pvy)),
          vz(std::move(pvz)), rho(std::move(prho)), mass(std::move(pmass)), kind(std::move(pkind)),
          body(std::move(pbody)), p(params) {
        std::size_t n = x.size();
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
        bodies.resize(nbodies);
        for (std::size_t a = 0; a < n; ++a) {
            if (kind[a] < 0 || kind[a] > 2) throw std::invalid_argument("Simulation: unknown particle kind");
            if (kind[a] == MOVING && (body[a] < 0 || body[a] >= nbodies)) throw std::invalid_argument("Simulation: moving particle without a valid body");
            if (kind[a] != MOVING) body[a] = -1;
        }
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
        acc_x_.resize(n); acc_y_.resize(n); acc_z_.resize(n); arho_.resize(n); visc_.resize(n); press_.resize(n);
        sort();
    }

    std::size_t size() const { return x.size(); }

    // Continue from a saved state: particle positions, velocities and densities given in
    // the original (id) order, with the time and step count at which they were saved.
    void restore(const std::vector<double>& px, const std::vector<double>& py, const std::vector<double>& pz,
                 const std::vector<double>& pvx, const std::vector<double>& pvy, const std::vector<double>& pvz,
                 const std::vector<double>& prho, double t, std::int64_t nsteps) {
        for (const auto* v : {&px, &py, &pz, &pvx, &pvy, &pvz, &prho})
            if (v->size() != size()) throw std::invalid_argument("restore: arrays must have one entry per particle");
        for (std::size_t a = 0; a < size(); ++a) {
            const std::int64_t i = id[a];
            x[a] = px[i]; y[a] = py[i]; z[a] = pz[i]; vx[a] = pvx[i]; vy[a] = pvy[i]; vz[a] = pvz[i]; rho[a] = prho[i];
        }
        time = t;
        steps = nsteps;
        sort();
    }

    // mDBC ghost offsets, given in the original particle order (by id).
    void set_ghosts(const std::vector<double>& ox, const std::vector<double>& oy, const std::vector<double>& oz) {
        if (ox.size() != size() || oy.size() != size() || oz.size() != size())
            throw std::invalid_argument("set_ghosts: arrays must have one entry per particle");
        for (std::size_t a = 0; a < size(); ++a) {
            gx[a] = ox[id[a]]; gy[a] = oy[id[a]]; gz[a] = oz[id[a]];
        }
    }
    double eos_b() const { return b_eos_; }

    // One symplectic step (predictor to t + dt/2, corrector). Returns dt.
    double step() {
        const std::size_t n = size();
        const bool mdbc = p.boundary == 1;
        // forces at t^n: the lists (and cell order) of an earlier stage serve while every
        // particle is within half the skin of where it was when they were gathered
        const bool reuse0 = lists_reusable();
        if (reuse0) ++list_reuses;
        else { choose_skin(); sort(); }
        if (mdbc) boundary_pass(reuse0);
        interact(false, reuse0);
        double dt = time_step();
        dt_last = dt;
        const double h2 = 0.5 * dt;
        // predictor
        rho_n_ = rho;
        vx_n_ = vx; vy_n_ = vy; vz_n_ = vz;
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < static_cast<std::int64_t>(n); ++a) {
            rho[a] = rho_n_[a] + h2 * arho_[a];
            if (kind[a] == FLUID) {
                x[a] += h2 * vx[a]; y[a] += h2 * vy[a]; z[a] += h2 * vz[a];
                vx[a] += h2 * acc_x_[a]; vy[a] += h2 * acc_y_[a]; vz[a] += h2 * acc_z_[a];
            } else {
                rho[a] = mdbc ? rho_n_[a] : std::max(rho[a], p.rho0);   // no suction at walls
            }
        }
        place_bodies(time + h2);
        // forces at t^{n+1/2}: likewise
        stale_margin_ = grid_margin();
        const bool reuse = lists_reusable();
        if (reuse) { refresh_pair_mass(); ++list_reuses; }
        else { choose_skin(); sort(); }
        if (mdbc) boundary_pass(reuse);
        interact(true, reuse);
        record_body_forces(time + h2);
        // corrector
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < static_cast<std::int64_t>(n); ++a) {
            double eps = -arho_[a] / rho[a] * dt;
            if (kind[a] == FLUID || !mdbc) rho[a] = rho_n_[a] * (2.0 - eps) / (2.0 + eps);
            if (kind[a] == FLUID) {
                vx[a] = vx_n_[a] + dt * acc_x_[a];
                vy[a] = vy_n_[a] + dt * acc_y_[a];
                vz[a] = vz_n_[a] + dt * acc_z_[a];
                x[a] += h2 * vx[a]; y[a] += h2 * vy[a]; z[a] += h2 * vz[a];
            } else {
                rho[a] = std::max(rho[a], p.rho0);
            }
        }
        time += dt;
        place_bodies(time);
        apply_damping(dt);
        wrap_periodic();
        refresh_pair_mass();
        stale_margin_ = grid_margin();
        ++steps;
        check();
        return dt;
    }

    // Advance until time >= t_end or max_steps steps. Returns steps taken.
    std::int64_t run_until(double t_end, std::int64_t max_steps) {
        std::int64_t k = 0;
        while (time < t_end && k < max_steps) { step(); ++k; }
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
        for (std::size_t g = 0; g < px.size(); ++g) {
            double num = 0, den = 0;
            for_point_neighbours(px[g], py[g], pz[g], -1, true,
                                 [&](std::int64_t b, double, double, double, double r2, double, double, double) {
                double w = kernel.w(std::sqrt(r2)) * pm_[b] / rho[b];
                num += w * pressure(rho[b], p.rho0, b_eos_);
                den += w;
            });
            if (den > 0.1) out[g] = num / den;   // enough fluid around the gauge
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
                (void)r2;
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
        for (std::size_t a = 0; a < size(); ++a) { out[3 * a] = acc_x_[a]; out[3 * a + 1] = acc_y_[a]; out[3 * a + 2] = acc_z_[a]; }
        return out;
    }
    std::vector<double> last_density_rate() const { return arho_; }

    // SPEC section 5b area monitor: fluid particle area V_a / dp^2 = mu_a / (rho_a dp^2):
    // {min, max, number of fluid particles outside [0.5, 2]} (1, 1, 0 outside the axisymmetric mode).
    std::vector<double> area_monitor() const {
        if (!p.axisymmetric) return {1.0, 1.0, 0.0};
        double lo = std::numeric_limits<double>::infinity(), hi = 0.0, out = 0.0;
        const double dp2 = p.dp * p.dp;
        for (std::size_t a = 0; a < size(); ++a) {
            if (kind[a] != FLUID) continue;
            const double v = pm_[a] / (rho[a] * dp2);
            lo = std::min(lo, v); hi = std::max(hi, v);
            if (v < 0.5 || v > 2.0) out += 1.0;
        }
        return {lo, hi, out};
    }
    void compute_rates() { sort(); interact(false); }
    std::int64_t list_reuses = 0;   // stages that reused stored neighbour lists (no sort, no search)
    double list_skin_now() const { return list_skin() / p.h; }   // the stored lists' skin [h]

    // Precision study (issue 3): the fluid rates of [SPH-2]..[SPH-5] at the current state in
    // double (the solver's pass) and again with every pair term in float (positions kept in
    // double, separations rounded to float, as DualSPHysics does). Returns, per particle in the
    // current order, acceleration (3 values) and density rate in double then in float:
    // {acc_d (3n), drho_d (n), acc_f (3n), drho_f (n)}; boundary particles carry zeros.
    std::vector<std::vector<double>> precision_study() {
        sort();
        if (p.boundary == 1) boundary_pass();
        interact(false);
        const std::int64_t n = static_cast<std::int64_t>(size());
        std::vector<double> acc_d(3 * n), drho_d(n), acc_f(3 * n, 0.0), drho_f(n, 0.0);
        for (std::int64_t a = 0; a < n; ++a) {
            const bool fl = kind[a] == FLUID;
            acc_d[3 * a] = fl ? acc_x_[a] : 0.0; acc_d[3 * a + 1] = fl ? acc_y_[a] : 0.0;
            acc_d[3 * a + 2] = fl ? acc_z_[a] : 0.0; drho_d[a] = fl ? arho_[a] : 0.0;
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
                ar += mb * vr * fk;
                if (diffuse && kind[b] == FLUID) {
                    F drho = rhob - rhoa;
                    if (fourtakas) drho -= hydrostatic_density_difference(F(z[a]), F(z[b]), rho0, g, beos);
                    ar += dcoef * diffusion_term(drho, r2, fk, eta2, mb, rhob);
                }
                const F pib = artificial_viscosity(vr, r2, h, eta2, alpha, c0, F(0.5) * (rhoa + rhob));
                const F s = -mb * ((pa + pf[b]) / (rhoa * rhob) + pib) * fk;
                ax += s * dx; ay += s * dy; az += s * dz;
            });
            acc_f[3 * a] = ax; acc_f[3 * a + 1] = ay; acc_f[3 * a + 2] = double(az) - p.gravity;
            drho_f[a] = ar;
        }
        return {acc_d, drho_d, acc_f, drho_f};
    }

private:
    double b_eos_ = 0.0, eta2_ = 0.0;
    std::vector<double> acc_x_, acc_y_, acc_z_, arho_, visc_, press_, inv_rho_, press_r2_, inv_x_;
    // interact's half-list pass (Params::half_pairs): per thread, per particle the fluid pairs' sums
    std::vector<double> half_sums_;
    // ar, ax, ay, az, qa, qz, vmax and a pad: one particle's sums in one cache line
    static constexpr int HALF_SUMS = 8;
    std::vector<double> rho_n_, vx_n_, vy_n_, vz_n_;
    std::vector<double> scratch_;
    std::vector<int> iscratch_;
    std::vector<std::int64_t> lscratch_;
    std::vector<double> body_f_;   // per body: fx, fy, fz, mx, my, mz
    std::vector<int> is_bound_;
    std::vector<double> area_mass_;   // axisymmetric: mu_a = m_a / (2 pi r_a)
    std::vector<double> sort_x_, sort_y_, sort_z_;   // positions when the grid was built
    // grid_margin() whenever positions moved without a sort (after the predictor, at the end of a
    // step; 0 after a sort): the searches read it instead of repeating the O(N) pass per point
    double stale_margin_ = 0.0;
    double skin_ = 0.0;               // the skin of the stored lists [m] (set in the constructor, choose_skin)
    std::int64_t reuses_at_gather_ = 0;   // list_reuses when the stored lists were gathered
    // the stored lists hold every pair within 2h now: no particle (nor ghost node, which moves
    // with its particle) drifted by more than half the skin since they were gathered
    bool lists_reusable() const {
        return p.reuse_lists && lists_.valid && (p.boundary != 1 || ghost_lists_.valid) &&
               2.0 * stale_margin_ <= list_skin();
    }
    const double* pm_ = nullptr;      // the mass the pair sums use: `mass`, or area_mass_ (axisymmetric)

    // SPEC section 5b: area mass mu_a = m_a / (2 pi r_a) from the current radius (the mirror
    // image of a particle carries the same mu); in 2D and 3D the particle mass itself (no copy).
    // Called by sort() (which moves `mass`) and after positions change.
    void refresh_pair_mass() {
        if (!p.axisymmetric) { pm_ = mass.data(); return; }
        const std::int64_t n = static_cast<std::int64_t>(size());
        area_mass_.resize(n);
        // radius floor dp/4: a ring of the innermost lattice column (r0 = dp/2) that a converging
        // flow carries closer to the axis would hold an area above 2 dp^2 and dominate its
        // neighbours' sums (cylinder2's viscous forced heave at D/dp = 20 stopped at t = 2.36 s
        // with a particle at r = 0.06 dp; with the floor it runs through)
        const double floor_r = 0.25 * p.dp;
        constexpr double two_pi = 6.283185307179586;
#pragma omp parallel for schedule(static)
        // (fluid only: boundary particles stay put, and a body's on a finer lattice sits nearer the axis)
        for (std::int64_t a = 0; a < n; ++a)
            area_mass_[a] = mass[a] / (two_pi * (kind[a] == FLUID ? std::max(std::fabs(x[a]), floor_r) : std::fabs(x[a])));
        pm_ = area_mass_.data();
    }

    template <class T>
    void permute(std::vector<T>& v, std::vector<T>& tmp) {
        const auto& o = grid.order;
        tmp.resize(v.size());
        const std::int64_t n = static_cast<std::int64_t>(v.size());
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) tmp[a] = v[o[a]];
        v.swap(tmp);
    }

    void sort() {
        for (std::size_t a = 0; a < size(); ++a) is_bound_[a] = kind[a] != FLUID;
        grid.build(x.data(), y.data(), z.data(), is_bound_.data(), static_cast<std::int64_t>(size()));
        for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &rho, &mass, &x0, &y0, &z0, &gx, &gy, &gz}) permute(*v, scratch_);
        // the start-of-step state saved by the predictor travels with its particles too
        for (auto* v : {&rho_n_, &vx_n_, &vy_n_, &vz_n_})
            if (v->size() == x.size()) permute(*v, scratch_);
        permute(kind, iscratch_);
        permute(body, iscratch_);
        permute(id, lscratch_);
        sort_x_ = x; sort_y_ = y; sort_z_ = z;
        stale_margin_ = 0.0;
        lists_.valid = ghost_lists_.valid = false;   // the stored lists' indices belong to the old order
        refresh_pair_mass();
    }

    // Largest displacement of any particle since the grid was built (sort): a search of radius
    // 2h + grid_margin() on that grid finds every pair within 2h now.
    double grid_margin() const {
        const std::int64_t n = static_cast<std::int64_t>(size());
        double m2 = 0.0;
#pragma omp parallel for reduction(max : m2) schedule(static)
        for (std::int64_t a = 0; a < n; ++a) {
            const double dx = x[a] - sort_x_[a], dy = y[a] - sort_y_[a], dz = z[a] - sort_z_[a];
            m2 = std::max(m2, dx * dx + dy * dy + dz * dz);
        }
        return std::sqrt(m2);
    }
    // Skin of the stored neighbour lists (see interact). A half step drifts a particle by at most
    // dt/2 |v| <= 0.01 h ([SPH-7]: dt <= 0.2 h / (10 |v|)), so the lists last at least a step in
    // the fastest flows and tens of steps where |v| << c0 / 10 (forced heave: about 0.01 c0);
    // step() checks the drift at every stage. The skin pairs (r > 2h) add exact zeros.
    double list_skin() const { return skin_; }

    // Params::list_skin_auto: the skin for the lists about to be gathered. A skin s keeps lists
    // for L = s / (2 delta) stages, delta the largest drift per stage, and widens the pair loop
    // by (1 + s / 2h)^dim; per stage a run pays about P (1 + s/2h)^dim + G / L, P a pair pass
    // over 2h and G a sort and gather. The least cost is at s^2 (1 + s/2h)^(dim - 1) =
    // (4 / dim) (G / P) delta h; with G / P = 4 (the 3D dam break's whole runs at 0.05 and 0.1 h
    // give 4.2) the skin is sqrt((16 / dim) delta h) / (1 + s/2h)^((dim - 1)/2), in
    // [list_skin, list_skin_max] h. delta is read off the lists being dropped: the drift
    // (stale_margin_) over the stages they served. Lists dropped for another reason (a sort
    // from outside, restore) keep the skin. Deterministic: it depends on the state only.
    void choose_skin() {
        if (p.list_skin_auto && lists_.valid) {
            // the stages the lists served, and this one that found them stale
            const double delta = stale_margin_ / static_cast<double>(list_reuses - reuses_at_gather_ + 1);
            const double h = p.h, lo = p.list_skin * h, hi = std::max(p.list_skin_max * h, lo);
            double s = std::sqrt(16.0 / p.dim * delta * h);
            s /= std::pow(1.0 + 0.5 * s / h, 0.5 * (p.dim - 1));   // one fixed-point pass of the factor
            skin_ = std::min(std::max(s, lo), hi);
        }
        reuses_at_gather_ = list_reuses;
    }

    template <class F>
    void for_neighbours(std::int64_t a, F&& f) const { for_neighbours(a, false, f); }

    // neighbours of a within 2h; fluid_only skips boundary particles
    template <class F>
    void for_neighbours(std::int64_t a, bool fluid_only, F&& f) const {
        for_point_neighbours(x[a], y[a], z[a], a, fluid_only, f);
    }

    // The candidate ranges of a point and of its mirror images across the symmetry planes:
    // range(mx, my, ox, oy, skip, b0, b1) for each range [b0, b1) of the grid within `radius` of
    // the point (mx = my = 1) or of its image (mx = -1: across x = sym_x; my likewise). Each
    // candidate b is to be mirrored back, x_b -> 2 sym_x - x_b when mx = -1, so that
    // xa - x_b' = ox - mx x_b with ox = xa - 2 sym_x (ox = xa for the direct scan), and the same
    // in y. Images are scanned when the point lies within `near` of the plane; skip is `self`
    // for the direct scan and -1 for the images (a particle's image is a true neighbour).
    template <class R>
    void for_image_ranges(double xa, double ya, double za, std::int64_t self, bool fluid_only, double radius,
                          double near, R&& range) const {
        auto scan = [&](int mx, int my, std::int64_t skip) {
            const double ox = mx == 1 ? xa : xa - 2.0 * p.sym_x, oy = my == 1 ? ya : ya - 2.0 * p.sym_y;
            grid.for_each_range(mx == 1 ? xa : 2.0 * p.sym_x - xa, my == 1 ? ya : 2.0 * p.sym_y - ya, za, radius,
                                fluid_only, [&](std::int64_t b0, std::int64_t b1) {
                range(mx, my, ox, oy, skip, b0, b1);
            });
        };
        scan(1, 1, self);
        const bool near_x = p.sym_x_on && xa - p.sym_x < near;
        const bool near_y = p.sym_y_on && p.dim == 3 && ya - p.sym_y < near;
        if (near_x) scan(-1, 1, -1);
        if (near_y) scan(1, -1, -1);
        if (near_x && near_y) scan(-1, -1, -1);
    }

    // All particles b (and mirror images of b across the symmetry planes) within 2h of the
    // point, excluding the direct pair with `self`. f(b, dx, dy, dz, r2, sx, sy) gets the
    // separation point - b (or point - image of b) and the signs sx, sy that the image
    // applies to b's x and y velocity (+1 for the direct pair).
    template <class F>
    void for_point_pairs(double xa, double ya, double za, std::int64_t self, bool fluid_only, F&& f) const {
        const double s2 = kernel.support2;
        const double radius = 2.0 * p.h + stale_margin_;   // the grid may be a stage old
        const bool wrap = grid.periodic[0] || grid.periodic[1] || grid.periodic[2];
        const double* xs = x.data();
        const double* ys = y.data();
        const double* zs = z.data();
        for_image_ranges(xa, ya, za, self, fluid_only, radius, radius,
                         [&](int mx, int my, double ox, double oy, std::int64_t skip, std::int64_t b0, std::int64_t b1) {
            const double smx = mx, smy = my;
            for (std::int64_t b = b0; b < b1; ++b) {
                double dx = ox - smx * xs[b], dy = oy - smy * ys[b], dz = za - zs[b];
                if (wrap) { dx = grid.wrap(dx, 0); dy = grid.wrap(dy, 1); dz = grid.wrap(dz, 2); }
                const double r2 = dx * dx + dy * dy + dz * dz;
                if (r2 >= s2 || b == skip) continue;
                f(b, dx, dy, dz, r2, smx, smy);
            }
        });
    }

    // The same pairs with the kernel factor F (grad_a W_ab = r_ab F): f(b, dx, dy, dz, r2, F, sx, sy).
    template <class F>
    void for_point_neighbours(double xa, double ya, double za, std::int64_t self, bool fluid_only, F&& f) const {
        for_point_pairs(xa, ya, za, self, fluid_only,
                        [&](std::int64_t b, double dx, double dy, double dz, double r2, double sx, double sy) {
            f(b, dx, dy, dz, r2, kernel.f(std::sqrt(r2)), sx, sy);
        });
    }

    // Neighbours of one particle gathered before the arithmetic (one list per thread): the
    // branchy candidate scan stays apart from the pair loops, which run over contiguous lists,
    // fluid and boundary neighbours apart. An entry is the index b with two flags, b seen
    // through the x mirror (bit 62) and the y mirror (bit 61); the pair loops recompute the
    // separation, which costs less than storing it. Aligned to a cache line: the threads'
    // counters n must not share one (false sharing cost a third of the two-thread speed).
    static constexpr std::int64_t MIRROR_X = std::int64_t(1) << 62, MIRROR_Y = std::int64_t(1) << 61,
                                  INDEX_MASK = MIRROR_Y - 1;
    struct alignas(64) PairList {
        std::vector<std::int64_t> e;
        std::size_t n = 0;
        void clear() { n = 0; }
        void reserve(std::int64_t more) {   // room for `more` entries after the n held
            const std::size_t need = n + static_cast<std::size_t>(more);
            if (need > e.size()) e.resize(std::max<std::size_t>(2 * need, 64));
        }
    };
    // Neighbour lists kept for the following stages (Verlet lists; see interact): per thread
    // the entries (PairLists: cache-line aligned, so the threads' appends do not share a line),
    // per particle its thread, offset and fluid / boundary counts; valid until the next sort.
    struct StoredLists {
        std::vector<PairList> entries;
        std::vector<int> tid;
        std::vector<std::int64_t> off;
        std::vector<std::int32_t> nf, nb;
        bool valid = false;
        void reset(std::int64_t n, int nthreads) {
            valid = true;
            entries.resize(nthreads);
            for (auto& v : entries) v.clear();
            tid.resize(n); off.resize(n); nf.resize(n); nb.resize(n);
        }
        // particle a's fluid then boundary neighbours, gathered by thread t
        void put(int t, std::int64_t a, const PairList& fl, const PairList& bl) {
            PairList& st = entries[t];
            tid[a] = t; off[a] = static_cast<std::int64_t>(st.n);
            nf[a] = static_cast<std::int32_t>(fl.n); nb[a] = static_cast<std::int32_t>(bl.n);
            st.reserve(static_cast<std::int64_t>(fl.n + bl.n));
            std::copy(fl.e.begin(), fl.e.begin() + fl.n, st.e.begin() + st.n);
            std::copy(bl.e.begin(), bl.e.begin() + bl.n, st.e.begin() + st.n + fl.n);
            st.n += fl.n + bl.n;
        }
        const std::int64_t* fluid(std::int64_t a) const { return entries[tid[a]].e.data() + off[a]; }
        const std::int64_t* boundary(std::int64_t a) const { return fluid(a) + nf[a]; }
    };
    StoredLists lists_;         // interact's
    StoredLists ghost_lists_;   // the mDBC ghost nodes' fluid neighbours (boundary_pass)
    // Separation a - b (or a - image of b) of a list entry and the image's velocity signs
    // (a mirror across x = sym_x maps x_b to 2 sym_x - x_b and reverses v_x).
    void pair_geometry(double xa, double ya, double za, std::int64_t entry, bool wrap, std::int64_t& b, double& dx,
                       double& dy, double& dz, double& r2, double& sx, double& sy) const {
        b = entry & INDEX_MASK;
        sx = (entry & MIRROR_X) ? -1.0 : 1.0;
        sy = (entry & MIRROR_Y) ? -1.0 : 1.0;
        dx = xa - (1.0 - sx) * p.sym_x - sx * x[b];
        dy = ya - (1.0 - sy) * p.sym_y - sy * y[b];
        dz = za - z[b];
        if (wrap) { dx = grid.wrap(dx, 0); dy = grid.wrap(dy, 1); dz = grid.wrap(dz, 2); }
        r2 = dx * dx + dy * dy + dz * dz;
    }
    // What every pair loop of interact() needs of a list entry: the geometry (pair_geometry),
    // the kernel factor F(r) of [SPH-1] (clamped to 0 beyond 2h, where list-skin pairs lie)
    // and v_ab . r_ab with the image's velocity signs.
    struct PairTerms {
        std::int64_t b;
        double dx, dy, dz, r2, sx, sy, fk, vr;
    };
    PairTerms pair_terms(double xa, double ya, double za, double vxa, double vya, double vza, std::int64_t entry,
                         bool wrap, double inv_h, double fk_c) const {
        PairTerms q;
        pair_geometry(xa, ya, za, entry, wrap, q.b, q.dx, q.dy, q.dz, q.r2, q.sx, q.sy);
        const double t = std::max(0.0, 1.0 - 0.5 * std::sqrt(q.r2) * inv_h);
        q.fk = fk_c * t * t * t;
        q.vr = (vxa - q.sx * vx[q.b]) * q.dx + (vya - q.sy * vy[q.b]) * q.dy + (vza - vz[q.b]) * q.dz;
        return q;
    }
    std::vector<PairList> fluid_pairs_, bound_pairs_;   // per thread
    // one fluid-fluid pair's share of the sums in interact()
    struct FluidPair { double ar, ax, ay, az, qa, qz, vm, big; };

    // The neighbours of particle a (the same pairs as for_point_pairs) into fl (fluid) and bl
    // (boundary). Written out rather than through for_point_pairs' callback: with the values the
    // loop needs in locals and the lists written through local pointers, the compiler keeps
    // them in registers (through captured references it reloaded them for every candidate,
    // since the list stores might alias them).
    // Pairs within `cut` (2h, or 2h + skin for lists kept for the next stage), searched on a grid
    // that is `margin` stale.
    void gather_pairs(std::int64_t a, bool fluid_only, double cut, double margin, PairList& fl, PairList& bl) const {
        gather_pairs_at(x[a], y[a], z[a], a, fluid_only, cut, margin, fl, bl);
    }
    // ... of any point (self: a particle to leave out, -1 for none)
    void gather_pairs_at(double xa, double ya, double za, std::int64_t self, bool fluid_only, double cut,
                         double margin, PairList& fl, PairList& bl) const {
        const double cut2 = cut * cut;
        const bool wrap = grid.periodic[0] || grid.periodic[1] || grid.periodic[2];
        for_image_ranges(xa, ya, za, self, fluid_only, cut + margin, cut,
                         [&](int mx, int my, double ox, double oy, std::int64_t skip, std::int64_t b0, std::int64_t b1) {
            fl.reserve(b1 - b0);
            bl.reserve(b1 - b0);
            const double s2 = cut2, oxl = ox, oyl = oy, zal = za, smx = mx, smy = my;
            const double* xs = x.data();
            const double* ys = y.data();
            const double* zs = z.data();
            const int* ks = kind.data();
            const std::int64_t skipl = skip, fl_l = (mx < 0 ? MIRROR_X : 0) | (my < 0 ? MIRROR_Y : 0);
            std::int64_t* fo = fl.e.data() + fl.n;
            std::int64_t* bo = bl.e.data() + bl.n;
            std::size_t nf = 0, nbd = 0;
            for (std::int64_t b = b0; b < b1; ++b) {
                double dx = oxl - smx * xs[b], dy = oyl - smy * ys[b], dz = zal - zs[b];
                if (wrap) { dx = grid.wrap(dx, 0); dy = grid.wrap(dy, 1); dz = grid.wrap(dz, 2); }
                const double r2 = dx * dx + dy * dy + dz * dz;
                if (r2 >= s2 || b == skipl) continue;
                if (ks[b] == FLUID) fo[nf++] = b | fl_l;
                else bo[nbd++] = b | fl_l;
            }
            fl.n += nf;
            bl.n += nbd;
        });
    }

    // interact's per-call constants, one set for its per-particle pass and for half_pass:
    // [SPH-5]'s pair factor 2 delta h c0 (dif, 0 without diffusion), the Fourtakas hydrostatic
    // factor rho0 g / B (hyd, 0 for the other diffusion forms), the kernel factor F(r) of [SPH-1]
    // as fk_c (1 - q/2)^3, fk_c = -5 alpha_D / h^2, and the near-axis viscosity floor's axa
    // (0 off the axisymmetric mode, where pair_alpha returns alpha itself).
    struct PairConsts {
        double h, c0, eta2, s2, inv_h, inv_2h, fk_c, alpha_v, axa, rho0, dif, hyd, axf;
        bool axi, mdbc, wrap;
    };
    PairConsts pair_consts() const {
        PairConsts k;
        k.h = p.h; k.c0 = p.c0; k.eta2 = eta2_; k.s2 = kernel.support2;
        k.inv_h = 1.0 / p.h; k.inv_2h = 0.5 * k.inv_h; k.fk_c = -5.0 * kernel.alpha / (p.h * p.h);
        k.axi = p.axisymmetric; k.mdbc = p.boundary == 1;
        k.wrap = grid.periodic[0] || grid.periodic[1] || grid.periodic[2];
        k.alpha_v = p.alpha; k.axa = k.axi ? p.axis_alpha : 0.0; k.rho0 = p.rho0; k.axf = k.axi ? 1.0 : 0.0;
        const bool fourtakas = p.diffusion == static_cast<int>(Diffusion::FOURTAKAS);
        const bool diffuse = p.diffusion != static_cast<int>(Diffusion::NONE) && p.delta > 0;
        k.dif = diffuse ? 2.0 * p.delta * p.h * p.c0 : 0.0;
        k.hyd = fourtakas ? p.rho0 * p.gravity / b_eos_ : 0.0;
        return k;
    }

    // The near-axis viscosity floor of a pair (Params::axis_alpha, see interact()):
    // alpha_ab = max(alpha, axa (1 - r_min / 2h)), axa 0 outside the axisymmetric mode.
    static double pair_alpha(double alpha, double axa, double inv_2h, double rmin) {
        return std::max(alpha, axa * std::max(0.0, 1.0 - rmin * inv_2h));
    }
    // [SPH-5], Fourtakas: what the series of rho^H_ab in x = hyd (z_a - z_b) misses where
    // |x| > 0.05, as the pair factor dif (series - exact) (-r2 F) / (r2 + eta2) of a's density
    // rate (times m_b / rho_b); 0 for the pairs the series serves and for list-skin pairs.
    double exact_hydrostatic_fix(double za, double zb, double r2, double hyd, double dif, double inv_h,
                                 double fk_c) const {
        const double xh = hyd * (za - zb);
        if (!(std::fabs(xh) > 0.05) || !(r2 < kernel.support2)) return 0.0;
        const double t = std::max(0.0, 1.0 - 0.5 * std::sqrt(r2) * inv_h), fk = fk_c * t * t * t;
        const double series = hydrostatic_series(xh, p.rho0);
        const double exact = hydrostatic_density_difference(za, zb, p.rho0, p.gravity, b_eos_);
        return dif * (series - exact) * (-r2 * fk) / (r2 + eta2_);
    }

    // Params::half_pairs, interact's first pass (called by every thread of its parallel region;
    // ends at the barrier of its loop): each fluid-fluid pair once, from the end with the lower
    // index (a's own mirror images from a), its terms for both ends from the one evaluation.
    // a's end is summed in registers, b's into this thread's half_sums_; interact adds up the
    // threads' sums per particle. b sees a (or a's image) at d_b = -S d, S = diag(sx, sy, 1) the
    // image's signs (a mirrored component keeps its sign), with the same r2, W, F and v_ab . r_ab
    // (the image's velocity signs cancel); in [AX-2] b's ring weight is r_a' / r_b, r_a' = sx x_a
    // signed for an image; the Fourtakas difference is taken at -x. Without stored lists to reuse
    // it gathers them, keeps fluid a's fluid pairs with b > a (or a's own images), and stores them.
    void half_pass(const PairConsts& pc, bool reuse, bool store, double cut, double margin, int tid, PairList& fl,
                   PairList& bl) {
        const std::int64_t n = static_cast<std::int64_t>(size());
        const std::size_t nn = static_cast<std::size_t>(n);
        double* hs = half_sums_.data() + static_cast<std::size_t>(tid) * HALF_SUMS * nn;
        std::fill(hs, hs + HALF_SUMS * nn, 0.0);   // this thread's block: no other thread writes it
        const double h = pc.h, c0 = pc.c0, eta2 = pc.eta2, s2 = pc.s2, dif = pc.dif, hyd = pc.hyd, rho0 = pc.rho0;
        const bool mdbc = pc.mdbc, wrap = pc.wrap;
        const double axf = pc.axf, w_ring = pc.axi ? 1.0 : 0.0, w_area = pc.axi ? 0.0 : 1.0;
        const double inv_h = pc.inv_h, fk_c = pc.fk_c, alpha_v = pc.alpha_v, axa = pc.axa, inv_2h = pc.inv_2h;
        const double* xs = x.data();
        const double* zs = z.data();
        const double* rhos = rho.data();
        const double* pms = pm_;
        const double* irs = inv_rho_.data();
        const double* prs = press_.data();
        const double* pr2s = press_r2_.data();
        const double* ixs = inv_x_.data();
        // one contiguous range per thread: in cell order most of b's ends fall in the thread's own
        // range (chunks of 64 dealt round-robin measured slower on two threads), and which
        // thread sums which pair is fixed by the thread count, so a run repeats bitwise on as
        // many threads (a dynamic schedule changed the last bits from run to run)
#pragma omp for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) {
            const bool fluid_a = kind[a] == FLUID;
            if (!fluid_a && mdbc) continue;
            const std::int64_t* fe;
            std::size_t nfl;
            if (reuse) {
                fe = lists_.fluid(a); nfl = static_cast<std::size_t>(lists_.nf[a]);
            } else {
                fl.clear(); bl.clear();
                gather_pairs(a, !fluid_a, cut, margin, fl, bl);
                if (fluid_a) {
                    std::size_t k2 = 0;
                    for (std::size_t k = 0; k < fl.n; ++k) {
                        const std::int64_t e = fl.e[k], b = e & INDEX_MASK;
                        if (b > a || (b == a && (e & (MIRROR_X | MIRROR_Y)))) fl.e[k2++] = e;
                    }
                    fl.n = k2;
                }
                if (store) lists_.put(tid, a, fl, bl);
                fe = fl.e.data(); nfl = fl.n;
            }
            if (!fluid_a) continue;
            const double xa = x[a], ya = y[a], za = z[a], vxa = vx[a], vya = vy[a], vza = vz[a];
            const double rhoa = rho[a], pa = press_[a], pa_r2 = press_r2_[a], inv_rhoa = inv_rho_[a];
            const double inv_xa = ixs[a], ma = pms[a];
            double ar = 0, ax = 0, ay = 0, az = 0, qa = 0, qz = 0, vm = 0;
            bool big = false;
            for (std::size_t k = 0; k < nfl; ++k) {
                const PairTerms q = pair_terms(xa, ya, za, vxa, vya, vza, fe[k], wrap, inv_h, fk_c);
                const std::int64_t b = q.b;
                const double dx = q.dx, dy = q.dy, dz = q.dz, r2 = q.r2, sx = q.sx, sy = q.sy, fk = q.fk, vr = q.vr;
                const double mb = pms[b], rhob = rhos[b];
                const double inv_r2e = 1.0 / (r2 + eta2);
                const double mu = h * vr * inv_r2e;   // [SPH-3]'s mu_ab, the same from b
                const double xh = hyd * dz;
                big = big || std::fabs(xh) > 0.05;
                const double kd = dif * (-r2 * fk) * inv_r2e;   // [SPH-5]'s pair factor, symmetric
                ar += mb * vr * fk + kd * (rhob - rhoa - hydrostatic_series(xh, rho0)) * (mb * irs[b]);
                const double vmab = r2 < s2 ? std::fabs(mu) : 0.0;
                vm = std::max(vm, vmab);
                const double rmin = std::min(xa, xs[b]);
                const double avc_ab = -2.0 * c0 * pair_alpha(alpha_v, axa, inv_2h, rmin);
                const double pib = vr < 0.0 ? avc_ab * mu / (rhoa + rhob) : 0.0;
                const double area = (pa + prs[b]) * inv_rhoa * irs[b];
                const double sca = -mb * (w_ring * (pa_r2 + (sx * xs[b]) * inv_xa * pr2s[b]) + w_area * area + pib) * fk;
                ax += sca * dx; ay += sca * dy; az += sca * dz;
                qa -= axf * mb * dx * dx * fk;
                qz -= axf * mb * dx * dz * fk;
                if (b == a) continue;   // a's own image: a's end only
                const double scb = -ma * (w_ring * (pr2s[b] + (sx * xa) * ixs[b] * pa_r2) + w_area * area + pib) * fk;
                double* cb = hs + HALF_SUMS * b;
                cb[0] += ma * vr * fk + kd * (rhoa - rhob - hydrostatic_series(-xh, rho0)) * (ma * inv_rhoa);
                cb[1] -= scb * sx * dx; cb[2] -= scb * sy * dy; cb[3] -= scb * dz;
                cb[4] -= axf * ma * dx * dx * fk;
                cb[5] -= axf * ma * sx * dx * dz * fk;
                cb[6] = std::max(cb[6], vmab);
            }
            if (big) {
                // |x| > 0.05: the exact rho^H_ab in place of the series, at both ends (as interact's gather form)
                for (std::size_t k = 0; k < nfl; ++k) {
                    std::int64_t b;
                    double dx, dy, dz, r2, sx, sy;
                    pair_geometry(xa, ya, za, fe[k], wrap, b, dx, dy, dz, r2, sx, sy);
                    ar += exact_hydrostatic_fix(za, zs[b], r2, hyd, dif, inv_h, fk_c) * (pms[b] * irs[b]);
                    if (b != a) hs[HALF_SUMS * b] += exact_hydrostatic_fix(zs[b], za, r2, hyd, dif, inv_h, fk_c) * (ma * inv_rhoa);
                }
            }
            double* ca = hs + HALF_SUMS * a;
            ca[0] += ar; ca[1] += ax; ca[2] += ay; ca[3] += az; ca[4] += qa; ca[5] += qz;
            ca[6] = std::max(ca[6], vm);
        }
    }


    // The interaction pass: per particle a (gather form, no races), the momentum [SPH-2]
    // with viscosity [SPH-3] for fluid, and continuity [SPH-4] (m_b form:
    // drho_a/dt = sum_b m_b v_ab . grad_a W_ab) with diffusion [SPH-5] for all.
    // Walls and bodies obey continuity from fluid neighbours only (DBC).
    // Body forces are accumulated as the exact opposite of what the fluid receives.
    //
    // Axisymmetric (SPEC section 5b): the same sums with area masses mu_b in place of m_b
    // (mirror neighbours across the axis carry the same mu and r_b < 0). [AX-1]:
    //   drho_a/dt = sum_b mu_b v_ab . grad_a W_ab - Q_a u_a / r_a + D_a,
    // and [AX-2] for fluid pairs in the ring form that is its energy partner (the pressure work
    // of this continuity in the ring-mass energy sum_a m_a e(rho_a)):
    //   dv_a/dt = - sum_b mu_b (P_a/rho_a^2 + (r_b/r_a) P_b/rho_b^2) grad_a W_ab + (P_a/(rho_a^2 r_a)) Q_a
    //             - sum_b mu_b Pi_ab grad_a W_ab + g,
    // with the discrete hoop vector Q_a = sum_b mu_b (r_b - r_a) grad_a W_ab (= rho_a e_r on a
    // full lattice); its radial part over the fluid pairs is also [AX-1]'s hoop factor. The pair
    // sum plus hoop term is, written out (w_ab = (r_b - r_a)/r_a, f = P/rho^2),
    //   - sum_b mu_b [ (f_a + f_b) + w_ab (f_b - f_a) ] grad_a W_ab :
    // the planar 2D form, which the walls' area-form pairs below complete as in 2D, and a part
    // that vanishes for uniform and for linear pressure only over a full kernel. Where a wall
    // cuts the fluid's kernel near the axis the uncorrected form (radial hoop from fluid pairs,
    // Params::axi_momentum 3) left 0.3 g dp / r_a radially on the fluid at the floor and under
    // a flat bottom (hydrostatic pressure), and 1.7 g axially under the hemisphere's curved bottom
    // at D/dp = 25 (uniform pressure, kernel cut unevenly in r): the seeds of a near-axis jet
    // (issue 6 note). The corrected form (axi_momentum 0, the default) completes that part over
    // the boundary pairs radially, w_ab (f_b - f_a), and axially by the z part of the hoop term
    // over the fluid pairs; of that z term, the share that a full kernel would have cancelled
    // with the body's pairs, sum over body pairs of -mu_b w_ab f_a dW/dz, is added to the body's
    // reaction, so the body feels what the fluid receives on its account. Fluid-fluid pairs
    // conserve vertical momentum pair by pair (m_a times the ring pair term is antisymmetric);
    // the z hoop term is the one exception, nonzero only where a wall cuts the kernel, where the
    // particles are disordered, or at the free surface (where P is small). Fluid-boundary pairs are otherwise in the area form
    // - sum_b mu_b (P_a + P_b)/(rho_a rho_b) grad W: in the ring form a particle near the axis
    // feels a boundary particle and its mirror image with weights +-r_b/r_a that cancel, and
    // fluid crossed the body's bottom there (issue 6 note).
    void interact(bool record_bodies, bool reuse = false) {
        const std::int64_t n = static_cast<std::int64_t>(size());
        // per particle once, so the pair loops multiply instead of divide: P, 1/rho, P/rho^2
        inv_rho_.resize(n); press_r2_.resize(n); inv_x_.resize(n);
        const bool axi_mode = p.axisymmetric;
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) {
            press_[a] = pressure(rho[a], p.rho0, b_eos_);
            inv_rho_[a] = 1.0 / rho[a];
            press_r2_[a] = press_[a] * inv_rho_[a] * inv_rho_[a];
            inv_x_[a] = axi_mode ? 1.0 / x[a] : 0.0;
        }
        const PairConsts pc = pair_consts();
        const double h = pc.h, c0 = pc.c0, eta2 = pc.eta2;
        const bool axi = pc.axi, mdbc = pc.mdbc;
        const bool normal_walls = mdbc && p.wall_force == 1;
        const bool wrap = pc.wrap;
        const int nb = static_cast<int>(bodies.size());
        const int nthreads = omp_get_max_threads();
        std::vector<double> bf(static_cast<std::size_t>(nthreads) * nb * 6, 0.0);
        if (static_cast<int>(fluid_pairs_.size()) < nthreads) { fluid_pairs_.resize(nthreads); bound_pairs_.resize(nthreads); }
        // kernel factor F(r) of [SPH-1] inline: -5 alpha_D (1 - q/2)^3 / h^2
        const double inv_h = pc.inv_h, fk_c = pc.fk_c;
        const double alpha_v = pc.alpha_v;
        // Fourtakas hydrostatic density difference of [SPH-5] as x = (rho0 g / B) (z_a - z_b): see
        // hydrostatic_density_difference, whose series and fallback this repeats without the division
        const double rho0 = pc.rho0;
        // the lists gathered here (pairs within 2h + skin) are kept for the following stages
        // (step()): about 8 bytes a pair, 0.3 kB a particle in 2D and 1.5 kB in 3D
        // Params::half_pairs: the fluid-fluid pairs once each, in a pass of their own before the
        // per-particle one (which then reads the lists that pass stored, and the pairs' sums)
        const bool half = p.half_pairs && !(axi && (p.axi_momentum == 1 || p.axi_momentum == 2));
        const bool store = !reuse && (p.reuse_lists || half);
        if (reuse && !lists_.valid) throw std::logic_error("interact: no stored neighbour lists to reuse");
        const double cut = 2.0 * h + list_skin(), s2 = pc.s2;
        const double margin = stale_margin_;
        if (store) lists_.reset(n, nthreads);
        const std::size_t nn = static_cast<std::size_t>(n);
        if (half) half_sums_.resize(static_cast<std::size_t>(nthreads) * HALF_SUMS * nn);
#pragma omp parallel
        {
            const int tid = omp_get_thread_num();
            double* mybf = bf.data() + static_cast<std::size_t>(tid) * nb * 6;
            PairList& fl = fluid_pairs_[tid];
            PairList& bl = bound_pairs_[tid];
            if (half) half_pass(pc, reuse, store, cut, margin, tid, fl, bl);   // ends at a barrier
#pragma omp for schedule(dynamic, 64)
            for (std::int64_t a = 0; a < n; ++a) {
                const bool fluid_a = kind[a] == FLUID;
                if (!fluid_a && mdbc) {
                    // mDBC: a boundary particle takes its density from its ghost node (boundary_pass),
                    // not from continuity
                    acc_x_[a] = acc_y_[a] = acc_z_[a] = arho_[a] = visc_[a] = 0.0;
                    continue;
                }
                const std::int64_t* fe;
                const std::int64_t* be;
                std::size_t nfl, nbl;
                if (reuse || half) {
                    fe = lists_.fluid(a); nfl = static_cast<std::size_t>(lists_.nf[a]);
                    be = lists_.boundary(a); nbl = static_cast<std::size_t>(lists_.nb[a]);
                } else {
                    fl.clear(); bl.clear();
                    // boundary particles see fluid only (boundary-boundary pairs do not interact)
                    gather_pairs(a, !fluid_a, cut, margin, fl, bl);
                    if (store) lists_.put(tid, a, fl, bl);
                    fe = fl.e.data(); nfl = fl.n; be = bl.e.data(); nbl = bl.n;
                }
                double ax = 0, ay = 0, az = 0, ar = 0, vmax = 0, qa = 0, qz = 0;
                const double xa = x[a], ya = y[a];
                const double rhoa = rho[a], pa = press_[a], vxa = vx[a], vya = vy[a], vza = vz[a], za = z[a];
                const double pa_r2 = press_r2_[a], inv_rhoa = inv_rho_[a], inv_xa = axi ? 1.0 / x[a] : 0.0;
                if (!fluid_a) {
                    // a DBC boundary particle: [SPH-4] from its fluid neighbours
                    for (std::size_t k = 0; k < nfl; ++k) {
                        const PairTerms q = pair_terms(xa, ya, za, vxa, vya, vza, fe[k], wrap, inv_h, fk_c);
                        ar += pm_[q.b] * q.vr * q.fk;
                        vmax = std::max(vmax, q.r2 < s2 ? std::fabs(h * q.vr / (q.r2 + eta2)) : 0.0);
                    }
                    acc_x_[a] = acc_y_[a] = acc_z_[a] = 0.0;
                    arho_[a] = ar;
                    visc_[a] = vmax;
                    continue;
                }
                // fluid neighbours of fluid a: [SPH-4] ([AX-1]: its (r, z) divergence part) with
                // [SPH-5], [SPH-2] with [SPH-3] (axisymmetric: the ring form of [AX-2], r_b signed for
                // mirror images). Without branches on the pair: the Fourtakas term takes its series
                // here, and the rare pairs outside the series' range are put right below.
                const double dif = pc.dif, hyd = pc.hyd, axf = pc.axf;
                // Params::axi_momentum: the area form's weight beta (1 near the axis or everywhere)
                const bool blend = axi && ((p.axi_momentum == 1 && xa < 2.0 * h) || p.axi_momentum == 2);
                const bool corr = axi && p.axi_momentum == 0;
                const double beta = blend ? (p.axi_momentum == 2 ? 1.0 : 1.0 - xa / (2.0 * h)) : 0.0,
                             ring_w = 1.0 - beta;
                int nbig = 0;
                // The fluid pairs as one SIMD loop over the gathered list, neighbours side by side
                // in the lanes (issue 3: the scalar loop's samples piled up behind its square root
                // and divisions; this loop ran the axisymmetric forced heave at D/dp 50 1.3-1.6x
                // faster): no branch on the pair, the mirror signs and the approaching-pair
                // viscosity as arithmetic, the periodic wrap only in the scalar twin of the loop.
                // The sums differ from the scalar loop's by their order (roundoff).
                const double* xs = x.data();
                const double* rhos = rho.data();
                const double* pms = pm_;
                const double* irs = inv_rho_.data();
                const double* prs = press_.data();
                const double* pr2s = press_r2_.data();
                // near-axis viscosity floor (Params::axis_alpha): alpha_ab = max(alpha, axis_alpha
                // (1 - r_min / 2h)), the same seen from either ring of the pair. In an inviscid
                // cylinder2 run (D/dp 20) a ring 0.3 dp from the axis, whose radial velocity noise
                // [AX-1]'s u/r turns into a density drop of 20 % in a few steps, was shot down the
                // axis at 6 m/s and through the tank floor; with the floor at 0.01 the run goes
                // through. At or below alpha it changes nothing (the max returns alpha itself).
                // Both pair loops below take alpha_ab from pair_alpha(r_min); in 2D and 3D axa is 0
                // and it returns alpha.
                const double axa = pc.axa, inv_2h = pc.inv_2h;
                auto pair_alpha = [alpha_v, axa, inv_2h](double rmin) {
                    return Simulation::pair_alpha(alpha_v, axa, inv_2h, rmin);
                };
                // the pressure term's forms as weights (a select on a loop-invariant flag stops
                // the vectorizer): the area form in 2D and 3D, the ring form in the axisymmetric
                // mode, blended near the axis (axi_momentum 1) or the area form (2)
                const double w_ring = axi ? ring_w : 0.0, w_area = axi ? beta : 1.0;
                auto fluid_pair = [&](std::int64_t e, auto wrap_tag) {
                    // wrap as a constant, so that the inlined pair_terms has no branch on the pair
                    const PairTerms q = pair_terms(xa, ya, za, vxa, vya, vza, e, decltype(wrap_tag)::value, inv_h, fk_c);
                    const std::int64_t b = q.b;
                    const double dx = q.dx, dz = q.dz, r2 = q.r2, sx = q.sx, fk = q.fk, vr = q.vr;
                    const double mb = pms[b], rhob = rhos[b];
                    const double inv_r2e = 1.0 / (r2 + eta2);
                    const double mu = h * vr * inv_r2e;   // [SPH-3]'s mu_ab
                    // [SPH-5], Fourtakas: rho^H_ab by its series in x = rho0 g z_ab / B
                    const double xh = hyd * dz;
                    const double drho = rhob - rhoa - hydrostatic_series(xh, rho0);
                    FluidPair c;
                    c.ar = mb * vr * fk + dif * drho * (-r2 * fk) * inv_r2e * (mb * irs[b]);   // diffusion_term, no divisions
                    c.vm = r2 < s2 ? std::fabs(mu) : 0.0;
                    c.big = std::fabs(xh) > 0.05 ? 1.0 : 0.0;
                    // [SPH-3]: Pi_ab = -alpha c0 mu_ab / rhobar for approaching pairs
                    // |r_b|: an image has its particle's radius
                    const double avc_ab = -2.0 * c0 * pair_alpha(std::min(xa, xs[b]));
                    const double pib = vr < 0.0 ? avc_ab * mu / (rhoa + rhob) : 0.0;
                    const double ring = pa_r2 + (sx * xs[b]) * inv_xa * pr2s[b];   // r_b signed for mirror images
                    const double area = (pa + prs[b]) * inv_rhoa * irs[b];
                    const double sc = -mb * (w_ring * ring + w_area * area + pib) * fk;
                    c.qa = -axf * mb * dx * dx * fk;   // Q_a = sum_b mu_b (r_b - r_a) dW/dr_a over ring pairs
                    c.qz = -axf * mb * dx * dz * fk;   // its z twin (the corrected form's z hoop term)
                    c.ax = sc * dx; c.ay = sc * q.dy; c.az = sc * dz;
                    return c;
                };
                double vm = 0.0, big = 0.0;
                if (half) {
                    // the half-list pass's sums of a's fluid pairs, over the threads
                    for (int t = 0; t < nthreads; ++t) {
                        const double* hs = half_sums_.data() + static_cast<std::size_t>(t) * HALF_SUMS * nn;
                        const double* c = hs + HALF_SUMS * a;
                        ar += c[0]; ax += c[1]; ay += c[2]; az += c[3]; qa += c[4]; qz += c[5]; vm = std::max(vm, c[6]);
                    }
                } else if (!wrap) {
#pragma omp simd reduction(+ : ar, ax, ay, az, qa, qz, big) reduction(max : vm)
                    for (std::size_t k = 0; k < nfl; ++k) {
                        const FluidPair c = fluid_pair(fe[k], std::false_type{});
                        ar += c.ar; ax += c.ax; ay += c.ay; az += c.az; qa += c.qa; qz += c.qz;
                        vm = std::max(vm, c.vm); big += c.big;
                    }
                } else {
                    for (std::size_t k = 0; k < nfl; ++k) {
                        const FluidPair c = fluid_pair(fe[k], std::true_type{});
                        ar += c.ar; ax += c.ax; ay += c.ay; az += c.az; qa += c.qa; qz += c.qz;
                        vm = std::max(vm, c.vm); big += c.big;
                    }
                }
                vmax = std::max(vmax, vm);
                nbig += static_cast<int>(big);
                if (nbig > 0) {
                    // |x| > 0.05 (c0 far below 10 sqrt(g d), or h large): the exact rho^H_ab in place of the series
                    for (std::size_t k = 0; k < nfl; ++k) {
                        std::int64_t b;
                        double dx, dy, dz, r2, sx, sy;
                        pair_geometry(xa, ya, za, fe[k], wrap, b, dx, dy, dz, r2, sx, sy);
                        ar += exact_hydrostatic_fix(za, z[b], r2, hyd, dif, inv_h, fk_c) * (pm_[b] * inv_rho_[b]);
                    }
                }
                // boundary neighbours of fluid a: continuity, and the area form of [SPH-2] with [SPH-3]
                // (also in the axisymmetric mode); their reaction is the force on the body
                for (std::size_t k = 0; k < nbl; ++k) {
                    const PairTerms q = pair_terms(xa, ya, za, vxa, vya, vza, be[k], wrap, inv_h, fk_c);
                    const std::int64_t b = q.b;
                    const double dx = q.dx, dy = q.dy, dz = q.dz, r2 = q.r2, sx = q.sx, sy = q.sy, fk = q.fk,
                                 vr = q.vr;
                    const double mb = pm_[b], rhob = rho[b];
                    ar += mb * vr * fk;
                    const double mu = h * vr / (r2 + eta2);
                    vmax = std::max(vmax, r2 < s2 ? std::fabs(mu) : 0.0);
                    const double alpha_ab = pair_alpha(std::min(xa, x[b]));
                    const double pib = (vr < 0.0 && alpha_ab != 0.0) ? -alpha_ab * c0 * mu * 2.0 / (rhoa + rhob) : 0.0;
                    const double s = -mb * ((pa + press_[b]) * inv_rhoa * inv_rho_[b] + pib) * fk;
                    // the corrected ring form (axi_momentum 0), w = (r_b - r_a)/r_a: radially the ring
                    // form's first-order part -mu_b w (P_b/rho_b^2 - P_a/rho_a^2) dW/dr_a, so a linear
                    // pressure is balanced where a wall cuts the fluid's kernel
                    const double w = corr ? -dx * inv_xa : 0.0;
                    double sr = s;
                    if (corr) sr -= mb * w * (press_r2_[b] - pa_r2) * fk;
                    // Params::wall_force 1: the pressure part of the pair force along the wall
                    // particle's unit normal n (mirror images: mirrored n), i.e. (F_p . n) n in
                    // place of F_p; (qx, qy, qz) is that change, given to the body's reaction too
                    double qx = 0.0, qy = 0.0, qz = 0.0;
                    if (normal_walls) {
                        double nx = sx * gx[b], ny = sy * gy[b], nz = gz[b];
                        const double gn = std::sqrt(nx * nx + ny * ny + nz * nz);
                        if (gn > 0.0) {
                            nx /= gn; ny /= gn; nz /= gn;
                            const double sp = -mb * (pa + press_[b]) * inv_rhoa * inv_rho_[b] * fk;
                            const double fn = sp * (dx * nx + dy * ny + dz * nz);
                            qx = fn * nx - sp * dx; qy = fn * ny - sp * dy; qz = fn * nz - sp * dz;
                        }
                    }
                    ax += sr * dx + qx; ay += s * dy + qy; az += s * dz + qz;
                    if (kind[b] == MOVING && record_bodies) {
                        // reaction on the body: -m_a times the acceleration a receives from b
                        const int kb = body[b];
                        // (corrected form: the body also takes the reaction of this pair's share
                        // -mu_b w (P_a/rho_a^2) dW/dz_a of the z hoop term below, which the fluid pairs'
                        // hoop term leaves to the body where its surface cuts the kernel)
                        double sz = s;
                        if (corr) sz -= mb * w * pa_r2 * fk;
                        double fx = -mass[a] * (sr * dx + qx), fy = -mass[a] * (s * dy + qy),
                               fz = -mass[a] * (sz * dz + qz);
                        double* o = mybf + 6 * kb;
                        o[0] += fx; o[1] += fy; o[2] += fz;
                        // moment about the moving reference point: for a translating body r_k - R(t) = r_k0 - R0
                        const double rx = (sx > 0 ? x0[b] : 2.0 * p.sym_x - x0[b]) - bodies[kb].ref[0],
                                     ry = (sy > 0 ? y0[b] : 2.0 * p.sym_y - y0[b]) - bodies[kb].ref[1],
                                     rz = z0[b] - bodies[kb].ref[2];
                        o[3] += ry * fz - rz * fy; o[4] += rz * fx - rx * fz; o[5] += rx * fy - ry * fx;
                    }
                }
                if (axi && fluid_a) {
                    // hoop terms of [AX-1] and [AX-2] (r_a >= 1e-3 dp: particles never sit on the axis)
                    const double ra = std::max(x[a], 1e-3 * p.dp);
                    // ([AX-1]: the area form of [AX-2] is no energy partner of the hoop term, which
                    // then takes rho_a: Q_a over fluid pairs alone is short of rho_a near walls)
                    ar -= (p.axi_momentum == 2 ? rhoa : qa) * vxa / ra;
                    ax += ring_w * (pa * qa / (rhoa * rhoa * ra));   // ring_w = 1 unless blending: exact
                    // the corrected ring form: the z hoop term over the fluid pairs, which balances
                    // uniform pressure where a wall cuts the kernel unevenly in r
                    if (corr) az += pa * qz / (rhoa * rhoa * ra);
                }
                acc_x_[a] = fluid_a ? ax : 0.0;
                acc_y_[a] = fluid_a ? ay : 0.0;
                acc_z_[a] = fluid_a ? az - p.gravity : 0.0;
                arho_[a] = ar;
                visc_[a] = vmax;
            }
        }
        if (half && !p.reuse_lists) lists_.valid = false;   // stored for this pass only
        body_f_.assign(static_cast<std::size_t>(nb) * 6, 0.0);
        for (int t = 0; t < nthreads; ++t)
            for (int k = 0; k < nb * 6; ++k) body_f_[k] += bf[static_cast<std::size_t>(t) * nb * 6 + k];
        if (axi) {
            // rings: the radial components cancel round the axis and no moment survives; only
            // the axial force (the sum above, which integrates p n_z 2 pi r ds) is kept
            for (int k = 0; k < nb; ++k)
                for (int c : {0, 1, 3, 4, 5}) body_f_[6 * k + c] = 0.0;
        }
    }

    // mDBC boundary pass (SPEC section 5; English et al. 2022, Comp. Part. Mech. 9, 1):
    // density and its gradient at each wall particle's ghost node from a first-order
    // consistent (corrected-kernel) interpolation over fluid neighbours,
    //   [sum V W,      sum V (x_b - x_g)^T W    ] [rho_g     ]   [sum m W     ]
    //   [sum V gradW,  sum V gradW (x_b - x_g)^T] [grad rho_g] = [sum m gradW ],
    // a Shepard average when the system is ill-conditioned, rho0 with no fluid
    // neighbours; the particle takes rho_g + (r_k - r_g) . grad rho_g, never below rho0.
    // reuse: the ghost nodes' lists stored by an earlier pass (lists_reusable()); otherwise
    // they are gathered (to 2h + skin) and stored.
    void boundary_pass(bool reuse = false) {
        const std::int64_t n = static_cast<std::int64_t>(size());
        const int dim = p.dim;
        const bool wrap = grid.periodic[0] || grid.periodic[1] || grid.periodic[2];
        const double inv_h = 1.0 / p.h, fk_c = -5.0 * kernel.alpha / (p.h * p.h), w_c = kernel.alpha;
        const double margin = stale_margin_;   // the grid may be a stage old
        const double cut = 2.0 * p.h + list_skin();
        const int nthreads = omp_get_max_threads();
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
                    gather_pairs_at(xg, yg, zg, -1, true, cut, margin, fl, unused);
                    if (store) ghost_lists_.put(tid, a, fl, unused);
                    ge = fl.e.data(); ng = fl.n;
                }
                // 4x4 system in 3D (x, y, z); in 2D the y row/column is replaced by identity
                double m[4][4] = {{0}}, rhs[4] = {0, 0, 0, 0};
                double shep_num = 0, shep_den = 0;
                for (std::size_t k = 0; k < ng; ++k) {
                    std::int64_t b;
                    double dx, dy, dz, r2, sx, sy;
                    pair_geometry(xg, yg, zg, ge[k], wrap, b, dx, dy, dz, r2, sx, sy);
                    // [SPH-1] W and F inline (0 beyond 2h: the list skin)
                    const double q = std::sqrt(r2) * inv_h, t = std::max(0.0, 1.0 - 0.5 * q), t3 = t * t * t;
                    const double w = w_c * t3 * t * (2.0 * q + 1.0), fk = fk_c * t3;
                    const double mb = pm_[b], vb = mb / rho[b];
                    const double e[4] = {1.0, -dx, -dy, -dz};               // (1, x_b - x_g)
                    const double g[4] = {w, dx * fk, dy * fk, dz * fk};     // (W, grad_g W)
                    for (int i = 0; i < 4; ++i) {
                        for (int j = 0; j < 4; ++j) m[i][j] += vb * g[i] * e[j];
                        rhs[i] += mb * g[i];
                    }
                    shep_num += mb * w;
                    shep_den += vb * w;
                }
                double rho_g = p.rho0, grad[3] = {0, 0, 0};
                if (ng > 0 && shep_den > 0) {
                    if (dim == 2) { m[2][0] = m[2][1] = m[2][3] = 0; m[0][2] = m[1][2] = m[3][2] = 0; m[2][2] = 1; rhs[2] = 0; }
                    double sol[4];
                    if (solve4(m, rhs, sol)) {
                        rho_g = sol[0]; grad[0] = sol[1]; grad[1] = dim == 2 ? 0.0 : sol[2]; grad[2] = sol[3];
                    } else {
                        rho_g = shep_num / shep_den;
                    }
                }
                double rk = rho_g - (gx[a] * grad[0] + gy[a] * grad[1] + gz[a] * grad[2]);   // r_k - r_g = -offset
                rho[a] = std::max(rk, p.rho0);
            }
        }
    }

    // Gaussian elimination with partial pivoting on a 4x4 system, scaled so the
    // condition test is dimensionless; false when (nearly) singular.
    static bool solve4(double m[4][4], double* rhs, double* out) {
        double a[4][5];
        for (int i = 0; i < 4; ++i) { for (int j = 0; j < 4; ++j) a[i][j] = m[i][j]; a[i][4] = rhs[i]; }
        // scale rows to unit max norm
        for (int i = 0; i < 4; ++i) {
            double s = 0;
            for (int j = 0; j < 4; ++j) s = std::max(s, std::fabs(a[i][j]));
            if (s == 0) return false;
            for (int j = 0; j < 5; ++j) a[i][j] /= s;
        }
        for (int c = 0; c < 4; ++c) {
            int piv = c;
            for (int r = c + 1; r < 4; ++r) if (std::fabs(a[r][c]) > std::fabs(a[piv][c])) piv = r;
            if (std::fabs(a[piv][c]) < 1e-3) return false;   // ill-conditioned: Shepard instead
            if (piv != c) for (int j = 0; j < 5; ++j) std::swap(a[c][j], a[piv][j]);
            for (int r = c + 1; r < 4; ++r) {
                double f = a[r][c] / a[c][c];
                for (int j = c; j < 5; ++j) a[r][j] -= f * a[c][j];
            }
        }
        for (int c = 3; c >= 0; --c) {
            double v = a[c][4];
            for (int j = c + 1; j < 4; ++j) v -= a[c][j] * out[j];
            out[c] = v / a[c][c];
        }
        return true;
    }

    void record_body_forces(double t) {
        for (std::size_t k = 0; k < bodies.size(); ++k) {
            Body& b = bodies[k];
            b.time.push_back(t);
            b.fx.push_back(body_f_[6 * k]); b.fy.push_back(body_f_[6 * k + 1]); b.fz.push_back(body_f_[6 * k + 2]);
            b.mx.push_back(body_f_[6 * k + 3]); b.my.push_back(body_f_[6 * k + 4]); b.mz.push_back(body_f_[6 * k + 5]);
        }
    }

    // [SPH-7] variable time step.
    double time_step() {
        const std::int64_t n = static_cast<std::int64_t>(size());
        if (steps == 0) return p.h / p.c0;   // first step
        double fmax = 0, vmax = 0, mumax = 0;
#pragma omp parallel for reduction(max : fmax, vmax, mumax)
        for (std::int64_t a = 0; a < n; ++a) {
            if (kind[a] != FLUID) continue;
            double fz = acc_z_[a] + p.gravity;   // without gravity
            double f = std::sqrt(acc_x_[a] * acc_x_[a] + acc_y_[a] * acc_y_[a] + fz * fz);
            double v = std::sqrt(vx[a] * vx[a] + vy[a] * vy[a] + vz[a] * vz[a]);
            fmax = std::max(fmax, f); vmax = std::max(vmax, v); mumax = std::max(mumax, visc_[a]);
        }
        double dtf = fmax > 0 ? std::sqrt(p.h / fmax) : std::numeric_limits<double>::infinity();
        double dtcv = p.h / (std::max(p.c0, 10.0 * vmax) + p.h * mumax);
        double dt = p.cfl * std::min(dtf, dtcv);
        if (dt < 0.05 * p.h / p.c0) ++dt_warnings;
        return dt;
    }

    void place_bodies(double t) {
        if (bodies.empty()) return;
        std::vector<double> d(3 * bodies.size()), v(3 * bodies.size());
        for (std::size_t k = 0; k < bodies.size(); ++k) bodies[k].motion.at(t, &d[3 * k], &v[3 * k]);
        const std::int64_t n = static_cast<std::int64_t>(size());
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) {
            if (kind[a] != MOVING) continue;
            const int k = body[a];
            x[a] = x0[a] + d[3 * k]; y[a] = y0[a] + d[3 * k + 1]; z[a] = z0[a] + d[3 * k + 2];
            vx[a] = v[3 * k]; vy[a] = v[3 * k + 1]; vz[a] = v[3 * k + 2];
        }
    }

    void apply_damping(double dt) {
        if (time < p.relax_until && p.relax_rate > 0) {
            const double f = std::max(0.0, 1.0 - p.relax_rate * dt);
            const std::int64_t n = static_cast<std::int64_t>(size());
#pragma omp parallel for schedule(static)
            for (std::int64_t a = 0; a < n; ++a)
                if (kind[a] == FLUID) { vx[a] *= f; vy[a] *= f; vz[a] *= f; }
        }
        if (p.damping_rate <= 0) return;   // zones along x and the box zone share the rate
        const std::int64_t n = static_cast<std::int64_t>(size());
        auto weight = [](double xv, double x0, double x1) {
            if (x1 == x0) return 0.0;
            double s = (xv - x0) / (x1 - x0);
            if (s <= 0) return 0.0;
            s = std::min(s, 1.0);
            return s * s;   // rises smoothly from zero at the zone's start
        };
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) {
            if (kind[a] != FLUID) continue;
            double w = std::max(weight(x[a], p.damping_x0, p.damping_x1), weight(x[a], p.damping2_x0, p.damping2_x1));
            if (p.damping_box_length > 0) {
                double e = std::fabs(x[a] - p.damping_box_cx) - p.damping_box_ax;
                if (p.dim == 3) e = std::max(e, std::fabs(y[a] - p.damping_box_cy) - p.damping_box_ay);
                if (e > 0) w = std::max(w, std::min(e / p.damping_box_length, 1.0) * std::min(e / p.damping_box_length, 1.0));
            }
            if (w <= 0) continue;
            double f = std::max(0.0, 1.0 - p.damping_rate * w * dt);
            vx[a] *= f; vy[a] *= f; vz[a] *= f;
        }
    }

    void wrap_periodic() {
        const std::int64_t n = static_cast<std::int64_t>(size());
        // a fluid particle that crossed a symmetry plane is reflected back (its image crossed the other way)
        if (p.sym_x_on || p.sym_y_on) {
            for (std::int64_t a = 0; a < n; ++a) {
                if (kind[a] != FLUID) continue;
                if (p.sym_x_on && x[a] < p.sym_x) { x[a] = 2.0 * p.sym_x - x[a]; vx[a] = -vx[a]; }
                if (p.sym_y_on && p.dim == 3 && y[a] < p.sym_y) { y[a] = 2.0 * p.sym_y - y[a]; vy[a] = -vy[a]; }
            }
        }
        for (int d = 0; d < 3; ++d) {
            if (!p.periodic[d]) continue;
            std::vector<double>& c = d == 0 ? x : (d == 1 ? y : z);
            const double lo = p.lo[d], len = p.hi[d] - p.lo[d];
            for (std::int64_t a = 0; a < n; ++a) {
                if (c[a] < lo) c[a] += len;
                else if (c[a] >= lo + len) c[a] -= len;
            }
        }
    }

    // SPEC section 5: a fluid density outside [0.7, 1.3] rho0, any NaN, or a particle
    // leaving the domain stops the run with the step, particle id and cause.
    void check() const {
        const std::int64_t n = static_cast<std::int64_t>(size());
        for (std::int64_t a = 0; a < n; ++a) {
            if (kind[a] != FLUID) continue;
            const char* cause = nullptr;
            if (!std::isfinite(rho[a]) || !std::isfinite(x[a]) || !std::isfinite(z[a]) || !std::isfinite(vz[a]))
                cause = "NaN or infinite state";
            else if (rho[a] < 0.7 * p.rho0 || rho[a] > 1.3 * p.rho0)
                cause = "density outside [0.7, 1.3] rho0";
            else {
                for (int d = 0; d < 3; ++d) {
                    if (d == 1 && p.dim == 2) continue;
                    const double c = d == 0 ? x[a] : (d == 1 ? y[a] : z[a]);
                    if (!p.periodic[d] && (c < p.lo[d] || c > p.hi[d])) cause = "particle left the domain";
                }
            }
            if (cause) {
                std::ostringstream s;
                s << "SPH instability at step " << steps << " (t = " << time << " s): particle " << id[a] << ": "
                  << cause << " (rho = " << rho[a] << ", x = " << x[a] << ", y = " << y[a] << ", z = " << z[a] << ")";
                throw std::runtime_error(s.str());
            }
        }
    }
};

}  // namespace wec::sph
