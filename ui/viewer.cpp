#include "viewer_window.hpp"

#include "staples/error.hpp"
#include "staples/team.hpp"
#include "glfw_context.hpp"
#include "physics_thread.hpp"
#include "plots.hpp"
#include "png_writer.hpp"
#include "presets.hpp"
#include "scene_export.hpp"
#include "scene_renderer.hpp"
#include "video_encoder.hpp"
#include "view_script.hpp"
#include "view_transform.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>
#include <thread>

namespace staples::ui {
namespace {

std::string last_glfw_error;

// SIGINT and SIGTERM end the frame loop after the frame in hand, so that a recording is
// finished (its index written) as when it is stopped by hand; the exit status is 130.
std::atomic<bool> interrupted{false};
extern "C" void on_view_signal(int) { interrupted.store(true); }

class StopSignals {
public:
    StopSignals() {
        interrupted.store(false);
        previous_int_ = std::signal(SIGINT, on_view_signal);
        previous_term_ = std::signal(SIGTERM, on_view_signal);
    }
    ~StopSignals() {
        std::signal(SIGINT, previous_int_);
        std::signal(SIGTERM, previous_term_);
    }
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;

private:
    void (*previous_int_)(int) = SIG_DFL;
    void (*previous_term_)(int) = SIG_DFL;
};

void remember_glfw_error(int, const char* description) { last_glfw_error = description; }

// Key presses as GLFW reports them, queued for the next frame: a press and its release
// can both arrive within one slow frame, and ImGui's key state then never shows the key
// down, so the shortcuts read this queue instead (ImGui, installed first, is chained to).
struct KeyPress {
    int key, mods;
    bool repeat;
};
std::vector<KeyPress> key_presses;
GLFWkeyfun imgui_key_callback = nullptr;

void queue_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
    if (imgui_key_callback) imgui_key_callback(window, key, scancode, action, mods);
    if (action == GLFW_PRESS || action == GLFW_REPEAT) key_presses.push_back({key, mods, action == GLFW_REPEAT});
}

bool parse_bool(const std::string& text, bool& out) {
    if (text == "1" || text == "true" || text == "on") {
        out = true;
        return true;
    }
    if (text == "0" || text == "false" || text == "off") {
        out = false;
        return true;
    }
    return false;
}

}  // namespace

namespace detail {

Viewer::Viewer(const ViewerOptions& options, GLFWwindow* window)
    : options_(options), window_(window), context_(window) {
    set_ui_scale(options.ui_scale);
    gl_ = render::load_gl_functions(context_.loader());
    presets_ = teaching_presets();
    for (const auto& file : scene_files()) {
        try {
            presets_.push_back(preset_from_scene(load_scene(file)));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "staples view: skipping preset %s: %s\n", file.string().c_str(), e.what());
        }
    }
    if (options_.script) script_ = read_script(*options_.script);
    // A recording the encoder cannot write is refused before the window runs.
    for (const ScriptCommand& c : script_)
        if (c.verb == "record" && !render::is_video_file(c.args[0]))
            throw InputError(c.where + ": record: " + c.args[0] +
                             ": not a video file the viewer writes (.mp4 for H.264, .mpg for MPEG-1)");
    if (options_.log) {
        log_.open(*options_.log);
        if (!log_) throw InputError(options_.log->string() + ": cannot be written");
        log_ << "frame,t,strain,phi,shear_rate,compression_rate,steps,holding,wall,ui_fps,steps_per_second,ui_scale\n";
    }
    const Scene scene =
        options_.scene ? load_scene(*options_.scene, options_.overrides) : demo_scene(options_.overrides);
    Preset start = preset_from_scene(scene);
    system_ = start.system;
    controls_ = start.programme.front().controls;
    // The thread builds the scene's random addition itself; only a state file needs loading.
    physics_ = std::make_unique<PhysicsThread>(controls_, system_);
    apply_preset(start, scene.state_file.has_value());
}

