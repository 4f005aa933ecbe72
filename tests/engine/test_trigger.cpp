// The one trigger type of every writer (trigger.hpp): grids in time, strain, phi and
// wall seconds, windows, events and their combinations, and their checkpoints.
#include "trigger.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

namespace staples {
namespace {

Moment at_time(double t) {
    Moment m;
    m.time = t;
    return m;
}

// The times at which `trigger` fires over t = t0, t0 + dt, ..., t1 (t computed as t0 + n dt).
std::vector<double> fires(Trigger& trigger, double t0, double t1, double dt) {
    std::vector<double> out;
    const long n = std::lround((t1 - t0) / dt);
    for (long k = 0; k <= n; ++k) {
        const double t = t0 + static_cast<double>(k) * dt;
        if (trigger(at_time(t))) out.push_back(t);
    }
    return out;
}

TEST(Trigger, FixedOriginFiresOnePeriodAfterItThroughRounding) {
    Trigger t = Trigger::every(Clock::time, 1.0, 0.0);
    const std::vector<double> f = fires(t, 0.0, 10.0, 0.02);  // 0.02 is not exact in binary
    ASSERT_EQ(f.size(), 10u);
    for (std::size_t k = 0; k < f.size(); ++k) EXPECT_NEAR(f[k], static_cast<double>(k + 1), 1e-9);
    EXPECT_DOUBLE_EQ(t.next_time(), 11.0);
}

TEST(Trigger, WithoutOriginTheFirstInstantIsTheOrigin) {
    Trigger t = Trigger::every(Clock::time, 1.0);
    EXPECT_TRUE(std::isinf(t.next_time()));
    const std::vector<double> f = fires(t, 5.0, 15.0, 0.02);
    ASSERT_EQ(f.size(), 11u);  // t = 5, 6, ..., 15
    EXPECT_DOUBLE_EQ(f.front(), 5.0);
    EXPECT_NEAR(f.back(), 15.0, 1e-9);
}

TEST(Trigger, ALongStepFiresOnceAndKeepsTheGrid) {
    Trigger t = Trigger::every(Clock::time, 1.0, 0.0);
    EXPECT_FALSE(t(at_time(0.0)));
    EXPECT_TRUE(t(at_time(2.5)));          // passes 1 and 2: one fire
    EXPECT_DOUBLE_EQ(t.next_time(), 3.0);  // the grid, not 2.5 + 1
    EXPECT_FALSE(t(at_time(2.9)));
    EXPECT_TRUE(t(at_time(3.0)));
}

// The points of the grid a fire passed over (the viewer's recording counts them as
// dropped frames); the first fire and the other kinds skip none.
TEST(Trigger, SkippedCountsTheGridPointsALongStepPassedOver) {
    Trigger t = Trigger::every(Clock::time, 1.0);
    EXPECT_TRUE(t(at_time(0.0)));  // the origin
    EXPECT_EQ(t.skipped(), 0);
    EXPECT_TRUE(t(at_time(3.5)));  // passes 1, 2 and 3: fires once for 3
    EXPECT_EQ(t.skipped(), 2);
    EXPECT_TRUE(t(at_time(4.0)));
    EXPECT_EQ(t.skipped(), 0);
    EXPECT_FALSE(t(at_time(4.5)));
    EXPECT_EQ(t.skipped(), 0);
    Trigger any = Trigger::any_of({Trigger::at_start(), Trigger::every(Clock::time, 1.0, 0.0)});
    EXPECT_TRUE(any(at_time(5.0)));
    EXPECT_EQ(any.skipped(), 0);
}

TEST(Trigger, ZeroPeriodNeverFires) {
    Trigger t = Trigger::every(Clock::time, 0.0, 0.0);
    EXPECT_FALSE(t.can_fire());
    EXPECT_TRUE(fires(t, 0.0, 1.0, 0.1).empty());
    EXPECT_FALSE(Trigger::never().can_fire());
    EXPECT_TRUE(Trigger::always()(at_time(3.0)));
}

TEST(Trigger, StrainCountsTheMagnitudeFromTheOriginAndPhiIsAClock) {
    Trigger s = Trigger::every(Clock::strain, 0.5);
    Moment m;
    m.strain = 1.0;
    EXPECT_TRUE(s(m));
    m.strain = 1.4;
    EXPECT_FALSE(s(m));
    m.strain = 1.5;
    EXPECT_TRUE(s(m));
    Trigger back = Trigger::every(Clock::strain, 0.5);
    m.strain = 0.0;
    EXPECT_TRUE(back(m));
    m.strain = -0.5;  // sheared the other way
    EXPECT_TRUE(back(m));
    Trigger phi = Trigger::every(Clock::phi, 0.01, 0.30);
    int count = 0;
    for (int k = 0; k <= 100; ++k) {
        Moment p;
        p.phi = 0.30 + 0.0005 * k;  // to 0.35
        count += phi(p);
    }
    EXPECT_EQ(count, 5);
}

TEST(Trigger, WindowsAndAllOf) {
    // Every 0.5 inside 1.95 <= t <= 4.05: the grid starts at the window's first instant.
    Trigger t = Trigger::all_of({Trigger::window(Clock::time, 1.95, 4.05), Trigger::every(Clock::time, 0.5)});
    const std::vector<double> f = fires(t, 0.0, 6.0, 0.1);
    ASSERT_EQ(f.size(), 5u);
    EXPECT_NEAR(f.front(), 2.0, 1e-9);
    EXPECT_NEAR(f.back(), 4.0, 1e-9);
    Trigger strain_window = Trigger::window(Clock::abs_strain, 0.1, 0.2);
    Moment m;
    m.strain = -0.15;
    EXPECT_TRUE(strain_window(m));
    m.strain = 0.25;
    EXPECT_FALSE(strain_window(m));
}

TEST(Trigger, EventsAndAnyOf) {
    Trigger t = Trigger::any_of({Trigger::at_start(), Trigger::every(Clock::time, 1.0, 0.0), Trigger::at_leg_end()});
    Moment m = at_time(0.0);
    m.start = true;
    EXPECT_TRUE(t(m));
    EXPECT_FALSE(t(at_time(0.3)));
    Moment end = at_time(0.7);
    end.leg_end = true;
    EXPECT_TRUE(t(end));
    EXPECT_TRUE(t(at_time(1.0)));  // the grid was asked at the leg end too, and kept
    Trigger not_start = Trigger::none_of(Trigger::at_start());
    EXPECT_FALSE(not_start(m));
    EXPECT_TRUE(not_start(at_time(1.0)));
    Moment stop = at_time(2.0);
    stop.stop = true;
    EXPECT_TRUE(Trigger::at_stop()(stop));
    EXPECT_FALSE(Trigger::at_stop()(at_time(2.0)));
}

TEST(Trigger, WallSecondsCountFromTheLastFireOfTheWholeTrigger) {
    Trigger wall = Trigger::every(Clock::wall, 10.0);
    auto ask = [](Trigger& t, double time, double seconds) {
        Moment m = at_time(time);
        m.wall = seconds;
        return t(m);
    };
    EXPECT_FALSE(ask(wall, 0, 5));
    EXPECT_TRUE(ask(wall, 0, 10));
    EXPECT_FALSE(ask(wall, 0, 15));
    EXPECT_TRUE(ask(wall, 0, 20));
    // A checkpoint by simulated time restarts the wall clock too.
    Trigger both = Trigger::any_of({Trigger::every(Clock::time, 3.0, 0.0), Trigger::every(Clock::wall, 10.0)});
    EXPECT_TRUE(ask(both, 3.0, 8.0));
    EXPECT_FALSE(ask(both, 4.0, 12.0));  // 4 s since the last fire
    EXPECT_TRUE(ask(both, 5.0, 18.0));
}

TEST(Trigger, SavedGridsGoOnAfterLoad) {
    auto make = [] {
        return Trigger::any_of({Trigger::every(Clock::time, 0.7, 0.0), Trigger::every(Clock::abs_strain, 0.3)});
    };
    Trigger a = make();
    for (int k = 0; k < 137; ++k) {
        Moment m = at_time(0.01 * k);
        m.strain = 0.004 * k;
        a(m);
    }
    std::ostringstream out;
    a.save(out);
    Trigger b = make();
    std::istringstream in(out.str());
    b.load(in);
    EXPECT_DOUBLE_EQ(a.next_time(), b.next_time());
    for (int k = 137; k < 400; ++k) {
        Moment m = at_time(0.01 * k);
        m.strain = 0.004 * k;
        EXPECT_EQ(a(m), b(m)) << k;
    }
    // A copy is independent of its original.
    Trigger c = a;
    Moment late = at_time(100.0);
    EXPECT_TRUE(c(late));
    EXPECT_TRUE(a(late));
}

}  // namespace
}  // namespace staples
