#pragma once
/// \file frame_sink.hpp
/// The run loop's only view of a renderer: something that wants snapshots on a trigger.
/// It lets `staples run` render while it simulates without the engine knowing about GL.

#include "snapshot.hpp"
#include "trigger.hpp"

#include <istream>
#include <ostream>
#include <string>

namespace staples {

class OutputSet;

/// A consumer of snapshots (a PNG writer, a video encoder). Its trigger (trigger.hpp)
/// says when it takes a frame: the run loop asks it once per instant, as it asks every
/// writer's, and calls `consume` when it fires.
class FrameSink {
public:
    /// Closes nothing: finish() does.
    virtual ~FrameSink() = default;
    /// When frames are taken.
    Trigger& trigger() { return trigger_; }
    /// When frames are taken (read-only).
    const Trigger& trigger() const { return trigger_; }
    /// Asks the trigger about an instant with these clocks (no leg end, not the start).
    bool due(double time, double strain, double packing_fraction) {
        Moment m;
        m.time = time;
        m.strain = strain;
        m.phi = packing_fraction;
        return trigger_(m);
    }
    /// Whether the snapshot given to `consume` must have contacts, z_i and energies.
    virtual bool needs_contacts() const = 0;
    /// Takes one frame.
    virtual void consume(const Snapshot& snapshot) = 0;
    /// Flushes and closes outputs; called once at the end of the run (also after an error).
    virtual void finish() = 0;
    /// Counters for summary.json (contexts created, frames written, renderer name).
    virtual std::string summary_json() const = 0;
    /// Frames taken so far. A checkpoint keeps the count, so that a resumed run numbers
    /// its frames on from there.
    virtual long frames_taken() const { return 0; }
    /// Continues the count from a checkpoint (called before the first frame).
    virtual void resume_frames(long frames) { (void)frames; }
    /// Where the sink notes the files it writes: the run's own set (output_dir.hpp), given
    /// once the sink is open and before its first frame; what it has opened already (a
    /// video file) it notes then.
    virtual void note_outputs_in(OutputSet& outputs) { (void)outputs; }
    /// State for a checkpoint, as whitespace-separated tokens: the trigger's grid and
    /// frames_taken() (the engine writes the tokens; src/frame_sink.cpp).
    void save(std::ostream& out) const;
    /// Restores what `save` wrote; an empty stream (a checkpoint from before sinks saved
    /// anything) leaves the sink as it was made.
    void load(std::istream& in);

protected:
    Trigger trigger_ = Trigger::always();  ///< fires at every instant unless the maker sets another
};

}  // namespace staples
