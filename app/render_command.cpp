#include "render_command.hpp"

#include "staples/error.hpp"
#include "frame_writer.hpp"
#include "staples/io.hpp"
#include "staples/snapshot_builder.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

namespace staples::render {
namespace {

std::atomic<bool> interrupted{false};

extern "C" void on_render_signal(int) { interrupted.store(true); }

// SIGINT and SIGTERM stop the loop after the frame in hand, so the video is finished
// (flushed, index written) and plays; the previous handlers come back afterwards.
class InterruptGuard {
public:
    InterruptGuard() {
        interrupted.store(false);
        previous_int_ = std::signal(SIGINT, on_render_signal);
        previous_term_ = std::signal(SIGTERM, on_render_signal);
    }
    ~InterruptGuard() {
        std::signal(SIGINT, previous_int_);
        std::signal(SIGTERM, previous_term_);
    }
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;

private:
    void (*previous_int_)(int) = SIG_DFL;
    void (*previous_term_)(int) = SIG_DFL;
};

struct RenderOptions {
    std::filesystem::path trajectory;
    std::filesystem::path out_dir = ".";
    std::string png_pattern;
    std::string video;
    std::string size = "1024x1024";
    std::string color = "distinct";
    bool contacts = false;
    bool no_images = false;
    bool no_overlay = false;
    std::vector<double> window;
    double fps = 30.0;
    int crf = 20;
    std::string preset = VideoSettings{}.preset;
    std::string tune = VideoSettings{}.tune;
    int bitrate_kbps = 0;
    std::string gl = "auto";
};

FrameSettings settings_from(const RenderOptions& options) {
    FrameSettings settings;
    settings.origin.source = "staples render";
    settings.origin.key_prefix = "--";
    settings.origin.table_key = "render";
    settings.origin.names = {{"width", "size"}, {"height", "size"}};  // --size WxH carries both
    auto fail = [&](const std::string& key, const std::string& message) {
        throw InputError(settings.located_message(key, message));
    };
    char rest = 0;
    if (std::sscanf(options.size.c_str(), "%dx%d%c", &settings.width, &settings.height, &rest) != 2 ||
        settings.width < 16 || settings.height < 16 || settings.width > 8192 || settings.height > 8192)
        fail("size", "must be WxH with 16 <= W, H <= 8192, not '" + options.size + "'");
    const auto mode = parse_color_mode(options.color);
    if (!mode) fail("color", "unknown colour mode '" + options.color + "' (" + color_mode_names() + ")");
    settings.style.color = *mode;
    settings.style.contact_network = options.contacts;
    settings.style.periodic_images = !options.no_images;
    settings.style.overlay = !options.no_overlay;
    if (!options.window.empty()) {
        if (options.window.size() != 3 || !(options.window[2] > 0.0)) fail("window", "must be CX,CY,W with W > 0");
        settings.style.window = ViewWindow{options.window[0], options.window[1], options.window[2]};
    }
    if (!options.video.empty()) {
        if (!is_video_file(options.video)) fail("video", "must end in .mp4 (H.264) or .mpg (MPEG-1)");
        settings.video = options.video;
    }
    if (!options.png_pattern.empty()) settings.png_pattern = options.png_pattern;
    if (!settings.png_pattern && !settings.video) settings.png_pattern = "frames/frame_%05d.png";
    if (!(options.fps > 0.0)) fail("fps", "must be positive");
    settings.video_settings.fps = options.fps;
    if (options.crf < 0 || options.crf > 51) fail("crf", "must be in 0..51");
    settings.video_settings.crf = options.crf;
    settings.video_settings.preset = options.preset;
    settings.video_settings.tune = options.tune;
    settings.video_settings.bitrate_kbps = options.bitrate_kbps;
    if (options.gl != "auto" && options.gl != "osmesa" && options.gl != "egl")
        fail("gl", "must be auto, osmesa or egl");
    settings.gl = options.gl;
    settings.cadence = {Clock::time, 0.0};  // every frame of the trajectory
    return settings;
}

void run_render(const RenderOptions& options, std::ostream& report) {
    const FrameSettings settings = settings_from(options);
    std::vector<ExtraColumns> extras;
    const std::vector<State> states = read_trajectory(options.trajectory, extras);
    if (states.empty()) throw InputError(located(options.trajectory.string(), 0, "", "no frames"));
    // theta-dot_i = tau_i / I - gamma-dot f(theta_i) needs the shear rate, which a frame
    // does not hold: the run writes it in an omega column ([output] trajectory_omega).
    // Without one, only a trajectory that does not shear is coloured by omega.
    const bool omega = settings.style.color == ColorMode::omega;
    for (std::size_t k = 0; omega && k < states.size(); ++k)
        if (extras[k].angular_velocity.empty() && states[k].strain != states.front().strain)
            throw InputError(located(options.trajectory.string(), 0, "omega",
                                     "the trajectory shears but has no omega column: --color omega needs theta-dot, "
                                     "written by a run with [output] trajectory_omega = true"));
    const std::unique_ptr<FrameSink> sink = make_frame_sink(settings, options.out_dir);
    const InterruptGuard guard;
    for (std::size_t k = 0; k < states.size(); ++k) {
        if (interrupted.load()) break;
        const State& state = states[k];
        Snapshot snapshot = make_snapshot(state, sink->needs_contacts());
        if (omega && !extras[k].angular_velocity.empty()) snapshot.angular_velocity = extras[k].angular_velocity;
        if (sink->due(snapshot.time, snapshot.strain, snapshot.packing_fraction)) sink->consume(snapshot);
    }
    sink->finish();
    report << sink->summary_json() << '\n';
    if (interrupted.load()) {
        std::fprintf(stderr, "staples: render interrupted; the frames drawn so far are written\n");
        throw CLI::RuntimeError(130);
    }
}

}  // namespace

CLI::App* add_render_subcommand(CLI::App& app, std::ostream& report) {
    auto options = std::make_shared<RenderOptions>();
    CLI::App* command = app.add_subcommand("render", "Draw the frames of a trajectory as PNGs and/or a video");
    command->add_option("trajectory", options->trajectory, "Extended XYZ trajectory (one or more frames)")
        ->required()
        ->check(CLI::ExistingFile);
    command->add_option("--out", options->out_dir, "Output directory (PNG pattern and video are relative to it)");
    command->add_option("--png", options->png_pattern, "Numbered PNG files, e.g. frames/frame_%05d.png");
    command->add_option("--video", options->video, "Video file: .mp4 (H.264) or .mpg (MPEG-1)");
    command->add_option("--size", options->size, "Image size WxH in pixels")->capture_default_str();
    command->add_option("--color", options->color, "distinct, orientation, contacts, omega or energy")
        ->capture_default_str();
    command->add_flag("--contacts", options->contacts, "Draw the contact network, width ~ |F|");
    command->add_flag("--no-images", options->no_images, "Do not draw periodic images across the box edge");
    command->add_flag("--no-overlay", options->no_overlay, "No text overlay or colour bar");
    command->add_option("--window", options->window, "View window CX,CY,W (default: the whole box)")
        ->delimiter(',')
        ->expected(3);
    command->add_option("--fps", options->fps, "Video frame rate")->capture_default_str();
    command->add_option("--crf", options->crf, "H.264 quality 0..51 (lower is better)")->capture_default_str();
    command
        ->add_option("--preset", options->preset,
                     "x264 speed preset (ultrafast, superfast, veryfast, faster, ... : faster encodes, larger files)")
        ->capture_default_str();
    command->add_option("--tune", options->tune, "x264 tuning (animation, film, stillimage, ... or none)")
        ->capture_default_str();
    command->add_option("--bitrate", options->bitrate_kbps, "MPEG-1 bit rate in kbit/s (0: automatic)");
    command->add_option("--gl", options->gl, "GL backend: auto, osmesa or egl")->capture_default_str();
    command->callback([options, &report] { run_render(*options, report); });
    return command;
}

}  // namespace staples::render
