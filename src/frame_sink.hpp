#pragma once
/// \file frame_sink.hpp
/// The run loop's only view of a renderer: something that wants snapshots at a cadence.
/// It lets `staples run` render while it simulates without the engine knowing about GL.

#include "snapshot.hpp"

#include <istream>
#include <ostream>
#include <string>

namespace staples {

/// What a frame cadence is measured in.
enum class CadenceClock { time, strain, packing_fraction };

/// A consumer of snapshots (a PNG writer, a video encoder). The run loop asks `due`
/// after every step with the current clocks and calls `consume` when it says yes.
class FrameSink {
public:
    virtual ~FrameSink() = default;
    /// True when a frame should be taken at this instant.
    virtual bool due(double time, double strain, double packing_fraction) = 0;
    /// Whether the snapshot given to `consume` must have contacts, z_i and energies.
    virtual bool needs_contacts() const = 0;
    /// Takes one frame.
    virtual void consume(const Snapshot& snapshot) = 0;
    /// Flushes and closes outputs; called once at the end of the run (also after an error).
    virtual void finish() = 0;
    /// Counters for summary.json (contexts created, frames written, renderer name).
    virtual std::string summary_json() const = 0;
    /// Cadence state for a checkpoint, as whitespace-separated tokens (none by default:
    /// a resumed sink then starts its cadence afresh).
    virtual void save(std::ostream& out) const { (void)out; }
    /// Restores what `save` wrote.
    virtual void load(std::istream& in) { (void)in; }
};

}  // namespace staples
