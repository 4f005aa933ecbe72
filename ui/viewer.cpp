#include "viewer.hpp"

#include "error.hpp"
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
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <numbers>

namespace staples::ui {
namespace {

constexpr float controls_width = 340.0f;
constexpr float plots_width = 360.0f;
constexpr std::size_t history_limit = 4000;

std::string last_glfw_error;
void remember_glfw_error(int, const char* description) { last_glfw_error = description; }

// Distance from point p to the segment a-b.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

bool parse_bool(const std::string& text, bool& out) {
    if (text == "1" || text == "true" || text == "on") { out = true; return true; }
    if (text == "0" || text == "false" || text == "off") { out = false; return true; }
    return false;
}

// A log slider over |value| in [lo, hi] with a sign button in front: true when changed.
bool signed_log_slider(const char* label, double& value, double lo, double hi) {
    bool changed = false;
    ImGui::PushID(label);
    if (ImGui::Button(value < 0 ? "-" : "+", ImVec2(22, 0))) { value = -value; changed = true; }
    ImGui::SameLine();
    float magnitude = float(std::clamp(std::abs(value), lo, hi));
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - 110);
    if (ImGui::SliderFloat(label, &magnitude, float(lo), float(hi), "%.2e", ImGuiSliderFlags_Logarithmic)) {
        value = std::copysign(double(magnitude), value < 0 ? -1.0 : 1.0);
        changed = true;
    }
    ImGui::PopID();
    return changed;
}

class Viewer {
public:
    Viewer(const ViewerOptions& options, GLFWwindow* window)
        : options_(options), window_(window), context_(window) {
        gl_ = render::load_gl_functions(context_.loader());
        gl_.GenTextures(1, &texture_);
        presets_ = teaching_presets();
        for (const auto& file : scene_files()) {
            try {
                presets_.push_back(preset_from_scene(load_scene(file)));
            } catch (const std::exception& e) {
                std::fprintf(stderr, "staples view: skipping preset %s: %s\n", file.string().c_str(), e.what());
            }
        }
        if (options_.script) script_ = read_script(*options_.script);
        if (options_.log) {
            log_.open(*options_.log);
            if (!log_) throw InputError(options_.log->string() + ": cannot be written");
            log_ << "frame,t,strain,phi,shear_rate,compression_rate,steps,holding,wall\n";
        }
        const Scene scene = options_.scene ? load_scene(*options_.scene, options_.overrides)
                                           : demo_scene(options_.overrides);
        Preset start = preset_from_scene(scene);
        system_ = start.system;
        controls_ = start.programme.front().controls;
        // The thread builds the scene's random addition itself; only a state file needs loading.
        physics_ = std::make_unique<PhysicsThread>(controls_, system_);
        apply_preset(start, scene.state_file.has_value());
    }

    ~Viewer() {
        stop_recording();
        physics_.reset();
        gl_.DeleteTextures(1, &texture_);
    }

    int run() {
        const bool scripted = options_.script || options_.frames > 0;
        glfwSwapInterval(scripted ? 0 : 1);
        auto fps_start = std::chrono::steady_clock::now();
        long fps_frames = 0;
        while (!glfwWindowShouldClose(window_) && !quit_) {
            glfwPollEvents();
            physics_->latest(frame_);
            physics_->drain_samples(incoming_);
            take_samples();
            follow_programme();
            run_script();

            ImGui_ImplOpenGL3_NewFrame();
            ImGui_ImplGlfw_NewFrame();
            ImGui::NewFrame();
            handle_keys();
            draw_controls();
            draw_plots();
            draw_scene();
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
            if (screenshot_request_) {
                write_screenshot(*screenshot_request_, fb_width, fb_height);
                screenshot_request_.reset();
            }
            write_log_row();
            glfwSwapBuffers(window_);
            ++frame_number_;
            ++fps_frames;
            const auto now = std::chrono::steady_clock::now();
            const double window = std::chrono::duration<double>(now - fps_start).count();
            if (window > 0.5) { ui_fps_ = fps_frames / window; fps_frames = 0; fps_start = now; }
            if (options_.exit && (last || (options_.frames == 0 && script_next_ >= script_.size()))) quit_ = true;
        }
        return exit_status_;
    }

private:
    // ---- edits: widgets and scripts both end here ----
    void push_controls() { physics_->push(SetControls{controls_}); }

