// Unit tests of the observables' building blocks against known answers.
#include "forces.hpp"
#include "observables_angles.hpp"
#include "observables_blocks.hpp"
#include "observables_correlations.hpp"
#include "observables_fabric.hpp"
#include "observables_rotation.hpp"
#include "observables_stress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace staples;
constexpr double pi = std::numbers::pi;

// ---- block averaging -------------------------------------------------------------

// AR(1) x_t = rho x_{t-1} + sqrt(1 - rho^2) e_t has unit variance and integrated
// autocorrelation (1 + rho)/(1 - rho), so var(mean of n) = (1 + rho) / ((1 - rho) n).
TEST(Blocks, Ar1ErrorMatchesKnownVariance) {
    const double rho = 0.9;
    const long n = 1L << 20;
    std::mt19937_64 rng(12345);
    std::normal_distribution<double> normal;
    std::vector<double> x(n);
    double v = normal(rng);
    for (long t = 0; t < n; ++t) {
        v = rho * v + std::sqrt(1 - rho * rho) * normal(rng);
        x[t] = v;
    }
    const double exact = std::sqrt((1 + rho) / (1 - rho) / static_cast<double>(n));
    const BlockEstimate e = block_average(x, 4096);  // 256 blocks of ~200 correlation times
    EXPECT_EQ(e.blocks, 256);
    EXPECT_NEAR(e.error / exact, 1.0, 0.15);
    EXPECT_LT(std::abs(e.mean), 4 * exact);
    // Without blocking the error is too small by sqrt(19).
    const BlockEstimate naive = block_average(x, 1);
    EXPECT_NEAR(exact / naive.error, std::sqrt((1 + rho) / (1 - rho)), 0.5);
}

TEST(Blocks, RatioAndNonFinite) {
    std::vector<double> a = {1, 2, NAN, 3, 4}, b = {2, 4, 1, 6, 8};
    const BlockEstimate r = block_ratio(a, b, 1);
    EXPECT_DOUBLE_EQ(r.mean, 0.5);
    EXPECT_NEAR(r.error, 0.0, 1e-15);
    EXPECT_EQ(r.samples, 4);
    const BlockEstimate m = block_average(a, 2);
    EXPECT_DOUBLE_EQ(m.mean, 2.5);
    EXPECT_EQ(m.blocks, 2);
    EXPECT_NEAR(m.error, 1.0, 1e-12);  // block means 1.5, 3.5: sd sqrt(2), / sqrt(2)
}

// ---- orientations ------------------------------------------------------------------

TEST(Angles, PaperFigure8IdealisedOrder) {
    const int n = 400;
    std::vector<double> vectorial(n, 0.0), nematic, tetratic;
    for (int i = 0; i < n; ++i) {
        nematic.push_back(i % 2 ? pi : 0.0);
        tetratic.push_back((i % 4) * pi / 2 + 2 * pi * (i % 3));  // unwrapped angles are fine
    }
    auto S = [](const std::vector<double>& t, int m) { return order_parameter(t, m); };
    EXPECT_NEAR(S(vectorial, 1).S, 1.0, 1e-12);
    EXPECT_NEAR(S(vectorial, 1).angle, 0.0, 1e-12);
    EXPECT_NEAR(S(nematic, 1).S, 0.0, 1e-12);
    EXPECT_NEAR(S(nematic, 2).S, 1.0, 1e-12);
    EXPECT_NEAR(S(nematic, 2).angle, 0.0, 1e-12);
    EXPECT_NEAR(S(tetratic, 1).S, 0.0, 1e-12);
    EXPECT_NEAR(S(tetratic, 2).S, 0.0, 1e-12);
    EXPECT_NEAR(S(tetratic, 4).S, 1.0, 1e-12);
    EXPECT_NEAR(S(tetratic, 4).angle, 0.0, 1e-12);
}

