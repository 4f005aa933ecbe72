#include "frame_writer.hpp"

#include "frame_pattern.hpp"
#include "frame_worker.hpp"
#include "gl_context.hpp"
#include "png_writer.hpp"
#include "scene_renderer.hpp"

#include "staples/error.hpp"
#include "staples/output_dir.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <fstream>
#include <optional>

namespace staples::render {
namespace {

std::atomic<int> contexts_created{0};

void check_directory_writable(const std::filesystem::path& directory) {
    std::error_code error;
    std::filesystem::create_directories(directory, error);
    if (error) throw std::runtime_error("cannot create directory " + directory.string() + ": " + error.message());
    const std::filesystem::path probe = directory / ".staples_write_probe";
    {
        std::ofstream stream(probe);
        if (!stream) throw std::runtime_error("cannot write in directory " + directory.string());
    }
    std::filesystem::remove(probe, error);
}

class FrameWriter final : public FrameSink {
public:
    FrameWriter(const FrameSettings& settings, const std::filesystem::path& out_dir) : settings_(settings) {
        // Frames fall on a grid of the cadence counted from the first frame (trigger.hpp).
        const FrameCadence& c = settings_.cadence;
        trigger_ = c.interval > 0.0 ? Trigger::every(c.clock, c.interval) : Trigger::always();
        open_png(out_dir);
        open_video(out_dir);
        open_renderer();
        open_worker();
    }

    ~FrameWriter() override {
        try {
            finish();
        } catch (...) {
            // finish() reports its errors when the run loop calls it.
        }
    }

    bool needs_contacts() const override {
        const SceneStyle& style = settings_.style;
        return style.contact_network || style.overlay || color_mode_needs_contacts(style.color);
    }

    // Frame n is drawn (and its copy into a pixel buffer started) before frame n - 1 is
    // mapped, and the writing of PNG and video happens on the worker thread; the
    // simulation waits only when the worker's queue is full.
    void consume(const Snapshot& snapshot) override {
        renderer_->draw(snapshot);
        ++frames_;
        if (renderer_->frames_waiting() == SceneRenderer::pixel_buffer_count) hand_oldest_to_worker();
    }

    void finish() override {
        if (finished_) return;
        finished_ = true;
        // Whatever happens, the worker is stopped and the video closed so that it plays.
        std::exception_ptr error;
        try {
            while (renderer_->frames_waiting() > 0) hand_oldest_to_worker();
        } catch (...) {
            error = std::current_exception();
        }
        try {
            worker_->finish();
        } catch (...) {
            if (!error) error = std::current_exception();
        }
        try {
            if (video_) video_->finish();
        } catch (...) {
            if (!error) error = std::current_exception();
        }
        if (error) std::rethrow_exception(error);
    }

    // A resumed run keeps the frame grid (FrameSink::load) and numbers its PNGs on from
    // where the checkpoint was.
    long frames_taken() const override { return frames_; }
    void resume_frames(long frames) override {
        frames_ = frames;
        png_base_ = frames_;  // this comes before the first frame
    }

    void note_outputs_in(OutputSet& outputs) override {
        outputs_ = &outputs;
        if (video_) outputs.note(video_file_);
    }

    std::string summary_json() const override {
        nlohmann::json summary = {{"gl_contexts_created", contexts_created.load()},
                                  {"gl_backend", context_->backend()},
                                  {"gl_renderer", renderer_->gl_renderer()},
                                  {"frames", frames_},
                                  {"width", settings_.width},
                                  {"height", settings_.height},
                                  {"color", color_mode_name(settings_.style.color)}};
        summary["png"] = png_pattern_ ? nlohmann::json{{"pattern", (png_directory_ / png_pattern_->text()).string()},
                                                       {"files", frames_}}
                                      : nlohmann::json(nullptr);
        summary["video"] = video_ ? nlohmann::json{{"file", video_file_.string()},
                                                   {"codec", video_->codec_name()},
                                                   {"fps", settings_.video_settings.fps},
                                                   {"frames", video_->frames()}}
                                  : nlohmann::json(nullptr);
        return summary.dump();
    }

private:
    [[noreturn]] void fail(const std::string& key, const std::string& message) const {
        throw InputError(settings_.located_message(key, message));
    }

    void open_png(const std::filesystem::path& out_dir) {
        if (!settings_.png_pattern) return;
        try {
            png_pattern_.emplace(*settings_.png_pattern);
            const std::filesystem::path first = out_dir / png_pattern_->format(0);
            png_directory_ = out_dir;
            check_directory_writable(first.parent_path().empty() ? "." : first.parent_path());
        } catch (const std::exception& error) {
            fail("png", error.what());
        }
    }

    void open_video(const std::filesystem::path& out_dir) {
        if (!settings_.video) return;
        video_file_ = out_dir / *settings_.video;
        try {
            if (video_file_.has_parent_path()) check_directory_writable(video_file_.parent_path());
            video_ = std::make_unique<VideoEncoder>(video_file_, settings_.width, settings_.height,
                                                    settings_.video_settings);
        } catch (const std::invalid_argument& error) {
            const std::string message = error.what();
            const bool about_size = message.find("even width") != std::string::npos;
            fail(about_size ? "width" : message.find("fps") != std::string::npos ? "fps" : "video", message);
        } catch (const std::exception& error) {
            fail("video", error.what());
        }
    }

    void open_renderer() {
        try {
            context_ = make_gl_context(settings_.gl);
            ++contexts_created;
            renderer_ = std::make_unique<SceneRenderer>(*context_, settings_.width, settings_.height, settings_.style);
        } catch (const std::runtime_error& error) {
            fail("gl", error.what());
        }
    }

    void hand_oldest_to_worker() {
        RgbaImage image = worker_->acquire();
        renderer_->read_back(image);
        worker_->push(std::move(image));
    }

    // Frames waiting to be written: enough to ride out a slow frame of the encoder, few
    // enough (4 MiB each at 1024^2) not to matter.
    static constexpr std::size_t worker_queue = 4;

    void open_worker() {
        worker_ = std::make_unique<FrameWorker>(worker_queue, [this](const RgbaImage& image, long index) {
            if (png_pattern_) {
                const std::filesystem::path file = png_directory_ / png_pattern_->format(png_base_ + index);
                write_png(file, image);
                if (outputs_) outputs_->note(file);
            }
            if (video_) video_->add_frame(image);
        });
    }

    FrameSettings settings_;
    std::optional<FramePattern> png_pattern_;
    std::filesystem::path png_directory_;
    std::filesystem::path video_file_;
    std::unique_ptr<VideoEncoder> video_;
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<SceneRenderer> renderer_;
    std::unique_ptr<FrameWorker> worker_;
    OutputSet* outputs_ = nullptr;  // the run's files (set before the first frame)
    long png_base_ = 0;             // the number of the worker's first frame (a resumed run goes on)
    bool finished_ = false;
    long frames_ = 0;
};

}  // namespace

std::unique_ptr<staples::FrameSink> make_frame_sink(const FrameSettings& settings,
                                                    const std::filesystem::path& out_dir) {
    return std::make_unique<FrameWriter>(settings, out_dir);
}

std::unique_ptr<staples::FrameSink> make_frame_sink(const toml::table& render_table, const std::string& scene_file,
                                                    const std::filesystem::path& out_dir) {
    return make_frame_sink(parse_frame_settings(render_table, scene_file), out_dir);
}

int gl_contexts_created() { return contexts_created.load(); }

}  // namespace staples::render
