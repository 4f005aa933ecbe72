#include "record_cadence.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace staples::ui {

RecordCadence::RecordCadence(Clock clock, double every) : clock_(clock), every_(every) { restart(); }

void RecordCadence::restart() {
    trigger_ = Trigger::every(clock_, every_);
    origin_.reset();
    previous_.reset();
    slot_ = 0;
}

bool RecordCadence::take(double time, double strain) {
    const double value = clock_ == Clock::strain ? strain : time;
    // A reset of the system starts the time again from 0: so does the grid.
    if (clock_ == Clock::time && previous_ && value < *previous_) restart();
    Moment m;
    m.time = time;
    m.strain = strain;
    const bool fire = trigger_(m);
    const double moved = previous_ ? std::abs(value - *previous_) : 0.0;
    previous_ = value;
    if (!fire) return false;
    ++taken_;
    if (!origin_) {
        origin_ = value;
        slot_ = 0;
        return true;
    }
    // The slot of the trigger's grid this frame stands for (the same slack as the
    // trigger's); the slots between the last frame's and this one had no frame.
    const double slack = 1e-6 * (moved > 0 ? std::min(every_, moved) : every_);
    const long slot = static_cast<long>(std::floor((std::abs(value - *origin_) + slack) / every_));
    dropped_ += std::max(0L, slot - slot_ - 1);
    slot_ = std::max(slot, slot_ + 1);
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
