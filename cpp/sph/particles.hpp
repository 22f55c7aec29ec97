// Particle storage of the SPH core (DESIGN.md, "Particles"): a structure of arrays,
// reordered by cell after every neighbour-grid build; `id` is stable across reorders, so
// inputs and outputs given "in id order" are comparable between steps.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "sph/params.hpp"

namespace wec::sph {

struct Particles {
    std::vector<double> x, y, z, vx, vy, vz, rho, mass;   // mass: ring mass in (r, z) [SPEC 5b]
    std::vector<double> x0, y0, z0;   // rest positions (bodies move from them)
    std::vector<double> gx, gy, gz;   // mDBC: ghost-node offset r_ghost - r_k (0 0 0: none)
    std::vector<int> kind, body;      // Kind; body index of MOVING particles, -1 otherwise
    std::vector<std::int64_t> id;
    // variable resolution (SPEC section 9): each particle's smoothing length; empty when every
    // particle has Params::h (the uniform runs, whose loops never read it)
    std::vector<double> hs;
    // two resolution levels (levels.hpp): 0 coarse, 1 fine; empty for one level
    std::vector<int> level;

    std::size_t size() const { return x.size(); }
    // the per-particle smoothing lengths, or nullptr when uniform (Params::h for all)
    const double* smoothing_lengths() const { return !hs.empty() && hs.size() == size() ? hs.data() : nullptr; }

    // Apply the permutation `order` (new index -> old) to every array and to `extra`
    // (arrays of the same length; others are skipped); tmp is scratch.
    void reorder(const std::vector<std::int64_t>& order, std::initializer_list<std::vector<double>*> extra) {
        for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &rho, &mass, &x0, &y0, &z0, &gx, &gy, &gz}) permute(order, *v, dtmp_);
        for (auto* v : extra)
            if (v->size() == x.size()) permute(order, *v, dtmp_);
        if (hs.size() == x.size()) permute(order, hs, dtmp_);
        permute(order, kind, itmp_);
        if (level.size() == x.size()) permute(order, level, itmp_);
        permute(order, body, itmp_);
        permute(order, id, ltmp_);
    }

    // The dynamic state given in id order (a checkpoint), copied into the current order.
    void set_state(const std::vector<double>& px, const std::vector<double>& py, const std::vector<double>& pz,
                   const std::vector<double>& pvx, const std::vector<double>& pvy, const std::vector<double>& pvz,
                   const std::vector<double>& prho) {
        for (const auto* v : {&px, &py, &pz, &pvx, &pvy, &pvz, &prho})
            if (v->size() != size()) throw std::invalid_argument("restore: arrays must have one entry per particle");
        for (std::size_t a = 0; a < size(); ++a) {
            const std::int64_t i = id[a];
            x[a] = px[i]; y[a] = py[i]; z[a] = pz[i]; vx[a] = pvx[i]; vy[a] = pvy[i]; vz[a] = pvz[i]; rho[a] = prho[i];
        }
    }

    // mDBC ghost offsets given in id order.
    void set_ghosts(const std::vector<double>& ox, const std::vector<double>& oy, const std::vector<double>& oz) {
        if (ox.size() != size() || oy.size() != size() || oz.size() != size())
            throw std::invalid_argument("set_ghosts: arrays must have one entry per particle");
        for (std::size_t a = 0; a < size(); ++a) {
            gx[a] = ox[id[a]]; gy[a] = oy[id[a]]; gz[a] = oz[id[a]];
        }
    }

private:
    std::vector<double> dtmp_;
    std::vector<int> itmp_;
    std::vector<std::int64_t> ltmp_;

    template <class T>
    static void permute(const std::vector<std::int64_t>& o, std::vector<T>& v, std::vector<T>& tmp) {
        tmp.resize(v.size());
        const std::int64_t n = static_cast<std::int64_t>(v.size());
#pragma omp parallel for schedule(static)
        for (std::int64_t a = 0; a < n; ++a) tmp[a] = v[o[a]];
        v.swap(tmp);
    }
};

// Per-particle rates of one interaction pass: acceleration, density rate and the largest
// |h v_ab . r_ab / (r^2 + eta^2)| of its pairs (the viscous term of [SPH-7]).
struct Rates {
    std::vector<double> ax, ay, az, drho, visc;
    void resize(std::size_t n) { ax.resize(n); ay.resize(n); az.resize(n); drho.resize(n); visc.resize(n); }
};

}  // namespace wec::sph
