// pybind11 layer: arrays in, arrays out, no physics (STYLE.md).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>
#include <limits>

#include "body/cummins.hpp"
#include "body/pto.hpp"
#include "sph/simulation.hpp"

namespace py = pybind11;
using Arr = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IArr = py::array_t<int, py::array::c_style | py::array::forcecast>;

static std::vector<double> vec(const Arr& a) { return std::vector<double>(a.data(), a.data() + a.size()); }
static std::vector<int> ivec(const IArr& a) { return std::vector<int>(a.data(), a.data() + a.size()); }
template <class T>
static py::array_t<T> arr(const std::vector<T>& v) { return py::array_t<T>(v.size(), v.data()); }

static py::array_t<double> to_numpy(std::vector<double>&& v) {
    auto* heap = new std::vector<double>(std::move(v));
    py::capsule owner(heap, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    return py::array_t<double>(heap->size(), heap->data(), owner);
}

using wec::sph::Params;
using wec::sph::Simulation;
using SimClass = py::class_<Simulation>;

// the time-domain body model: the PTO parameters and the Cummins integration
static void bind_body_models(py::module_& m) {
    py::class_<wec::PtoParams>(m, "PtoParams")
        .def(py::init<>())
        .def_readwrite("damping", &wec::PtoParams::damping)
        .def_readwrite("friction", &wec::PtoParams::friction)
        .def_readwrite("stiffness", &wec::PtoParams::stiffness)
        .def_readwrite("stop_low", &wec::PtoParams::stop_low)
        .def_readwrite("stop_high", &wec::PtoParams::stop_high)
        .def_readwrite("stop_stiffness", &wec::PtoParams::stop_stiffness)
        .def_readwrite("stop_damping", &wec::PtoParams::stop_damping);

    m.def(
        "cummins_run",
        [](double inertia, double stiffness, double dt, double drag_factor, const wec::PtoParams& pto, double z0,
           double v0, Arr excitation, Arr wave_velocity, Arr kernel) {
            if (excitation.ndim() != 1 || wave_velocity.ndim() != 1 || kernel.ndim() != 1)
                throw std::invalid_argument("cummins_run: 1-D arrays expected");
            if (excitation.shape(0) != wave_velocity.shape(0))
                throw std::invalid_argument("cummins_run: excitation and wave_velocity differ in length");
            wec::CumminsParams p;
            p.inertia = inertia; p.stiffness = stiffness; p.dt = dt; p.drag_factor = drag_factor;
            p.pto = pto; p.z0 = z0; p.v0 = v0;
            wec::CumminsOutput out;
            {
                py::gil_scoped_release release;
                out = wec::cummins_run(p, excitation.data(), wave_velocity.data(), excitation.shape(0),
                                       kernel.data(), kernel.shape(0));
            }
            py::dict d;
            d["z"] = to_numpy(std::move(out.z));
            d["v"] = to_numpy(std::move(out.v));
            d["f_pto"] = to_numpy(std::move(out.f_pto));
            d["f_rad"] = to_numpy(std::move(out.f_rad));
            d["f_drag"] = to_numpy(std::move(out.f_drag));
            return d;
        },
        py::arg("inertia"), py::arg("stiffness"), py::arg("dt"), py::arg("drag_factor"), py::arg("pto"),
        py::arg("z0"), py::arg("v0"), py::arg("excitation"), py::arg("wave_velocity"), py::arg("kernel"),
        "Cummins heave integration (SPEC section 4). Returns dict of z, v, f_pto, f_rad, f_drag arrays.");
}

// the SPH parameters (sph/params.hpp)
static void bind_params(py::module_& m) {
    py::class_<Params>(m, "SphParams")
        .def(py::init<>())
        .def_readwrite("dim", &Params::dim).def_readwrite("dp", &Params::dp).def_readwrite("h", &Params::h)
        .def_readwrite("rho0", &Params::rho0).def_readwrite("c0", &Params::c0)
        .def_readwrite("gravity", &Params::gravity).def_readwrite("alpha", &Params::alpha).def_readwrite("axis_alpha", &Params::axis_alpha)
        .def_readwrite("delta", &Params::delta).def_readwrite("diffusion", &Params::diffusion)
        .def_readwrite("boundary", &Params::boundary)
        .def_readwrite("cfl", &Params::cfl)
        .def_readwrite("damping_x0", &Params::damping_x0).def_readwrite("damping_x1", &Params::damping_x1)
        .def_readwrite("damping2_x0", &Params::damping2_x0).def_readwrite("damping2_x1", &Params::damping2_x1)
        .def_readwrite("damping_rate", &Params::damping_rate)
        .def_readwrite("damping_box_cx", &Params::damping_box_cx).def_readwrite("damping_box_cy", &Params::damping_box_cy)
        .def_readwrite("damping_box_ax", &Params::damping_box_ax).def_readwrite("damping_box_ay", &Params::damping_box_ay)
        .def_readwrite("damping_box_length", &Params::damping_box_length)
        .def_readwrite("sym_x_on", &Params::sym_x_on).def_readwrite("sym_y_on", &Params::sym_y_on)
        .def_readwrite("sym_x", &Params::sym_x).def_readwrite("sym_y", &Params::sym_y)
        .def_readwrite("sym_y2_on", &Params::sym_y2_on).def_readwrite("sym_y2", &Params::sym_y2)
        .def_readwrite("axisymmetric", &Params::axisymmetric)

        .def_readwrite("relax_until", &Params::relax_until).def_readwrite("relax_rate", &Params::relax_rate)
        .def_readwrite("reuse_lists", &Params::reuse_lists)
        .def_readwrite("half_pairs", &Params::half_pairs)
        .def_readwrite("list_skin", &Params::list_skin)
        .def_readwrite("list_skin_auto", &Params::list_skin_auto)
        .def_readwrite("list_skin_max", &Params::list_skin_max)
        .def_readwrite("axi_momentum", &Params::axi_momentum)
        .def_readwrite("wall_force", &Params::wall_force)
        .def_readwrite("refine_mls_velocity", &Params::refine_mls_velocity)
        .def_readwrite("refine_shift", &Params::refine_shift)
        .def("set_domain", [](Params& p, std::array<double, 3> lo, std::array<double, 3> hi, std::array<bool, 3> per) {
            for (int d = 0; d < 3; ++d) { p.lo[d] = lo[d]; p.hi[d] = hi[d]; p.periodic[d] = per[d]; }
        });
}

static void bind_kernel(py::module_& m) {
    // kernel evaluated on an array of distances (tests of [SPH-1])
    auto kernel_map = [](Arr r, double h, int dim, bool gradient) {
        wec::sph::Kernel k(h, dim);
        std::vector<double> out(r.size());
        for (py::ssize_t i = 0; i < r.size(); ++i) out[i] = gradient ? k.f(r.data()[i]) : k.w(r.data()[i]);
        return arr(out);
    };
    m.def("kernel_w", [kernel_map](Arr r, double h, int dim) { return kernel_map(r, h, dim, false); },
          "Wendland C2 W(r) [SPH-1]");
    m.def("kernel_f", [kernel_map](Arr r, double h, int dim) { return kernel_map(r, h, dim, true); },
          "F(r) with grad W = r F(r)");
}

// a simulation's set-up: particles, bodies, levels, ghosts and a restored state
static void bind_simulation_setup(SimClass& c) {
    c
        .def(py::init([](const Params& p, Arr x, Arr y, Arr z, Arr vx, Arr vy, Arr vz, Arr rho, Arr mass, IArr kind,
                         IArr body, int nbodies) {
                 return new Simulation(p, vec(x), vec(y), vec(z), vec(vx), vec(vy), vec(vz), vec(rho), vec(mass),
                                       ivec(kind), ivec(body), nbodies);
             }),
             py::arg("params"), py::arg("x"), py::arg("y"), py::arg("z"), py::arg("vx"), py::arg("vy"),
             py::arg("vz"), py::arg("rho"), py::arg("mass"), py::arg("kind"), py::arg("body"), py::arg("nbodies"))
        .def("set_motion",
             [](Simulation& s, int k, Arr t, Arr dx, Arr dy, Arr dz, Arr vx, Arr vy, Arr vz, std::array<double, 3> ref) {
                 if (k < 0 || k >= static_cast<int>(s.bodies.size())) throw std::invalid_argument("set_motion: no such body");
                 auto& mo = s.bodies[k].motion;
                 mo.t = vec(t); mo.dx = vec(dx); mo.dy = vec(dy); mo.dz = vec(dz);
                 mo.vx = vec(vx); mo.vy = vec(vy); mo.vz = vec(vz);
                 std::size_t n = mo.t.size();
                 for (auto* v : {&mo.dx, &mo.dy, &mo.dz, &mo.vx, &mo.vy, &mo.vz})
                     if (v->size() != n) throw std::invalid_argument("set_motion: arrays differ in length");
                 for (std::size_t i = 1; i < n; ++i)
                     if (!(mo.t[i] > mo.t[i - 1])) throw std::invalid_argument("set_motion: times must increase");
                 for (int d = 0; d < 3; ++d) s.bodies[k].ref[d] = ref[d];
             })
        .def("set_floating",
             [](Simulation& s, int k, double mass, double scale, double origin, double release, const wec::PtoParams& pto) {
                 if (k < 0 || k >= static_cast<int>(s.bodies.size())) throw std::invalid_argument("set_floating: no such body");
                 if (!(mass > 0) || !(scale > 0) || !std::isfinite(origin) || !std::isfinite(release))
                     throw std::invalid_argument("set_floating: mass and scale must be > 0, origin and release finite");
                 pto.validate();
                 auto& f = s.bodies[k].floating;
                 f.on = true; f.mass = mass; f.scale = scale; f.origin = origin; f.release = release; f.pto = pto;
                 f.cs = wec::CoulombState{};
             },
             py::arg("body"), py::arg("mass"), py::arg("scale"), py::arg("origin"), py::arg("release"), py::arg("pto"),
             "make body k float in heave (SPEC section 5, Bodies): full-body mass, force scale, heave of the "
             "rest positions, hold-until time, PTO")
        .def("set_floating_state", [](Simulation& s, int k, double z, double w, bool stuck, int direction) {
                 if (k < 0 || k >= static_cast<int>(s.bodies.size()) || !s.bodies[k].floating.on)
                     throw std::invalid_argument("set_floating_state: no such floating body");
                 auto& f = s.bodies[k].floating;
                 f.z = z; f.w = w; f.cs.stuck = stuck; f.cs.direction = direction;
                 s.place();
             }, "resume: displacement from the rest positions, velocity, Coulomb state")
        .def("floating", [](const Simulation& s, int k) {
                 if (k < 0 || k >= static_cast<int>(s.bodies.size()) || !s.bodies[k].floating.on)
                     throw std::invalid_argument("floating: no such floating body");
                 const auto& f = s.bodies[k].floating;
                 py::dict d;
                 d["time"] = arr(f.t); d["heave"] = arr(f.heave); d["velocity"] = arr(f.velocity);
                 d["f_fluid"] = arr(f.f_fluid); d["f_pto"] = arr(f.f_pto); d["power"] = arr(f.power);
                 d["z"] = f.z; d["w"] = f.w; d["stuck"] = f.cs.stuck; d["direction"] = f.cs.direction;
                 return d;
             }, "a floating body's series (one entry per step, at its end) and state")
        .def("set_smoothing", [](Simulation& s, Arr h) { s.set_smoothing(vec(h)); }, py::arg("h"),
             "variable resolution: each particle's smoothing length, in id order (SPEC section 9)")
        .def("set_levels", [](Simulation& s, IArr level, std::vector<double> lo, std::vector<double> hi) {
                 s.set_levels(ivec(level), lo, hi);
             }, py::arg("level"), py::arg("lo"), py::arg("hi"),
             "two resolution levels: each particle's level (0, 1) in id order and the refinement box")
        .def("set_level_overlap", [](Simulation& s, std::vector<double> lo, std::vector<double> hi) {
                 s.set_level_overlap(lo, hi);
             }, py::arg("lo"), py::arg("hi"), "two levels: the box inside which coarse particles are passive")
        .def("passive", [](Simulation& s) { return arr(s.passive()); })
        .def("set_ghosts", [](Simulation& s, Arr ox, Arr oy, Arr oz) { s.set_ghosts(vec(ox), vec(oy), vec(oz)); },
             "mDBC ghost-node offsets r_ghost - r_k per particle, in the original order (0 0 0: none)")
        .def("restore", [](Simulation& s, Arr x, Arr y, Arr z, Arr vx, Arr vy, Arr vz, Arr rho, double t, std::int64_t n) {
            s.restore(vec(x), vec(y), vec(z), vec(vx), vec(vy), vec(vz), vec(rho), t, n);
        }, "continue from a saved state (arrays in particle-id order)")
        ;
}

// a simulation's run and what it reports
static void bind_simulation_run(SimClass& c) {
    c
        .def("step", &Simulation::step, py::arg("t_stop") = std::numeric_limits<double>::infinity(),
             py::call_guard<py::gil_scoped_release>())
        .def("run_until", &Simulation::run_until, py::arg("t_end"), py::arg("max_steps"),
             py::arg("t_stop") = std::numeric_limits<double>::infinity(),
             py::call_guard<py::gil_scoped_release>())
        .def("compute_rates", &Simulation::compute_rates)
        .def_readonly("time", &Simulation::time)
        .def_readonly("steps", &Simulation::steps)
        .def_readonly("dt_last", &Simulation::dt_last)
        .def_readonly("dt_warnings", &Simulation::dt_warnings)
        .def_readonly("list_reuses", &Simulation::list_reuses)
        .def_property_readonly("list_skin_now", &Simulation::list_skin_now)
        .def_property_readonly("eos_b", &Simulation::eos_b)
        .def_property_readonly("size", &Simulation::size)
        .def("arrays", [](const Simulation& s) {
            py::dict d;
            d["x"] = arr(s.x); d["y"] = arr(s.y); d["z"] = arr(s.z);
            d["vx"] = arr(s.vx); d["vy"] = arr(s.vy); d["vz"] = arr(s.vz);
            d["rho"] = arr(s.rho); d["mass"] = arr(s.mass); d["kind"] = arr(s.kind); d["id"] = arr(s.id);
            d["pressure"] = arr(s.pressures());
            d["h"] = arr(s.smoothing());
            if (!s.level.empty()) d["level"] = arr(s.level);
            return d;
        })
        .def("vorticity", [](Simulation& s) { auto v = s.vorticity(); auto a = arr(v); return a.reshape({(py::ssize_t)s.size(), (py::ssize_t)3}); })
        .def("probe_pressure", [](Simulation& s, Arr px, Arr py_, Arr pz) { return arr(s.probe_pressure(vec(px), vec(py_), vec(pz))); })
        .def("surface_elevation", [](Simulation& s, Arr gx, Arr gy, double z_bottom, double z_top) {
                 return arr(s.surface_elevation(vec(gx), vec(gy), z_bottom, z_top));
             }, py::arg("x"), py::arg("y"), py::arg("z_bottom"), py::arg("z_top"),
             "free-surface z at gauges (x, y) [WV-3] (NaN where dry)")
        .def("neighbour_counts", [](Simulation& s, bool brute) { return arr(s.neighbour_counts(brute)); })
        .def("fluid_momentum", &Simulation::fluid_momentum)
        .def("precision_study", [](Simulation& s) {
            auto r = s.precision_study();
            py::dict d;
            d["acc_double"] = arr(r[0]); d["drho_double"] = arr(r[1]);
            d["acc_single"] = arr(r[2]); d["drho_single"] = arr(r[3]);
            d["kind"] = arr(s.kind);
            return d;
        }, "fluid rates in double and with the pair terms in float (benchmarks/bench_precision.py)")
        .def("area_monitor", &Simulation::area_monitor,
             "axisymmetric: fluid particle area V/dp^2 as (min, max, count outside [0.5, 2])")
        .def("last_acceleration", [](const Simulation& s) { auto v = s.last_acceleration(); return arr(v); })
        .def("last_density_rate", [](const Simulation& s) { return arr(s.last_density_rate()); })
        .def("body_forces", [](const Simulation& s, int k) {
            if (k < 0 || k >= static_cast<int>(s.bodies.size())) throw std::invalid_argument("body_forces: no such body");
            const auto& b = s.bodies[k];
            py::dict d;
            d["time"] = arr(b.time); d["fx"] = arr(b.fx); d["fy"] = arr(b.fy); d["fz"] = arr(b.fz);
            d["mx"] = arr(b.mx); d["my"] = arr(b.my); d["mz"] = arr(b.mz);
            return d;
        });
}

PYBIND11_MODULE(_core, m) {
    m.doc() = "wecpipe C++ core";

    m.def("openmp_threads", []() { return omp_get_max_threads(); },
          "threads an SPH pass uses (OMP_NUM_THREADS, else the cores)");
    // per calling thread (OpenMP's nthreads-var): a sweep's worker sets it for the runs it calls
    m.def("set_openmp_threads", [](int n) {
        if (n < 1) throw std::invalid_argument("set_openmp_threads: n must be >= 1");
        omp_set_num_threads(n);
    }, py::arg("n"), "threads for the SPH passes this thread starts from now on");

    bind_body_models(m);
    bind_params(m);
    bind_kernel(m);
    SimClass sim(m, "Simulation");
    bind_simulation_setup(sim);
    bind_simulation_run(sim);
}
