// The viewer's control and plot panels (see viewer_window.hpp).
#include "viewer_window.hpp"

#include "staples/error.hpp"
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
#include <imgui_internal.h>  // the windows' item extents, for the `layout` report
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

namespace staples::ui::detail {
namespace {

// A log slider over |value| in [lo, hi] behind a button that names the sign it sets
// (`positive` / `negative`, e.g. "compress" / "decompress"): true when changed.
bool signed_log_slider(const char* label, double& value, double lo, double hi, const char* positive,
                       const char* negative, float label_width) {
    bool changed = false;
    ImGui::PushID(label);
    const float button_width = std::max(ImGui::CalcTextSize(positive).x, ImGui::CalcTextSize(negative).x) +
                               2.0f * ImGui::GetStyle().FramePadding.x;
    if (ImGui::Button(value < 0 ? negative : positive, ImVec2(button_width, 0))) {
        value = -value;
        changed = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("click to reverse the sign of %s", label);
    ImGui::SameLine();
    float magnitude = float(std::clamp(std::abs(value), lo, hi));
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - label_width);
    if (ImGui::SliderFloat(label, &magnitude, float(lo), float(hi), "%.2e", ImGuiSliderFlags_Logarithmic)) {
        value = std::copysign(double(magnitude), value < 0 ? -1.0 : 1.0);
        changed = true;
    }
    ImGui::PopID();
    return changed;
}

// Continues the row only when a widget `width` wide still fits before the panel's
// right edge; otherwise the widget starts a new line (nothing is cut off at any scale).
void same_line_if_fits(float width) {
    const float right = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width;
    if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}

float button_width(const char* label) {
    return ImGui::CalcTextSize(label, nullptr, true).x + 2.0f * ImGui::GetStyle().FramePadding.x;
}

float check_width(const char* label) {
    return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label, nullptr, true).x;
}

}  // namespace

// ---- panels ----
namespace {

ImU32 to_imgui(const render::Rgba& c) {
    return IM_COL32(int(c.r * 255.0f + 0.5f), int(c.g * 255.0f + 0.5f), int(c.b * 255.0f + 0.5f), 255);
}

}  // namespace

