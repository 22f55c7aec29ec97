// Run parameters of the SPH core (SPEC section 5): a plain struct of named options,
// filled by wecpipe/sph.py (SolverSettings). SI units; gravity acts along -z.
#pragma once

namespace wec::sph {

enum Kind : int { FLUID = 0, WALL = 1, MOVING = 2 };
enum class Diffusion { NONE = 0, MOLTENI = 1, FOURTAKAS = 2 };

struct Params {
    int dim = 2;                 // 2: the vertical (x, z) plane or, axisymmetric, (r, z); 3
    double dp = 0.01;            // lattice spacing [m]
    double h = 0.0;              // smoothing length, coefh sqrt(dim) dp [m]
    double rho0 = 1000.0;        // reference density [kg/m3]
    double c0 = 0.0;             // reference speed of sound [m/s], [SPH-6]
    double gravity = 9.81;       // [m/s2], along -z
    double alpha = 0.01;         // artificial viscosity [SPH-3]
    // axisymmetric: a pair whose nearer ring is within 2h of the axis takes at least
    // axis_alpha (1 - r_min / 2h) as its artificial viscosity (axisymmetric.hpp)
    double axis_alpha = 0.0;
    double delta = 0.1;          // density diffusion [SPH-5]
    int diffusion = 2;           // Diffusion
    int boundary = 0;            // 0: DBC, 1: mDBC (ghost nodes, English et al. 2022)
    double cfl = 0.2;            // [SPH-7]
    double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};   // domain [m]: a particle leaving it stops the run
    bool periodic[3] = {false, false, false};
    // damping zones along x (zones.hpp): velocities relaxed to zero with weight
    // ((x - x0)/(x1 - x0))^2 at `damping_rate` [1/s]; x0 > x1 makes the weight grow towards -x
    double damping_x0 = 0.0, damping_x1 = 0.0, damping_rate = 0.0;
    double damping2_x0 = 0.0, damping2_x1 = 0.0;
    // box damping zone: weight (max(|x - cx| - ax, |y - cy| - ay, 0) / length)^2 (y ignored in 2D)
    double damping_box_cx = 0.0, damping_box_cy = 0.0, damping_box_ax = 0.0, damping_box_ay = 0.0,
           damping_box_length = 0.0;
    // symmetry planes (mirror particles, SPEC section 5): x = sym_x (fluid on x > sym_x), y = sym_y
    bool sym_x_on = false, sym_y_on = false;
    double sym_x = 0.0, sym_y = 0.0;
    // a second y mirror plane, fluid on y < sym_y2 (3D): with sym_y, a tank between two mirrors
    bool sym_y2_on = false;
    double sym_y2 = 0.0;
    // SPEC section 5b: x is the radius r > 0 and `mass` holds ring masses rho0 2 pi r_a0 dp^2;
    // the axis r = 0 becomes a mirror plane (set by the Simulation's constructor)
    bool axisymmetric = false;
    // start-up relaxation: until relax_until [s] every fluid velocity is relaxed towards zero
    // at relax_rate [1/s], so the lattice settles into its discrete equilibrium first
    double relax_until = 0.0, relax_rate = 0.0;
    // [AX-2] for fluid pairs: 0 the corrected ring form (default), 1 the uncorrected ring form
    // blended to the area form within 2h of the axis, 2 the area form everywhere, 3 the
    // uncorrected ring form (docs/method.md, "Axisymmetric momentum")
    int axi_momentum = 0;
    // mDBC, the pressure part of a fluid-wall pair force: 0 along the pair line (DualSPHysics,
    // default); 1 along the wall particle's normal, its ghost offset's direction (experimental;
    // docs/method.md, "Wall roughness")
    int wall_force = 0;
    // Verlet lists: pairs gathered to 2h + skin serve later stages while no particle has
    // drifted by more than half the skin (off: every stage gathers afresh, same results)
    bool reuse_lists = true;
    double list_skin = 0.05;     // the skin [h]
    // choose the skin again at each gather, in [list_skin, list_skin_max] h, from the drift
    // rate the last lists saw (Simulation::choose_skin)
    bool list_skin_auto = false;
    double list_skin_max = 0.3;
    // fluid-fluid pairs once each (half lists, b > a) with both ends' terms from one
    // evaluation (interaction.hpp); off: each pair from both ends in the SIMD gather loop.
    // Only the order of the sums differs (benchmarks/bench_half_pairs.py for the speed)
    bool half_pairs = true;
    // two resolution levels (levels.hpp, SPEC section 9): fine particles (Particles::level 1)
    // active inside the box [refine_lo, refine_hi] (y ignored in 2D), coarse ones outside it
    bool refine_on = false;
    double refine_lo[3] = {0, 0, 0}, refine_hi[3] = {0, 0, 0};
    // coarse particles passive only inside [refine_in_lo, refine_in_hi] (the box by default): an
    // overlap band where both levels are active, so that every passive particle's interpolation
    // draws on a full kernel of the other level (levels.hpp)
    double refine_in_lo[3] = {0, 0, 0}, refine_in_hi[3] = {0, 0, 0};
    double refine_shift = 0.0;   // passive particles' shifting coefficient per step (levels.hpp; 0: none)
    bool refine_mls_velocity = false;   // passive velocities to first order (else Shepard; levels.hpp)
};

}  // namespace wec::sph
