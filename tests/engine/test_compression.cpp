// Compression (docs/physics.md): L(t) = L0 exp(-epsilon t), phi(t) = phi0 exp(2 epsilon t),
// exact after 10^6 steps because the scaled positions carry the affine part.
#include "forces.hpp"
#include "helpers.hpp"
#include "integrator.hpp"

#include <gtest/gtest.h>

namespace staples {
namespace {

TEST(Compression, PhiFollowsTheExponentialForAMillionSteps) {
    for (Method m : {Method::euler, Method::heun}) {
        State s;
        s.shape = StapleShape::make(4.0, DragModel::thin_rod);
        s.L = 30.0;
        s.strain = 0.25;
        s.time = 3.0;
        // Two staples far apart: no forces, only the affine flow.
        s.position = {Eigen::Vector2d(-7.0, 5.0), Eigen::Vector2d(6.0, -8.0)};
        s.theta = {0.3, 2.0};
        const State s0 = s;
        const double phi0 = 2 * s.shape.area / (30.0 * 30.0);
        const double eps = 1e-7, dt = 0.02;
        const long steps = m == Method::euler ? 1000000 : 300000;
        Flow flow;
        flow.compression_rate = eps;
        flow.t0 = s.time;
        flow.L0 = s.L;
        flow.strain0 = s.strain;
        ForceField ff(s.shape, 0.5);
        Integrator integ(m, ff);
        for (long n = 1; n <= steps; ++n) {
            const double t = flow.t0 + static_cast<double>(n) * dt;
            integ.step(s, flow, t - s.time, t);
        }
        const double t = static_cast<double>(steps) * dt;
        SCOPED_TRACE(to_string(m));
        EXPECT_NEAR(s.time, s0.time + t, 1e-9);
        EXPECT_NEAR(s.packing_fraction() / (phi0 * std::exp(2 * eps * t)), 1.0, 1e-12);
        EXPECT_NEAR(s.L / (30.0 * std::exp(-eps * t)), 1.0, 1e-12);
        EXPECT_EQ(s.strain, 0.25);  // compression leaves the strain alone
        const double scale = std::exp(-eps * t);
        for (int i = 0; i < 2; ++i) {
            EXPECT_NEAR(s.position[i].x(), s0.position[i].x() * scale, 1e-11);
            EXPECT_NEAR(s.position[i].y(), s0.position[i].y() * scale, 1e-11);
            EXPECT_EQ(s.theta[i], s0.theta[i]);
        }
    }
}

}  // namespace
}  // namespace staples
