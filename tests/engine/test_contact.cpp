// Closest points of two rod axes and the rod-rod contact (docs/physics.md, "Contacts"),
// against brute-force minimisation over both segments and hand-worked cases.
#include "contact.hpp"
#include "helpers.hpp"

#include <gtest/gtest.h>

#include <random>

namespace staples {
namespace {

using V = Eigen::Vector2d;

struct Brute {
    double d;
    V p, q;
};

// min over s, t in [0, 1] of |a(s) - b(t)|: a fine grid, then repeated local refinement
// around the best point (the distance is convex in (s, t), so this finds the minimum).
Brute brute_closest(const V& a0, const V& a1, const V& b0, const V& b1) {
    auto at = [](const V& x0, const V& x1, double s) { return V(x0 + s * (x1 - x0)); };
    double bs = 0, bt = 0, bd = INFINITY;
    const int G = 200;
    for (int i = 0; i <= G; ++i)
        for (int j = 0; j <= G; ++j) {
            const double s = double(i) / G, t = double(j) / G;
            const double d = (at(a0, a1, s) - at(b0, b1, t)).norm();
            if (d < bd) {
                bd = d;
                bs = s;
                bt = t;
            }
        }
    double w = 2.0 / G;
    for (int it = 0; it < 60; ++it) {
        const double cs = bs, ct = bt;
        for (int i = -10; i <= 10; ++i)
            for (int j = -10; j <= 10; ++j) {
                const double s = std::clamp(cs + w * i / 10, 0.0, 1.0), t = std::clamp(ct + w * j / 10, 0.0, 1.0);
                const double d = (at(a0, a1, s) - at(b0, b1, t)).norm();
                if (d < bd) {
                    bd = d;
                    bs = s;
                    bt = t;
                }
            }
        w *= 0.5;
    }
    return {bd, at(a0, a1, bs), at(b0, b1, bt)};
}

// Distance from x to the segment s0-s1 and whether x lies on it.
double point_segment(const V& x, const V& s0, const V& s1) {
    const V v = s1 - s0;
    const double vv = v.squaredNorm();
    const double t = vv > 0 ? std::clamp((x - s0).dot(v) / vv, 0.0, 1.0) : 0.0;
    return (x - (s0 + t * v)).norm();
}

void expect_finite(const ClosestPoints& cp) {
    EXPECT_TRUE(std::isfinite(cp.distance));
    EXPECT_TRUE(cp.p.allFinite());
    EXPECT_TRUE(cp.q.allFinite());
}

void expect_near(const V& got, const V& want, double tol, const char* what) {
    EXPECT_NEAR(got.x(), want.x(), tol) << what;
    EXPECT_NEAR(got.y(), want.y(), tol) << what;
}

// Checks closest_points and segment_distance against the brute force; when the
// minimiser is unique (`unique`), also p and q.
void check_against_brute(const V& a0, const V& a1, const V& b0, const V& b1, bool unique) {
    SCOPED_TRACE(::testing::Message() << "a " << a0.transpose() << " -> " << a1.transpose() << ", b " << b0.transpose()
                                      << " -> " << b1.transpose());
    const Brute br = brute_closest(a0, a1, b0, b1);
    const ClosestPoints cp = closest_points(a0, a1, b0, b1);
    expect_finite(cp);
    EXPECT_NEAR(cp.distance, br.d, 1e-9);
    EXPECT_NEAR(segment_distance(a0, a1, b0, b1), br.d, 1e-9);
    // p on a, q on b, d = |p - q| in every case.
    EXPECT_LT(point_segment(cp.p, a0, a1), 1e-12);
    EXPECT_LT(point_segment(cp.q, b0, b1), 1e-12);
    if (cp.kind != ClosestKind::crossing) EXPECT_NEAR((cp.p - cp.q).norm(), cp.distance, 1e-12);
    if (unique) {
        expect_near(cp.p, br.p, 1e-6, "p");
        expect_near(cp.q, br.q, 1e-6, "q");
    }
}

V rot(const V& v, double a) {
    return V(std::cos(a) * v.x() - std::sin(a) * v.y(), std::sin(a) * v.x() + std::cos(a) * v.y());
}

TEST(ClosestPoints, GenericRandomPairsMatchBruteForce) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-3.0, 3.0), len(0.2, 5.0), ang(0, 2 * test::pi);
    int checked = 0;
    while (checked < 300) {
        // Unequal lengths, random directions.
        const V a0(u(rng), u(rng)), b0(u(rng), u(rng));
        const V a1 = a0 + len(rng) * rot(V(1, 0), ang(rng));
        const V b1 = b0 + len(rng) * rot(V(1, 0), ang(rng));
        const ClosestPoints cp = closest_points(a0, a1, b0, b1);
        if (cp.kind == ClosestKind::crossing) continue;  // checked below
        const V ua = (a1 - a0).normalized(), ub = (b1 - b0).normalized();
        const double sine = std::abs(ua.x() * ub.y() - ua.y() * ub.x());
        if (sine < 0.05 || cp.distance < 1e-3) continue;  // keep the minimiser well conditioned
        EXPECT_EQ(cp.kind, ClosestKind::endpoint);
        check_against_brute(a0, a1, b0, b1, true);
        ++checked;
    }
}