Viewer::~Viewer() {
    stop_recording();
    physics_.reset();
}

int Viewer::run() {
    const bool scripted = options_.script || options_.frames > 0;
    glfwSwapInterval(scripted ? 0 : 1);
    auto fps_start = std::chrono::steady_clock::now();
    long fps_frames = 0;
    while (!glfwWindowShouldClose(window_) && !quit_) {
        if (interrupted.load()) {
            std::fprintf(stderr, "staples: view interrupted%s\n", recorder_ ? "; finishing the recording" : "");
            exit_status_ = 130;
            break;
        }
        glfwPollEvents();
        physics_->latest(frame_);
        physics_->drain_samples(incoming_);
        take_samples();
        follow_programme();
        run_script();

        apply_ui_scale();
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        handle_keys();
        update_layout();
        panel_notes_.clear();
        item_notes_.clear();
        if (controls_visible()) draw_controls();
        if (plots_visible()) draw_plots();
        if (!controls_visible()) draw_legend();  // floating over the canvas, bottom left
        if (layout_.plots_place == PanelPlace::closed) draw_plots_toggle();
        draw_scene();
        if (layout_request_) {
            write_layout(*layout_request_);
            layout_request_.reset();
        }
        ImGui::Render();

        int fb_width = 0, fb_height = 0;
        glfwGetFramebufferSize(window_, &fb_width, &fb_height);
        gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
        gl_.Viewport(0, 0, fb_width, fb_height);
        gl_.ClearColor(0.12f, 0.12f, 0.14f, 1.0f);
        gl_.Clear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

        const bool last = options_.frames > 0 && frame_number_ + 1 >= options_.frames;
        if (last && options_.screenshot) screenshot_request_ = *options_.screenshot;
        // --screenshot without --frames: the first frame that shows the scene.
        const bool first_shot = options_.frames == 0 && options_.screenshot && !first_shot_taken_ && scene_shown_;
        if (first_shot) {
            screenshot_request_ = *options_.screenshot;
            first_shot_taken_ = true;
        }
        if (screenshot_request_) {
            write_screenshot(*screenshot_request_, fb_width, fb_height);
            screenshot_request_.reset();
        }
        write_log_row();
        glfwSwapBuffers(window_);
        ++frame_number_;
        ++fps_frames;
        // The frame cap: a frame drawn early waits for its slot, leaving the cores to the
        // physics (a slow frame starts the next at once; slots are not caught up).
        if (options_.max_fps > 0.0) {
            const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                std::chrono::duration<double>(1.0 / options_.max_fps));
            next_frame_ = std::max(next_frame_ + period, std::chrono::steady_clock::now());
            std::this_thread::sleep_until(next_frame_);
        }
        const auto now = std::chrono::steady_clock::now();
        const double window = std::chrono::duration<double>(now - fps_start).count();
        if (window > 0.5) {
            ui_fps_ = fps_frames / window;
            fps_frames = 0;
            fps_start = now;
        }
        const bool shot_pending = options_.frames == 0 && options_.screenshot && !first_shot_taken_;
        if (options_.exit && (last || (options_.frames == 0 && script_next_ >= script_.size() && !shot_pending)))
            quit_ = true;
    }
    return exit_status_;
}

// A change made by hand (or by a script's `set`): the preset's programme stops.
void Viewer::user_edit() {
    programme_.clear();
    push_controls();
}

void Viewer::reset_system() {
    physics_->push(ResetSystem{system_});
    history_.clear();
    selected_ = -1;
}

