// Parallel determinism (issue 6): the force loop writes one slot per pair and gathers
// them per staple in a fixed order, so the thread count cannot change a single bit.
// N = 4096 is above parallel_min_staples, so two threads really split the loops.
#include "stress_helpers.hpp"

#include "team.hpp"

#include <cstring>

namespace staples {
namespace {

struct Result {
    Forces forces;
    State after;
};

Result compute(const State& start, int threads) {
    set_threads(threads);
    Result r;
    ForceField field(start.shape, 0.5);
    field.evaluate(start.position, start.theta, start.box(), r.forces);
    r.after = start;
    Integrator heun(Method::heun, field);
    Flow shear{0.0, 1e-3, start.time, start.L, start.strain};
    for (int n = 1; n <= 20; ++n) heun.step(r.after, shear, 0.02, shear.t0 + n * 0.02);
    return r;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(StressDeterminism, OneAndTwoThreadsGiveIdenticalBits) {
    const State start = stress::lattice(64, 7.5, 21);  // 4096 overlapping staples
    ASSERT_GE(static_cast<int>(start.size()), parallel_min_staples());
    const Result one = compute(start, 1);
    const Result two = compute(start, 2);
    ASSERT_EQ(max_threads(), 2);
    set_threads(0);
    double largest = 0.0;
    for (const auto& f : one.forces.force) largest = std::max(largest, f.norm());
    ASSERT_GT(largest, 0.1);  // there are contacts
    EXPECT_TRUE(same_bits(one.forces.force, two.forces.force));
    EXPECT_TRUE(same_bits(one.forces.torque, two.forces.torque));
    EXPECT_TRUE(same_bits(one.after.position, two.after.position));
    EXPECT_TRUE(same_bits(one.after.theta, two.after.theta));
    EXPECT_EQ(std::memcmp(&one.after.time, &two.after.time, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&one.after.strain, &two.after.strain, sizeof(double)), 0);
}

}  // namespace
}  // namespace staples
