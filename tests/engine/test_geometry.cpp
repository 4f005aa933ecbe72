// The staple's constants (docs/physics.md, "Geometry of one staple"): the table's digits for
// both drag models, the thin-rod moments by direct integration along the backbone and
// the area model's moments by Monte Carlo integration over the three spherocylinders.
#include "helpers.hpp"
#include "staple.hpp"

#include <gtest/gtest.h>

#include <random>

namespace staples {
namespace {

using test::pi;

// Half a unit in the last digit given in docs/physics.md's table.
constexpr double half_ulp5 = 0.5e-5, half_ulp6 = 0.5e-6;

TEST(Geometry, AreaAndBox) {
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape s = StapleShape::make(4.0, m);
        EXPECT_NEAR(s.rod_area, 4.0 + pi / 4, 1e-14);
        EXPECT_NEAR(s.area, 3 * (4.0 + pi / 4), 1e-13);
        EXPECT_NEAR(s.area, 14.3562, 0.5e-4);
        EXPECT_NEAR(s.min_box, 8.21110, half_ulp5);
        EXPECT_NEAR(s.min_box, std::sqrt(36.0 + 16.0) + 1.0, 1e-14);
        EXPECT_NEAR(s.packing_fraction(10, 20.0), 10 * s.area / 400.0, 1e-15);
        EXPECT_NEAR(s.box_side(10, 0.25), std::sqrt(10 * s.area / 0.25), 1e-12);
    }
}

TEST(Geometry, ThinRodTable) {
    const StapleShape s = StapleShape::make(4.0, DragModel::thin_rod);
    EXPECT_NEAR(s.offset, 8.0 / 7.0, 1e-14);
    EXPECT_NEAR(s.moment, 8.17007, half_ulp5);
    EXPECT_NEAR(s.anisotropy, 0.573689, half_ulp6);
    EXPECT_NEAR(s.isolated_rotation_ratio(), 0.409537, half_ulp6);
    EXPECT_NEAR(s.isolated_rotation_ratio(), 0.5 * std::sqrt(1 - s.anisotropy * s.anisotropy), 1e-15);
    EXPECT_NEAR(pi / s.isolated_rotation_ratio(), 7.671, 0.5e-3);  // strain per half turn
    // The paper's formulas, written out for w = 6, l = 4.
    const double w = 6, l = 4, c = l * l / (w + 2 * l);
    EXPECT_NEAR(s.moment, (w * w * w / 12 + w * w * l / 2 + 2 * l * l * l / 3 - c * l * l) / (w + 2 * l), 1e-13);
}

TEST(Geometry, AreaTable) {
    const StapleShape s = StapleShape::make(4.0, DragModel::area);
    EXPECT_NEAR(s.offset, 4.0 / 3.0, 1e-14);
    EXPECT_NEAR(s.moment, 8.88937, half_ulp5);
    EXPECT_NEAR(s.anisotropy, 0.505948, half_ulp6);
    EXPECT_NEAR(s.isolated_rotation_ratio(), 0.431282, half_ulp6);
}

TEST(Geometry, BodyFrameFollowsModelTable) {
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape s = StapleShape::make(4.0, m);
        const double c = s.offset;
        EXPECT_NEAR((s.body_from[0] - Eigen::Vector2d(-2, c)).norm(), 0, 1e-15);
        EXPECT_NEAR((s.body_to[0] - Eigen::Vector2d(2, c)).norm(), 0, 1e-15);
        EXPECT_NEAR((s.body_from[1] - Eigen::Vector2d(-3, c)).norm(), 0, 1e-15);
        EXPECT_NEAR((s.body_to[1] - Eigen::Vector2d(-3, c - 4)).norm(), 0, 1e-15);
        EXPECT_NEAR((s.body_from[2] - Eigen::Vector2d(3, c)).norm(), 0, 1e-15);
        EXPECT_NEAR((s.body_to[2] - Eigen::Vector2d(3, c - 4)).norm(), 0, 1e-15);
        // f(theta) = (1 - C cos 2 theta) / 2
        for (double th : {0.0, 0.3, 1.2, 2.5, -4.0})
            EXPECT_NEAR(s.rotation_factor(th), 0.5 * (1 - s.anisotropy * std::cos(2 * th)), 1e-15);
    }
}

