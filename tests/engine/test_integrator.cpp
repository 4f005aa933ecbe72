// Integrators: energy never rises during Heun relaxation of loose states; the global
// error of euler, heun and rk4 scales as dt, dt^2, dt^4 (against a tiny-dt rk4
// reference), also in shear with a contact through the Lees-Edwards boundary; the
// affine flow is exact; a bad step throws and leaves the state as it was.
#include "error.hpp"
#include "forces.hpp"
#include "helpers.hpp"
#include "integrator.hpp"
#include "placement.hpp"

#include <gtest/gtest.h>

namespace staples {
namespace {

State integrate(State s, Method m, const Flow& flow, double T, int steps) {
    ForceField ff(s.shape, 0.5);
    Integrator integ(m, ff);
    const double dt = T / steps;
    for (int n = 1; n <= steps; ++n) integ.step(s, flow, flow.t0 + n * dt - s.time, flow.t0 + n * dt);
    EXPECT_DOUBLE_EQ(s.time, flow.t0 + T);
    return s;
}

// Largest difference of positions (through the nearest image) and angles.
double state_error(const State& a, const State& b) {
    double e = 0;
    const Box box = a.box();
    for (int i = 0; i < a.size(); ++i) {
        e = std::max(e, box.nearest_image(a.position[i] - b.position[i]).norm());
        e = std::max(e, std::abs(a.theta[i] - b.theta[i]));
    }
    return e;
}

// Smallest axis distance among rod pairs that are not in contact (all images).
double smallest_gap(const State& s) {
    double gap = INFINITY;
    for (int i = 0; i < s.size(); ++i)
        for (int j = i + 1; j < s.size(); ++j)
            for (int ny = -1; ny <= 1; ++ny)
                for (int nx = -2; nx <= 2; ++nx) {
                    const Eigen::Vector2d off(ny * s.strain * s.L + nx * s.L, ny * s.L);
                    for (int a = 0; a < 3; ++a)
                        for (int b = 0; b < 3; ++b) {
                            const auto ra = test::model_rod(s.shape.A, s.shape.offset, s.position[i], s.theta[i], a);
                            const auto rb =
                                test::model_rod(s.shape.A, s.shape.offset, s.position[j] + off, s.theta[j], b);
                            const double d = segment_distance(ra.from, ra.to, rb.from, rb.to);
                            if (d >= 1.0) gap = std::min(gap, d);
                        }
                }
    return gap;
}

void check_orders(const State& s0, const Flow& flow, double T) {
    const State ref = integrate(s0, Method::rk4, flow, T, 2000);
    // The contacts neither form nor break along the way (U is smooth on the path).
    EXPECT_EQ(test::brute_force(ref).contacts.size(), test::brute_force(s0).contacts.size());
    EXPECT_GT(smallest_gap(s0), 1.2);
    EXPECT_GT(smallest_gap(ref), 1.2);
    struct Case {
        Method m;
        int n1;
        double order;
    };
    for (const Case& c : {Case{Method::euler, 20, 1.0}, Case{Method::heun, 10, 2.0}, Case{Method::rk4, 8, 4.0}}) {
        const double e1 = state_error(integrate(s0, c.m, flow, T, c.n1), ref);
        const double e2 = state_error(integrate(s0, c.m, flow, T, 2 * c.n1), ref);
        const double order = std::log2(e1 / e2);
        EXPECT_NEAR(order, c.order, 0.3) << to_string(c.m) << ": errors " << e1 << ", " << e2;
        EXPECT_GT(e2, 1e-13) << "error below round-off: the test would not see the order";
    }
}

// A random cluster with 2 or more overlapping, well-conditioned contacts and every
// other rod pair well apart.
State order_test_state(std::mt19937_64& rng, double L, double spread, double strain, bool need_image) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (int attempt = 0; attempt < 200000; ++attempt) {
        State s = test::random_state(shape, 3, L, spread, rng, strain);
        const auto bf = test::brute_force(s);
        if (bf.contacts.size() < 2 || !test::smooth_contacts(s, bf, 0.3, 0.4)) continue;
        bool deep = true;  // overlaps of 0.25 or more do not open up within the run
        for (const auto& c : bf.contacts) deep = deep && c.c.overlap > 0.25;
        if (!deep) continue;
        bool image = false;
        for (const auto& c : bf.contacts) image = image || c.offset.y() != 0;
        if (need_image && !image) continue;
        if (smallest_gap(s) < 1.4) continue;
        return s;
    }
    ADD_FAILURE() << "no state for the order test";
    return test::random_state(shape, 3, L, spread, rng, strain);
}

TEST(Integrator, ConvergenceOrderInRelaxation) {
    std::mt19937_64 rng(61);
    const State s0 = order_test_state(rng, 30.0, 6.0, 0.0, false);
    Flow flow;
    flow.L0 = s0.L;
    check_orders(s0, flow, 0.2);
}

TEST(Integrator, ConvergenceOrderInShearThroughBoundary) {
    // Every stage must see the box strain at its own time, or the order drops to 1.
    std::mt19937_64 rng(62);
    const State s0 = order_test_state(rng, 12.0, 12.0, 0.3, true);
    Flow flow;
    flow.shear_rate = 0.05;
    flow.L0 = s0.L;
    flow.strain0 = s0.strain;
    check_orders(s0, flow, 0.2);
}

TEST(Integrator, ConvergenceOrderInCompression) {
    std::mt19937_64 rng(63);
    const State s0 = order_test_state(rng, 30.0, 6.0, 0.0, false);
    Flow flow;
    flow.compression_rate = 0.05;
    flow.L0 = s0.L;
    check_orders(s0, flow, 0.2);
}

TEST(Integrator, EnergyNeverRisesInHeunRelaxation) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    int states = 0;
    for (std::uint64_t seed = 1; seed < 80 && states < 2; ++seed) {
        // Random sequential addition at 0.3, squeezed affinely to phi = 0.37: mild overlaps.
        State s = random_sequential_addition(shape, 40, 0.3, seed);
        const double f = 0.9;
        for (auto& r : s.position) r *= f;
        s.L *= f;
        ASSERT_LE(s.packing_fraction(), 0.4);
        const auto bf = test::brute_force(s);
        if (bf.contacts.size() < 3 || !test::smooth_contacts(s, bf, 0.1, 0.0)) continue;
        ++states;
        ForceField ff(shape, 0.5);
        Integrator integ(Method::heun, ff);
        Flow flow;
        flow.L0 = s.L;
        double e = ff.report(s.position, s.theta, s.box()).energy;
        const double e0 = e;
        ASSERT_GT(e0, 0.0);
        for (int n = 1; n <= 1000; ++n) {
            integ.step(s, flow, 0.02 * n - s.time, 0.02 * n);
            const double e1 = ff.report(s.position, s.theta, s.box()).energy;
            ASSERT_LE(e1, e + 1e-15 * e0) << "seed " << seed << " step " << n;
            e = e1;
        }
        EXPECT_LT(e, 0.5 * e0);
    }
    EXPECT_EQ(states, 2);
}

