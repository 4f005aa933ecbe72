#include "record_cadence.hpp"

#include <cstdio>

namespace staples::ui {

RecordCadence::RecordCadence(Clock clock, double every) : clock_(clock), every_(every) { restart(); }

void RecordCadence::restart() {
    trigger_ = Trigger::every(clock_, every_);
    previous_.reset();
}

bool RecordCadence::take(double time, double strain) {
    const double value = clock_ == Clock::strain ? strain : time;
    // A reset of the system starts the time again from 0: so does the grid.
    if (clock_ == Clock::time && previous_ && value < *previous_) restart();
    previous_ = value;
    Moment m;
    m.time = time;
    m.strain = strain;
    if (!trigger_(m)) return false;
    ++taken_;
    // The points of the trigger's grid this frame passed over had no frame.
    dropped_ += trigger_.skipped();
    return true;
}

std::string RecordCadence::dropped_message() const {
    if (dropped_ == 0) return "";
    char text[160];
    std::snprintf(text, sizeof text, "recording: %ld frame%s dropped (speed too high for 1 frame per %g %s)", dropped_,
                  dropped_ == 1 ? "" : "s", every_, clock_ == Clock::strain ? "strain" : "t");
    return text;
}

}  // namespace staples::ui
