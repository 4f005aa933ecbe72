// The neighbour list: forces computed with it equal a brute-force sum over all pairs
// and all images (tests/engine/helpers.hpp), for dense random states, Lees-Edwards
// strains, shrinking boxes, boxes only a few staples wide, and after many steps in
// which the list is reused.
#include "forces.hpp"
#include "helpers.hpp"
#include "integrator.hpp"
#include "neighbours.hpp"
#include "rods.hpp"

#include <gtest/gtest.h>

namespace staples {
namespace {

void expect_matches_brute(ForceField& ff, const State& s, const char* what) {
    Forces f;
    ff.evaluate(s.position, s.theta, s.box(), f);
    const test::BruteForces bf = test::brute_force(s);
    double worst = 0;
    for (int i = 0; i < s.size(); ++i) {
        worst = std::max(worst, (f.force[i] - bf.force[i]).norm());
        worst = std::max(worst, std::abs(f.torque[i] - bf.torque[i]));
    }
    // Near-crossing contacts (d ~ 1e-6) make the force direction sensitive to rounding
    // in the rod coordinates; a missed or extra contact shows up as an error ~0.01-1.
    EXPECT_LT(worst, 1e-9) << what << " (L = " << s.L << ", strain = " << s.strain << ", N = " << s.size() << ")";
    const ContactReport rep = ff.report(s.position, s.theta, s.box());
    EXPECT_EQ(rep.contacts.size(), bf.contacts.size()) << what;
    EXPECT_NEAR(rep.energy, bf.energy, 1e-11 * std::max(1.0, bf.energy)) << what;
}

TEST(Neighbours, DenseRandomStatesAndStrains) {
    std::mt19937_64 rng(51);
    for (DragModel m : {DragModel::thin_rod, DragModel::area}) {
        const StapleShape shape = StapleShape::make(4.0, m);
        for (double phi : {0.3, 0.55, 0.8}) {
            for (double g : {0.0, 0.37, 3.37, -0.81}) {
                const double L = shape.box_side(80, phi);
                const State s = test::random_state(shape, 80, L, L, rng, g);
                ForceField ff(shape, 0.5);
                expect_matches_brute(ff, s, "dense");
            }
        }
    }
}

// The list of state s (identity internal order) built by `list`.
void build_list(NeighbourList& list, const State& s) {
    const std::size_t n = static_cast<std::size_t>(s.size());
    std::vector<double> x(n), y(n), sines(n), cosines(n);
    for (std::size_t k = 0; k < n; ++k) {
        x[k] = s.position[k].x();
        y[k] = s.position[k].y();
    }
    RodArrays rods;
    rods.resize(n, s.shape);
    std::vector<std::uint32_t> user_rod(rods.size());
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t m = 0; m < rods_per_staple; ++m)
            user_rod[rods.index(k, m)] = static_cast<std::uint32_t>(rods_per_staple * k + m);
    place_rods(s.shape, x.data(), y.data(), s.theta.data(), IndexRange{0, n}, rods, sines.data(), cosines.data());
    const double cutoff = s.shape.D + 0.5;
    list.build(Team(), rods, user_rod, s.box(), cutoff, s.shape.A + cutoff);
}

// A list rebuilt after larger and smaller ones (its scratch reused, never cleared) is the
// list a fresh one builds: pairs and entries.
TEST(Neighbours, RebuildsAfterOtherListsEqualAFreshBuild) {
    std::mt19937_64 rng(53);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    NeighbourList reused;
    for (double phi : {0.8, 0.2, 0.55, 0.8, 0.3}) {
        const double L = shape.box_side(400, phi);
        const State s = test::random_state(shape, 400, L, L, rng, 0.37);
        build_list(reused, s);
        NeighbourList fresh;
        build_list(fresh, s);
        ASSERT_GT(fresh.size(), 0u);
        EXPECT_EQ(reused.rod_a(), fresh.rod_a()) << phi;
        EXPECT_EQ(reused.rod_b(), fresh.rod_b()) << phi;
        EXPECT_EQ(reused.entries(), fresh.entries()) << phi;
        EXPECT_EQ(reused.entry_start(), fresh.entry_start()) << phi;
    }
}

TEST(Neighbours, TinyBoxes) {
    std::mt19937_64 rng(52);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (int N : {2, 3, 5}) {
        for (double L : {8.25, 9.0, 11.0, 16.0, 23.0}) {
            for (double g : {0.0, 0.5, -0.37, 2.2}) {
                for (int k = 0; k < 3; ++k) {
                    const State s = test::random_state(shape, N, L, L, rng, g);
                    ForceField ff(shape, 0.5);
                    expect_matches_brute(ff, s, "tiny box");
                }
            }
        }
    }
}

TEST(Neighbours, ReusedListFollowsRandomMotionStrainAndShrink) {
    std::mt19937_64 rng(53);
    std::uniform_real_distribution<double> u(-1, 1);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (double skin : {0.3, 0.5, 1.5}) {
        double L = shape.box_side(60, 0.4);
        State s = test::random_state(shape, 60, L, L, rng, 0.1);
        ForceField ff(shape, skin);
        for (int step = 0; step < 120; ++step) {
            // Small non-affine moves and turns, strain and box shrink carried affinely.
            const double shrink = step % 3 == 0 ? 0.996 : 1.0;
            for (int i = 0; i < s.size(); ++i) {
                s.position[i] = s.position[i] * shrink + 0.04 * Eigen::Vector2d(u(rng), u(rng));
                s.position[i].x() += 0.013 * s.position[i].y();
                s.theta[i] += 0.02 * u(rng);
            }
            s.L *= shrink;
            s.strain += 0.013;
            if (step % 7 == 0) s.wrap_positions();
            expect_matches_brute(ff, s, "reused list");
        }
        EXPECT_GT(ff.rebuilds(), 1);
        if (skin > 1) EXPECT_LT(ff.rebuilds(), 60);  // with a wide skin the list is in fact reused
    }
}

// Runs `steps` integration steps with one force field, checking it against the brute
// force every `every` steps, and at the end against a fresh force field too.
void integrate_and_check(State s, const Flow& flow, int steps, int every) {
    ForceField ff(s.shape, 0.5);
    Integrator integ(Method::heun, ff);
    const double dt = 0.02;
    for (int n = 1; n <= steps; ++n) {
        integ.step(s, flow, flow.t0 + n * dt - s.time, flow.t0 + n * dt);
        if (n % every == 0) expect_matches_brute(ff, s, "after steps");
    }
    ForceField fresh(s.shape, 0.5);
    Forces a, b;
    ff.evaluate(s.position, s.theta, s.box(), a);
    fresh.evaluate(s.position, s.theta, s.box(), b);
    for (int i = 0; i < s.size(); ++i) {
        EXPECT_LT((a.force[i] - b.force[i]).norm(), 1e-9);
        EXPECT_LT(std::abs(a.torque[i] - b.torque[i]), 1e-9);
    }
    EXPECT_LT(ff.rebuilds(), steps);
}

TEST(Neighbours, AfterManyShearSteps) {
    std::mt19937_64 rng(54);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const double L = shape.box_side(60, 0.5);
    const State s = test::random_state(shape, 60, L, L, rng, 0.0);
    Flow flow;
    flow.shear_rate = 0.05;
    flow.L0 = s.L;
    integrate_and_check(s, flow, 600, 25);
}

TEST(Neighbours, AfterManyCompressionSteps) {
    std::mt19937_64 rng(55);
    const StapleShape shape = StapleShape::make(4.0, DragModel::area);
    const double L = shape.box_side(60, 0.35);
    const State s = test::random_state(shape, 60, L, L, rng, 0.3);
    Flow flow;
    flow.compression_rate = 5e-3;
    flow.L0 = s.L;
    flow.strain0 = s.strain;
    integrate_and_check(s, flow, 600, 25);
}

}  // namespace
}  // namespace staples
