#include "packing.hpp"

#include "forces.hpp"
#include "integrator.hpp"
#include "placement.hpp"

#include <cmath>

namespace staples {

State compressed_packing(const StapleShape& shape, int N, double phi, std::uint64_t seed,
                         double rate, double relax_time) {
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

}  // namespace staples
