// The [observables] table of a scene turned into a Sampler that measures the paper's
// quantities at its own cadence and writes one CSV per observable (with block-averaged
// error bars), samples.csv (the per-sample scalar series) and observables.json (the
// scalar means, for sweeps) at the end of the run.
//
// [observables] keys (all optional except one of every / every_strain):
//   select        = ["p_theta", "order", "g_m", "c_y", "omega", "c_omega", "fabric", "stress"]
//                   (default: all of them)
//   every         = time between samples (0: every step)
//   every_strain  = |strain| between samples (0: every step)
//   start_time, end_time      sampling window in time (default: whole run)
//   start_strain, end_strain  sampling window in |strain| (accumulated, unreduced)
//   during        = "shear" | "compress" | "relax" | "any" (default "any"): samples taken
//                   while another protocol runs are dropped
//   block         = samples per block for the error bars (default 0: 20 blocks)
//   theta_bins    = bins of P(theta) on [0, 2 pi) (default 72)
//   bin_width     = width of the correlation bins (default 2, i.e. 2D)
//   r_max         = largest separation of the correlations (default 0: L/2)
//   strip         = half-width in y of the pairs C_y(x) uses (default 1, i.e. D)
//   strain_window = width of the p(gamma) windows (default 5, the paper's)
//   min_pairs, min_pair_density = a correlation bin with fewer pairs (over all samples),
//                   or fewer than this fraction of the pairs uniformly placed centres
//                   would give, is flagged `sparse` and left out of xi (default 100, 0.1)
//   min_pair_distance = pairs of centres closer than this are left out of g_m, c_y and

#include "observables.hpp"

#include "checkpoint.hpp"
#include "error.hpp"
#include "io.hpp"
#include "observables_blocks.hpp"
#include "paper_angles.hpp"
#include "paper_correlations.hpp"
#include "paper_fabric.hpp"
#include "paper_rotation.hpp"
#include "paper_settings.hpp"
#include "paper_stress.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace staples {
namespace {

using namespace paper;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The tagged parts of the record (paper_observable.hpp), in their order.
constexpr std::pair<RecordPart, const char*> tagged_parts[] = {{RecordPart::pooled_pairs, "pooled-pairs"},
                                                               {RecordPart::angle_increments, "angle-increments"}};

// The [observables] table as a writer: one observable each (paper_*.hpp), driven in turn.
// Their accumulators (BlockSeries) keep memory and checkpoint size from growing with the
// number of samples; samples.csv and stress_windows.csv are appended to as the run goes
// (truncated back on resume). The writer itself keeps the sample count, the shape and
// <phi>, <|shear rate|>.
class PaperObservables final : public Writer {
public:
    PaperObservables(Settings settings, const Scene& scene, OutputSet* outputs)
        : Writer(make_trigger(settings)),
          s_(std::move(settings)),
          out_dir_(scene.out_dir),
          basic_(s_.block),
          own_outputs_(outputs ? nullptr : std::make_unique<OutputSet>()),
          outputs_(outputs ? *outputs : *own_outputs_) {
        // In the order of the record's shares and of samples.csv's columns.
        auto order = std::make_unique<OrderObservable>(s_);
        auto rotation = std::make_unique<RotationObservable>(s_);
        auto g_m = std::make_unique<GmObservable>(s_, *order);
        auto c_omega = std::make_unique<COmegaObservable>(s_, *rotation);
        all_.push_back(std::move(order));
        all_.push_back(std::make_unique<PThetaObservable>(s_));
        all_.push_back(std::move(rotation));
        all_.push_back(std::make_unique<FabricObservable>(s_));
        all_.push_back(std::make_unique<StressObservable>(s_, out_dir_));
        all_.push_back(std::move(g_m));
        all_.push_back(std::make_unique<CyObservable>(s_));
        all_.push_back(std::move(c_omega));
    }

    std::string name() const override { return "observables"; }
    Needs needs() const override { return Needs{true, false, s_.on("omega") || s_.on("c_omega")}; }

    void begin(bool resumed) override {
        if (resumed) return;  // the files hold what was written so far (load truncates them)
        std::string header = "t,strain,phi,rate";
        for (const auto& o : all_) header += o->columns();
        write_file_atomic(outputs_, out_dir_ / "samples.csv", header + "\n", true);
        for (const auto& o : all_) o->begin(out_dir_, outputs_);
    }

    void write(const Instant& in) override {
        const std::string protocol = in.shear_rate != 0 ? "shear" : (in.compression_rate != 0 ? "compress" : "relax");
        if (s_.during != "any" && s_.during != protocol) return;
        const State& st = in.state;
        const int n = st.size();
        if (n == 0) return;
        shape_ = st.shape;
        has_shape_ = true;
        const double r_max = s_.r_max > 0 ? std::min(s_.r_max, 0.5 * st.L) : 0.5 * st.L;
        const PaperSample sample(in, st.box(), r_max, s_.step_rates);
        ++samples_;
        const double phi = st.packing_fraction();
        basic_.add({phi, std::abs(in.shear_rate)});
        std::string row = fmt(st.time) + "," + fmt(st.strain) + "," + fmt(phi) + "," + fmt(in.shear_rate);
        for (const auto& o : all_) o->sample(sample, row);
        append_file(out_dir_ / "samples.csv", row + "\n");
    }