    // A change made by hand (or by a script's `set`): the preset's programme stops.
    void user_edit() {
        programme_.clear();
        push_controls();
    }

    void reset_system() {
        physics_->push(ResetSystem{system_});
        history_.clear();
        selected_ = -1;
    }

    void apply_preset(const Preset& preset, bool rebuild = true) {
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
        if (preset.scene && rebuild) physics_->push(LoadScene{*preset.scene});
        else if (rebuild) physics_->push(ResetSystem{system_});
        history_.clear();
        selected_ = -1;
        programme_ = preset.programme;
        stage_ = 0;
        start_stage(speed, paused);
    }

    void start_stage(double speed, bool paused) {
        controls_ = programme_[stage_].controls;
        controls_.speed = speed;
        controls_.paused = paused;
        stage_started_ = false;
        push_controls();
    }

    // Advances the preset's programme when the frame shows its stage is over.
    void follow_programme() {
        if (programme_.empty() || frame_.serial == 0) return;
        const Controls& applied = frame_.controls;
        if (applied.drive != controls_.drive || applied.shear_rate != controls_.shear_rate ||
            applied.compression_rate != controls_.compression_rate || applied.target_phi != controls_.target_phi)
            return;
        if (!stage_started_) {
            stage_started_ = true;
            stage_time_ = frame_.snapshot.time;
            stage_strain_ = frame_.snapshot.strain;
        }
        const StageEnd& end = programme_[stage_].end;
        const bool over = (end.at_target && frame_.holding) ||
                          (end.strain && std::abs(frame_.snapshot.strain - stage_strain_) >= *end.strain) ||
                          (end.duration && frame_.snapshot.time - stage_time_ >= *end.duration);
        if (!over) return;
        if (stage_ + 1 < programme_.size()) {
            ++stage_;
            start_stage(controls_.speed, controls_.paused);
        } else {
            controls_.drive = Drive::relax;
            user_edit();
        }
    }

    // Sets one named setting as its widget would; false with a message when the value is bad.
    bool apply_setting(const std::string& key, const std::string& value, std::string& message) {
        double number = 0.0;
        bool flag = false;
        const bool numeric = [&] {
            try {
                std::size_t used = 0;
                number = std::stod(value, &used);
                return used == value.size() && std::isfinite(number);
            } catch (const std::exception&) {
                return false;
            }
        }();
        auto need_number = [&](double lo, double hi) {
            if (numeric && number >= lo && number <= hi) return true;
            message = key + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], not '" +
                      value + "'";
            return false;
        };
        if (key == "protocol") {
            if (!parse_drive(value, controls_.drive)) { message = "unknown protocol '" + value + "'"; return false; }
            user_edit();
        } else if (key == "target_phi") {
            if (!need_number(1e-4, 0.95)) return false;
            controls_.target_phi = number;
            user_edit();
        } else if (key == "compression_rate") {
            if (!need_number(-10, 10)) return false;
            if (number == 0.0) { message = "compression_rate must be non-zero (use protocol relax)"; return false; }
            controls_.compression_rate = std::abs(number);
            if (number < 0 && controls_.drive == Drive::compress) controls_.drive = Drive::decompress;
            user_edit();
        } else if (key == "shear_rate") {
            if (!need_number(-10, 10)) return false;
            controls_.shear_rate = number;
            user_edit();
        } else if (key == "integrator") {
            if (!parse_method(value, controls_.method)) { message = "unknown integrator '" + value + "'"; return false; }
            user_edit();
        } else if (key == "dt") {
            if (!need_number(1e-6, 1.0)) return false;
            controls_.dt = number;
            user_edit();
        } else if (key == "speed") {
            if (value == "max") number = 0.0;
            else if (!need_number(0, 1e9)) return false;
            controls_.speed = number;
            push_controls();
        } else if (key == "N") {
            if (!need_number(1, 100000)) return false;
            system_.N = int(number);
        } else if (key == "A") {
            if (!need_number(0.1, 100)) return false;
            system_.A = number;
        } else if (key == "drag") {
            if (!parse_drag_model(value, system_.drag)) { message = "unknown drag model '" + value + "'"; return false; }
        } else if (key == "phi0") {
            if (!need_number(1e-4, 0.9)) return false;
            system_.phi0 = number;
        } else if (key == "seed") {
            if (!need_number(0, 1e18)) return false;
            system_.seed = std::uint64_t(number);
        } else if (key == "color") {
            const auto mode = render::parse_color_mode(value);
            if (!mode) { message = "unknown colour mode '" + value + "' (" + render::color_mode_names() + ")"; return false; }
            style_.color = *mode;
            style_dirty_ = true;
        } else if (key == "contacts" || key == "images" || key == "overlay") {
            if (!parse_bool(value, flag)) { message = key + " must be on or off"; return false; }
            (key == "contacts" ? style_.contact_network : key == "images" ? style_.periodic_images : style_.overlay) = flag;
            style_dirty_ = true;
        }
        return true;
    }

