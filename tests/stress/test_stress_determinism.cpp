// Parallel determinism (issue 6): the force loop writes one slot per pair and gathers
// them per staple in a fixed order, so the thread count cannot change a single bit.
// N = 4096 is above parallel_min_staples, so two threads really split the loops.
#include "stress_helpers.hpp"

#include "team.hpp"

#include <cstring>
#include <functional>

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

// Issue 28: a team may change its size at any job (the adaptation shrinks it while the
// cores are busy). Heun and adaptive Heun steps with the team's size forced to 2, 1, 2
// over blocks of steps, and to alternate every step (a neighbour list built by two
// members used by one, k1 kept by one and reused by two), give the same bits as a team
// of fixed size.
struct SizedRun {
    State heun, adaptive;
    long rebuilds = 0;
};

SizedRun run_with_sizes(const State& start, const std::function<int(int)>& size_at) {
    set_threads(2);
    SizedRun r;
    r.heun = start;
    ForceField field(start.shape, 0.5);
    Integrator heun(Method::heun, field);
    Flow shear{0.0, 1e-3, start.time, start.L, start.strain};
    for (int n = 1; n <= 30; ++n) {
        set_team_size_limit(size_at(n));
        heun.step(r.heun, shear, 0.02, shear.t0 + n * 0.02);
    }
    r.rebuilds = field.rebuilds();
    r.adaptive = start;
    ForceField field2(start.shape, 0.5);
    Integrator adaptive(Method::heun_adaptive, field2);
    AdaptiveControl control;
    control.tolerance = 1e-3;
    double h = 0.05;
    for (int n = 1; n <= 30; ++n) {
        set_team_size_limit(size_at(n));
        const double t = r.adaptive.time;
        const AdaptiveAttempt a = adaptive.attempt(r.adaptive, shear, h, t + h, control);
        h = a.accepted ? h * 1.2 : h * 0.5;  // some attempts rejected: k1 is kept for the next
    }
    set_team_size_limit(0);
    set_threads(0);
    return r;
}

TEST(StressDeterminism, ChangingTheTeamSizeMidRunKeepsTheBits) {
    const State start = stress::lattice(64, 7.5, 21);
    ASSERT_GE(static_cast<int>(start.size()), parallel_min_staples());
    const SizedRun fixed = run_with_sizes(start, [](int) { return 0; });  // two throughout
    const SizedRun blocks = run_with_sizes(start, [](int n) { return n <= 10 ? 2 : n <= 20 ? 1 : 2; });
    const SizedRun alternating = run_with_sizes(start, [](int n) { return 1 + n % 2; });
    ASSERT_GT(fixed.rebuilds, 1);  // lists built at one size and used at another
    for (const SizedRun* r : {&blocks, &alternating}) {
        EXPECT_TRUE(same_bits(fixed.heun.position, r->heun.position));
        EXPECT_TRUE(same_bits(fixed.heun.theta, r->heun.theta));
        EXPECT_EQ(std::memcmp(&fixed.heun.time, &r->heun.time, sizeof(double)), 0);
        EXPECT_TRUE(same_bits(fixed.adaptive.position, r->adaptive.position));
        EXPECT_TRUE(same_bits(fixed.adaptive.theta, r->adaptive.theta));
        EXPECT_EQ(std::memcmp(&fixed.adaptive.time, &r->adaptive.time, sizeof(double)), 0);
        EXPECT_EQ(fixed.rebuilds, r->rebuilds);
    }
}

}  // namespace
}  // namespace staples