// Angles drawn (as exact quantiles) from P(theta) = (1 + a cos 2(theta - theta0)) / (2 pi)
// have S_1 = 0, S_2 = a / 2, theta_2 = theta0, S_4 = 0.
TEST(Angles, KnownNematicDistribution) {
    const double a = 0.6, theta0 = 0.4;
    const int n = 20000;
    std::vector<double> t;
    for (int k = 0; k < n; ++k) {
        const double u = (k + 0.5) / n;
        double x = 2 * pi * u;
        for (int it = 0; it < 60; ++it) {  // Newton on the CDF
            const double F = (x + 0.5 * a * (std::sin(2 * (x - theta0)) + std::sin(2 * theta0))) / (2 * pi) - u;
            const double f = (1 + a * std::cos(2 * (x - theta0))) / (2 * pi);
            x -= F / f;
        }
        t.push_back(x);
    }
    EXPECT_NEAR(order_parameter(t, 1).S, 0.0, 1e-6);
    EXPECT_NEAR(order_parameter(t, 2).S, a / 2, 1e-6);
    EXPECT_NEAR(order_parameter(t, 2).angle, theta0, 1e-6);
    EXPECT_NEAR(order_parameter(t, 4).S, 0.0, 1e-6);
    const std::vector<double> h = angle_density(t, 36);
    for (int k = 0; k < 36; ++k) {
        const double lo = k * 2 * pi / 36, hi = lo + 2 * pi / 36;
        const double exact =
            ((hi - lo) + 0.5 * a * (std::sin(2 * (hi - theta0)) - std::sin(2 * (lo - theta0)))) / (2 * pi) / (hi - lo);
        EXPECT_NEAR(h[k], exact, 2e-3) << k;
    }
}

TEST(Angles, CountsWrapAndLandInTheirBins) {
    // Four bins of width pi/2: an angle just below 2 pi (and -0.1) in the last, 2 pi and
    // 4 pi + 0.1 in the first; angle_density is the counts over N times the width.
    const std::vector<double> t = {std::nextafter(2 * pi, 0.0), -0.1, 2 * pi, 4 * pi + 0.1, 0.5 * pi + 0.01};
    std::vector<double> counts(4, 0.0);
    add_angle_counts(t, counts);
    EXPECT_EQ(counts, (std::vector<double>{2, 1, 0, 2}));
    add_angle_counts(t, counts);  // adds to what is there
    EXPECT_EQ(counts, (std::vector<double>{4, 2, 0, 4}));
    const std::vector<double> h = angle_density(t, 4);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(h[k], counts[k] / 2 / (5 * (pi / 2)));
}

TEST(Angles, IsolatedDensityIsNormalisedAndMatchesClosedForm) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const int bins = 24;
    const std::vector<double> p = isolated_angle_density(shape, bins);
    const double C = shape.anisotropy, w = 2 * pi / bins;
    // Antiderivative of 1/f = 2/(1 - C cos 2t): (2/sqrt(1-C^2)) atan(sqrt((1+C)/(1-C)) tan t),
    // used on bins inside (-pi/2, pi/2) shifted by pi (P has period pi).
    auto F = [&](double t) { return 2 / std::sqrt(1 - C * C) * std::atan(std::sqrt((1 + C) / (1 - C)) * std::tan(t)); };
    double total = 0;
    for (int k = 0; k < bins; ++k) {
        total += p[k] * w;
        double lo = k * w, hi = lo + w;
        lo -= pi * std::round(lo / pi);  // into [-pi/2, pi/2)
        hi = lo + w;
        if (hi > pi / 2 - 1e-9) continue;  // bins straddling pi/2 are left out
        const double exact = shape.isolated_rotation_ratio() / (2 * pi) * (F(hi) - F(lo)) / w;
        EXPECT_NEAR(p[k], exact, 1e-6 * exact) << k;
    }
    EXPECT_NEAR(total, 1.0, 1e-8);
}

// ---- correlations --------------------------------------------------------------------