void Viewer::apply_preset(const Preset& preset, bool rebuild) {
    system_ = preset.system;
    style_.color = preset.color;
    style_.contact_network = preset.contact_network;
    style_.window.reset();
    style_dirty_ = true;
    isolated_staple_ = preset.isolated_staple;
    plot_against_phi_ = preset.plot_against_phi;
    preset_name_ = preset.name;
    const double speed = controls_.speed;
    const bool paused = controls_.paused;
    if (preset.scene && rebuild)
        physics_->push(LoadScene{*preset.scene});
    else if (rebuild)
        physics_->push(ResetSystem{system_});
    history_.clear();
    selected_ = -1;
    programme_ = preset.programme;
    stage_ = 0;
    // The stages run in the physics thread as legs of its protocol, each landing exactly
    // on its end; the controls here follow the frames (follow_programme).
    controls_ = programme_.front().controls;
    controls_.speed = speed;
    controls_.paused = paused;
    push_controls();
    physics_->push(RunProgramme{programme_, ++programme_id_, preset.scene});
}

// Shows the stage the physics thread runs: its controls replace the widgets' when the
// stage changes, and the programme is over when the thread says so.
void Viewer::follow_programme() {
    if (programme_.empty() || frame_.programme_id != programme_id_) return;
    if (frame_.programme_done) {
        programme_.clear();
    } else if (frame_.programme_stage == stage_) {
        return;
    }
    stage_ = frame_.programme_stage;
    const double speed = controls_.speed;
    const bool paused = controls_.paused;
    controls_ = frame_.controls;
    controls_.speed = speed;
    controls_.paused = paused;
}

// A setting's key and value as apply_setting received them, the value as a number
// where it is one, and the message a bad value leaves.
struct Viewer::SettingValue {
    const std::string& key;
    const std::string& value;
    std::string& message;
    double number = 0.0;
    bool numeric = false;

    // True when the value is a number in [lo, hi]; else false with the message.
    bool need_number(double lo, double hi) const {
        if (numeric && number >= lo && number <= hi) return true;
        message =
            key + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], not '" + value + "'";
        return false;
    }
    // True with flag set when the value is on or off; else false with the message.
    bool need_flag(bool& flag) const {
        if (parse_bool(value, flag)) return true;
        message = key + " must be on or off";
        return false;
    }
    // False with the message (a bad value).
    bool fail(const std::string& why) const {
        message = why;
        return false;
    }
};

std::optional<bool> Viewer::apply_control_setting(const SettingValue& v) {
    const std::string& key = v.key;
    const double number = v.number;
    if (key == "protocol") {
        if (!parse_drive(v.value, controls_.drive)) return v.fail("unknown protocol '" + v.value + "'");
    } else if (key == "target_phi") {
        if (!v.need_number(1e-4, 0.95)) return false;
        controls_.target_phi = number;
    } else if (key == "compression_rate") {
        if (!v.need_number(-10, 10)) return false;
        if (number == 0.0) return v.fail("compression_rate must be non-zero (use protocol relax)");
        controls_.compression_rate = std::abs(number);
        if (number < 0 && controls_.drive == Drive::compress) controls_.drive = Drive::decompress;
    } else if (key == "shear_rate") {
        if (!v.need_number(-10, 10)) return false;
        controls_.shear_rate = number;
    } else if (key == "integrator") {
        if (!parse_method(v.value, controls_.stepping.method)) return v.fail("unknown integrator '" + v.value + "'");
    } else if (key == "dt") {
        if (!v.need_number(1e-6, 1.0)) return false;
        controls_.stepping.dt = number;
    } else if (key == "skin") {
        if (!v.need_number(0.01, 10)) return false;
        controls_.stepping.skin = number;
    } else if (key == "speed") {
        if (v.value != "max" && !v.need_number(0, 1e9)) return false;
        controls_.speed = v.value == "max" ? 0.0 : number;
        push_controls();
        return true;
    } else {
        return std::nullopt;
    }
    user_edit();
    return true;
}

