#pragma once
/// \file viewer_window.hpp
/// The viewer's window (internal to ui/). viewer.cpp opens it and runs the frame loop,
/// the edits, the presets' programmes and the scripts; viewer_panels.cpp draws the
/// control and plot panels; viewer_canvas.cpp draws the scene and handles the mouse,
/// screenshots, video recording, scene export and the frame log.

#include "viewer.hpp"

#include "glfw_context.hpp"
#include "layout.hpp"
#include "physics_thread.hpp"
#include "plots.hpp"
#include "presets.hpp"
#include "record_cadence.hpp"
#include "scene_renderer.hpp"
#include "video_encoder.hpp"
#include "view_script.hpp"
#include "view_transform.hpp"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace staples::ui::detail {

constexpr float smallest_ui_scale = 0.5f, largest_ui_scale = 4.0f;
constexpr std::size_t history_limit = 4000;

class Viewer {
public:
    Viewer(const ViewerOptions& options, GLFWwindow* window);
    ~Viewer();
    int run();

private:
    // ---- edits: widgets and scripts both end here ----
    // Sends the controls; while a programme runs only its speed and pause (the stages
    // are the physics thread's), else the whole drive.
    void push_controls() {
        if (!programme_.empty())
            physics_->push(SetPace{controls_.speed, controls_.paused});
        else
            physics_->push(SetControls{controls_});
    }

    // A change made by hand (or by a script's `set`): the preset's programme stops.
    void user_edit();
    void reset_system();
    void apply_preset(const Preset& preset, bool rebuild = true);

    // Follows the programme the physics thread runs (its stage, its end).
    void follow_programme();

    // Sets one named setting as its widget would; false with a message when the value is bad.
    bool apply_setting(const std::string& key, const std::string& value, std::string& message);
    // apply_setting's keys of the physics controls, of the next system and of the view;
    // nullopt when the key is none of theirs.
    struct SettingValue;
    std::optional<bool> apply_control_setting(const SettingValue& v);
    std::optional<bool> apply_system_setting(const SettingValue& v);
    std::optional<bool> apply_view_setting(const SettingValue& v);
    void run_script();
    void step_once();
    void take_samples();
    void handle_keys();
    std::filesystem::path next_screenshot_name();

    // ---- panels ----
    // Fonts and style for ui_scale_, rebuilt between frames when the scale changed.
    void apply_ui_scale();
    void set_ui_scale(float scale);
    // The layout of this frame (layout.hpp), from the window's size, the scale, Tab and
    // the collapsed panels' toggles.
    void update_layout();
    void toggle_controls();
    void toggle_plots();
    bool controls_visible() const {
        return layout_.controls_place == PanelPlace::docked || layout_.controls_place == PanelPlace::overlay;
    }
    bool plots_visible() const {
        return layout_.plots_place == PanelPlace::docked || layout_.plots_place == PanelPlace::overlay;
    }
    void draw_plots_toggle();
    // Ends a panel's window, noting its rectangle and how far its items reach (for `layout`).
    void end_panel(const char* name);
    // Notes the last item's rectangle under `name` (for `layout`).
    void note_item(const char* name);
    void write_layout(const std::filesystem::path& file);
    void draw_legend();
    void draw_controls();
    // The controls panel's parts, top to bottom.
    void draw_state_lines();
    void draw_dropped_frames();
    void draw_presets_section();
    void draw_protocol_section();
    void draw_system_section();
    void draw_display_section();
    void draw_files_section();
    void draw_staple_section();
    void draw_help_section();
    void draw_plots();

    // ---- the scene ----
    void draw_scene();
    template <class ToPlane>
    void handle_mouse(const render::ViewTransform& view, ImVec2 origin, ImVec2 corner, ToPlane to_plane);
    void select_at(const Eigen::Vector2d& point);
    template <class ToScreen>
    void draw_selection(const Snapshot& s, ToScreen to_screen);

    // ---- files ----
    void write_screenshot(const std::filesystem::path& file, int width, int height);
    // False with a message (also in status_) when it cannot start.
    bool start_recording(const std::filesystem::path& file, std::string* message = nullptr);
    void stop_recording();
    void save_current_scene();
    void write_log_row();

    ViewerOptions options_;
    GLFWwindow* window_;
    GlfwContext context_;
    render::GlFunctions gl_;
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
    long programme_id_ = 0;
    bool isolated_staple_ = false, show_analytic_ = false, plot_against_phi_ = false, plot_vs_strain_ = false;

    int selected_ = -1;
    bool dragged_ = false;
    std::unique_ptr<render::VideoEncoder> recorder_;
    std::filesystem::path record_file_;
    // Recording by the simulation's clock, like [render].every / every_strain: a frame
    // each time t (or the strain) moved another record_every_ along a grid counted from
    // the first frame, at most one per drawn frame (record_cadence.hpp); intervals that
    // passed between two drawn frames without a frame are counted as dropped and shown.
    double record_every_ = 1.0;
    bool record_by_strain_ = false;
    std::optional<RecordCadence> cadence_;  // while recording
    char scene_file_[256] = "viewer-scene.toml";
    char video_file_[256] = "viewer.mp4";
    std::optional<std::filesystem::path> screenshot_request_;
    int screenshots_ = 0;
    bool scene_shown_ = false;       // a frame has shown the scene
    bool first_shot_taken_ = false;  // --screenshot without --frames: taken
    std::string status_;

    std::vector<ScriptCommand> script_;
    std::size_t script_next_ = 0;
    long frame_number_ = 0;
    std::ofstream log_;
    bool quit_ = false;
    int exit_status_ = 0;
    double ui_fps_ = 0.0;
    float ui_scale_ = 1.0f;
    float applied_ui_scale_ = 0.0f;  // the scale the font atlas was built for
    bool canvas_only_ = false;       // the scene fills the window, no panels
    bool controls_open_ = false;     // a collapsed controls panel is opened over the canvas
    bool plots_open_ = false;        // a collapsed plots panel is opened over the canvas
    Layout layout_;
    // What this frame drew, for the script's `layout FILE`: each window's rectangle, the
    // right edge of its content region and the furthest any of its items reached, and
    // the rectangles of the labelled widgets noted.
    struct PanelNote {
        std::string name;
        Rect rect;
        float content_right = 0.0f, items_right = 0.0f;
    };
    struct ItemNote {
        std::string name, window;
        Rect rect;
        float content_right = 0.0f;
    };
    std::vector<PanelNote> panel_notes_;
    std::vector<ItemNote> item_notes_;
    std::optional<std::filesystem::path> layout_request_;
    float plots_rest_height_ = 0.0f;  // the plots panel's height less its plots, last frame
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point next_frame_ = started_;  // the frame cap's next slot
};

}  // namespace staples::ui::detail