// What the colours mean, for every colour mode (with or without the scene's overlay).
void Viewer::draw_legend() {
    const bool floating = !controls_visible();
    if (floating) {
        // Bottom left, clear of the scene's own overlay (state at the top left, colour bar at the top right).
        ImGui::SetNextWindowPos(ImVec2(8.0f * ui_scale_, ImGui::GetIO().DisplaySize.y - 8.0f * ui_scale_),
                                ImGuiCond_Always, ImVec2(0.0f, 1.0f));
        ImGui::SetNextWindowBgAlpha(0.75f);
        ImGui::Begin("Legend", nullptr,
                     ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                         ImGuiWindowFlags_NoFocusOnAppearing);
        if (canvas_only_) {
            if (ImGui::SmallButton("Panels (Tab)")) canvas_only_ = false;
        } else if (ImGui::SmallButton("Controls (C)")) {
            toggle_controls();
        }
        // Every line wraps at the colour bar's width, so the window keeps its size.
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 220.0f * ui_scale_);
        ImGui::Text("%.0f frames/s   %.0f steps/s", ui_fps_, frame_.steps_per_second);
        if (recorder_)
            ImGui::TextWrapped("recording %s: %ld frames", record_file_.filename().string().c_str(),
                               recorder_->frames());
        draw_dropped_frames();
    }
    const Snapshot& s = frame_.snapshot;
    const render::StapleColors colors = render::color_staples(s, style_.color, style_.color_range);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const float swatch = ImGui::GetTextLineHeight();
    const float bar_width = floating ? 220.0f * ui_scale_ : ImGui::GetContentRegionAvail().x;
    if (style_.color == render::ColorMode::distinct) {
        ImGui::TextWrapped("colour: one per staple, only to tell staples apart");
    } else if (colors.contact_range) {
        ImGui::TextUnformatted("colour: contact number z");
        const auto [lowest, highest] = *colors.contact_range;
        std::vector<int> values = {0};
        const int step = std::max(1, (highest - lowest + 12) / 12);
        for (int z = lowest; z < highest; z += step) values.push_back(z);
        values.push_back(highest);
        float used = 0.0f;
        for (const int z : values) {
            char label[16];
            std::snprintf(label, sizeof label, "%d", z);
            const float item = swatch + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
            if (used > 0.0f && used + item + ImGui::GetStyle().ItemSpacing.x <= bar_width)
                ImGui::SameLine();
            else
                used = 0.0f;
            const ImVec2 at = ImGui::GetCursorScreenPos();
            draw->AddRectFilled(at, ImVec2(at.x + swatch, at.y + swatch),
                                to_imgui(render::contact_number_color(z, lowest, highest)));
            ImGui::Dummy(ImVec2(swatch, swatch));
            ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);
            ImGui::TextUnformatted(label);
            used += item + ImGui::GetStyle().ItemSpacing.x;
        }
    } else if (colors.scale) {
        ImGui::Text("colour: %s", colors.scale->label.c_str());
        const ImVec2 at = ImGui::GetCursorScreenPos();
        constexpr int steps = 48;
        for (int k = 0; k < steps; ++k) {
            const float x0 = at.x + bar_width * k / steps, x1 = at.x + bar_width * (k + 1) / steps;
            draw->AddRectFilled(ImVec2(x0, at.y), ImVec2(x1 + 0.5f, at.y + swatch),
                                to_imgui(render::color_map_at(style_.color, (k + 0.5) / steps)));
        }
        ImGui::Dummy(ImVec2(bar_width, swatch));
        char lower[32], upper[32];
        std::snprintf(lower, sizeof lower, "%.3g", colors.scale->lower);
        std::snprintf(upper, sizeof upper, "%.3g", colors.scale->upper);
        const float start = ImGui::GetCursorPosX();
        ImGui::TextUnformatted(lower);
        ImGui::SameLine(start + bar_width - ImGui::CalcTextSize(upper).x);
        ImGui::TextUnformatted(upper);
    }
    if (style_.contact_network) ImGui::TextWrapped("dark lines: contact network, rod to contact to rod, width ~ |F|");
    if (floating) {
        ImGui::PopTextWrapPos();
        end_panel("legend");
    }
}

// A collapsed, closed plots panel: its button at the bottom right of the canvas.
void Viewer::draw_plots_toggle() {
    const ImGuiIO& io = ImGui::GetIO();
    ImGui::SetNextWindowPos(ImVec2(io.DisplaySize.x - 8.0f * ui_scale_, io.DisplaySize.y - 8.0f * ui_scale_),
                            ImGuiCond_Always, ImVec2(1.0f, 1.0f));
    ImGui::SetNextWindowBgAlpha(0.75f);
    ImGui::Begin("Plots toggle", nullptr,
                 ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                     ImGuiWindowFlags_NoFocusOnAppearing);
    if (ImGui::SmallButton("Plots (P)")) toggle_plots();
    end_panel("plots toggle");
}

void Viewer::end_panel(const char* name) {
    const ImGuiWindow* window = ImGui::GetCurrentWindowRead();
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    PanelNote note;
    note.name = name;
    note.rect = {pos.x, pos.y, pos.x + size.x, pos.y + size.y};
    note.content_right = pos.x + ImGui::GetWindowContentRegionMax().x;
    note.items_right = window->DC.CursorMaxPos.x;
    panel_notes_.push_back(note);
    ImGui::End();
}

void Viewer::note_item(const char* name) {
    ItemNote note;
    note.name = name;
    note.window = ImGui::GetCurrentWindowRead()->Name;
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    note.rect = {lo.x, lo.y, hi.x, hi.y};
    note.content_right = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
    item_notes_.push_back(note);
}