std::optional<bool> Viewer::apply_system_setting(const SettingValue& v) {
    const std::string& key = v.key;
    if (key == "N") {
        if (!v.need_number(1, 100000)) return false;
        system_.N = int(v.number);
    } else if (key == "A") {
        if (!v.need_number(0.1, 100)) return false;
        system_.A = v.number;
    } else if (key == "drag") {
        if (!parse_drag_model(v.value, system_.drag)) return v.fail("unknown drag model '" + v.value + "'");
    } else if (key == "phi0") {
        if (!v.need_number(1e-4, 0.9)) return false;
        system_.phi0 = v.number;
    } else if (key == "seed") {
        if (!v.need_number(0, 1e18)) return false;
        system_.seed = std::uint64_t(v.number);
    } else {
        return std::nullopt;
    }
    return true;
}

std::optional<bool> Viewer::apply_view_setting(const SettingValue& v) {
    const std::string& key = v.key;
    bool flag = false;
    if (key == "color") {
        const auto mode = render::parse_color_mode(v.value);
        if (!mode) return v.fail("unknown colour mode '" + v.value + "' (" + render::color_mode_names() + ")");
        style_.color = *mode;
        style_dirty_ = true;
    } else if (key == "contacts" || key == "images" || key == "overlay") {
        if (!v.need_flag(flag)) return false;
        (key == "contacts" ? style_.contact_network : key == "images" ? style_.periodic_images : style_.overlay) = flag;
        style_dirty_ = true;
    } else if (key == "ui_scale") {
        if (!v.need_number(smallest_ui_scale, largest_ui_scale)) return false;
        set_ui_scale(float(v.number));
    } else if (key == "record_every") {
        if (!v.need_number(1e-9, 1e12)) return false;
        record_every_ = v.number;
    } else if (key == "record_clock") {
        if (v.value != "time" && v.value != "strain") return v.fail("record_clock must be time or strain");
        record_by_strain_ = v.value == "strain";
    } else if (key == "canvas_only") {
        if (!v.need_flag(flag)) return false;
        canvas_only_ = flag;
    } else if (key == "controls" || key == "plots") {
        if (!v.need_flag(flag)) return false;
        if (flag != (key == "controls" ? controls_open_ : plots_open_)) {
            if (key == "controls")
                toggle_controls();
            else
                toggle_plots();
        }
    } else {
        return std::nullopt;
    }
    return true;
}

// Sets one named setting as its widget would; false with a message when the value is bad.
bool Viewer::apply_setting(const std::string& key, const std::string& value, std::string& message) {
    SettingValue v{key, value, message};
    try {
        std::size_t used = 0;
        v.number = std::stod(value, &used);
        v.numeric = used == value.size() && std::isfinite(v.number);
    } catch (const std::exception&) {
        v.numeric = false;
    }
    if (const auto done = apply_control_setting(v)) return *done;
    if (const auto done = apply_system_setting(v)) return *done;
    if (const auto done = apply_view_setting(v)) return *done;
    return true;
}

void Viewer::run_script() {
    while (script_next_ < script_.size() && script_[script_next_].frame <= frame_number_) {
        // A recording starts from a drawn scene (its size is the movie's): until the
        // first one is drawn, it and the commands after it wait.
        if (script_[script_next_].verb == "record" && render_width_ <= 0) break;
        const ScriptCommand& c = script_[script_next_++];
        std::string message;
        bool ok = true;
        if (c.verb == "set")
            ok = apply_setting(c.args[0], c.args[1], message);
        else if (c.verb == "pause" || c.verb == "resume") {
            controls_.paused = c.verb == "pause";
            push_controls();
        } else if (c.verb == "step")
            step_once();
        else if (c.verb == "reset")
            reset_system();
        else if (c.verb == "clear")
            physics_->push(ClearStatistics{});
        else if (c.verb == "screenshot")
            screenshot_request_ = c.args[0];
        else if (c.verb == "layout")
            layout_request_ = c.args[0];
        else if (c.verb == "record") {
            ok = start_recording(c.args[0], &message);
            if (!ok) message = "record: " + message;
        } else if (c.verb == "stop")
            stop_recording();
        else if (c.verb == "quit")
            quit_ = true;
        else if (c.verb == "preset") {
            auto it = std::find_if(presets_.begin(), presets_.end(), [&](const Preset& p) {
                return p.name == c.args[0] || std::filesystem::path(p.name).stem() == c.args[0];
            });
            if (it == presets_.end()) {
                ok = false;
                message = "unknown preset '" + c.args[0] + "'";
            } else
                apply_preset(*it);
        }
        if (!ok) {
            std::fprintf(stderr, "staples: error: view: %s: %s\n", c.where.c_str(), message.c_str());
            exit_status_ = 1;
            quit_ = true;
        }
    }
}

