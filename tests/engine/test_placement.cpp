// Random sequential addition (docs/physics.md, "Initial states"): zero energy, no rods within
// D of each other through any image, the requested phi, and a clear failure message
// when phi0 cannot be reached.
#include "error.hpp"
#include "forces.hpp"
#include "helpers.hpp"
#include "io.hpp"
#include "packing.hpp"
#include "placement.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <set>

namespace staples {
namespace {

TEST(Placement, ZeroEnergyNoOverlapAtTarget) {
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape shape = StapleShape::make(4.0, m);
        for (auto [N, phi] : {std::pair{3, 0.2}, std::pair{60, 0.2}, std::pair{100, 0.3}}) {
            const State s = random_sequential_addition(shape, N, phi, 7);
            ASSERT_EQ(s.size(), N);
            EXPECT_NEAR(s.packing_fraction(), phi, 1e-12);
            EXPECT_NEAR(s.L, std::sqrt(N * 3 * (4 + test::pi / 4) / phi), 1e-10);
            EXPECT_EQ(s.strain, 0.0);
            EXPECT_EQ(s.time, 0.0);
            // No two rods within D through any image: the brute-force sum finds nothing.
            const auto bf = test::brute_force(s);
            EXPECT_EQ(bf.contacts.size(), 0u);
            EXPECT_EQ(bf.energy, 0.0);
            ForceField ff(shape, 0.5);
            EXPECT_EQ(ff.report(s.position, s.theta, s.box()).energy, 0.0);
            for (const auto& r : s.position) {
                EXPECT_GE(r.x(), -0.5 * s.L);
                EXPECT_LT(r.x(), 0.5 * s.L);
                EXPECT_GE(r.y(), -0.5 * s.L);
                EXPECT_LT(r.y(), 0.5 * s.L);
            }
        }
    }
}

TEST(Placement, SameSeedSameState) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const State a = random_sequential_addition(shape, 30, 0.25, 99),
                b = random_sequential_addition(shape, 30, 0.25, 99);
    const State c = random_sequential_addition(shape, 30, 0.25, 100);
    for (int i = 0; i < 30; ++i) {
        EXPECT_EQ(a.position[i], b.position[i]);
        EXPECT_EQ(a.theta[i], b.theta[i]);
    }
    EXPECT_NE(a.position[0], c.position[0]);
}

TEST(Placement, UnreachableTargetSaysHowFarItGot) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const int N = 20;
    try {
        random_sequential_addition(shape, N, 0.7, 1);
        FAIL() << "phi0 = 0.7 should be unreachable";
    } catch (const SimulationError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        // "... placed K of 20 staples, phi = X ..."
        std::smatch m;
        ASSERT_TRUE(std::regex_search(msg, m, std::regex(R"(placed (\d+) of 20 staples, phi = ([0-9.eE+-]+))"))) << msg;
        const int placed = std::stoi(m[1]);
        const double phi = std::stod(m[2]);
        EXPECT_GT(placed, 0);
        EXPECT_LT(placed, N);
        const double L = shape.box_side(N, 0.7);
        EXPECT_NEAR(phi, placed * shape.area / (L * L), 1e-5);
        EXPECT_NE(msg.find("0.7"), std::string::npos) << msg;
    }
}

TEST(Placement, BoxBelowTheSmallestAllowedIsInputError) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    // N = 1 at phi 0.5: L = 5.36 < 8.2111.
    EXPECT_THROW(random_sequential_addition(shape, 1, 0.5, 1), InputError);
    // Just above the limit it works: L = 8.22.
    const double phi = shape.area / (8.22 * 8.22);
    EXPECT_EQ(random_sequential_addition(shape, 1, phi, 1).size(), 1);
}

TEST(Placement, OverlapTestByHandAndAgainstBruteForce) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const double c = shape.offset;
    const Box box{20.0, 0.0};  // wide enough that no other image comes near
    // j upside down above i: spines parallel at gap g, barb ends collinear at gap g.
    EXPECT_FALSE(staples_overlap(shape, box, {0, 0}, 0, {0, 2 * c + 1.05}, test::pi));
    EXPECT_TRUE(staples_overlap(shape, box, {0, 0}, 0, {0, 2 * c + 0.95}, test::pi));
    // The same through the x boundary.
    EXPECT_TRUE(staples_overlap(shape, box, {9.9, 0}, 0, {-10.1, 2 * c + 0.95}, test::pi));
    // Random pairs in small sheared boxes: overlap exactly when the brute-force sum over
    // all images finds a contact.
    std::mt19937_64 rng(71);
    std::uniform_real_distribution<double> u(-0.5, 0.5), g(-2.0, 2.0);
    int hits = 0, misses = 0;
    for (int k = 0; k < 3000; ++k) {
        State s;
        s.shape = shape;
        s.L = 8.3 + 6 * (u(rng) + 0.5);
        s.strain = g(rng);
        for (int i = 0; i < 2; ++i) {
            s.position.emplace_back(s.L * u(rng), s.L * u(rng));
            s.theta.push_back(10 * u(rng));
        }
        const bool brute = !test::brute_force(s).contacts.empty();
        EXPECT_EQ(staples_overlap(shape, s.box(), s.position[0], s.theta[0], s.position[1], s.theta[1]), brute)
            << "L " << s.L << " strain " << s.strain;
        (brute ? hits : misses)++;
    }
    EXPECT_GT(hits, 100);
    EXPECT_GT(misses, 100);
}

// The packing cache (packing.hpp) is keyed by every parameter of the builder and its
// version: a changed rate, relaxation, seed, shape or builder version never reuses a state.
TEST(PackingCache, KeyedByEveryParameterAndTheBuildersVersion) {
    const PackingRecipe base{4.0, DragModel::thin_rod, 16, 0.25, 3, 5e-3, 0.2};
    std::set<std::string> names{packing_cache_name(base)};
    auto vary = [&](auto&& edit) {
        PackingRecipe r = base;
        edit(r);
        return names.insert(packing_cache_name(r)).second;
    };
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.rate = 4e-3; }));
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.relax_time = 0.4; }));
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.seed = 4; }));
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.A = 3.0; }));
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.drag = DragModel::area; }));
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.N = 17; }));
    EXPECT_TRUE(vary([](PackingRecipe& r) { r.phi = 0.26; }));
    EXPECT_TRUE(names.insert(packing_cache_name(base, compressed_packing_version + 1)).second);

    // A cached state is reused for the same recipe only.
    const auto dir = test::scratch_dir("packing_cache");
    const State made = cached_packing(dir, base);
    ASSERT_TRUE(std::filesystem::exists(dir / packing_cache_name(base)));
    State marked = made;
    marked.theta[0] += 0.5;
    write_state(dir / packing_cache_name(base), marked);
    EXPECT_NEAR(cached_packing(dir, base).theta[0], marked.theta[0], 1e-12);
    PackingRecipe slower = base;
    slower.rate = 4e-3;
    EXPECT_GT(std::abs(cached_packing(dir, slower).theta[0] - marked.theta[0]), 0.25);  // made anew
}

}  // namespace
}  // namespace staples