// The controls panel: the state line, then one collapsible section per topic. When the
// sections are taller than the window (scale 2 on 1920x1080 with everything open) the
// panel scrolls; the scroll bar takes its width from the content, so no row runs under it.
void Viewer::draw_controls() {
    const Rect& r = layout_.controls;
    const bool overlay = layout_.controls_place == PanelPlace::overlay;
    ImGui::SetNextWindowPos(ImVec2(r.x0, r.y0));
    ImGui::SetNextWindowSize(ImVec2(r.width(), r.height()));
    if (overlay) ImGui::SetNextWindowBgAlpha(1.0f);  // over the scene: opaque
    // Collapsed and opened over the canvas: its title bar's cross (or C) closes it.
    ImGui::Begin("Controls", overlay ? &controls_open_ : nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    draw_state_lines();
    draw_presets_section();
    draw_protocol_section();
    draw_system_section();
    draw_display_section();
    draw_files_section();
    draw_staple_section();
    draw_help_section();
    end_panel("controls");
}

void Viewer::draw_state_lines() {
    const Snapshot& s = frame_.snapshot;
    ImGui::TextWrapped("N = %d   t = %.4g   phi = %.5f", s.N, s.time, s.packing_fraction);
    ImGui::TextWrapped("strain = %.4g   p = %.3e   <z> = %.3f", s.strain, s.pressure, s.mean_contact_number);
    note_item("<z> = ...");
    ImGui::TextWrapped("%.0f steps/s   %.0f frames/s   %s", frame_.steps_per_second, ui_fps_,
                       frame_.controls.paused ? "PAUSED"
                       : frame_.holding       ? "holding at target"
                                              : "running");
    if (!frame_.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "error: %s", frame_.error.c_str());
    if (!status_.empty()) ImGui::TextWrapped("%s", status_.c_str());
    draw_dropped_frames();
}

// While a recording drops frames (the clock moved more than one interval between two
// drawn frames), a line in red says how many and why.
void Viewer::draw_dropped_frames() {
    if (!recorder_ || !cadence_ || cadence_->dropped() == 0) return;
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.45f, 1.0f));
    ImGui::TextWrapped("%s", cadence_->dropped_message().c_str());
    ImGui::PopStyleColor();
}

