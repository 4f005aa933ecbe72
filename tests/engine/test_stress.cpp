// The stress tensor (docs/physics.md, "Observables"): the pair form -(1/L^2) sum (r_j' - r_i) F
// and the contact form -(1/L^2) sum_i sum_ab (c_ab - r_i) F_ab agree; the antisymmetric
// part balances the torques, sum tau_i = -L^2 (P_xy - P_yx).
#include "forces.hpp"
#include "helpers.hpp"

#include <gtest/gtest.h>

namespace staples {
namespace {

double cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

TEST(Stress, PairAndContactFormsAgree) {
    std::mt19937_64 rng(31);
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape shape = StapleShape::make(4.0, m);
        for (double g : {0.0, 0.37, -1.6}) {
            const State s = test::random_state(shape, 30, 26.0, 26.0, rng, g);
            ForceField ff(shape, 0.5);
            const ContactReport rep = ff.report(s.position, s.theta, s.box());
            ASSERT_GT(rep.contacts.size(), 10u);
            const double area = s.L * s.L;
            Eigen::Matrix2d pair = Eigen::Matrix2d::Zero(), contact = Eigen::Matrix2d::Zero();
            double scale = 0;
            std::vector<double> torque(s.size(), 0.0);
            for (const ContactRecord& c : rep.contacts) {
                // The record's vectors are what their names say.
                EXPECT_NEAR((c.arm_i - (c.point - s.position[c.i])).norm(), 0.0, 1e-12);
                EXPECT_NEAR((c.arm_i - c.arm_j - c.separation).norm(), 0.0, 1e-12);
                EXPECT_NEAR((c.point - 0.5 * (c.p + c.q)).norm() * (c.crossing ? 0.0 : 1.0), 0.0, 1e-12);
                // r_j' is an image of r_j: the difference is a lattice vector of the sheared box.
                const Eigen::Vector2d img = s.position[c.i] + c.separation - s.position[c.j];
                const double ny = std::round(img.y() / s.L);
                EXPECT_NEAR(img.y(), ny * s.L, 1e-9);
                const double nx = (img.x() - ny * g * s.L) / s.L;
                EXPECT_NEAR(nx, std::round(nx), 1e-9);
                pair -= c.separation * c.force.transpose() / area;
                // Staple i feels F at arm c - r_i; staple j feels -F at arm c - r_j'.
                contact -= c.arm_i * c.force.transpose() / area;
                contact -= c.arm_j * (-c.force).transpose() / area;
                torque[c.i] += cross(c.arm_i, c.force);
                torque[c.j] -= cross(c.arm_j, c.force);
                scale += c.separation.norm() * c.force.norm() / area;
            }
            EXPECT_NEAR((pair - contact).norm(), 0.0, 1e-13 * scale);
            EXPECT_NEAR((rep.stress - pair).norm(), 0.0, 1e-13 * scale);
            EXPECT_NEAR(rep.pressure(), 0.5 * (pair(0, 0) + pair(1, 1)), 1e-13 * scale);
            double tsum = 0, tsum_rep = 0;
            for (int i = 0; i < s.size(); ++i) {
                EXPECT_NEAR(torque[i], rep.forces.torque[i], 1e-12);
                tsum += torque[i];
                tsum_rep += rep.forces.torque[i];
            }
            EXPECT_NEAR(tsum_rep, -area * (rep.stress(0, 1) - rep.stress(1, 0)), 1e-11 * std::max(1.0, scale * area));
            // The torques do not cancel here, so the stress is not symmetric.
            EXPECT_GT(std::abs(rep.stress(0, 1) - rep.stress(1, 0)), 0.0);
        }
    }
}

}  // namespace
}  // namespace staples
