// The viewer recording's cadence (ui/record_cadence.hpp) with a fake clock: the drawn
// frames are calls with made-up simulation times, so nothing here is timed.
#include "record_cadence.hpp"

#include <gtest/gtest.h>

using staples::Clock;
using staples::ui::RecordCadence;

TEST(RecordCadence, AJumpOfAThousandIntervalsWritesOneFrameAndCountsTheRestDropped) {
    RecordCadence cadence(Clock::time, 0.5);
    EXPECT_TRUE(cadence.take(10.0, 0.0));  // the first drawn frame starts the movie
    EXPECT_EQ(cadence.dropped_message(), "");
    EXPECT_TRUE(cadence.take(10.0 + 1000 * 0.5, 0.0));
    EXPECT_EQ(cadence.taken(), 2);
    EXPECT_EQ(cadence.dropped(), 999);
    EXPECT_EQ(cadence.dropped_message(), "recording: 999 frames dropped (speed too high for 1 frame per 0.5 t)");
}

TEST(RecordCadence, SlowerThanTheIntervalTakesAFrameEachIntervalAndDropsNone) {
    RecordCadence cadence(Clock::time, 0.5);
    long taken = 0;
    // dt = 0.1 (rounded as a stepper would add it): a frame every fifth drawn frame.
    double t = 0.0;
    for (int k = 0; k <= 100; ++k, t += 0.1) taken += cadence.take(t, 0.0);
    EXPECT_EQ(taken, 21);  // t = 0, 0.5, ..., 10
    EXPECT_EQ(cadence.dropped(), 0);
}

TEST(RecordCadence, DroppedCountsKeepTheGridOfTheFirstFrame) {
    RecordCadence cadence(Clock::time, 1.0);
    EXPECT_TRUE(cadence.take(0.0, 0.0));
    EXPECT_TRUE(cadence.take(3.5, 0.0));  // slots 1 and 2 passed without a frame
    EXPECT_EQ(cadence.dropped(), 2);
    EXPECT_FALSE(cadence.take(3.9, 0.0));  // still slot 3
    EXPECT_TRUE(cadence.take(4.0, 0.0));   // slot 4, on the grid from 0, not from 3.5
    EXPECT_EQ(cadence.dropped(), 2);
    EXPECT_EQ(cadence.taken(), 3);
}

TEST(RecordCadence, TheStrainClockCountsStrainEitherWay) {
    RecordCadence cadence(Clock::strain, 0.01);
    EXPECT_TRUE(cadence.take(0.0, 0.2));
    EXPECT_FALSE(cadence.take(5.0, 0.205));  // time is not this clock
    EXPECT_TRUE(cadence.take(6.0, 0.15));    // five intervals of negative shear
    EXPECT_EQ(cadence.dropped(), 4);
    EXPECT_EQ(cadence.dropped_message(), "recording: 4 frames dropped (speed too high for 1 frame per 0.01 strain)");
}

TEST(RecordCadence, AResetOfTheTimeStartsTheGridAgain) {
    RecordCadence cadence(Clock::time, 1.0);
    EXPECT_TRUE(cadence.take(50.0, 0.0));
    EXPECT_TRUE(cadence.take(0.0, 0.0));  // the system was reset: t starts again
    EXPECT_FALSE(cadence.take(0.5, 0.0));
    EXPECT_TRUE(cadence.take(1.0, 0.0));
    EXPECT_EQ(cadence.dropped(), 0);
}