void Viewer::step_once() {
    if (!controls_.paused) {
        controls_.paused = true;
        push_controls();
    }
    physics_->push(StepOnce{});
}

void Viewer::take_samples() {
    history_.insert(history_.end(), incoming_.begin(), incoming_.end());
    incoming_.clear();
    if (history_.size() > history_limit) {
        // Keep the whole run at half the resolution rather than only its end.
        std::vector<Sample> thinned;
        for (std::size_t k = 0; k < history_.size(); k += 2) thinned.push_back(history_[k]);
        history_.swap(thinned);
    }
}

void Viewer::handle_keys() {
    std::vector<KeyPress> presses;
    presses.swap(key_presses);
    if (ImGui::GetIO().WantCaptureKeyboard) return;  // typing into a field
    for (const KeyPress& press : presses) {
        if (press.mods & GLFW_MOD_CONTROL) {
            if (press.key == GLFW_KEY_EQUAL || press.key == GLFW_KEY_KP_ADD) set_ui_scale(ui_scale_ + 0.25f);
            if (press.key == GLFW_KEY_MINUS || press.key == GLFW_KEY_KP_SUBTRACT) set_ui_scale(ui_scale_ - 0.25f);
            if (press.key == GLFW_KEY_0 && !press.repeat) set_ui_scale(1.0f);
            continue;
        }
        if (press.key == GLFW_KEY_S) step_once();  // repeats while held
        if (press.repeat) continue;
        if (press.key == GLFW_KEY_SPACE) {
            controls_.paused = !controls_.paused;
            push_controls();
        }
        if (press.key == GLFW_KEY_R) reset_system();
        if (press.key == GLFW_KEY_F) screenshot_request_ = next_screenshot_name();
        if (press.key == GLFW_KEY_TAB) canvas_only_ = !canvas_only_;
        // C and P open and close a collapsed panel (docked ones stay).
        if (press.key == GLFW_KEY_C && !canvas_only_ && layout_.controls_place != PanelPlace::docked) toggle_controls();
        if (press.key == GLFW_KEY_P && !canvas_only_ && layout_.plots_place != PanelPlace::docked) toggle_plots();
    }
}

void Viewer::update_layout() {
    const ImGuiIO& io = ImGui::GetIO();
    LayoutRequest request;
    request.width = io.DisplaySize.x;
    request.height = io.DisplaySize.y;
    request.scale = ui_scale_;
    request.canvas_only = canvas_only_;
    request.controls_open = controls_open_;
    request.plots_open = plots_open_;
    layout_ = make_layout(request);
}

// Opening one overlay closes the other when the two would overlap.
void Viewer::toggle_controls() {
    controls_open_ = !controls_open_;
    int width = 0, height = 0;
    glfwGetWindowSize(window_, &width, &height);
    if (controls_open_ && (base_controls_width + base_plots_width) * ui_scale_ > float(width)) plots_open_ = false;
}

void Viewer::toggle_plots() {
    plots_open_ = !plots_open_;
    int width = 0, height = 0;
    glfwGetWindowSize(window_, &width, &height);
    if (plots_open_ && (base_controls_width + base_plots_width) * ui_scale_ > float(width)) controls_open_ = false;
}

void Viewer::set_ui_scale(float scale) {
    ui_scale_ = std::clamp(std::round(scale * 20.0f) / 20.0f, smallest_ui_scale, largest_ui_scale);
}