    void run_script() {
        while (script_next_ < script_.size() && script_[script_next_].frame <= frame_number_) {
            const ScriptCommand& c = script_[script_next_++];
            std::string message;
            bool ok = true;
            if (c.verb == "set") ok = apply_setting(c.args[0], c.args[1], message);
            else if (c.verb == "pause" || c.verb == "resume") { controls_.paused = c.verb == "pause"; push_controls(); }
            else if (c.verb == "step") step_once();
            else if (c.verb == "reset") reset_system();
            else if (c.verb == "clear") physics_->push(ClearStatistics{});
            else if (c.verb == "screenshot") screenshot_request_ = c.args[0];
            else if (c.verb == "record") start_recording(c.args[0]);
            else if (c.verb == "stop") stop_recording();
            else if (c.verb == "quit") quit_ = true;
            else if (c.verb == "preset") {
                auto it = std::find_if(presets_.begin(), presets_.end(), [&](const Preset& p) {
                    return p.name == c.args[0] || std::filesystem::path(p.name).stem() == c.args[0];
                });
                if (it == presets_.end()) { ok = false; message = "unknown preset '" + c.args[0] + "'"; }
                else apply_preset(*it);
            }
            if (!ok) {
                std::fprintf(stderr, "staples view: error: %s: %s\n", c.where.c_str(), message.c_str());
                exit_status_ = 1;
                quit_ = true;
            }
        }
    }

    void step_once() {
        if (!controls_.paused) { controls_.paused = true; push_controls(); }
        physics_->push(StepOnce{});
    }

    void take_samples() {
        history_.insert(history_.end(), incoming_.begin(), incoming_.end());
        incoming_.clear();
        if (history_.size() > history_limit) {
            // Keep the whole run at half the resolution rather than only its end.
            std::vector<Sample> thinned;
            for (std::size_t k = 0; k < history_.size(); k += 2) thinned.push_back(history_[k]);
            history_.swap(thinned);
        }
    }

