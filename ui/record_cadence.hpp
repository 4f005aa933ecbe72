#pragma once
/// \file record_cadence.hpp
/// When the viewer's recording takes a video frame: once per `every` of the simulation's
/// clock (time t or strain), counted from the first frame, and at most once per drawn
/// frame. The decision is the project's Trigger::every (trigger.hpp, the cadence of
/// `staples run`'s writers); when the clock moved more than one interval between two
/// drawn frames (the speed is too high for the chosen interval) the frame is written
/// once and the intervals skipped (Trigger::skipped) are counted as dropped, instead of
/// the frame being repeated once per interval.

#include "staples/trigger.hpp"

#include <optional>
#include <string>

namespace staples::ui {

class RecordCadence {
public:
    /// `clock` is Clock::time or Clock::strain; `every` > 0 in that clock's units.
    RecordCadence(Clock clock, double every);

    /// Asked once per drawn frame showing a new snapshot with these clocks: true when
    /// that frame goes into the movie (the first one always does).
    bool take(double time, double strain);

    long taken() const { return taken_; }
    /// Intervals of the clock that passed without a frame of their own.
    long dropped() const { return dropped_; }
    Clock clock() const { return clock_; }
    double every() const { return every_; }

    /// "" while nothing was dropped, else e.g.
    /// "recording: 37 frames dropped (speed too high for 1 frame per 0.5 t)".
    std::string dropped_message() const;

private:
    void restart();

    Clock clock_;
    double every_;
    Trigger trigger_;
    std::optional<double> previous_;  // the clock at the last frame asked (a reset goes back)
    long taken_ = 0, dropped_ = 0;
};

}  // namespace staples::ui