void Viewer::draw_presets_section() {
    if (!ImGui::CollapsingHeader("Presets", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::SetNextItemWidth(-1);
    // A scene given by path shows its file name (the whole path would not fit).
    const std::string shown = preset_name_.find('/') != std::string::npos
                                  ? std::filesystem::path(preset_name_).filename().string()
                                  : preset_name_;
    if (ImGui::BeginCombo("##preset", shown.c_str())) {
        for (const Preset& p : presets_) {
            if (ImGui::Selectable(p.name.c_str(), p.name == preset_name_)) apply_preset(p);
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", p.description.c_str());
        }
        ImGui::EndCombo();
    }
    if (!programme_.empty())
        ImGui::TextWrapped("programme: stage %zu of %zu (%s)", stage_ + 1, programme_.size(),
                           drive_name(controls_.drive));
}

void Viewer::draw_protocol_section() {
    if (!ImGui::CollapsingHeader("Protocol", ImGuiTreeNodeFlags_DefaultOpen)) return;
    int drive = int(controls_.drive);
    bool changed = false;
    for (Drive d : {Drive::relax, Drive::compress, Drive::decompress, Drive::shear}) {
        if (d != Drive::relax) same_line_if_fits(check_width(drive_name(d)));
        changed |= ImGui::RadioButton(drive_name(d), &drive, int(d));
    }
    controls_.drive = Drive(drive);
    float target = float(controls_.target_phi);
    ImGui::SetNextItemWidth(-110.0f * ui_scale_);
    if (ImGui::SliderFloat("target phi", &target, 0.01f, 0.9f, "%.4f")) {
        controls_.target_phi = target;
        changed = true;
    }
    note_item("target phi");
    double epsilon = controls_.drive == Drive::decompress ? -controls_.compression_rate : controls_.compression_rate;
    const float label_width = 110.0f * ui_scale_;
    if (signed_log_slider("epsilon", epsilon, 1e-7, 1e-1, "compress", "expand", label_width)) {
        controls_.compression_rate = std::abs(epsilon);
        if (controls_.drive == Drive::compress || controls_.drive == Drive::decompress)
            controls_.drive = epsilon < 0 ? Drive::decompress : Drive::compress;
        changed = true;
    }
    note_item("epsilon");
    changed |= signed_log_slider("gamma-dot", controls_.shear_rate, 1e-7, 1.0, "shear +x", "shear -x", label_width);
    note_item("gamma-dot");
    int method = int(controls_.stepping.method);
    ImGui::SetNextItemWidth(100.0f * ui_scale_);
    if (ImGui::Combo("integrator", &method, "euler\0heun\0rk4\0heun_adaptive\0")) {
        controls_.stepping.method = Method(method);
        changed = true;
    }
    note_item("integrator");
    same_line_if_fits(80.0f * ui_scale_ + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize("dt").x);
    float dt = float(controls_.stepping.dt);
    ImGui::SetNextItemWidth(80.0f * ui_scale_);
    if (ImGui::InputFloat("dt", &dt, 0, 0, "%.4f", ImGuiInputTextFlags_EnterReturnsTrue) && dt > 0) {
        controls_.stepping.dt = dt;
        changed = true;
    }
    note_item("dt");
    if (changed) user_edit();

    bool fastest = controls_.speed == 0.0;
    if (ImGui::Checkbox("as fast as possible", &fastest)) {
        controls_.speed = fastest ? 0.0 : 10.0;
        push_controls();
    }
    note_item("as fast as possible");
    if (!fastest) {
        float speed = float(controls_.speed);
        ImGui::SetNextItemWidth(-110.0f * ui_scale_);
        if (ImGui::SliderFloat("time / s", &speed, 0.1f, 1e4f, "%.3g", ImGuiSliderFlags_Logarithmic)) {
            controls_.speed = speed;
            push_controls();
        }
    }
    if (ImGui::Button(controls_.paused ? "Run (space)" : "Pause (space)")) {
        controls_.paused = !controls_.paused;
        push_controls();
    }
    same_line_if_fits(button_width("Step (S)"));
    if (ImGui::Button("Step (S)")) step_once();
    same_line_if_fits(button_width("Clear statistics"));
    if (ImGui::Button("Clear statistics")) physics_->push(ClearStatistics{});
}

void Viewer::draw_system_section() {
    if (!ImGui::CollapsingHeader("System")) return;
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    ImGui::InputInt("N", &system_.N);
    system_.N = std::clamp(system_.N, 1, 65536);
    float A = float(system_.A), phi0 = float(system_.phi0);
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    if (ImGui::SliderFloat("A", &A, 1.0f, 10.0f, "%.2f")) system_.A = A;
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    if (ImGui::SliderFloat("phi0", &phi0, 0.01f, 0.4f, "%.3f")) system_.phi0 = phi0;
    int drag = int(system_.drag);
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    if (ImGui::Combo("drag", &drag, "thin_rod\0area\0")) system_.drag = DragModel(drag);
    int shape = int(system_.shape);  // composite: an L of two arms of length A
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    if (ImGui::Combo("shape", &shape, "staple\0rod\0disk\0L (composite)\0")) system_.shape = ShapeKind(shape);
    int seed = int(system_.seed);
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    if (ImGui::InputInt("seed", &seed)) system_.seed = std::uint64_t(std::max(0, seed));
    if (ImGui::Button("Reset (R)")) reset_system();
}

void Viewer::draw_display_section() {
    if (!ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) return;
    int color = int(style_.color);
    ImGui::SetNextItemWidth(140.0f * ui_scale_);
    if (ImGui::Combo("colour", &color, "distinct\0orientation\0contacts\0omega\0energy\0")) {
        style_.color = render::ColorMode(color);
        style_dirty_ = true;
    }
    style_dirty_ |= ImGui::Checkbox("contact network", &style_.contact_network);
    same_line_if_fits(check_width("images"));
    style_dirty_ |= ImGui::Checkbox("images", &style_.periodic_images);
    same_line_if_fits(check_width("overlay"));
    style_dirty_ |= ImGui::Checkbox("overlay", &style_.overlay);
    if (ImGui::Button("Whole box")) {
        style_.window.reset();
        style_dirty_ = true;
    }
    same_line_if_fits(button_width("Canvas only (Tab)"));
    if (ImGui::Button("Canvas only (Tab)")) canvas_only_ = true;
    draw_legend();
    float scale = ui_scale_;
    ImGui::SetNextItemWidth(-110.0f * ui_scale_);
    if (ImGui::SliderFloat("UI scale", &scale, smallest_ui_scale, largest_ui_scale, "%.2f")) set_ui_scale(scale);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("fonts, widgets and plots; also Ctrl +, Ctrl -, Ctrl 0");
    note_item("UI scale");
}

void Viewer::draw_files_section() {
    if (!ImGui::CollapsingHeader("Files", ImGuiTreeNodeFlags_DefaultOpen)) return;
    ImGui::SetNextItemWidth(-110.0f * ui_scale_);
    ImGui::InputText("##scene file", scene_file_, sizeof scene_file_);
    same_line_if_fits(button_width("Save scene"));
    if (ImGui::Button("Save scene")) save_current_scene();
    if (ImGui::Button("Screenshot (F)")) screenshot_request_ = next_screenshot_name();
    same_line_if_fits(120.0f * ui_scale_);
    ImGui::SetNextItemWidth(120.0f * ui_scale_);
    ImGui::InputText("##video", video_file_, sizeof video_file_);
    same_line_if_fits(button_width(recorder_ ? "Stop" : "Record"));
    if (recorder_ ? ImGui::Button("Stop") : ImGui::Button("Record")) {
        if (recorder_)
            stop_recording();
        else
            start_recording(video_file_);
    }
    float every = float(record_every_);
    ImGui::SetNextItemWidth(100.0f * ui_scale_);
    if (ImGui::InputFloat("##record every", &every, 0, 0, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue) && every > 0)
        record_every_ = every;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "a frame each time the simulation clock advanced by this much (from the next Record); at "
            "most one per drawn frame, the rest are counted as dropped");
    same_line_if_fits(110.0f * ui_scale_);
    int clock = record_by_strain_ ? 1 : 0;
    ImGui::SetNextItemWidth(110.0f * ui_scale_);
    if (ImGui::Combo("##record clock", &clock, "of time t\0of strain\0")) record_by_strain_ = clock == 1;
    same_line_if_fits(ImGui::CalcTextSize("per frame").x);
    ImGui::TextUnformatted("per frame");
    if (recorder_) ImGui::TextWrapped("recording %s: %ld frames", record_file_.string().c_str(), recorder_->frames());
}

void Viewer::draw_staple_section() {
    if (!ImGui::CollapsingHeader("Staple", ImGuiTreeNodeFlags_DefaultOpen)) return;
    const Snapshot& s = frame_.snapshot;
    if (selected_ < 0 || selected_ >= s.N) {
        ImGui::TextDisabled("click a staple");
        return;
    }
    const int i = selected_;
    ImGui::TextWrapped("staple %d   r = (%.3f, %.3f)", i, s.position[i].x(), s.position[i].y());
    ImGui::TextWrapped("theta = %.4f (%.1f deg mod 360)", s.theta[i],
                       std::fmod(std::fmod(s.theta[i] * 180 / std::numbers::pi, 360.0) + 360.0, 360.0));
    if (i < int(s.contact_number.size()))
        ImGui::TextWrapped("z = %d   energy = %.3e", s.contact_number[i], s.energy[i]);
    if (i < int(frame_.force.size()))
        ImGui::TextWrapped("F = (%.3e, %.3e)   tau = %.3e", frame_.force[i].x(), frame_.force[i].y(), frame_.torque[i]);
    if (i < int(s.angular_velocity.size())) ImGui::TextWrapped("theta-dot = %.3e", s.angular_velocity[i]);
}

void Viewer::draw_help_section() {
    if (!ImGui::CollapsingHeader("Help")) return;
    ImGui::TextUnformatted(
        "space  pause / run\nS      single step\nR      reset (new random addition)\n"
        "F      screenshot (PNG)\nTab    canvas only / panels\n"
        "C, P   open / close the controls, the plots (when collapsed)\n"
        "Ctrl + / Ctrl -   larger / smaller UI\nCtrl 0  UI scale 1\nwheel  zoom about the cursor\n"
        "drag   pan\nclick  select a staple (its contacts in red)");
}

void Viewer::draw_plots() {
    const Rect& r = layout_.plots;
    const bool overlay = layout_.plots_place == PanelPlace::overlay;
    ImGui::SetNextWindowPos(ImVec2(r.x0, r.y0));
    ImGui::SetNextWindowSize(ImVec2(r.width(), r.height()));
    if (overlay) ImGui::SetNextWindowBgAlpha(1.0f);
    ImGui::Begin("Plots", overlay ? &plots_open_ : nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    const float top = ImGui::GetCursorPosY();
    ImGui::Checkbox("against strain", &plot_vs_strain_);
    ImGui::Checkbox("compression: against phi", &plot_against_phi_);
    // Five plots (the histogram 1.3 times as tall) share what the rest of the panel leaves
    // of the window's height, as measured in the previous frame, so the panel never needs
    // a scroll bar (which would cover its right edge). The first frame guesses the rest.
    const float line = ImGui::GetFrameHeightWithSpacing();
    const float bottom = ImGui::GetWindowContentRegionMax().y;
    const float rest = plots_rest_height_ > 0.0f ? plots_rest_height_ : 18.0f * line;
    const float shortest = shortest_plot_height(ImGui::GetFontSize());
    const float height = std::clamp((bottom - top - rest - 0.5f * line) / 5.3f, shortest, 160.0f * ui_scale_);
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
        plot_xy("p against phi", {series([](const Sample& s) { return s.pressure; }, x_phi)}, {}, height, "phi", false);
        plot_xy("<z> against phi", {series([](const Sample& s) { return s.mean_contact_number; }, x_phi)}, {isostatic},
                height, "phi");
    } else {
        plot_xy("p", {series([](const Sample& s) { return s.pressure; }, x_axis)}, {}, height, x_name, false);
        plot_xy("<z>", {series([](const Sample& s) { return s.mean_contact_number; }, x_axis)}, {isostatic}, height,
                x_name, false);
    }
    // The plots against t (or strain) share one x axis, whose range is under the last.
    plot_xy("S2", {series([](const Sample& s) { return s.nematic_order; }, x_axis)}, {}, height, x_name, false);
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
    plot_histogram_with_curve("P(theta) on [0, 2 pi); red: isolated", density, analytic, 1.3f * height);
    ImGui::Checkbox("analytic isolated-staple curve", &show_analytic_);
    const double rate = std::abs(frame_.snapshot.shear_rate);
    if (rate > 0.0) {
        ImGui::TextWrapped("<|theta-dot|>/gamma-dot = %.4f", frame_.mean_abs_rotation_rate / rate);
        ImGui::TextWrapped("  isolated staple: %.4f", frame_.shape.isolated_rotation_ratio());
    } else
        ImGui::TextWrapped("<|theta-dot|>/gamma-dot: needs shear");
    ImGui::TextWrapped("statistics over %ld steps", frame_.statistics_steps);
    if (!frame_.statistics_note.empty()) ImGui::TextWrapped("%s", frame_.statistics_note.c_str());
    plots_rest_height_ = ImGui::GetCursorPosY() - top - 5.3f * height;
    end_panel("plots");
}

}  // namespace staples::ui::detail
