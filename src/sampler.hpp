#pragma once
/// \file sampler.hpp
/// The run loop's view of the paper's observables: something that samples the state at
/// its own cadence and writes its results at the end.

#include "forces.hpp"
#include "state.hpp"

#include <filesystem>
#include <istream>
#include <ostream>

namespace staples {

/// What a sample sees: the state, its contact report (forces, torques, contacts) and
/// the background flow's rates at that instant.
struct SampleContext {
    const State& state;
    const ContactReport& report;
    double shear_rate = 0.0;
    double compression_rate = 0.0;
};

/// Accumulates observables over a run.
class Sampler {
public:
    virtual ~Sampler() = default;
    /// True when a sample should be taken now (the run loop then computes the report).
    virtual bool due(double time, double strain, double packing_fraction) = 0;
    /// Takes one sample.
    virtual void sample(const SampleContext& context) = 0;
    /// Writes results into the output directory (also after a failed run).
    virtual void finish(const std::filesystem::path& out_dir) = 0;
    /// Number of samples taken.
    virtual long samples() const = 0;
    /// Writes everything accumulated so far (cadence included) as whitespace-separated
    /// tokens for a checkpoint (checkpoint.hpp: ckpt::put writes doubles bit-exactly).
    virtual void save(std::ostream& out) const = 0;
    /// Restores what `save` wrote, replacing the current contents; throws InputError
    /// (via the ckpt::get readers) on malformed input.
    virtual void load(std::istream& in) = 0;
};

}  // namespace staples