// The font is rasterised at the scaled size (sharp text, unlike a stretched texture) and
// every style size scales with it, so fonts, widgets and plots grow together.
void Viewer::apply_ui_scale() {
    // Latin-1 and Greek: the colour scales' labels use θ, ω and π.
    static const ImWchar latin_and_greek[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0};
    if (applied_ui_scale_ == ui_scale_) return;
    ImGuiIO& io = ImGui::GetIO();
    io.Fonts->Clear();
    ImFontConfig config;
    config.OversampleH = 2;
    const float pixels = std::round(15.0f * ui_scale_);
    if (std::filesystem::exists(STAPLES_UI_FONT_FILE))
        io.Fonts->AddFontFromFileTTF(STAPLES_UI_FONT_FILE, pixels, &config, latin_and_greek);
    else {
        config.SizePixels = std::round(13.0f * ui_scale_);
        io.Fonts->AddFontDefault(&config);
    }
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    ImGui_ImplOpenGL3_CreateFontsTexture();
    ImGuiStyle style;
    ImGui::StyleColorsDark(&style);
    style.ScaleAllSizes(ui_scale_);
    ImGui::GetStyle() = style;
    applied_ui_scale_ = ui_scale_;
    style_.overlay_scale = ui_scale_;  // the scene's own text grows with the panels'
    style_dirty_ = true;
}

std::filesystem::path Viewer::next_screenshot_name() {
    char name[64];
    std::snprintf(name, sizeof name, "staples-view-%03d.png", ++screenshots_);
    return name;
}

}  // namespace detail

int viewer_physics_threads(int cores) { return std::max(1, cores - 1); }

int run_viewer(const ViewerOptions& options) {
    if (options.threads > 0)
        set_threads(options.threads);
    else if (!std::getenv("STAPLES_THREADS") && !std::getenv("OMP_NUM_THREADS"))
        set_threads(viewer_physics_threads(available_cpus()), false);  // a default: the team adapts
    glfwSetErrorCallback(remember_glfw_error);
    if (!glfwInit()) {
        std::fprintf(stderr,
                     "staples: error: view: cannot open a window (%s); without a display, run the simulation "
                     "headless with `staples run SCENE` (a [render] table writes frames), or give the viewer a "
                     "virtual display: xvfb-run -a staples view ...\n",
                     last_glfw_error.empty() ? "no display" : last_glfw_error.c_str());
        return 2;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    // Without --size the window takes the primary monitor's work area (the screen less
    // the desktop's panels), maximised where a window manager runs.
    int width = options.width, height = options.height;
    if (width <= 0 || height <= 0) {
        int x = 0, y = 0;
        width = height = 0;
        if (GLFWmonitor* monitor = glfwGetPrimaryMonitor()) glfwGetMonitorWorkarea(monitor, &x, &y, &width, &height);
        if (width < 320 || height < 240) {
            width = 1280;
            height = 800;
        }
        glfwWindowHint(GLFW_MAXIMIZED, GLFW_TRUE);
    }
    GLFWwindow* window = glfwCreateWindow(width, height, "staples view", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr,
                     "staples: error: view: cannot create an OpenGL 3.3 window (%s); use `staples run` instead\n",
                     last_glfw_error.c_str());
        glfwTerminate();
        return 2;
    }
    glfwMakeContextCurrent(window);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(window, true);
    imgui_key_callback = glfwSetKeyCallback(window, queue_key);
    int status = 0;
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
        std::fprintf(stderr, "staples: error: view: Dear ImGui's OpenGL 3 backend did not start\n");
        status = 2;
    } else {
        try {
            const StopSignals signals;
            detail::Viewer viewer(options, window);
            status = viewer.run();
        } catch (const InputError& e) {
            std::fprintf(stderr, "staples: error: view: %s\n", e.what());
            status = 1;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "staples: error: view: %s\n", e.what());
            status = 1;
        }
        ImGui_ImplOpenGL3_Shutdown();
    }
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}

}  // namespace staples::ui
