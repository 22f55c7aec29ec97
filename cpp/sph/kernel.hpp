// Wendland C2 kernel ("quintic" in DualSPHysics), SPEC [SPH-1]:
//   W = alpha_D (1 - q/2)^4 (2q + 1),  q = r/h in [0, 2],
//   alpha_D = 7/(4 pi h^2) in 2D, 21/(16 pi h^3) in 3D.
// Wendland (1995), Adv. Comput. Math. 4, 389.
#pragma once

#include <cmath>

namespace wec::sph {

struct Kernel {
    double h = 0.0;
    double alpha = 0.0;       // alpha_D
    double support2 = 0.0;    // (2h)^2

    Kernel() = default;
    Kernel(double h_, int dim) : h(h_) {
        alpha = dim == 3 ? 21.0 / (16.0 * M_PI * h * h * h) : 7.0 / (4.0 * M_PI * h * h);
        support2 = 4.0 * h * h;
    }

    double w(double r) const {
        double q = r / h;
        if (q >= 2.0) return 0.0;
        double t = 1.0 - 0.5 * q;
        double t2 = t * t;
        return alpha * t2 * t2 * (2.0 * q + 1.0);
    }

    // F(r) with grad_a W_ab = r_ab F(r): dW/dr = -5 alpha q (1 - q/2)^3 / h, so
    // F = (dW/dr)/r = -5 alpha (1 - q/2)^3 / h^2 (finite at r = 0).
    double f(double r) const { return f_as<double>(r); }

    // F in the arithmetic of T (float for the precision study)
    template <class T>
    T f_as(T r) const {
        const T hh = static_cast<T>(h);
        T q = r / hh;
        if (q >= T(2)) return T(0);
        T t = T(1) - T(0.5) * q;
        return T(-5) * static_cast<T>(alpha) * t * t * t / (hh * hh);
    }
};

// Variable resolution (SPEC section 9): a pair of particles with smoothing lengths h_a, h_b
// interacts through the kernel at the mean h_ab = (h_a + h_b) / 2, symmetric in a and b, so
// every pair force stays antisymmetric and momentum is kept (Vacondio et al. 2013, CMAME 256).
// The constants of [SPH-1], [SPH-3] and [SPH-5] at h_ab; c_dim = alpha_D h^dim (7 / 4 pi in
// 2D, 21 / 16 pi in 3D), d3 = 1 in 3D and 0 in 2D (arithmetic, so the SIMD loop keeps no branch).
struct PairScale {
    double h, inv_h, inv_2h, fk_c, w_c, eta2, s2;
};

inline PairScale pair_scale(double ha, double hb, double c_dim, double d3) {
    PairScale s;
    s.h = 0.5 * (ha + hb);
    s.inv_h = 1.0 / s.h;
    s.inv_2h = 0.5 * s.inv_h;
    const double ih2 = s.inv_h * s.inv_h;
    s.w_c = c_dim * ih2 * (1.0 + d3 * (s.inv_h - 1.0));   // alpha_D = c_dim / h^dim
    s.fk_c = -5.0 * s.w_c * ih2;
    s.eta2 = 0.01 * s.h * s.h;
    s.s2 = 4.0 * s.h * s.h;
    return s;
}

inline double kernel_c_dim(int dim) { return dim == 3 ? 21.0 / (16.0 * M_PI) : 7.0 / (4.0 * M_PI); }

}  // namespace wec::sph
