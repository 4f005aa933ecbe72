// Isolated bodies of other shapes in shear (docs/physics.md, "Other shapes"): with no
// contacts theta-dot = -gamma-dot f(theta), f = (1 - C cos 2 theta)/2 in the body's
// principal frame, so <|theta-dot|>/gamma-dot = sqrt(1 - C^2)/2 with the body's own
// computed C. The same contract as the isolated staple (test_shear_isolated.cpp).
#include "forces.hpp"
#include "helpers.hpp"
#include "integrator.hpp"
#include "shape.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace staples {
namespace {

using test::pi;

// Four half turns of one body by RK4 at shear rate 0.8; returns <|theta-dot|>/gamma-dot.
double isolated_ratio(const StapleShape& shape, double expected) {
    State s;
    s.shape = shape;
    if (shape.kind == ShapeKind::disk) s.shape.particle_D = {shape.species_D.front()};
    s.L = 20.0;
    s.position = {Eigen::Vector2d(0.0, 0.0)};
    s.theta = {0.4};
    const double gdot = 0.8;
    Flow flow;
    flow.shear_rate = gdot;
    flow.L0 = s.L;
    const double T = 4 * pi / (gdot * expected);
    const int n = 40000;
    const double h = T / n;
    ForceField ff(s.shape, 0.5);
    Integrator integ(Method::rk4, ff);
    double abs_turn = 0;
    for (int k = 1; k <= n; ++k) {
        const double before = s.theta[0];
        integ.step(s, flow, k * h - s.time, k * h);
        abs_turn += std::abs(s.theta[0] - before);
    }
    EXPECT_NEAR(s.position[0].norm(), 0.0, 1e-12);
    EXPECT_NEAR((0.4 - s.theta[0]) / (gdot * T), abs_turn / (gdot * T), 1e-12);  // it turns one way
    return abs_turn / (gdot * T);
}

TEST(IsolatedShapeShear, RodTurnsAtHalfSqrtOneMinusCSquared) {
    // thin_rod gives a line C = 1 (it aligns with the flow and stops); the area model's C < 1.
    const StapleShape rod = make_rod_shape(4.0, DragModel::area);
    ASSERT_LT(rod.anisotropy, 1.0);
    ASSERT_GT(rod.anisotropy, 0.5);
    const double want = 0.5 * std::sqrt(1 - rod.anisotropy * rod.anisotropy);
    EXPECT_NEAR(isolated_ratio(rod, want), want, 1e-4);
}

TEST(IsolatedShapeShear, LShapeTurnsAtHalfSqrtOneMinusCSquared) {
    for (DragModel drag : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape L = make_composite_shape({{0, 0, 4, 0}, {0, 0, 0, 2}}, drag);
        ASSERT_NE(L.delta, 0.0);  // an L's principal axes are not its arms
        const double want = 0.5 * std::sqrt(1 - L.anisotropy * L.anisotropy);
        EXPECT_NEAR(isolated_ratio(L, want), want, 1e-4) << to_string(drag);
    }
}

// Composites of more than three rods: an E of four rods with prongs of three lengths (no
// symmetry, so its principal axes are turned from the given frame) under both drag
// models, and a zig-zag of six rods under thin_rod.
TEST(IsolatedShapeShear, ManyRodCompositesTurnAtHalfSqrtOneMinusCSquared) {
    const std::vector<std::array<double, 4>> e = {{0, -2, 0, 2}, {0, 2, 2, 2}, {0, 0, 1, 0}, {0, -2, 1.5, -2}};
    std::vector<std::array<double, 4>> zig;
    for (int k = 0; k < 6; ++k) zig.push_back({1.5 * k, k % 2 ? 1.0 : 0.0, 1.5 * (k + 1), k % 2 ? 0.0 : 1.0});
    for (const auto& [rods, drag] :
         {std::pair{e, DragModel::thin_rod}, std::pair{e, DragModel::area}, std::pair{zig, DragModel::thin_rod}}) {
        const StapleShape s = make_composite_shape(rods, drag);
        ASSERT_EQ(s.rods, static_cast<int>(rods.size()));
        ASSERT_GT(std::abs(s.anisotropy), 0.1);  // a body that does not turn evenly
        const double want = 0.5 * std::sqrt(1 - s.anisotropy * s.anisotropy);
        EXPECT_NEAR(isolated_ratio(s, want), want, 1e-4) << rods.size() << " rods, " << to_string(drag);
    }
    EXPECT_NE(make_composite_shape(e, DragModel::thin_rod).delta, 0.0);
}

TEST(IsolatedShapeShear, DiskTurnsWithTheVorticity) {
    const StapleShape d = make_disk_shape({1.0}, {1.0}, DragModel::thin_rod);
    EXPECT_NEAR(isolated_ratio(d, 0.5), 0.5, 1e-12);
}

}  // namespace
}  // namespace staples