namespace {
// n x n square lattice of spacing a filling the box [-L/2, L/2)^2, L = n a.
std::vector<Eigen::Vector2d> lattice(int n, double a) {
    std::vector<Eigen::Vector2d> r;
    const double L = n * a;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) r.emplace_back(-L / 2 + (x + 0.5) * a, -L / 2 + (y + 0.5) * a);
    return r;
}
}  // namespace

// Checkerboard angles 0 / 90 degrees: cos 2(theta_i - theta_j) = -1 for nearest
// neighbours, +1 for diagonal ones, S_2 = 0. A Lees-Edwards shift of one lattice
// spacing puts same-parity sites next to each other across the y edge (n of the 2 n^2
// nearest-neighbour pairs), a shift of two spacings restores the checkerboard.
TEST(Correlations, CheckerboardG2WithLeesEdwardsImages) {
    const int n = 8;
    const double a = 3.0, L = n * a;
    const auto r = lattice(n, a);
    std::vector<double> theta;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) theta.push_back(((x + y) % 2) * pi / 2);
    std::vector<std::vector<double>> f(2);
    for (double t : theta) {
        f[0].push_back(std::cos(2 * t));
        f[1].push_back(std::sin(2 * t));
    }
    EXPECT_NEAR(order_parameter(theta, 2).S, 0.0, 1e-12);

    const PairBins plain = pair_products(r, Box{L, 0.0}, f, PairGeometry::radial, 2.0, L / 2);
    const auto m0 = plain.means();
    EXPECT_NEAR(m0[1], -1.0, 1e-12);  // r = 3 in [2, 4)
    EXPECT_NEAR(m0[2], +1.0, 1e-12);  // r = 4.24 in [4, 6)
    EXPECT_EQ(plain.count[1], 2L * n * n);
    EXPECT_NEAR(plain.self_mean(), 1.0, 1e-12);

    const PairBins one = pair_products(r, Box{L, 1.0 / n}, f, PairGeometry::radial, 2.0, L / 2);
    EXPECT_EQ(one.count[1], 2L * n * n);
    EXPECT_NEAR(one.means()[1], -1.0 + 1.0 / n, 1e-12);
    const PairBins two = pair_products(r, Box{L, 2.0 / n + 7.0}, f, PairGeometry::radial, 2.0, L / 2);
    EXPECT_NEAR(two.means()[1], -1.0, 1e-12);
}

// Two staples across the top edge: their separation is the Lees-Edwards nearest image.
TEST(Correlations, NearestImageAcrossShiftedEdge) {
    const double L = 20;
    const std::vector<Eigen::Vector2d> r = {{0.0, 9.5}, {4.0, -9.5}};
    const std::vector<std::vector<double>> f = {{1.0, 1.0}};
    auto bin_of_pair = [&](double strain) {
        const PairBins b = pair_products(r, Box{L, strain}, f, PairGeometry::radial, 2.0, L / 2);
        for (std::size_t k = 0; k < b.count.size(); ++k)
            if (b.count[k]) return static_cast<int>(k);
        return -1;
    };
    EXPECT_EQ(bin_of_pair(0.0), 2);   // (4, 1): r = 4.12
    EXPECT_EQ(bin_of_pair(0.25), 4);  // image shifted by 5: (9, 1), r = 9.06
    EXPECT_EQ(bin_of_pair(0.75), 0);  // shifted by 15: (-1, 1), r = 1.41
    EXPECT_EQ(bin_of_pair(3.75), 0);  // only gamma mod 1 matters
}

