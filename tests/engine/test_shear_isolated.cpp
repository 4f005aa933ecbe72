// An isolated staple in shear (docs/physics.md): theta-dot = -gamma-dot f(theta), so it turns
// with <|theta-dot|>/gamma-dot = sqrt(1 - C^2)/2 and spends time P(theta) ~ 1/f(theta)
// at each angle. Checked for both drag models against the table's values.
#include "forces.hpp"
#include "helpers.hpp"
#include "integrator.hpp"
#include "run.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>

namespace staples {
namespace {

using test::pi;

struct Expect {
    DragModel drag;
    double C;      // docs/physics.md's table
    double ratio;  // docs/physics.md's table: sqrt(1 - C^2) / 2
};

class IsolatedShear : public ::testing::TestWithParam<Expect> {};

TEST_P(IsolatedShear, TurnsAtTheTableRateWithPOfThetaOneOverF) {
    const Expect ex = GetParam();
    State s;
    s.shape = StapleShape::make(4.0, ex.drag);
    s.L = 20.0;
    s.position = {Eigen::Vector2d(0.0, 0.0)};
    s.theta = {0.4};
    const double gdot = 0.8;
    Flow flow;
    flow.shear_rate = gdot;
    flow.L0 = s.L;
    // Four half turns by the table's rate.
    const double T = 4 * pi / (gdot * ex.ratio);
    const int n = 40000;
    const double h = T / n;
    ForceField ff(s.shape, 0.5);
    Integrator integ(Method::rk4, ff);
    const int bins = 18;
    std::vector<double> hist(bins, 0.0);
    double abs_rate = 0;
    for (int k = 1; k <= n; ++k) {
        const double before = s.theta[0];
        integ.step(s, flow, k * h - s.time, k * h);
        abs_rate += std::abs(s.theta[0] - before);
        // The angle mid-step, folded into [0, pi) (f has period pi).
        double mid = 0.5 * (before + s.theta[0]);
        mid -= pi * std::floor(mid / pi);
        hist[std::min(bins - 1, static_cast<int>(mid / pi * bins))] += 1.0 / n;
    }
    EXPECT_LT(s.theta[0], 0.4);  // it turns clockwise for gamma-dot > 0
    EXPECT_NEAR((0.4 - s.theta[0]) / (gdot * T), ex.ratio, 1e-4);
    EXPECT_NEAR(abs_rate / (gdot * T), ex.ratio, 1e-4);
    EXPECT_NEAR(s.position[0].norm(), 0.0, 1e-12);  // at y = 0 the flow does not move it
    // P(theta) = (ratio / pi) / f(theta) on [0, pi), with the table's C.
    auto f = [&](double th) { return 0.5 * (1 - ex.C * std::cos(2 * th)); };
    for (int b = 0; b < bins; ++b) {
        double want = 0;
        const int q = 400;
        for (int k = 0; k < q; ++k) {
            const double th = pi * (b + (k + 0.5) / q) / bins;
            want += ex.ratio / pi / f(th) * (pi / bins / q);
        }
        EXPECT_NEAR(hist[b], want, 0.01 * want) << "bin " << b;
    }
}

INSTANTIATE_TEST_SUITE_P(DragModels, IsolatedShear,
                         ::testing::Values(Expect{DragModel::thin_rod, 0.573689, 0.409537},
                                           Expect{DragModel::area, 0.505948, 0.431282}),
                         [](const ::testing::TestParamInfo<Expect>& info) { return to_string(info.param.drag); });

TEST(IsolatedShear, ThroughRunScene) {
    // The same through a scene: strain 7.671 per half turn (thin_rod), two half turns.
    const auto dir = test::scratch_dir("isolated_scene");
    test::write_text(dir / "one.xyz",
                     "1\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Time=0 Strain=0\n"
                     "St 0 0 0 1.0\n");
    const double ratio = 0.409537;
    const std::string strain_text = std::to_string(2 * pi / ratio);
    const double strain = std::stod(strain_text);
    const std::string text =
        "[system]\nstate = \"one.xyz\"\n[integrator]\nmethod = \"rk4\"\ndt = 0.01\n"
        "[[stage]]\nprotocol = \"shear\"\nrate = 0.5\nstrain = " +
        strain_text + "\n[output]\ndir = \"out\"\n";
    const Scene scene = parse_scene(text, (dir / "scene.toml").string(), dir);
    RunOptions opt;
    const RunSummary sum = run_scene(scene, opt);
    ASSERT_EQ(sum.status, "ok");
    EXPECT_NEAR(sum.final_state.strain, strain, 1e-9);
    EXPECT_NEAR((1.0 - sum.final_state.theta[0]) / strain, ratio, 1e-4);
}

}  // namespace
}  // namespace staples
