#include "run_writers.hpp"

#include "checkpoint.hpp"
#include "error.hpp"
#include "io.hpp"
#include "output_dir.hpp"
#include "run.hpp"
#include "snapshot_builder.hpp"
#include "trajectory_export.hpp"

#include <algorithm>
#include <cstdio>

namespace staples {

namespace {

std::string fmt(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.12g", x);
    return buf;
}

Trigger with_start(double every, double t0) {
    std::vector<Trigger> parts{Trigger::at_start()};
    if (every > 0) parts.push_back(Trigger::every(Clock::time, every, t0));
    return Trigger::any_of(std::move(parts));
}

class MeasurementRows final : public Writer {
public:
    MeasurementRows(const Scene& scene, double t0, OutputSet& outputs)
        : Writer(Trigger::any_of({with_start(scene.every, t0), Trigger::at_leg_end()})),
          scene_(scene),
          outputs_(outputs),
          path_(scene.out_dir / "measurements.csv") {}
    std::string name() const override { return "measurements"; }
    Needs needs() const override { return Needs{scene_.needs_contacts(), false}; }
    bool lands() const override { return true; }
    void begin(bool resumed) override {
        if (resumed) return;  // the file holds the rows written so far
        std::string header;
        for (std::size_t k = 0; k < scene_.columns.size(); ++k) header += (k ? "," : "") + scene_.columns[k];
        write_file_atomic(outputs_, path_, header + "\n");
    }
    void write(const Instant& in) override {
        const MeasurementCounters counters{in.counters.rebuilds, in.counters.evaluations, in.counters.dt};
        std::string row;
        for (std::size_t k = 0; k < scene_.columns.size(); ++k)
            row += (k ? "," : "") + fmt(measurement_value(scene_.columns[k], in.state, in.report, counters));
        append_file(path_, row + "\n");
    }
    // The rows a checkpoint counts are on disk before it is.
    void save(std::ostream& out) const override {
        Writer::save(out);
        sync_file(path_);
        ckpt::put(out, file_bytes(path_));
    }
    void load(std::istream& in) override {
        Writer::load(in);
        truncate_file(path_, ckpt::integer(in, 0, 1LL << 62));
    }

private:
    const Scene& scene_;
    OutputSet& outputs_;
    std::filesystem::path path_;
};

class TrajectoryFrames final : public Writer {
public:
    TrajectoryFrames(const Scene& scene, double t0, OutputSet& outputs)
        : Writer(scene.trajectory_every > 0 ? with_start(scene.trajectory_every, t0) : Trigger::never()),
          scene_(scene),
          outputs_(outputs),
          path_(scene.out_dir / "trajectory.xyz") {}
    std::string name() const override { return "trajectory"; }
    // With [output] trajectory_omega, theta-dot_i as the renderer's omega colour computes it.
    Needs needs() const override { return Needs{scene_.trajectory_omega, false}; }
    bool lands() const override { return true; }
    void begin(bool resumed) override {
        if (on() && !resumed) write_file_atomic(outputs_, path_, "");
    }
    void write(const Instant& in) override {
        ExtraColumns extra;
        if (scene_.trajectory_omega) extra.angular_velocity = angular_velocities(in.state, *in.report, in.shear_rate);
        append_frame(outputs_, path_, in.state, extra);
    }
    void save(std::ostream& out) const override {
        Writer::save(out);
        if (on()) sync_file(path_);
        ckpt::put(out, on() ? file_bytes(path_) : 0LL);
    }
    void load(std::istream& in) override {
        Writer::load(in);
        const long long bytes = ckpt::integer(in, 0, 1LL << 62);
        if (on()) truncate_file(path_, bytes);
    }
    void finish(const Instant&) override {
        if (!on()) return;
        for (const std::string& format : scene_.trajectory_formats) {
            const std::filesystem::path out =
                scene_.out_dir / (format == "gsd" ? "trajectory.gsd" : "trajectory.ovito.xyz");
            write_trajectory_as(read_trajectory(path_), format, out);
            outputs_.note(out);
        }
    }

private:
    bool on() const { return scene_.trajectory_every > 0; }
    const Scene& scene_;
    OutputSet& outputs_;
    std::filesystem::path path_;
};

class SinkFrames final : public Writer {
public:
    explicit SinkFrames(FrameSink& sink) : sink_(sink) {}
    std::string name() const override { return "sink"; }
    Needs needs() const override { return Needs{sink_.needs_contacts(), true}; }
    void write(const Instant& in) override {
        sink_.consume(sink_.needs_contacts() ? *in.snapshot_with_contacts : *in.snapshot);
    }
    void save(std::ostream& out) const override { sink_.save(out); }
    void load(std::istream& in) override { sink_.load(in); }
    void finish(const Instant&) override { sink_.finish(); }
    Trigger& trigger() override { return sink_.trigger(); }
    const Trigger& trigger() const override { return sink_.trigger(); }

private:
    FrameSink& sink_;
};

}  // namespace

std::unique_ptr<Writer> make_measurement_writer(const Scene& scene, double t0, OutputSet& outputs) {
    return std::make_unique<MeasurementRows>(scene, t0, outputs);
}
std::unique_ptr<Writer> make_trajectory_writer(const Scene& scene, double t0, OutputSet& outputs) {
    return std::make_unique<TrajectoryFrames>(scene, t0, outputs);
}
std::unique_ptr<Writer> make_sink_writer(FrameSink& sink) { return std::make_unique<SinkFrames>(sink); }

namespace {

std::string duration_text(double seconds) {
    char buf[64];
    if (seconds < 120)
        std::snprintf(buf, sizeof buf, "%.0f s", seconds);
    else if (seconds < 7200)
        std::snprintf(buf, sizeof buf, "%.0f min", seconds / 60);
    else
        std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
    return buf;
}

// Progress on stderr: a live line redrawn in place on a terminal; elsewhere (nohup, Slurm,
// CI logs) a plain line when the run starts and one every `every` seconds after.
class ProgressLine final : public Writer {
public:
    ProgressLine(const ProgressSettings& s, std::FILE* out)
        : Writer(s.mode == ProgressMode::none       ? Trigger::never()
                 : s.mode == ProgressMode::terminal ? Trigger::every(Clock::wall, 0.5)
                                                    : Trigger::every(Clock::wall, s.every)),
          settings_(s),
          out_(out) {}
    std::string name() const override { return "progress"; }
    void begin(bool) override {
        if (settings_.mode != ProgressMode::lines) return;
        std::fprintf(out_, "staples: started %s\n", settings_.description.c_str());
        std::fflush(out_);
    }
    void write(const Instant& in) override {
        const double fraction = in.done, wall = in.moment.wall;
        const double eta = fraction > 0 ? wall * (1 - fraction) / fraction : 0;
        const double rate = static_cast<double>(in.counters.steps - settings_.first_steps) / std::max(wall, 1e-9);
        const bool shear = in.shear_rate != 0.0;
        const double clock = shear ? in.state.strain : in.moment.phi;
        if (settings_.mode == ProgressMode::terminal) {
            std::fprintf(out_, "\r%5.1f%%  ETA %6.0fs  t=%-10.4g %s=%-8.5g  %6.0f steps/s   ", 100 * fraction, eta,
                         in.state.time, shear ? "strain" : "phi", clock, rate);
            shown_ = true;
        } else {
            std::fprintf(out_, "staples: %.1f%% done, ETA %s, t = %.6g, %s = %.6g, %.0f steps/s, %.0f s elapsed\n",
                         100 * fraction, duration_text(eta).c_str(), in.state.time, shear ? "strain" : "phi", clock,
                         rate, wall);
        }
        std::fflush(out_);
    }
    // The live line ends with the run; nothing of it goes into a checkpoint (the wall
    // clock restarts with a resumed run).
    void finish(const Instant&) override {
        if (shown_) std::fprintf(out_, "\n");
        shown_ = false;
    }

private:
    ProgressSettings settings_;
    std::FILE* out_;
    bool shown_ = false;
};

}  // namespace

std::unique_ptr<Writer> make_progress_writer(const ProgressSettings& settings, std::FILE* out) {
    return std::make_unique<ProgressLine>(settings, out);
}

}  // namespace staples