TEST(ClosestPoints, PerpendicularAndUnequalLengths) {
    // T shape: b stands 0.5 above the middle of a.
    const ClosestPoints cp = closest_points(V(0, 0), V(4, 0), V(2, 0.5), V(2, 3));
    EXPECT_NEAR(cp.distance, 0.5, 1e-15);
    expect_near(cp.p, V(2, 0), 1e-15, "p");
    expect_near(cp.q, V(2, 0.5), 1e-15, "q");
    check_against_brute(V(0, 0), V(4, 0), V(2, 0.5), V(2, 3), true);
    // Perpendicular, past the end of a: nearest point is a's end (4, 0) to b's foot.
    check_against_brute(V(0, 0), V(4, 0), V(5, -1), V(5, 2), true);
    EXPECT_NEAR(closest_points(V(0, 0), V(4, 0), V(5, -1), V(5, 2)).distance, 1.0, 1e-15);
    // A short rod near a long one.
    check_against_brute(V(-4, 0), V(4, 0), V(0.3, 0.4), V(0.6, 1.2), true);
}

TEST(ClosestPoints, ParallelOverlappingUsesMidpointRule) {
    struct Case {
        V a0, a1, b0, b1, p, q;
    };
    const Case cases[] = {
        // b's projection covers [1, 4] of a; a's projection covers [1, 4] of b.
        {V(0, 0), V(4, 0), V(1, 0.7), V(6, 0.7), V(2.5, 0), V(2.5, 0.7)},
        // the same with b reversed (antiparallel)
        {V(0, 0), V(4, 0), V(6, 0.7), V(1, 0.7), V(2.5, 0), V(2.5, 0.7)},
        // unequal lengths, b sticking out on the left
        {V(0, 0), V(4, 0), V(-1, -0.5), V(1.5, -0.5), V(0.75, 0), V(0.75, -0.5)},
        // b inside a's projection
        {V(0, 0), V(4, 0), V(1, 0.3), V(2, 0.3), V(1.5, 0), V(1.5, 0.3)},
        // a inside b's projection
        {V(1, 0.3), V(2, 0.3), V(0, 0), V(4, 0), V(1.5, 0.3), V(1.5, 0)},
    };
    for (const Case& c : cases) {
        for (double angle : {0.0, 0.7, 2.9}) {
            const V shift(0.3, -1.1);
            const V a0 = rot(c.a0, angle) + shift, a1 = rot(c.a1, angle) + shift;
            const V b0 = rot(c.b0, angle) + shift, b1 = rot(c.b1, angle) + shift;
            const ClosestPoints cp = closest_points(a0, a1, b0, b1);
            SCOPED_TRACE(::testing::Message() << "angle " << angle << " a0 " << c.a0.transpose());
            EXPECT_EQ(cp.kind, ClosestKind::parallel);
            expect_near(cp.p, rot(c.p, angle) + shift, 1e-12, "p (midpoint rule)");
            expect_near(cp.q, rot(c.q, angle) + shift, 1e-12, "q (midpoint rule)");
            EXPECT_NEAR(cp.distance, (c.p - c.q).norm(), 1e-12);
            check_against_brute(a0, a1, b0, b1, false);
            // Symmetric in a and b.
            const ClosestPoints sw = closest_points(b0, b1, a0, a1);
            expect_near(sw.p, cp.q, 1e-12, "swapped p");
            expect_near(sw.q, cp.p, 1e-12, "swapped q");
        }
    }
}

TEST(ClosestPoints, ParallelDisjointProjectionsUseNearestEndpoints) {
    const ClosestPoints cp = closest_points(V(0, 0), V(4, 0), V(5, 0.5), V(7, 0.5));
    EXPECT_NEAR(cp.distance, std::sqrt(1.25), 1e-15);
    expect_near(cp.p, V(4, 0), 1e-15, "p");
    expect_near(cp.q, V(5, 0.5), 1e-15, "q");
    check_against_brute(V(0, 0), V(4, 0), V(5, 0.5), V(7, 0.5), true);
    check_against_brute(V(0, 0), V(4, 0), V(-3, -0.5), V(-1, -0.5), true);
}