TEST(Geometry, ThinRodMomentsByIntegrationAlongBackbone) {
    // Backbone: spine y = 0 from x = -3 to 3 (w = 6), barbs x = +-3 from y = 0 to -4.
    // Midpoint rule with many points on each rod, drag per unit length 1.
    for (double A : {4.0, 2.5, 7.0}) {
        const double w = A + 2, l = A;
        const int n = 200000;
        double W = 0, Sy = 0;
        for (int k = 0; k < n; ++k) {
            const double t = (k + 0.5) / n;
            Sy += 2 * (-l * t) * (l / n);
            W += w / n + 2 * l / n;
        }
        const double cy = Sy / W;  // centroid height relative to the spine
        double Mxx = 0, Myy = 0;
        for (int k = 0; k < n; ++k) {
            const double t = (k + 0.5) / n;
            const double xs = -w / 2 + w * t, ys = -cy;
            Mxx += xs * xs * (w / n);
            Myy += ys * ys * (w / n);
            const double yb = -l * t - cy;
            Mxx += 2 * (w / 2) * (w / 2) * (l / n);
            Myy += 2 * yb * yb * (l / n);
        }
        const StapleShape s = StapleShape::make(A, DragModel::thin_rod);
        SCOPED_TRACE(A);
        EXPECT_NEAR(s.offset, -cy, 1e-9);
        EXPECT_NEAR(s.moment, (Mxx + Myy) / W, 1e-6 * s.moment);
        EXPECT_NEAR(s.anisotropy, (Mxx - Myy) / (Mxx + Myy), 1e-6);
    }
}

// Distance from x to the segment s0-s1.
double to_segment(const Eigen::Vector2d& x, const Eigen::Vector2d& s0, const Eigen::Vector2d& s1) {
    const Eigen::Vector2d v = s1 - s0;
    const double t = std::clamp((x - s0).dot(v) / v.squaredNorm(), 0.0, 1.0);
    return (x - s0 - t * v).norm();
}

TEST(Geometry, AreaModelMomentsByMonteCarlo) {
    // Jittered (stratified) Monte Carlo over a box around the staple, body frame about
    // r_i: spine axis at y = +c, barbs from y = c to c - A at x = -+h (docs/physics.md).
    const double A = 4.0, h = 3.0, R = 0.5;
    const StapleShape s = StapleShape::make(A, DragModel::area);
    const double c = s.offset;
    const Eigen::Vector2d ax[3][2] = {{{-A / 2, c}, {A / 2, c}}, {{-h, c}, {-h, c - A}}, {{h, c}, {h, c - A}}};
    const double x0 = -h - R, x1 = h + R, y0 = c - A - R, y1 = c + R;
    const int nx = 1400, ny = 1000;
    const double dx = (x1 - x0) / nx, dy = (y1 - y0) / ny;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    double area = 0, mx = 0, my = 0, Mxx = 0, Myy = 0, Mxy = 0;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j) {
            const Eigen::Vector2d p(x0 + (i + u(rng)) * dx, y0 + (j + u(rng)) * dy);
            bool inside = false;
            for (const auto& a : ax) inside = inside || to_segment(p, a[0], a[1]) < R;
            if (!inside) continue;
            const double w = dx * dy;
            area += w;
            mx += w * p.x();
            my += w * p.y();
            Mxx += w * p.x() * p.x();
            Myy += w * p.y() * p.y();
            Mxy += w * p.x() * p.y();
        }
    EXPECT_NEAR(area, s.area, 2e-4 * s.area);
    // The centroid is at r_i.
    EXPECT_NEAR(mx / area, 0.0, 1e-3);
    EXPECT_NEAR(my / area, 0.0, 1e-3);
    EXPECT_NEAR(Mxy, 0.0, 1e-3 * (Mxx + Myy));
    const double tr = Mxx + Myy;
    EXPECT_NEAR(s.moment, tr / s.area, 1e-3 * s.moment);
    EXPECT_NEAR(s.anisotropy, (Mxx - Myy) / tr, 1e-3);
    for (double th : {0.0, 0.4, 1.1, 2.0})
        EXPECT_NEAR(s.rotation_factor(th), (Mxx * std::sin(th) * std::sin(th) + Myy * std::cos(th) * std::cos(th)) / tr,
                    1e-3);
}

}  // namespace
}  // namespace staples