    void handle_keys() {
        const ImGuiIO& io = ImGui::GetIO();
        if (io.WantCaptureKeyboard) return;
        if (ImGui::IsKeyPressed(GLFW_KEY_SPACE, false)) { controls_.paused = !controls_.paused; push_controls(); }
        if (ImGui::IsKeyPressed(GLFW_KEY_S)) step_once();
        if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) reset_system();
        if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) screenshot_request_ = next_screenshot_name();
    }

    std::filesystem::path next_screenshot_name() {
        char name[64];
        std::snprintf(name, sizeof name, "staples-view-%03d.png", ++screenshots_);
        return name;
    }

    // ---- panels ----
    void draw_controls() {
        const ImGuiIO& io = ImGui::GetIO();
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(controls_width, io.DisplaySize.y));
        ImGui::Begin("Controls", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
        const Snapshot& s = frame_.snapshot;
        ImGui::Text("N = %d   t = %.4g   phi = %.5f", s.N, s.time, s.packing_fraction);
        ImGui::Text("strain = %.4g   p = %.3e   <z> = %.3f", s.strain, s.pressure, s.mean_contact_number);
        ImGui::Text("%.0f steps/s   %.0f frames/s   %s", frame_.steps_per_second, ui_fps_,
                    frame_.controls.paused ? "PAUSED" : frame_.holding ? "holding at target" : "running");
        if (!frame_.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "error: %s", frame_.error.c_str());
        if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());

        if (ImGui::CollapsingHeader("Presets", ImGuiTreeNodeFlags_DefaultOpen)) {
            ImGui::SetNextItemWidth(-1);
            if (ImGui::BeginCombo("##preset", preset_name_.c_str())) {
                for (const Preset& p : presets_) {
                    if (ImGui::Selectable(p.name.c_str(), p.name == preset_name_)) apply_preset(p);
                    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", p.description.c_str());
                }
                ImGui::EndCombo();
            }
            if (!programme_.empty())
                ImGui::Text("programme: stage %zu of %zu (%s)", stage_ + 1, programme_.size(), drive_name(controls_.drive));
        }

        if (ImGui::CollapsingHeader("Protocol", ImGuiTreeNodeFlags_DefaultOpen)) {
            int drive = int(controls_.drive);
            bool changed = false;
            for (Drive d : {Drive::relax, Drive::compress, Drive::decompress, Drive::shear}) {
                if (d != Drive::relax) ImGui::SameLine();
                changed |= ImGui::RadioButton(drive_name(d), &drive, int(d));
            }
            controls_.drive = Drive(drive);
            float target = float(controls_.target_phi);
            ImGui::SetNextItemWidth(-110);
            if (ImGui::SliderFloat("target phi", &target, 0.01f, 0.9f, "%.4f")) { controls_.target_phi = target; changed = true; }
            double epsilon = controls_.drive == Drive::decompress ? -controls_.compression_rate : controls_.compression_rate;
            if (signed_log_slider("epsilon", epsilon, 1e-7, 1e-1)) {
                controls_.compression_rate = std::abs(epsilon);
                if (controls_.drive == Drive::compress || controls_.drive == Drive::decompress)
                    controls_.drive = epsilon < 0 ? Drive::decompress : Drive::compress;
                changed = true;
            }
            changed |= signed_log_slider("gamma-dot", controls_.shear_rate, 1e-7, 1.0);
            int method = int(controls_.method);
            ImGui::SetNextItemWidth(100);
            if (ImGui::Combo("integrator", &method, "euler\0heun\0rk4\0")) { controls_.method = Method(method); changed = true; }
            ImGui::SameLine();
            float dt = float(controls_.dt);
            ImGui::SetNextItemWidth(80);
            if (ImGui::InputFloat("dt", &dt, 0, 0, "%.4f", ImGuiInputTextFlags_EnterReturnsTrue) && dt > 0) {
                controls_.dt = dt;
                changed = true;
            }
            if (changed) user_edit();

            bool fastest = controls_.speed == 0.0;
            if (ImGui::Checkbox("as fast as possible", &fastest)) { controls_.speed = fastest ? 0.0 : 10.0; push_controls(); }
            if (!fastest) {
                float speed = float(controls_.speed);
                ImGui::SetNextItemWidth(-110);
                if (ImGui::SliderFloat("time / s", &speed, 0.1f, 1e4f, "%.3g", ImGuiSliderFlags_Logarithmic)) {
                    controls_.speed = speed;
                    push_controls();
                }
            }
            if (ImGui::Button(controls_.paused ? "Run (space)" : "Pause (space)")) { controls_.paused = !controls_.paused; push_controls(); }
            ImGui::SameLine();
            if (ImGui::Button("Step (S)")) step_once();
            ImGui::SameLine();
            if (ImGui::Button("Clear statistics")) physics_->push(ClearStatistics{});
        }

        if (ImGui::CollapsingHeader("System")) {
            ImGui::SetNextItemWidth(120);
            ImGui::InputInt("N", &system_.N);
            system_.N = std::clamp(system_.N, 1, 65536);
            float A = float(system_.A), phi0 = float(system_.phi0);
            ImGui::SetNextItemWidth(120);
            if (ImGui::SliderFloat("A", &A, 1.0f, 10.0f, "%.2f")) system_.A = A;
            ImGui::SetNextItemWidth(120);
            if (ImGui::SliderFloat("phi0", &phi0, 0.01f, 0.4f, "%.3f")) system_.phi0 = phi0;
            int drag = int(system_.drag);
            ImGui::SetNextItemWidth(120);
            if (ImGui::Combo("drag", &drag, "thin_rod\0area\0")) system_.drag = DragModel(drag);
            int seed = int(system_.seed);
            ImGui::SetNextItemWidth(120);
            if (ImGui::InputInt("seed", &seed)) system_.seed = std::uint64_t(std::max(0, seed));
            if (ImGui::Button("Reset (R)")) reset_system();
        }

        if (ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) {
            int color = int(style_.color);
            ImGui::SetNextItemWidth(140);
            if (ImGui::Combo("colour", &color, "distinct\0orientation\0contacts\0omega\0energy\0")) {
                style_.color = render::ColorMode(color);
                style_dirty_ = true;
            }
            style_dirty_ |= ImGui::Checkbox("contact network", &style_.contact_network);
            ImGui::SameLine();
            style_dirty_ |= ImGui::Checkbox("images", &style_.periodic_images);
            ImGui::SameLine();
            style_dirty_ |= ImGui::Checkbox("overlay", &style_.overlay);
            if (ImGui::Button("Whole box")) { style_.window.reset(); style_dirty_ = true; }
        }

        if (ImGui::CollapsingHeader("Files", ImGuiTreeNodeFlags_DefaultOpen)) {
            ImGui::SetNextItemWidth(-110);
            ImGui::InputText("##scene file", scene_file_, sizeof scene_file_);
            ImGui::SameLine();
            if (ImGui::Button("Save scene")) save_current_scene();
            if (ImGui::Button("Screenshot (F)")) screenshot_request_ = next_screenshot_name();
            ImGui::SameLine();
            ImGui::SetNextItemWidth(120);
            ImGui::InputText("##video", video_file_, sizeof video_file_);
            ImGui::SameLine();
            if (recorder_ ? ImGui::Button("Stop") : ImGui::Button("Record")) {
                if (recorder_) stop_recording();
                else start_recording(video_file_);
            }
            if (recorder_) ImGui::Text("recording %s: %ld frames", record_file_.string().c_str(), recorder_->frames());
        }

        if (ImGui::CollapsingHeader("Staple", ImGuiTreeNodeFlags_DefaultOpen)) {
            if (selected_ >= 0 && selected_ < s.N) {
                const int i = selected_;
                ImGui::Text("staple %d   r = (%.3f, %.3f)", i, s.position[i].x(), s.position[i].y());
                ImGui::Text("theta = %.4f (%.1f deg mod 360)", s.theta[i],
                            std::fmod(std::fmod(s.theta[i] * 180 / std::numbers::pi, 360.0) + 360.0, 360.0));
                if (i < int(s.contact_number.size())) ImGui::Text("z = %d   energy = %.3e", s.contact_number[i], s.energy[i]);
                if (i < int(frame_.force.size()))
                    ImGui::Text("F = (%.3e, %.3e)   tau = %.3e", frame_.force[i].x(), frame_.force[i].y(), frame_.torque[i]);
                if (i < int(s.angular_velocity.size())) ImGui::Text("theta-dot = %.3e", s.angular_velocity[i]);
            } else {
                ImGui::TextDisabled("click a staple");
            }
        }

        if (ImGui::CollapsingHeader("Help")) {
            ImGui::TextUnformatted("space  pause / run\nS      single step\nR      reset (new random addition)\n"
                                   "F      screenshot (PNG)\nwheel  zoom about the cursor\ndrag   pan\n"
                                   "click  select a staple (its contacts in red)");
        }
        ImGui::End();
    }

    void draw_plots() {
        const ImGuiIO& io = ImGui::GetIO();
        ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - plots_width, 0));
        ImGui::SetNextWindowSize(ImVec2(plots_width, io.DisplaySize.y));
        ImGui::Begin("Plots", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
        ImGui::Checkbox("against strain", &plot_vs_strain_);
        ImGui::SameLine();
        ImGui::Checkbox("compression: against phi", &plot_against_phi_);
        const float height = 70.0f;
        auto series = [&](auto value, auto x_of) {
            Curve c;
            for (const Sample& sample : history_) {
                c.x.push_back(float(x_of(sample)));
                c.y.push_back(float(value(sample)));
            }
            return c;
        };
        auto x_axis = [&](const Sample& s) { return plot_vs_strain_ ? s.strain : s.time; };
        auto x_phi = [](const Sample& s) { return s.packing_fraction; };
        const char* x_name = plot_vs_strain_ ? "strain" : "t";
        const ReferenceLine isostatic{6.0f, 0xFF4040E0, "z = 6"};
        if (plot_against_phi_) {
            plot_xy("p against phi", {series([](const Sample& s) { return s.pressure; }, x_phi)}, {}, height, "phi");
            plot_xy("<z> against phi", {series([](const Sample& s) { return s.mean_contact_number; }, x_phi)}, {isostatic},
                    height, "phi");
        } else {
            plot_xy("p", {series([](const Sample& s) { return s.pressure; }, x_axis)}, {}, height, x_name);
            plot_xy("<z>", {series([](const Sample& s) { return s.mean_contact_number; }, x_axis)}, {isostatic}, height,
                    x_name);
        }
        plot_xy("S2", {series([](const Sample& s) { return s.nematic_order; }, x_axis)}, {}, height, x_name);
        const float isolated = float(frame_.shape.isolated_rotation_ratio());
        plot_xy("omega-bar / gamma-dot", {series([](const Sample& s) { return s.rotation_ratio; }, x_axis)},
                {{isolated, 0xFF40C040, "isolated"}, {0.5f, 0xFF808080, "1/2"}}, height, x_name);

        // P(theta), time-averaged, as a density over [0, 2 pi).
        const auto& counts = frame_.orientation_counts;
        double total = 0.0;
        for (double c : counts) total += c;
        const double bin = 2.0 * std::numbers::pi / orientation_bins;
        std::vector<float> density(counts.size(), 0.0f);
        for (std::size_t k = 0; k < counts.size(); ++k) density[k] = total > 0 ? float(counts[k] / (total * bin)) : 0.0f;
        std::vector<float> analytic;
        if (isolated_staple_ || show_analytic_) {
            for (int k = 0; k <= orientation_bins; ++k)
                analytic.push_back(float(frame_.shape.isolated_rotation_ratio() /
                                         (2.0 * std::numbers::pi * frame_.shape.rotation_factor(k * bin))));
        }
        plot_histogram_with_curve("P(theta) on [0, 2 pi); red: isolated staple", density, analytic, 90.0f);
        ImGui::Checkbox("analytic isolated-staple curve", &show_analytic_);
        const double rate = std::abs(frame_.snapshot.shear_rate);
        if (rate > 0.0)
            ImGui::Text("<|theta-dot|>/gamma-dot = %.4f  (isolated: %.4f)", frame_.mean_abs_rotation_rate / rate,
                        frame_.shape.isolated_rotation_ratio());
        else
            ImGui::TextDisabled("<|theta-dot|>/gamma-dot: needs shear");
        ImGui::Text("statistics over %ld steps", frame_.statistics_steps);
        ImGui::End();
    }

    // ---- the scene ----
    void draw_scene() {
        const ImGuiIO& io = ImGui::GetIO();
        const ImVec2 origin(controls_width, 0);
        const ImVec2 corner(io.DisplaySize.x - plots_width, io.DisplaySize.y);
        const float scale = io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f;
        // Even sizes, so that H.264 recordings of the scene accept them.
        const int width = std::max(16, int((corner.x - origin.x) * scale) & ~1);
        const int height = std::max(16, int((corner.y - origin.y) * scale) & ~1);
        if (frame_.serial == 0 || frame_.snapshot.N == 0) return;
        const Snapshot& s = frame_.snapshot;

        if (!renderer_ || style_dirty_ || width != render_width_ || height != render_height_) {
            if (recorder_ && (width != render_width_ || height != render_height_)) stop_recording();
            renderer_.reset();
            renderer_ = std::make_unique<render::SceneRenderer>(context_, width, height, style_);
            render_width_ = width;
            render_height_ = height;
            style_dirty_ = false;
            rendered_serial_ = -1;
        }
        if (rendered_serial_ != frame_.serial) {
            renderer_->render(s, image_);
            rendered_serial_ = frame_.serial;
            gl_.BindTexture(GL_TEXTURE_2D, texture_);
            gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
            gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
            gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
            gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image_.width, image_.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                           image_.pixels.data());
            if (recorder_) recorder_->add_frame(image_);
        }
        gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
        const ImVec2 shown(origin.x + width / scale, origin.y + height / scale);
        ImDrawList* draw = ImGui::GetBackgroundDrawList();
        draw->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(texture_)), origin, shown);

        const render::ViewTransform view = render::make_view_transform(s.L, width, height, style_.window);
        auto to_plane = [&](ImVec2 p) {
            return Eigen::Vector2d(view.visible.x_min + (p.x - origin.x) * scale / view.pixels_per_unit,
                                   view.visible.y_max - (p.y - origin.y) * scale / view.pixels_per_unit);
        };
        auto to_screen = [&](const Eigen::Vector2d& q) {
            return ImVec2(origin.x + float(view.pixel_x(q.x()) / scale), origin.y + float(view.pixel_y(q.y()) / scale));
        };
        handle_mouse(view, origin, shown, to_plane);
        draw_selection(s, to_screen);
    }

    template <class ToPlane>
    void handle_mouse(const render::ViewTransform& view, ImVec2 origin, ImVec2 corner, ToPlane to_plane) {
        const ImGuiIO& io = ImGui::GetIO();
        const ImVec2 mouse = io.MousePos;
        const bool inside = mouse.x >= origin.x && mouse.x < corner.x && mouse.y >= origin.y && mouse.y < corner.y;
        if (io.WantCaptureMouse || !inside) return;
        render::ViewWindow window{0.5 * (view.visible.x_min + view.visible.x_max),
                                  0.5 * (view.visible.y_min + view.visible.y_max),
                                  view.visible.x_max - view.visible.x_min};
        bool moved = false;
        if (io.MouseWheel != 0.0f) {
            // Zoom about the point under the cursor, which stays where it is.
            const double factor = std::pow(0.85, double(io.MouseWheel));
            const Eigen::Vector2d p = to_plane(mouse);
            window.center_x = p.x() + (window.center_x - p.x()) * factor;
            window.center_y = p.y() + (window.center_y - p.y()) * factor;
            window.width *= factor;
            moved = true;
        }
        if (ImGui::IsMouseDragging(ImGuiMouseButton_Left, 3.0f)) {
            const double units = (view.visible.x_max - view.visible.x_min) / (corner.x - origin.x);
            window.center_x -= io.MouseDelta.x * units;
            window.center_y += io.MouseDelta.y * units;
            moved = moved || io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f;
            dragged_ = true;
        }
        if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
            if (!dragged_) select_at(to_plane(mouse));
            dragged_ = false;
        }
        if (moved) {
            style_.window = window;
            style_dirty_ = true;
        }
    }

    void select_at(const Eigen::Vector2d& point) {
        const Snapshot& s = frame_.snapshot;
        const Box box{s.L, s.strain};
        double best = 0.5 * s.D + 0.3;
        selected_ = -1;
        for (int i = 0; i < s.N; ++i) {
            const Eigen::Vector2d near = s.position[i] + box.nearest_image(point - s.position[i]);
            for (const RodAxis& rod : s.rods[i]) {
                const double d = segment_distance(near, rod.from, rod.to);
                if (d < best) { best = d; selected_ = i; }
            }
        }
    }

    template <class ToScreen>
    void draw_selection(const Snapshot& s, ToScreen to_screen) {
        if (selected_ < 0 || selected_ >= s.N) return;
        ImDrawList* draw = ImGui::GetBackgroundDrawList();
        const Box box{s.L, s.strain};
        const Eigen::Vector2d home = s.position[selected_];
        for (const RodAxis& rod : s.rods[selected_])
            draw->AddLine(to_screen(rod.from), to_screen(rod.to), IM_COL32(255, 220, 0, 160), 4.0f);
        for (const ContactSegment& c : s.contacts) {
            if (int(c.i) != selected_ && int(c.j) != selected_) continue;
            // Bring the contact next to the selected staple's own copy.
            const Eigen::Vector2d shift = box.nearest_image(c.p - home) - (c.p - home);
            draw->AddLine(to_screen(c.p + shift), to_screen(c.q + shift), IM_COL32(230, 30, 30, 255), 3.0f);
            draw->AddCircleFilled(to_screen(0.5 * (c.p + c.q) + shift), 4.0f, IM_COL32(230, 30, 30, 255));
        }
    }

    // ---- files ----
    void write_screenshot(const std::filesystem::path& file, int width, int height) {
        render::RgbaImage image;
        image.width = width;
        image.height = height;
        std::vector<std::uint8_t> rows(std::size_t(4) * width * height);
        gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
        gl_.ReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
        image.pixels.resize(rows.size());
        const std::size_t row_bytes = std::size_t(4) * width;
        for (int row = 0; row < height; ++row)
            std::memcpy(image.pixels.data() + row_bytes * row, rows.data() + row_bytes * (height - 1 - row), row_bytes);
        for (std::size_t k = 3; k < image.pixels.size(); k += 4) image.pixels[k] = 255;
        try {
            render::write_png(file, image);
            status_ = "screenshot " + file.string();
        } catch (const std::exception& e) {
            status_ = std::string("screenshot failed: ") + e.what();
            std::fprintf(stderr, "staples view: %s\n", status_.c_str());
            exit_status_ = 1;
        }
    }

    void start_recording(const std::filesystem::path& file) {
        stop_recording();
        try {
            if (!render::is_video_file(file)) throw InputError(file.string() + ": must end in .mp4 or .mpg");
            if (render_width_ <= 0) throw InputError("nothing drawn yet");
            recorder_ = std::make_unique<render::VideoEncoder>(file, render_width_, render_height_, render::VideoSettings{});
            record_file_ = file;
            status_ = "recording " + file.string();
        } catch (const std::exception& e) {
            status_ = std::string("cannot record: ") + e.what();
        }
    }

    void stop_recording() {
        if (!recorder_) return;
        recorder_->finish();
        status_ = "wrote " + record_file_.string() + " (" + std::to_string(recorder_->frames()) + " frames)";
        recorder_.reset();
    }

    void save_current_scene() {
        try {
            const Scene scene = save_scene(scene_file_, frame_.snapshot, frame_.shape, controls_, frame_.holding);
            status_ = "saved " + scene.file + " (run it with `staples run " + scene.file + "`)";
        } catch (const std::exception& e) {
            status_ = std::string("save failed: ") + e.what();
        }
    }

    void write_log_row() {
        if (!log_.is_open() || frame_.serial == 0) return;
        const Snapshot& s = frame_.snapshot;
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
        char row[256];
        std::snprintf(row, sizeof row, "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%ld,%d,%.6f\n", frame_number_, s.time,
                      s.strain, s.packing_fraction, s.shear_rate, s.compression_rate, frame_.steps,
                      frame_.holding ? 1 : 0, wall);
        log_ << row;
        log_.flush();
    }

    ViewerOptions options_;
    GLFWwindow* window_;
    GlfwContext context_;
    render::GlFunctions gl_;
    GLuint texture_ = 0;
    std::unique_ptr<render::SceneRenderer> renderer_;
    render::SceneStyle style_;
    bool style_dirty_ = true;
    int render_width_ = 0, render_height_ = 0;
    long rendered_serial_ = -1;
    render::RgbaImage image_;

    Controls controls_;
    SystemSpec system_;
    std::unique_ptr<PhysicsThread> physics_;
    ViewFrame frame_;
    std::vector<Sample> incoming_, history_;

    std::vector<Preset> presets_;
    std::string preset_name_;
    std::vector<ProgrammeStage> programme_;
    std::size_t stage_ = 0;
    bool stage_started_ = false;
    double stage_time_ = 0.0, stage_strain_ = 0.0;
    bool isolated_staple_ = false, show_analytic_ = false, plot_against_phi_ = false, plot_vs_strain_ = false;

    int selected_ = -1;
    bool dragged_ = false;
    std::unique_ptr<render::VideoEncoder> recorder_;
    std::filesystem::path record_file_;
    char scene_file_[256] = "viewer-scene.toml";
    char video_file_[256] = "viewer.mp4";
    std::optional<std::filesystem::path> screenshot_request_;
    int screenshots_ = 0;
    std::string status_;

    std::vector<ScriptCommand> script_;
    std::size_t script_next_ = 0;
    long frame_number_ = 0;
    std::ofstream log_;
    bool quit_ = false;
    int exit_status_ = 0;
    double ui_fps_ = 0.0;
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace

int run_viewer(const ViewerOptions& options) {
    glfwSetErrorCallback(remember_glfw_error);
    if (!glfwInit()) {
        std::fprintf(stderr,
                     "staples view: error: cannot open a window (%s).\n"
                     "  Without a display, run the simulation headless with `staples run SCENE` (a [render] table "
                     "writes frames),\n  or give the viewer a virtual display: xvfb-run -a staples view ...\n",
                     last_glfw_error.empty() ? "no display" : last_glfw_error.c_str());
        return 2;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    GLFWwindow* window = glfwCreateWindow(options.width, options.height, "staples view", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "staples view: error: cannot create an OpenGL 3.3 window (%s); use `staples run` instead\n",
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
    int status = 0;
    if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
        std::fprintf(stderr, "staples view: error: Dear ImGui's OpenGL 3 backend did not start\n");
        status = 2;
    } else {
        try {
            Viewer viewer(options, window);
            status = viewer.run();
        } catch (const InputError& e) {
            std::fprintf(stderr, "staples view: error: %s\n", e.what());
            status = 1;
        } catch (const std::exception& e) {
            std::fprintf(stderr, "staples view: error: %s\n", e.what());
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