TEST(ClosestPoints, CollinearOverlappingIsCrossing) {
    const ClosestPoints cp = closest_points(V(0, 0), V(4, 0), V(3, 0), V(6, 0));
    EXPECT_EQ(cp.kind, ClosestKind::crossing);
    EXPECT_EQ(cp.distance, 0.0);
    expect_near(cp.crossing_point, V(3.5, 0), 1e-15, "middle of the overlap");
    check_against_brute(V(0, 0), V(4, 0), V(3, 0), V(6, 0), false);
}

TEST(ClosestPoints, CollinearDisjoint) {
    const ClosestPoints cp = closest_points(V(0, 0), V(4, 0), V(5, 0), V(7, 0));
    EXPECT_NE(cp.kind, ClosestKind::crossing);
    EXPECT_NEAR(cp.distance, 1.0, 1e-15);
    expect_near(cp.p, V(4, 0), 1e-15, "p");
    expect_near(cp.q, V(5, 0), 1e-15, "q");
    check_against_brute(V(0, 0), V(4, 0), V(5, 0), V(7, 0), true);
    check_against_brute(V(1, 1), V(3, 3), V(4, 4), V(5, 5), true);
}

TEST(ClosestPoints, ZeroLengthSegments) {
    // One point.
    ClosestPoints cp = closest_points(V(1, 1), V(1, 1), V(0, 0), V(4, 0));
    EXPECT_NEAR(cp.distance, 1.0, 1e-15);
    expect_near(cp.q, V(1, 0), 1e-15, "q");
    check_against_brute(V(1, 1), V(1, 1), V(0, 0), V(4, 0), true);
    cp = closest_points(V(0, 0), V(4, 0), V(5, 1), V(5, 1));
    EXPECT_NEAR(cp.distance, std::sqrt(2.0), 1e-15);
    expect_near(cp.p, V(4, 0), 1e-15, "p");
    // Both points.
    cp = closest_points(V(0, 0), V(0, 0), V(0.3, 0.4), V(0.3, 0.4));
    EXPECT_NEAR(cp.distance, 0.5, 1e-15);
    EXPECT_NEAR(segment_distance(V(0, 0), V(0, 0), V(0.3, 0.4), V(0.3, 0.4)), 0.5, 1e-15);
    check_against_brute(V(2, -1), V(2, -1), V(-1, 3), V(3, 2), true);
}

TEST(ClosestPoints, CrossingAxes) {
    const ClosestPoints cp = closest_points(V(-1, 0), V(1, 0), V(0.3, -1), V(0.3, 2));
    EXPECT_EQ(cp.kind, ClosestKind::crossing);
    EXPECT_EQ(cp.distance, 0.0);
    expect_near(cp.crossing_point, V(0.3, 0), 1e-15, "intersection");
    EXPECT_EQ(segment_distance(V(-1, 0), V(1, 0), V(0.3, -1), V(0.3, 2)), 0.0);
    check_against_brute(V(-1, 0), V(1, 0), V(0.3, -1), V(0.3, 2), true);
}

TEST(RodContact, HandWorkedOverlap) {
    // T shape at d = 0.5: U = (1 - 0.5)^2 / 2, |F| = 0.5 pushing a down, away from b.
    RodContact c;
    ASSERT_TRUE(rod_contact(V(0, 0), V(4, 0), V(2, 0.5), V(2, 3), 1.0, c));
    EXPECT_NEAR(c.energy, 0.125, 1e-15);
    EXPECT_NEAR(c.overlap, 0.5, 1e-15);
    expect_near(c.force_on_a, V(0, -0.5), 1e-15, "F");
    expect_near(c.point, V(2, 0.25), 1e-15, "c_ab");
    EXPECT_FALSE(c.crossing);
    // Just out of reach: no contact.
    EXPECT_FALSE(rod_contact(V(0, 0), V(4, 0), V(2, 1.0000001), V(2, 3), 1.0, c));
    EXPECT_FALSE(rod_contact(V(0, 0), V(4, 0), V(2, 1.0), V(2, 3), 1.0, c));
    // Parallel overlap d = 0.7 uses the midpoints.
    ASSERT_TRUE(rod_contact(V(0, 0), V(4, 0), V(1, 0.7), V(6, 0.7), 1.0, c));
    EXPECT_NEAR(c.energy, 0.5 * 0.3 * 0.3, 1e-15);
    expect_near(c.force_on_a, V(0, -0.3), 1e-15, "F parallel");
    expect_near(c.point, V(2.5, 0.35), 1e-15, "c_ab parallel");
}

