// The Stepper (stepper.hpp): the one object `staples run` and the viewer step through.
// Legs end exactly where they should, fixed steps keep t = t0 + n dt, heun_adaptive
// varies its step and lands on the events it is given, and edits re-anchor the leg.
#include "placement.hpp"
#include "stepper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace staples {
namespace {

State sample_state(int n = 64, double phi = 0.3) {
    return random_sequential_addition(StapleShape::make(4.0, DragModel::thin_rod), n, phi, 3);
}

TEST(Stepper, FixedStepsKeepTheGridAndLandOnTheLegEnd) {
    State s = sample_state();
    StepperSettings set;
    set.dt = 0.03;
    Stepper stepper(s.shape, set);
    // 0.1 is not a multiple of 0.03: the fourth step is shortened to land on 0.1.
    stepper.set_protocol({Leg{0.0, 1e-2, 0.1}, Leg{0.0, 0.0, 0.0}, Leg{2e-3, 0.0, 0.05}}, s);
    std::vector<StepInfo> steps;
    while (!stepper.finished()) steps.push_back(stepper.step(s));
    ASSERT_EQ(steps.size(), 6u);
    EXPECT_EQ(steps[2].leg, 0u);
    EXPECT_DOUBLE_EQ(steps[1].h, 0.03);
    EXPECT_TRUE(steps[3].leg_end);
    EXPECT_EQ(steps[3].leg, 0u);
    EXPECT_NEAR(steps[3].h, 0.01, 1e-15);
    // The empty second leg is skipped; the third starts where the first ended.
    EXPECT_EQ(steps[4].leg, 2u);
    EXPECT_EQ(steps[4].step, 1);
    EXPECT_EQ(s.time, 0.1 + 0.05);
    EXPECT_NEAR(s.strain, 1e-2 * 0.1, 1e-15);
}

TEST(Stepper, ACompressionLegEndsExactlyOnItsPackingFraction) {
    State s = sample_state();
    const double phi0 = s.packing_fraction(), target = 0.35, epsilon = 1e-2;
    StepperSettings set;
    set.dt = 0.05;
    Stepper stepper(s.shape, set);
    stepper.set_protocol({Leg{epsilon, 0.0, std::log(target / phi0) / (2 * epsilon)}, Leg{}}, s);
    while (stepper.leg() == 0) stepper.step(s);
    EXPECT_NEAR(s.packing_fraction(), target, 1e-12);
    EXPECT_FALSE(stepper.finished());  // the open-ended hold
    stepper.begin_leg(s);
    EXPECT_EQ(stepper.flow().compression_rate, 0.0);
}

TEST(Stepper, HeunAdaptiveVariesItsStepAndLandsOnEvents) {
    State s = sample_state(64, 0.3);
    StepperSettings set;
    set.method = Method::heun_adaptive;
    set.dt = 1e-3;
    set.tolerance = 1e-3;
    Stepper stepper(s.shape, set);
    stepper.set_protocol({Leg{0.0, 1e-2, 2.0}}, s);
    std::set<double> sizes;
    const double event = 0.7;
    bool landed = false;
    while (!stepper.finished()) {
        const StepInfo info = stepper.step(s, s.time < event ? event : INFINITY);
        sizes.insert(info.h);
        if (s.time == event) landed = true;
    }
    EXPECT_TRUE(landed);
    EXPECT_EQ(s.time, 2.0);
    EXPECT_GT(sizes.size(), 3u);
    EXPECT_GT(*sizes.rbegin(), 10 * set.dt);  // the controller grew the step
}

TEST(Stepper, AnEditOfTheSettingsReanchorsTheRestOfTheLeg) {
    State s = sample_state();
    StepperSettings set;
    set.dt = 0.02;
    Stepper stepper(s.shape, set);
    stepper.set_protocol({Leg{0.0, 1e-2, 1.0}}, s);
    for (int k = 0; k < 5; ++k) stepper.step(s);
    set.dt = 0.07;
    set.skin = 1.0;
    stepper.set_settings(set, s);
    EXPECT_EQ(stepper.forces().skin(), 1.0);
    const double t = s.time;
    const StepInfo info = stepper.step(s);
    EXPECT_NEAR(info.h, 0.07, 1e-15);
    EXPECT_EQ(s.time, t + 0.07);
    while (!stepper.finished()) stepper.step(s);
    EXPECT_NEAR(s.time, 1.0, 1e-14);
    EXPECT_NEAR(s.strain, 1e-2, 1e-14);
}

}  // namespace
}  // namespace staples