    void finish(const Instant&) override {
        nlohmann::json j;
        j["warnings"] = nlohmann::json::array();  // one line per flagged curve (correlations)
        j["samples"] = samples_;
        j["block"] = basic_.block();
        nlohmann::json sel = nlohmann::json::array();
        for (const auto& o : s_.select) sel.push_back(o);
        j["select"] = sel;
        const double rate = samples_ > 0 ? basic_.estimate(1).mean : nan;
        j["shear_rate"] = json_number(rate);
        if (samples_ > 0) {
            // The standard error of independent samples is not kept (it would need every
            // sample); phi_err is the blocked error, as every other.
            const BlockEstimate phi = basic_.estimate(0);
            j["phi"] = json_number(phi.mean);
            j["phi_err"] = json_number(phi.error);
        }
        const PaperReport report{out_dir_, j, outputs_, samples_, rate, has_shape_ ? &shape_ : nullptr};
        for (const auto& o : all_) o->finish(report);
        write_file_atomic(outputs_, out_dir_ / "observables.json", j.dump(2) + "\n", true);
    }

    long written() const override { return samples_; }

    // Checkpoints: the trigger's grid, the files' lengths, then the record's parts
    // (paper_observable.hpp), each observable writing its own share.
    void save(std::ostream& out) const override {
        using ckpt::put;
        Writer::save(out);
        put(out, file_bytes(out_dir_ / "samples.csv"));
        for (const auto& o : all_) o->save(RecordPart::file_lengths, out);
        put(out, has_shape_);
        put(out, shape_.A);
        put(out, shape_.drag == DragModel::area);
        put(out, samples_);
        out << '\n';
        basic_.save(out);
        out << '\n';
        for (RecordPart part : {RecordPart::series, RecordPart::curves, RecordPart::window})
            for (const auto& o : all_) o->save(part, out);
        for (const auto& [part, tag] : tagged_parts) {
            out << '\n';
            put(out, std::string(tag));
            for (const auto& o : all_) o->save(part, out);
        }
    }

    void load(std::istream& in) override {
        using ckpt::get;
        Writer::load(in);
        const long long samples_bytes = ckpt::integer(in, 0, 1LL << 62);
        for (const auto& o : all_) o->load(RecordPart::file_lengths, in);
        get(in, has_shape_);
        const double A = ckpt::real(in);
        bool area = false;
        get(in, area);
        if (has_shape_) {
            if (!(A > 0) || !std::isfinite(A) || A > 1e6) throw InputError("checkpoint: observables: bad shape");
            shape_ = StapleShape::make(A, area ? DragModel::area : DragModel::thin_rod);
        }
        get(in, samples_);
        basic_.load(in);
        for (RecordPart part : {RecordPart::series, RecordPart::curves, RecordPart::window})
            for (const auto& o : all_) o->load(part, in);
        // A record without a tagged part (an older staples' checkpoint): its sums start
        // empty here and cover the samples from now on (observables.json says how many).
        while ((in >> std::ws) && in.peek() != std::char_traits<char>::eof()) {
            const std::string tag = ckpt::word(in);
            const auto* t = std::find_if(std::begin(tagged_parts), std::end(tagged_parts),
                                         [&](const auto& p) { return tag == p.second; });
            if (t == std::end(tagged_parts)) throw InputError("checkpoint: observables: unknown section '" + tag + "'");
            for (const auto& o : all_) o->load(t->first, in);
        }
        truncate_file(out_dir_ / "samples.csv", samples_bytes);
        for (const auto& o : all_) o->restore_files(out_dir_);
    }

private:
    static Trigger make_trigger(const Settings& s) {
        const bool by_time = std::isfinite(s.every);
        const double every = by_time ? s.every : s.every_strain;
        Trigger grid = every > 0 ? Trigger::every(by_time ? Clock::time : Clock::abs_strain, every) : Trigger::always();
        // Not at the run's first instant: samples follow steps.
        return Trigger::all_of({Trigger::none_of(Trigger::at_start()),
                                Trigger::window(Clock::time, s.start_time, s.end_time),
                                Trigger::window(Clock::abs_strain, s.start_strain, s.end_strain), std::move(grid)});
    }

    Settings s_;
    std::filesystem::path out_dir_;
    StapleShape shape_;
    bool has_shape_ = false;
    long samples_ = 0;
    BlockSeries basic_;                       // phi, |shear rate|
    std::unique_ptr<OutputSet> own_outputs_;  // without a run
    OutputSet& outputs_;                      // the run's files
    std::vector<std::unique_ptr<PaperObservable>> all_;
};

}  // namespace

std::unique_ptr<Writer> make_observables(const toml::table& table, const Scene& scene, OutputSet* outputs) {
    return std::make_unique<PaperObservables>(read_settings(table, scene), scene, outputs);
}

}  // namespace staples