// v_y = cos(2 pi x / L) on a lattice: pairs in one row at |dx| = k a give
// <v_y v_y> = cos(2 pi k / n) / 2; the minimum is at the largest |dx| below L/2.
TEST(Correlations, TransverseVelocityAlongFlow) {
    const int n = 16;
    const double a = 2.0, L = n * a;
    const auto r = lattice(n, a);
    std::vector<std::vector<double>> f(1);
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) f[0].push_back(std::cos(2 * pi * x / n));
    for (double strain : {0.0, 0.3}) {
        const PairBins b = pair_products(r, Box{L, strain}, f, PairGeometry::along_flow, 2.0, L / 2, 1.0);
        const auto m = b.means();
        ASSERT_EQ(static_cast<int>(m.size()), n / 2);
        EXPECT_NEAR(b.self_mean(), 0.5, 1e-12);
        EXPECT_EQ(b.count[0], 0);
        for (int k = 1; k < n / 2; ++k) {
            EXPECT_NEAR(m[k], 0.5 * std::cos(2 * pi * k / n), 1e-12) << k;
            EXPECT_EQ(b.count[k], 2L * n * n / 2) << k;  // each site has partners at +-k
        }
        std::vector<double> x, y;
        for (int k = 0; k < n / 2; ++k) {
            x.push_back(b.centre(k));
            y.push_back(m[k]);
        }
        EXPECT_NEAR(minimum_position(x, y), b.centre(n / 2 - 1), 1e-12);
    }
    // A parabola's vertex is found between bins.
    EXPECT_NEAR(minimum_position({1, 3, 5, 7}, {9, 1, 1, 9}), 4.0, 1e-12);
}

