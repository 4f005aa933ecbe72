// Issue 7: forces must not depend on the neighbour list's contents beyond the pairs in
// contact, so that a list built at another moment (a resumed run's, a stale one, one
// with a larger skin) gives bit-identical forces, torques, energy and stress.
#include "forces.hpp"
#include "placement.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace staples {
namespace {

// A jammed-ish configuration: random sequential addition at phi = 0.3, then every
// position and the box shrunk by 20 % so that many rods overlap.
State crowded(int n, std::uint64_t seed) {
    State s = random_sequential_addition(StapleShape::make(4.0, DragModel::thin_rod), n, 0.3, seed);
    const double k = 0.8;
    s.L *= k;
    for (auto& r : s.position) r *= k;
    s.strain = 0.37;
    s.wrap_positions();
    return s;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_identical(const Forces& a, const Forces& b) {
    ASSERT_EQ(a.force.size(), b.force.size());
    for (std::size_t i = 0; i < a.force.size(); ++i) {
        EXPECT_TRUE(same_bits(a.force[i].x(), b.force[i].x())) << "staple " << i;
        EXPECT_TRUE(same_bits(a.force[i].y(), b.force[i].y())) << "staple " << i;
        EXPECT_TRUE(same_bits(a.torque[i], b.torque[i])) << "staple " << i;
    }
}

TEST(ListOrder, StaleSupersetAndFreshListsGiveTheSameBits) {
    for (int n : {40, 300}) {  // the all-pairs path (small box) and the cell path
        const State s0 = crowded(n, 5 + n);
        // A nearby configuration: small random moves that keep the old list valid.
        State s1 = s0;
        std::mt19937_64 rng(17);
        std::uniform_real_distribution<double> u(-0.02, 0.02);
        for (int i = 0; i < n; ++i) {
            s1.position[i] += Eigen::Vector2d(u(rng), u(rng));
            s1.theta[i] += 0.2 * u(rng);
        }
        s1.wrap_positions();

        ForceField stale(s0.shape, 0.5), fresh(s0.shape, 0.5), wide(s0.shape, 3.0);
        Forces f_stale, f_fresh, f_wide;
        stale.evaluate(s0.position, s0.theta, s0.box(), f_stale);
        stale.evaluate(s1.position, s1.theta, s1.box(), f_stale);
        ASSERT_EQ(stale.rebuilds(), 1) << "the moves were meant to keep the first list";
        fresh.evaluate(s1.position, s1.theta, s1.box(), f_fresh);
        wide.evaluate(s1.position, s1.theta, s1.box(), f_wide);
        ASSERT_GT(wide.neighbours().size(), fresh.neighbours().size());
        expect_identical(f_stale, f_fresh);
        expect_identical(f_wide, f_fresh);

        const ContactReport a = stale.report(s1.position, s1.theta, s1.box());
        const ContactReport b = wide.report(s1.position, s1.theta, s1.box());
        ASSERT_GT(a.contacts.size(), static_cast<std::size_t>(n));
        EXPECT_EQ(a.contacts.size(), b.contacts.size());
        EXPECT_TRUE(same_bits(a.energy, b.energy));
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) EXPECT_TRUE(same_bits(a.stress(r, c), b.stress(r, c)));
        expect_identical(a.forces, b.forces);
    }
}

TEST(ListOrder, RestoredListRebuildsIdentically) {
    const State s0 = crowded(300, 9);
    ForceField original(s0.shape, 0.5);
    Forces f;
    original.evaluate(s0.position, s0.theta, s0.box(), f);
    ForceField restored(s0.shape, 0.5);
    restored.restore_list(original.list_origin(), original.rebuilds(), original.evaluations());
    EXPECT_EQ(restored.rebuilds(), original.rebuilds());
    EXPECT_EQ(restored.neighbours().rod_a(), original.neighbours().rod_a());
    EXPECT_EQ(restored.neighbours().rod_b(), original.neighbours().rod_b());
}

}  // namespace
}  // namespace staples
