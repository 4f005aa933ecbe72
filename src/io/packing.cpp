#include "packing.hpp"

#include "forces.hpp"
#include "integrator.hpp"
#include "io.hpp"
#include "placement.hpp"

#include <cmath>
#include <cstdio>

namespace staples {

State compressed_packing(const StapleShape& shape, int N, double phi, std::uint64_t seed, double rate,
                         double relax_time) {
    constexpr double dt = 0.02;
    State s = random_sequential_addition(shape, N, 0.2, seed);
    ForceField field(s.shape, 0.5);
    Integrator heun(Method::heun, field);
    if (phi > 0.2) {
        const Flow flow{rate, 0.0, s.time, s.L, s.strain};
        const double T = std::log(phi / 0.2) / (2 * rate);
        const long steps = static_cast<long>(std::ceil(T / dt));
        for (long n = 1; n <= steps; ++n) {
            const double t = n == steps ? flow.t0 + T : flow.t0 + n * dt;
            heun.step(s, flow, t - s.time, t);
        }
    }
    const Flow rest{0.0, 0.0, s.time, s.L, s.strain};
    const long m = static_cast<long>(std::lround(relax_time / dt));
    for (long n = 1; n <= m; ++n) heun.step(s, rest, dt, rest.t0 + n * dt);
    return s;
}

std::string packing_cache_name(const PackingRecipe& r, int version) {
    char name[256];
    std::snprintf(name, sizeof name, "packing_v%d_A%.17g_%s_N%d_phi%.17g_seed%llu_rate%.17g_relax%.17g.xyz", version,
                  r.A, to_string(r.drag).c_str(), r.N, r.phi, static_cast<unsigned long long>(r.seed), r.rate,
                  r.relax_time);
    return name;
}

State cached_packing(const std::filesystem::path& dir, const PackingRecipe& r) {
    const std::filesystem::path path = dir / packing_cache_name(r);
    if (std::filesystem::exists(path)) return read_state(path, r.drag);
    State s = compressed_packing(StapleShape::make(r.A, r.drag), r.N, r.phi, r.seed, r.rate, r.relax_time);
    write_state(path, s);
    return s;
}

}  // namespace staples