// Four centres on a line at 0, 1, 3, 7 (f = 1, 2, 3, 4) in a big box: separations 1, 3,
// 7, 2, 6, 4 fall in bins 0, 1, 3, 1, 3, 2 of width 2, so the counts, product sums and
// (f_i^2 + f_j^2)/2 sums of every bin are known by hand; a cutoff of 3 removes exactly
// the pairs at 1 and 2 (a pair at exactly 3 stays).
TEST(Correlations, PairCountsPerBinByHand) {
    const std::vector<Eigen::Vector2d> r = {{0, 0}, {1, 0}, {3, 0}, {7, 0}};
    const std::vector<std::vector<double>> f = {{1, 2, 3, 4}};
    const PairBins b = pair_products(r, Box{40, 0.0}, f, PairGeometry::radial, 2.0, 20.0);
    ASSERT_EQ(b.count.size(), 10u);
    EXPECT_EQ(b.count, (std::vector<long>{1, 2, 1, 2, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(b.sum[0], 2.0);   // 1 * 2
    EXPECT_EQ(b.sum[1], 9.0);   // 1 * 3 + 2 * 3
    EXPECT_EQ(b.sum[2], 12.0);  // 3 * 4
    EXPECT_EQ(b.sum[3], 12.0);  // 1 * 4 + 2 * 4
    EXPECT_EQ(b.square[0], 2.5);
    EXPECT_EQ(b.square[1], 11.5);  // (1 + 9)/2 + (4 + 9)/2
    EXPECT_EQ(b.square[2], 12.5);
    EXPECT_EQ(b.square[3], 18.5);  // (1 + 16)/2 + (4 + 16)/2
    ASSERT_EQ(b.linear.size(), 1u);
    EXPECT_EQ(b.linear[0][1], 4.5);  // (1 + 3)/2 + (2 + 3)/2
    EXPECT_EQ(b.self_count, 4);
    EXPECT_EQ(b.self_sum, 30.0);

    const PairBins cut = pair_products(r, Box{40, 0.0}, f, PairGeometry::radial, 2.0, 20.0, 1.0, 3.0);
    EXPECT_EQ(cut.count, (std::vector<long>{0, 1, 1, 2, 0, 0, 0, 0, 0, 0}));
    EXPECT_EQ(cut.sum[1], 3.0);     // only (0, 2) at exactly 3
    EXPECT_EQ(cut.self_sum, 30.0);  // the i = j terms are not pairs
    // Zero cutoff is the default: every pair.
    const PairBins zero = pair_products(r, Box{40, 0.0}, f, PairGeometry::radial, 2.0, 20.0, 1.0, 0.0);
    EXPECT_EQ(zero.count, b.count);
}

// Along the flow the cutoff is on the full centre distance |r_ij|, not on |dx|: a pair at
// (1, 0.9) (|r| = 1.345) goes with a cutoff of 1.4 and stays with 1.3.
TEST(Correlations, CutoffAlongFlowIsOnTheCentreDistance) {
    const std::vector<Eigen::Vector2d> r = {{0, 0}, {1, 0.9}, {5, 0.2}};
    const std::vector<std::vector<double>> f = {{1, 1, 1}};
    auto counts = [&](double cutoff) {
        return pair_products(r, Box{40, 0.0}, f, PairGeometry::along_flow, 2.0, 20.0, 1.0, cutoff).count;
    };
    EXPECT_EQ(counts(0.0)[0], 1);  // (0, 1); (1, 2) has |dy| = 0.7 and dx = 4: bin 2
    EXPECT_EQ(counts(0.0)[2], 2);  // (0, 2) at dx = 5, (1, 2) at dx = 4
    EXPECT_EQ(counts(1.3)[0], 1);
    EXPECT_EQ(counts(1.4)[0], 0);
    EXPECT_EQ(counts(1.4)[2], 2);
    // Random centres: a cutoff removes exactly the pairs closer than it, bin by bin.
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> u(-10, 10);
    std::vector<Eigen::Vector2d> p;
    for (int i = 0; i < 200; ++i) p.emplace_back(u(gen), u(gen));
    const std::vector<std::vector<double>> ones = {std::vector<double>(p.size(), 1.0)};
    const Box box{20, 0.3};
    for (PairGeometry g : {PairGeometry::radial, PairGeometry::along_flow}) {
        const PairBins all = pair_products(p, box, ones, g, 1.0, 10.0, 1.5, 0.0);
        const PairBins cut = pair_products(p, box, ones, g, 1.0, 10.0, 1.5, 2.0);
        std::vector<long> close(all.count.size(), 0);
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = i + 1; j < p.size(); ++j) {
                const Eigen::Vector2d d = box.nearest_image(p[j] - p[i]);
                const double x = g == PairGeometry::radial ? d.norm() : std::abs(d.x());
                if (g == PairGeometry::along_flow && std::abs(d.y()) >= 1.5) continue;
                if (x < 10.0 && d.norm() < 2.0) ++close[static_cast<std::size_t>(x / 1.0)];
            }
        long removed = 0;
        for (std::size_t k = 0; k < all.count.size(); ++k) {
            EXPECT_EQ(all.count[k] - cut.count[k], close[k]) << k;
            removed += close[k];
        }
        EXPECT_GT(removed, 0);
    }
}

// The area of a bin less the cutoff disk: the uniform expectation of pair_density.
TEST(Correlations, BinAreaWithAndWithoutCutoff) {
    EXPECT_NEAR(bin_area(PairGeometry::radial, 0, 2.0, 1.0, 0.0), 4 * pi, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::radial, 1, 2.0, 1.0, 0.0), 12 * pi, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::radial, 0, 2.0, 1.0, 1.0), 3 * pi, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::radial, 0, 2.0, 1.0, 5.0), 0.0, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::radial, 1, 2.0, 1.0, 3.0), 7 * pi, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::along_flow, 0, 2.0, 1.0, 0.0), 8.0, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::along_flow, 3, 2.0, 1.0, 0.0), 8.0, 1e-12);
    EXPECT_NEAR(bin_area(PairGeometry::along_flow, 0, 2.0, 1.0, 1.0), 8.0 - pi,
                1e-5);                                                              // the unit disk inside the strip
    EXPECT_NEAR(bin_area(PairGeometry::along_flow, 0, 2.0, 1.0, 3.0), 0.0, 1e-12);  // corner at sqrt(5) < 3
}

// Sparse: too few pairs, or far fewer than uniform centres give; NaN density is not known.
TEST(Correlations, SparseAndOutOfRangeFlags) {
    EXPECT_TRUE(sparse_bin(99, 1.0, 100, 0.1));
    EXPECT_FALSE(sparse_bin(100, 1.0, 100, 0.1));
    EXPECT_TRUE(sparse_bin(5000, 0.05, 100, 0.1));
    EXPECT_FALSE(sparse_bin(5000, std::nan(""), 100, 0.1));
    EXPECT_FALSE(sparse_bin(0, 0.0, 0, 0.0));
    EXPECT_TRUE(out_of_unit_range(-3.2));
    EXPECT_TRUE(out_of_unit_range(1.0001));
    EXPECT_FALSE(out_of_unit_range(-1.0));
    EXPECT_FALSE(out_of_unit_range(0.3));
    EXPECT_FALSE(out_of_unit_range(std::nan("")));
}

