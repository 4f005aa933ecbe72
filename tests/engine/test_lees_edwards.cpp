// Lees-Edwards images (docs/physics.md): moving a staple by one box along y with the strain
// offset gamma L along x, or by one box along x, and evaluating at strain g + 1 instead
// of g, change no energy, force or torque.
#include "forces.hpp"
#include "helpers.hpp"
#include "wrap_lanes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

namespace staples {
namespace {

struct Eval {
    double energy;
    Forces f;
};

Eval eval(const State& s) {
    ForceField ff(s.shape, 0.5);
    const ContactReport rep = ff.report(s.position, s.theta, s.box());
    Forces fast;
    ForceField ff2(s.shape, 0.5);
    ff2.evaluate(s.position, s.theta, s.box(), fast);
    for (int i = 0; i < s.size(); ++i) {
        EXPECT_NEAR((fast.force[i] - rep.forces.force[i]).norm(), 0.0,
                    1e-12 * std::max(1.0, rep.forces.force[i].norm()));
        EXPECT_NEAR(fast.torque[i], rep.forces.torque[i], 1e-12 * std::max(1.0, std::abs(rep.forces.torque[i])));
    }
    return {rep.energy, rep.forces};
}

void expect_same(const Eval& a, const Eval& b, double tol = 1e-12) {
    EXPECT_NEAR(a.energy, b.energy, tol * std::max(1.0, a.energy));
    ASSERT_EQ(a.f.force.size(), b.f.force.size());
    for (std::size_t i = 0; i < a.f.force.size(); ++i) {
        EXPECT_NEAR((a.f.force[i] - b.f.force[i]).norm(), 0.0, tol * std::max(1.0, a.f.force[i].norm())) << i;
        EXPECT_NEAR(a.f.torque[i], b.f.torque[i], tol * std::max(1.0, std::abs(a.f.torque[i]))) << i;
    }
}

class LeesEdwards : public ::testing::TestWithParam<double> {};

TEST_P(LeesEdwards, ShiftingByOneBoxChangesNothing) {
    const double g = GetParam();
    std::mt19937_64 rng(41);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (double L : {9.0, 14.0, 30.0}) {
        const int N = L < 10 ? 3 : L < 20 ? 8 : 40;
        // Overlapping staples, but no contact so near-crossing that the rounding of a
        // coordinate moved by L changes its exact force by 1e-12 (helpers.hpp).
        const State s = test::conditioned_random_state(shape, N, L, L, rng, g);
        const Eval base = eval(s);
        ASSERT_GT(base.energy, 0.0);
        // The energy is what an independent sum over all images gives.
        EXPECT_NEAR(base.energy, test::brute_force(s).energy, 1e-12 * std::max(1.0, base.energy));
        for (int i = 0; i < N; i += std::max(1, N / 5)) {
            for (int dir : {+1, -1}) {
                State up = s;  // one box along y, with the x offset gamma L
                up.position[i] += dir * Eigen::Vector2d(g * L, L);
                expect_same(base, eval(up));
                State side = s;  // one box along x
                side.position[i].x() += dir * L;
                expect_same(base, eval(side));
            }
        }
        // All staples up by one box at once, and rewrapped.
        State all = s;
        for (auto& r : all.position) r += Eigen::Vector2d(g * L, L);
        expect_same(base, eval(all));
        all.wrap_positions();
        expect_same(base, eval(all));
        for (const auto& r : all.position) {
            EXPECT_GE(r.x(), -0.5 * L);
            EXPECT_LT(r.x(), 0.5 * L);
            EXPECT_GE(r.y(), -0.5 * L);
            EXPECT_LT(r.y(), 0.5 * L);
        }
        // Strain g + 1 and g - 1 are the same boundary.
        for (double dg : {1.0, -1.0, 3.0}) {
            State t = s;
            t.strain = g + dg;
            expect_same(base, eval(t));
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Strains, LeesEdwards, ::testing::Values(0.0, 0.37, 3.37, -0.37, -2.5, 0.999),
                         [](const ::testing::TestParamInfo<double>& info) {
                             std::string name = "strain_" + std::to_string(info.param);
                             for (char& ch : name)
                                 if (ch == '.')
                                     ch = 'p';
                                 else if (ch == '-')
                                     ch = 'm';
                             return name;
                         });

TEST(Box, WrapByHand) {
    // L = 10, strain 0.3: the image one box up is shifted by 3 along x.
    const Box b{10.0, 0.3};
    Eigen::Vector2d r = b.wrap(Eigen::Vector2d(1.0, 7.0));
    EXPECT_NEAR(r.x(), -2.0, 1e-14);
    EXPECT_NEAR(r.y(), -3.0, 1e-14);
    // Negative strain: shift (gamma mod 1) L = 0.7 L = 7.
    const Box n{10.0, -0.3};
    r = n.wrap(Eigen::Vector2d(1.0, 7.0));
    EXPECT_NEAR(r.x(), 4.0, 1e-14);
    EXPECT_NEAR(r.y(), -3.0, 1e-14);
    EXPECT_NEAR(n.shift(), 7.0, 1e-14);
    // Down two boxes.
    r = b.wrap(Eigen::Vector2d(0.5, -16.0));
    EXPECT_NEAR(r.y(), 4.0, 1e-14);
    EXPECT_NEAR(r.x(), 0.5 + 6.0 - 10.0, 1e-14);
}

// The integrator commits a vector of staples at a time through wrap_lanes and
// store_pairs: each lane must be Box::wrap's result bit for bit, at the edges where
// rounding decides, for either value type.
TEST(Box, WrapLanesIsBoxWrapBitForBit) {
    auto bits = [](double v) {
        std::uint64_t b;
        std::memcpy(&b, &v, sizeof b);
        return b;
    };
    std::mt19937_64 rng(7);
    for (const Box box : {Box{10.0, 0.0}, Box{10.0, 0.3}, Box{161.3, -0.3}, Box{37.1, 0.9999999999}}) {
        const double L = box.L, h = 0.5 * L;
        std::vector<double> xs, ys;
        // Edges and their neighbours, one and several boxes away, and random values.
        for (double e : {-h, h, -L, L, 1.5 * L, -1.5 * L, 3 * L, 0.0, -0.0})
            for (double v : {e, std::nextafter(e, -1e300), std::nextafter(e, 1e300)}) {
                xs.push_back(v);
                ys.push_back(v);
                xs.push_back(v);
                ys.push_back(0.25 * L);
                xs.push_back(0.1 * L);
                ys.push_back(v);
            }
        std::uniform_real_distribution<double> any(-3 * L, 3 * L);
        for (int k = 0; k < 1000; ++k) {
            xs.push_back(any(rng));
            ys.push_back(any(rng));
        }
        while (xs.size() % 8 != 0) {
            xs.push_back(0.0);
            ys.push_back(0.0);
        }
        for (std::size_t k = 0; k < xs.size(); ++k) {
            const Eigen::Vector2d want = box.wrap(Eigen::Vector2d(xs[k], ys[k]));
            double x = xs[k], y = ys[k];
            wrap_lanes(x, y, L, box.shift());
            EXPECT_EQ(bits(x), bits(want.x())) << xs[k] << " " << ys[k] << " L " << L;
            EXPECT_EQ(bits(y), bits(want.y())) << xs[k] << " " << ys[k] << " L " << L;
        }
#if STAPLES_HAVE_XSIMD
        // Through the vectors, stored as points.
        using simd::vdouble;
        constexpr std::size_t w = simd::width;
        const std::size_t n = xs.size() - xs.size() % w;
        std::vector<Eigen::Vector2d> out(n);
        for (std::size_t k = 0; k < n; k += w) {
            vdouble x = vdouble::load_unaligned(xs.data() + k), y = vdouble::load_unaligned(ys.data() + k);
            wrap_lanes(x, y, L, box.shift());
            simd::store_pairs(out.data()->data() + 2 * k, x, y);
        }
        for (std::size_t k = 0; k < n; ++k) {
            const Eigen::Vector2d want = box.wrap(Eigen::Vector2d(xs[k], ys[k]));
            EXPECT_EQ(bits(out[k].x()), bits(want.x())) << xs[k] << " " << ys[k] << " L " << L;
            EXPECT_EQ(bits(out[k].y()), bits(want.y())) << xs[k] << " " << ys[k] << " L " << L;
        }
#endif
    }
}

TEST(Box, RoundNearestMatchesStdRoundOffTies) {
    // The two-addition rounding agrees with std::round everywhere but at exact halves,
    // where it rounds to even; beyond 2^51 it falls back to std::round.
    for (double x : {0.0, 0.2, -0.2, 0.49999999999999994, -0.49999999999999994, 0.5000000000000001, 1.7, -1.7, 2.4999,
                     -3.6, 123456.789, -98765.4321, 4.0e15, -4.0e15, 1e300})
        EXPECT_EQ(round_nearest(x), std::round(x)) << x;
    EXPECT_EQ(round_nearest(0.5), 0.0);
    EXPECT_EQ(round_nearest(1.5), 2.0);
    EXPECT_EQ(round_nearest(2.5), 2.0);
    EXPECT_EQ(round_nearest(-2.5), -2.0);
}

TEST(Box, NearestImageIsTheNearestOfAllImages) {
    // Against a brute-force search over the 7 x 7 nearest images, at several strains.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.6, 1.6);
    for (double strain : {0.0, 0.25, 0.5, 0.93, -0.61, 1e4 + 0.3}) {
        const Box b{11.0, strain};
        for (int k = 0; k < 2000; ++k) {
            const Eigen::Vector2d d(u(rng) * b.L, u(rng) * b.L);
            const Eigen::Vector2d n = b.nearest_image(d);
            double best = INFINITY;
            for (int ny = -3; ny <= 3; ++ny)
                for (int nx = -3; nx <= 3; ++nx) {
                    const Eigen::Vector2d off(ny * b.shift() + nx * b.L, ny * b.L);
                    best = std::min(best, (d + off).norm());
                }
            // Nearest along y first, then x: within a rounding of the true nearest
            // whenever that is nearer than L/2 in both directions.
            if (best < 0.45 * b.L) EXPECT_NEAR(n.norm(), best, 1e-9 * b.L) << strain << " " << d.transpose();
            EXPECT_LE(std::abs(n.y()), 0.5 * b.L + 1e-12);
            EXPECT_LE(std::abs(n.x()), 0.5 * b.L + 1e-12);
        }
    }
}

}  // namespace
}  // namespace staples