TEST(RodContact, CrossingRule) {
    RodContact c;
    // b's centre (0.3, 0.5) is above a's axis: a is pushed down, |F| = 1/D.
    ASSERT_TRUE(rod_contact(V(-1, 0), V(1, 0), V(0.3, -1), V(0.3, 2), 1.0, c));
    EXPECT_TRUE(c.crossing);
    EXPECT_NEAR(c.energy, 0.5, 1e-15);
    expect_near(c.point, V(0.3, 0), 1e-15, "intersection");
    expect_near(c.force_on_a, V(0, -1), 1e-15, "F");
    // The same at D = 2: |F| = 1/D = 0.5.
    ASSERT_TRUE(rod_contact(V(-1, 0), V(1, 0), V(0.3, -1), V(0.3, 2), 2.0, c));
    EXPECT_NEAR(c.force_on_a.norm(), 0.5, 1e-15);
    // A tilted a: the direction is (a's centre - b's centre) with its component along
    // a removed.
    {
        const V a0(-2, -1), a1(2, 1), b0(1, -2), b1(0, 3);
        ASSERT_TRUE(rod_contact(a0, a1, b0, b1, 1.0, c));
        EXPECT_TRUE(c.crossing);
        const V ea = (a1 - a0).normalized();
        V want = 0.5 * (a0 + a1) - 0.5 * (b0 + b1);
        want = (want - want.dot(ea) * ea).normalized();
        expect_near(c.force_on_a, want, 1e-14, "tilted F");
        // intersection of y = x/2 with b's line x = 1 - (y + 2)/5: x = 0.6 / 1.1
        const double x = 0.6 / 1.1;
        expect_near(c.point, V(x, x / 2), 1e-14, "tilted intersection");
    }
    // b's centre on a's line: the projection vanishes, so z x a-hat = (0, 1).
    ASSERT_TRUE(rod_contact(V(-1, 0), V(1, 0), V(0.3, -1), V(0.3, 1), 1.0, c));
    expect_near(c.force_on_a, V(0, 1), 1e-15, "z x a-hat");
    // Collinear overlap: the middle of the overlap, z x a-hat.
    ASSERT_TRUE(rod_contact(V(0, 0), V(4, 0), V(3, 0), V(6, 0), 1.0, c));
    EXPECT_TRUE(c.crossing);
    expect_near(c.point, V(3.5, 0), 1e-15, "collinear point");
    expect_near(c.force_on_a, V(0, 1), 1e-15, "collinear F");
    // Nearly touching without intersecting (d < 1e-12): midpoint of p and q.
    ASSERT_TRUE(rod_contact(V(0, 0), V(4, 0), V(4 + 1e-13, -1), V(4 + 1e-13, 1), 1.0, c));
    EXPECT_TRUE(c.crossing);
    EXPECT_NEAR(c.force_on_a.norm(), 1.0, 1e-15);
    expect_near(c.point, V(4, 0), 1e-12, "near crossing point");
}

TEST(RodContact, NeverNaN) {
    std::mt19937_64 rng(5);
    std::uniform_int_distribution<int> pick(0, 4);
    std::uniform_real_distribution<double> u(-1, 1);
    const V pts[] = {V(0, 0), V(1, 0), V(0, 1), V(1, 1), V(0.5, 0.5)};
    long checked = 0;
    for (int it = 0; it < 20000; ++it) {
        // Endpoints drawn from a few lattice points (zero lengths, identical and
        // collinear segments, shared endpoints), some nudged by tiny amounts.
        V e[4];
        for (auto& x : e) {
            x = pts[pick(rng)];
            if (pick(rng) == 0) x += 1e-13 * V(u(rng), u(rng));
        }
        RodContact c;
        const ClosestPoints cp = closest_points(e[0], e[1], e[2], e[3]);
        expect_finite(cp);
        if (rod_contact(e[0], e[1], e[2], e[3], 1.0, c)) {
            ASSERT_TRUE(c.force_on_a.allFinite()) << it;
            ASSERT_TRUE(c.point.allFinite()) << it;
            ASSERT_TRUE(std::isfinite(c.energy)) << it;
            ASSERT_LE(c.energy, 0.5 + 1e-15);
            ++checked;
        }
    }
    EXPECT_GT(checked, 1000);
}

}  // namespace
}  // namespace staples
