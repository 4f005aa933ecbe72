// Forces and torques are minus the gradient of the total energy (central finite
// differences of ForceField::report(...).energy), also under Lees-Edwards strain and in
// a box so small that a pair touches through several images; the fast path (evaluate)
// and the detailed pass (report) agree, and the net force vanishes.
#include "forces.hpp"
#include "helpers.hpp"

#include <gtest/gtest.h>

#include <set>

namespace staples {
namespace {

using test::BruteForces;

// Checks F = -dU/dr and tau = -dU/dtheta for every staple by central differences.
void check_gradient(const State& s0) {
    ForceField ff(s0.shape, 0.5);
    const ContactReport rep = ff.report(s0.position, s0.theta, s0.box());
    ASSERT_GT(rep.contacts.size(), 0u);
    EXPECT_EQ(rep.crossings, 0);
    // Central differences at h and h/2, Richardson-extrapolated: error O(h^4).
    auto derivative = [&](auto&& move) { return test::energy_derivative(ff, s0, move); };
    const double tol = 1e-8;
    for (int i = 0; i < s0.size(); ++i) {
        for (int k = 0; k < 2; ++k) {
            const double fd = -derivative([&](State& s, double h) { s.position[i][k] += h; });
            EXPECT_NEAR(rep.forces.force[i][k], fd, tol * std::max(1.0, std::abs(fd)))
                << "force on " << i << " component " << k;
        }
        const double fd = -derivative([&](State& s, double h) { s.theta[i] += h; });
        EXPECT_NEAR(rep.forces.torque[i], fd, tol * std::max(1.0, std::abs(fd))) << "torque on " << i;
    }
    // Net force zero.
    Eigen::Vector2d net = Eigen::Vector2d::Zero();
    for (const auto& f : rep.forces.force) net += f;
    EXPECT_LT(net.norm(), 1e-12);
    // The fast path agrees with the detailed pass.
    Forces fast;
    ForceField ff2(s0.shape, 0.5);
    ff2.evaluate(s0.position, s0.theta, s0.box(), fast);
    for (int i = 0; i < s0.size(); ++i) {
        EXPECT_NEAR((fast.force[i] - rep.forces.force[i]).norm(), 0.0, 1e-13) << i;
        EXPECT_NEAR(fast.torque[i], rep.forces.torque[i], 1e-13) << i;
    }
}

bool has_y_image_contact(const BruteForces& bf) {
    for (const auto& c : bf.contacts)
        if (c.offset.y() != 0.0) return true;
    return false;
}

TEST(Forces, GradientOfEnergyRandomClusters) {
    std::mt19937_64 rng(21);
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape shape = StapleShape::make(4.0, m);
        for (int rep = 0; rep < 4; ++rep) {
            const State s = test::smooth_random_state(shape, 4, 30.0, 7.0, rng, 4);
            SCOPED_TRACE(::testing::Message() << "drag " << to_string(m) << " config " << rep);
            check_gradient(s);
        }
    }
}

TEST(Forces, GradientUnderLeesEdwardsStrain) {
    std::mt19937_64 rng(22);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (double g : {0.37, 3.37, -0.37, -2.81}) {
        // Staples over the whole box of side 12, at least one contact through the
        // sheared top/bottom edge.
        State s;
        bool found = false;
        for (int attempt = 0; attempt < 100000 && !found; ++attempt) {
            s = test::random_state(shape, 4, 12.0, 12.0, rng, g);
            const BruteForces bf = test::brute_force(s);
            found = bf.contacts.size() >= 3 && has_y_image_contact(bf) && test::smooth_contacts(s, bf);
        }
        ASSERT_TRUE(found);
        SCOPED_TRACE(::testing::Message() << "strain " << g);
        check_gradient(s);
    }
}

TEST(Forces, GradientInSmallBoxWithSeveralImages) {
    std::mt19937_64 rng(23);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (double g : {0.0, 0.37}) {
        State s;
        bool found = false;
        for (int attempt = 0; attempt < 200000 && !found; ++attempt) {
            s = test::random_state(shape, 2, 8.5, 8.5, rng, g);
            const BruteForces bf = test::brute_force(s);
            std::set<std::pair<double, double>> images;
            for (const auto& c : bf.contacts) images.insert({c.offset.x(), c.offset.y()});
            found = images.size() >= 2 && test::smooth_contacts(s, bf);
        }
        ASSERT_TRUE(found) << "no two-image configuration found";
        SCOPED_TRACE(::testing::Message() << "strain " << g);
        check_gradient(s);
        // The report lists the pair once per touching image, with different separations.
        ForceField ff(shape, 0.5);
        const ContactReport rep = ff.report(s.position, s.theta, s.box());
        std::set<std::pair<double, double>> seps;
        for (const auto& c : rep.contacts)
            seps.insert({std::round(c.separation.x() * 1e6), std::round(c.separation.y() * 1e6)});
        EXPECT_GE(seps.size(), 2u);
    }
}

TEST(Forces, EnergyMatchesBruteForceSum) {
    std::mt19937_64 rng(24);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (int k = 0; k < 5; ++k) {
        const State s = test::random_state(shape, 12, 16.0, 16.0, rng, 0.2 * k - 0.3);
        const BruteForces bf = test::brute_force(s);
        ForceField ff(shape, 0.5);
        const ContactReport rep = ff.report(s.position, s.theta, s.box());
        EXPECT_NEAR(rep.energy, bf.energy, 1e-12 * std::max(1.0, bf.energy));
        EXPECT_EQ(rep.contacts.size(), bf.contacts.size());
        double se = 0;
        for (double e : rep.staple_energy) se += e;
        EXPECT_NEAR(se, bf.energy, 1e-12 * std::max(1.0, bf.energy));
        long z = 0;
        for (int zi : rep.contact_number) z += zi;
        EXPECT_EQ(z, 2 * static_cast<long>(bf.contacts.size()));
        EXPECT_NEAR(rep.mean_contact_number(), 2.0 * bf.contacts.size() / s.size(), 1e-15);
    }
}

}  // namespace
}  // namespace staples