// One deeply overlapping pair among N = 8 staples, pushed apart along y with +-F: the
// pair's product is -F^2 while C(0) = 2 F^2 / N, so C(x)/C(0) = -N/2 = -4, outside
// [-1, 1]; the same pairs' (f_i^2 + f_j^2)/2 bound it: sum / square = -1.
TEST(Correlations, GlobalNormalisationExceedsOneSamePairsDoNot) {
    std::vector<Eigen::Vector2d> r = {{0, 0}, {0.5, 0.2}};
    std::vector<double> v = {0.4, -0.4};
    for (int k = 0; k < 6; ++k) {
        r.emplace_back(-20 + 7.0 * k, 3.0 + 6.0 * k);
        v.push_back(0.0);
    }
    const PairBins b = pair_products(r, Box{64, 0.0}, {v}, PairGeometry::along_flow, 2.0, 32.0, 1.0);
    EXPECT_EQ(b.count[0], 1);
    const double norm = b.means()[0] / b.self_mean();
    EXPECT_NEAR(norm, -4.0, 1e-12);
    EXPECT_TRUE(out_of_unit_range(norm));
    EXPECT_NEAR(b.sum[0] / b.square[0], -1.0, 1e-12);
    EXPECT_FALSE(out_of_unit_range(b.sum[0] / b.square[0]));
    // Random features: |sum| <= square in every bin (pair by pair |ab| <= (a^2 + b^2)/2).
    std::mt19937 gen(5);
    std::normal_distribution<double> g(0, 1);
    std::uniform_real_distribution<double> u(-16, 16);
    std::vector<Eigen::Vector2d> p;
    std::vector<std::vector<double>> f(2);
    for (int i = 0; i < 300; ++i) {
        p.emplace_back(u(gen), u(gen));
        f[0].push_back(g(gen) * (i % 7 == 0 ? 30 : 1));
        f[1].push_back(g(gen));
    }
    const PairBins rb = pair_products(p, Box{32, 0.1}, f, PairGeometry::radial, 2.0, 16.0);
    for (std::size_t k = 0; k < rb.count.size(); ++k) EXPECT_LE(std::abs(rb.sum[k]), rb.square[k] + 1e-9) << k;
}

// xi is the minimum over the bins not flagged: a flagged first bin far below the rest
// (the deep-overlap pairs) is neither the minimum nor a parabola neighbour.
TEST(Correlations, XiIgnoresFlaggedBins) {
    const std::vector<double> x = {1, 3, 5, 7, 9, 11};
    const std::vector<double> y = {-50, 2, 0.5, -1, 0.5, 2};
    EXPECT_NEAR(minimum_position(x, y), 1.0, 1e-12);
    EXPECT_NEAR(minimum_position(x, y, {true}), 7.0, 1e-12);
    EXPECT_NEAR(minimum_position(x, y, {true, false, false, false, false, false}), 7.0, 1e-12);
    // A flagged neighbour of the minimum: no parabola through it, the bin's centre.
    const std::vector<double> z = {5, 2, 0.2, 0, 1, 2};
    EXPECT_NEAR(minimum_position(x, z), 7.0 + (0.2 - 1.0) / 1.2, 1e-12);  // x_b + h/2 (y- - y+)/(y- - 2 y_b + y+)
    EXPECT_NEAR(minimum_position(x, z, {false, false, false, false, true}), 7.0, 1e-12);
    // Everything flagged: no xi.
    EXPECT_TRUE(std::isnan(minimum_position(x, y, std::vector<bool>(6, true))));
}

// ---- rotation, fabric, stress ----------------------------------------------------