TEST(Integrator, AffineShearOfAnIsolatedStapleIsExact) {
    // x(t) = x0 + gamma-dot y0 t, wrapped with the Lees-Edwards shift; y fixed.
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    for (Method m : {Method::euler, Method::heun, Method::rk4}) {
        State s;
        s.shape = shape;
        s.L = 20.0;
        s.position = {Eigen::Vector2d(1.0, 6.0)};
        s.theta = {0.3};
        Flow flow;
        flow.shear_rate = 0.1;
        flow.L0 = s.L;
        const State e = integrate(s, m, flow, 100.0, 500);
        const double x = 1.0 + 0.1 * 6.0 * 100.0;  // 61: three boxes and 1
        EXPECT_NEAR(e.position[0].x(), x - 60.0, 1e-9) << to_string(m);
        EXPECT_NEAR(e.position[0].y(), 6.0, 1e-12);
        EXPECT_NEAR(e.strain, 10.0, 1e-12);
        EXPECT_EQ(e.L, 20.0);
    }
}

TEST(Integrator, BadStepThrowsAndKeepsState) {
    std::mt19937_64 rng(64);
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    const State s0 = test::random_state(shape, 20, 12.0, 12.0, rng);  // phi ~ 2: deep overlaps
    State s = s0;
    ForceField ff(shape, 0.5);
    Integrator integ(Method::heun, ff);
    Flow flow;
    flow.L0 = s.L;
    EXPECT_THROW(integ.step(s, flow, 5.0, 5.0), SimulationError);
    EXPECT_EQ(s.time, s0.time);
    for (int i = 0; i < s.size(); ++i) {
        EXPECT_EQ(s.position[i], s0.position[i]);
        EXPECT_EQ(s.theta[i], s0.theta[i]);
    }
}

TEST(Integrator, MethodNames) {
    Method m;
    for (Method x : {Method::euler, Method::heun, Method::rk4}) {
        ASSERT_TRUE(parse_method(to_string(x), m));
        EXPECT_EQ(m, x);
    }
    EXPECT_FALSE(parse_method("leapfrog", m));
    EXPECT_EQ(evaluations_per_step(Method::euler), 1);
    EXPECT_EQ(evaluations_per_step(Method::heun), 2);
    EXPECT_EQ(evaluations_per_step(Method::rk4), 4);
}

}  // namespace
}  // namespace staples
