// The viewer's scene view, mouse picking and files (see viewer_window.hpp).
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
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <nlohmann/json.hpp>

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

// Distance from point p to the segment a-b.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

}  // namespace

// ---- the scene ----
void Viewer::draw_scene() {
    const ImGuiIO& io = ImGui::GetIO();
    const ImVec2 origin(layout_.canvas.x0, layout_.canvas.y0);
    const ImVec2 corner(layout_.canvas.x1, layout_.canvas.y1);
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
        // The frame stays on the GPU, shown from the renderer's texture; only a recording
        // reads it back.
        const bool take = recorder_ && cadence_ && cadence_->take(s.time, s.strain);
        renderer_->draw(s, take);
        if (take && renderer_->read_back(image_)) recorder_->add_frame(image_);
        rendered_serial_ = frame_.serial;
    }
    gl_.BindFramebuffer(GL_FRAMEBUFFER, 0);
    const ImVec2 shown(origin.x + width / scale, origin.y + height / scale);
    ImDrawList* draw = ImGui::GetBackgroundDrawList();
    // GL's first row is the bottom: the texture is shown flipped.
    draw->AddImage(reinterpret_cast<ImTextureID>(static_cast<std::intptr_t>(renderer_->color_texture())), origin, shown,
                   ImVec2(0, 1), ImVec2(1, 0));
    scene_shown_ = true;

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
void Viewer::handle_mouse(const render::ViewTransform& view, ImVec2 origin, ImVec2 corner, ToPlane to_plane) {
    const ImGuiIO& io = ImGui::GetIO();
    const ImVec2 mouse = io.MousePos;
    const bool inside = mouse.x >= origin.x && mouse.x < corner.x && mouse.y >= origin.y && mouse.y < corner.y;
    if (io.WantCaptureMouse || !inside) return;
    render::ViewWindow window{0.5 * (view.visible.x_min + view.visible.x_max),
                              0.5 * (view.visible.y_min + view.visible.y_max), view.visible.x_max - view.visible.x_min};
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

void Viewer::select_at(const Eigen::Vector2d& point) {
    const Snapshot& s = frame_.snapshot;
    const Box box{s.L, s.strain};
    double best = 0.5 * s.D + 0.3;
    selected_ = -1;
    for (int i = 0; i < s.N; ++i) {
        const Eigen::Vector2d near = s.position[i] + box.nearest_image(point - s.position[i]);
        for (const RodAxis& rod : s.rods[i]) {
            const double d = segment_distance(near, rod.from, rod.to);
            if (d < best) {
                best = d;
                selected_ = i;
            }
        }
    }
}

template <class ToScreen>
void Viewer::draw_selection(const Snapshot& s, ToScreen to_screen) {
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
void Viewer::write_screenshot(const std::filesystem::path& file, int width, int height) {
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

bool Viewer::start_recording(const std::filesystem::path& file, std::string* message) {
    stop_recording();
    try {
        if (!render::is_video_file(file)) throw InputError(file.string() + ": must end in .mp4 or .mpg");
        if (render_width_ <= 0) throw InputError("nothing drawn yet");
        recorder_ =
            std::make_unique<render::VideoEncoder>(file, render_width_, render_height_, render::VideoSettings{});
        record_file_ = file;
        cadence_.emplace(record_by_strain_ ? Clock::strain : Clock::time, record_every_);
        rendered_serial_ = -1;  // the movie starts with the snapshot on screen now
        status_ = "recording " + file.string();
        return true;
    } catch (const std::exception& e) {
        status_ = std::string("cannot record: ") + e.what();
        if (message) *message = e.what();
        return false;
    }
}

void Viewer::stop_recording() {
    if (!recorder_) return;
    recorder_->finish();
    status_ = "wrote " + record_file_.string() + " (" + std::to_string(recorder_->frames()) + " frames";
    if (cadence_ && cadence_->dropped() > 0)
        status_ += "; " + cadence_->dropped_message().substr(std::string("recording: ").size());
    status_ += ")";
    std::fprintf(stderr, "staples view: %s\n", status_.c_str());
    recorder_.reset();
}

// The layout drawn this frame, for tests and for checking a projector's size: the
// window, the canvas and its share of the width, where each panel is, and the
// rectangles of the windows and of the labelled widgets with their windows' content edge.
void Viewer::write_layout(const std::filesystem::path& file) {
    auto rect = [](const Rect& r) { return nlohmann::json::array({r.x0, r.y0, r.x1, r.y1}); };
    const ImGuiIO& io = ImGui::GetIO();
    nlohmann::json out;
    out["window"] = {io.DisplaySize.x, io.DisplaySize.y};
    out["ui_scale"] = ui_scale_;
    out["min_canvas_share"] = min_canvas_share;
    out["canvas"] = rect(layout_.canvas);
    out["canvas_share"] = io.DisplaySize.x > 0 ? layout_.canvas.width() / io.DisplaySize.x : 0.0f;
    out["recording_size"] = {render_width_, render_height_};
    out["controls"] = panel_place_name(layout_.controls_place);
    out["plots"] = panel_place_name(layout_.plots_place);
    out["windows"] = nlohmann::json::array();
    for (const PanelNote& n : panel_notes_)
        out["windows"].push_back({{"name", n.name},
                                  {"rect", rect(n.rect)},
                                  {"content_right", n.content_right},
                                  {"items_right", n.items_right}});
    out["items"] = nlohmann::json::array();
    for (const ItemNote& n : item_notes_)
        out["items"].push_back(
            {{"name", n.name}, {"window", n.window}, {"rect", rect(n.rect)}, {"content_right", n.content_right}});
    std::ofstream stream(file);
    stream << out.dump(1) << "\n";
    if (!stream) {
        status_ = "layout: cannot write " + file.string();
        std::fprintf(stderr, "staples view: %s\n", status_.c_str());
        exit_status_ = 1;
    }
}

void Viewer::save_current_scene() {
    try {
        const Scene scene = save_scene(scene_file_, frame_.snapshot, frame_.shape, controls_, frame_.holding);
        status_ = "saved " + scene.file + " (run it with `staples run " + scene.file + "`)";
    } catch (const std::exception& e) {
        status_ = std::string("save failed: ") + e.what();
    }
}

void Viewer::write_log_row() {
    if (!log_.is_open() || frame_.serial == 0) return;
    const Snapshot& s = frame_.snapshot;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    char row[320];
    std::snprintf(row, sizeof row, "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%ld,%d,%.6f,%.2f,%.1f,%.2f\n", frame_number_,
                  s.time, s.strain, s.packing_fraction, s.shear_rate, s.compression_rate, frame_.steps,
                  frame_.holding ? 1 : 0, wall, ui_fps_, frame_.steps_per_second, double(ui_scale_));
    log_ << row;
    log_.flush();
}

}  // namespace staples::ui::detail
