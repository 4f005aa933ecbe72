#pragma once
// One of the paper's observables as the [observables] writer (observables.cpp) drives it:
// it owns its accumulators, adds a sample at each of the writer's instants, writes its
// files and its keys of observables.json at the end, and saves and restores its own
// share of the checkpoint record.

#include "appended_files.hpp"
#include "output_dir.hpp"
#include "paper_settings.hpp"
#include "staple.hpp"
#include "writer.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace staples::paper {

/// One sample: the instant and what several observables share.
struct PaperSample {
    PaperSample(const Instant& in, Box b, double r, bool steps = false)
        : instant(in), state(in.state), report(*in.report), box(b), r_max(r), step_rates(steps) {
        n = state.size();
    }
    const Instant& instant;
    const State& state;
    const ContactReport& report;
    Box box;
    int n = 0;           ///< staples
    double r_max = 0.0;  ///< largest separation of the correlations
    /// theta-dot_i is the step's rate (theta_dot = "step"), not the sampled state's
    bool step_rates = false;
    /// Whether theta-dot_i is known: always for the state's rates, after a step for the
    /// step's.
    bool has_rates() const;
    /// theta-dot_i (observables_rotation.hpp, or the step's rates), computed at its first
    /// use; has_rates() first.
    const std::vector<double>& angular_velocities() const;
    /// <theta-dot_i> over the step that reached the sample, (theta_i - theta_before_i)/h
    /// (NaN where the instant has no step).
    double mean_step_rate() const;

private:
    mutable std::optional<std::vector<double>> rates_;
};

/// What the end of the run hands every observable.
struct PaperReport {
    std::filesystem::path dir;
    nlohmann::json& json;
    OutputSet& outputs;  ///< the run's files (output_dir.hpp): every file written is noted here
    long samples = 0;
    double rate = 0.0;                   ///< mean |shear rate| over the samples (NaN without)
    const StapleShape* shape = nullptr;  ///< the staples' shape (none before the first sample)
};

/// The checkpoint record's parts, in their order in the record. The layout is that of
/// the single writer of earlier staples (whose checkpoints must resume): by kind (every
/// file length, then every block series, ...), so each observable writes and reads its own
/// share of every part, in the writer's order of observables. The tagged parts come after
/// the others, each behind its tag; a record without one (an older staples') still loads.
enum class RecordPart { file_lengths, series, curves, window, pooled_pairs, angle_increments };

class PaperObservable {
public:
    virtual ~PaperObservable() = default;
    /// Its columns of samples.csv (each with a leading comma; none by default).
    virtual std::string columns() const { return ""; }
    /// Called at the start of a run that is not resumed (its files' headers).
    virtual void begin(const std::filesystem::path& dir, OutputSet& outputs) const {
        (void)dir;
        (void)outputs;
    }
    /// Adds the sample; appends its columns' values to `row`.
    virtual void sample(const PaperSample& s, std::string& row) = 0;
    /// Writes its files and keys.
    virtual void finish(const PaperReport& r) = 0;
    /// Its share of a part of the checkpoint record, and back.
    virtual void save(RecordPart part, std::ostream& out) const {
        (void)part;
        (void)out;
    }
    virtual void load(RecordPart part, std::istream& in) {
        (void)part;
        (void)in;
    }
    /// After the whole record loaded: cuts its appended files back to the checkpoint's lengths.
    virtual void restore_files(const std::filesystem::path& dir) const { (void)dir; }
};

// Helpers of the observables' files.
std::string fmt(double x);                             ///< %.10g, "nan" for a non-finite value
std::string csv_row(std::initializer_list<double> v);  ///< fmt of each, comma-separated, with a newline
double json_number(double x);                          ///< NaN (null in JSON) for a non-finite value

}  // namespace staples::paper