TEST(Rotation, FreeStaplesFollowTheFlow) {
    State s;
    s.L = 100;
    s.position = {{0, 0}, {20, 0}};
    s.theta = {0.0, pi / 2};
    Forces f;
    f.force = {{0, 0}, {0, 0}};
    f.torque = {0.0, 2 * s.shape.moment};
    const auto w = angular_velocities(s, f, 0.1);
    EXPECT_NEAR(w[0], -0.1 * (1 - s.shape.anisotropy) / 2, 1e-15);
    EXPECT_NEAR(w[1], 2.0 - 0.1 * (1 + s.shape.anisotropy) / 2, 1e-15);
    const RotationSample r = rotation_sample(s, f, w);
    EXPECT_NEAR(r.mean_f, 0.5, 1e-15);
    EXPECT_NEAR(r.mean_elastic, 1.0, 1e-15);
    EXPECT_NEAR(r.mean_rate, 0.5 * (w[0] + w[1]), 1e-15);
}

TEST(Fabric, TraceOfUnitFabricIsMeanContactNumber) {
    // A dense random (overlapping) configuration has many contacts of every kind.
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const int N = 64;
    const double L = shape.box_side(N, 0.6);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-L / 2, L / 2), ang(0, 2 * pi);
    std::vector<Eigen::Vector2d> r;
    std::vector<double> t;
    for (int i = 0; i < N; ++i) {
        r.emplace_back(u(rng), u(rng));
        t.push_back(ang(rng));
    }
    ForceField field(shape, 0.5);
    const Box box{L, 0.37};
    const ContactReport rep = field.report(r, t, box);
    ASSERT_GT(rep.contacts.size(), 50u);
    const FabricTensors R = fabric_tensors(rep, N);
    EXPECT_NEAR(R.unit.trace(), rep.mean_contact_number(), 1e-12);
    double arms = 0;
    for (const auto& c : rep.contacts) arms += c.arm_i.squaredNorm() + c.arm_j.squaredNorm();
    EXPECT_NEAR(R.literal.trace(), arms / N, 1e-9);
    EXPECT_GT(R.literal.trace(), R.unit.trace());  // arms are longer than 1 on average
    const FabricAnisotropy a = fabric_anisotropy(R.unit);
    EXPECT_NEAR(a.lambda1 + a.lambda2, rep.mean_contact_number(), 1e-12);
    EXPECT_GE(a.delta, 0.0);
}

TEST(Fabric, EigenvectorAngleOfKnownTensor) {
    const double angle = -30 * pi / 180;
    Eigen::Matrix2d Q;
    Q << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    const Eigen::Matrix2d R = Q * Eigen::Vector2d(3.0, 1.0).asDiagonal() * Q.transpose();
    FabricAnisotropy a = fabric_anisotropy(R);
    EXPECT_NEAR(a.delta, 2.0, 1e-12);
    EXPECT_NEAR(a.angle, angle, 1e-12);
    // A non-symmetric tensor is analysed by its symmetric part.
    Eigen::Matrix2d S = R;
    S(0, 1) += 0.5;
    S(1, 0) -= 0.5;
    a = fabric_anisotropy(S);
    EXPECT_NEAR(a.delta, 2.0, 1e-12);
    EXPECT_NEAR(a.angle, angle, 1e-12);
}

TEST(Stress, StrainWindows) {
    std::vector<double> g, p;
    for (int i = 0; i < 100; ++i) {
        g.push_back(0.1 * i + 0.05);
        p.push_back(i < 50 ? 1.0 : 3.0);
    }
    const auto w = strain_windows(g, {p}, 5.0);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_EQ(w[0].count, 50);
    EXPECT_DOUBLE_EQ(w[0].lo, 0.0);
    EXPECT_DOUBLE_EQ(w[0].mean[0], 1.0);
    EXPECT_DOUBLE_EQ(w[1].mean[0], 3.0);
    EXPECT_DOUBLE_EQ(w[1].hi, 10.0);
}
