#pragma once
/// \file layout.hpp
/// Where the viewer's panels and its scene (the canvas) go in the window, for a window
/// size and UI scale. The canvas keeps at least min_canvas_share of the width: panels
/// that do not fit beside it at their scaled widths are collapsed, the plots first, then
/// the controls. A collapsed panel is a toggle (a button, a key) that opens it as an
/// overlay over the canvas, so the canvas (and a recording of it) keeps its size. Two
/// open overlays never overlap each other: when they would, opening one closes the other.

namespace staples::ui {

/// The smallest part of the window's width the canvas keeps while panels are shown.
constexpr float min_canvas_share = 0.55f;
/// Panel widths at UI scale 1; they grow with the scale.
constexpr float base_controls_width = 340.0f;
constexpr float base_plots_width = 360.0f;

struct Rect {
    float x0 = 0.0f, y0 = 0.0f, x1 = 0.0f, y1 = 0.0f;
    float width() const { return x1 - x0; }
    float height() const { return y1 - y0; }
    bool empty() const { return !(x1 > x0 && y1 > y0); }
    /// Whether the two share an area (touching edges do not count).
    bool overlaps(const Rect& o) const {
        return !empty() && !o.empty() && x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
    }
};

/// How a panel is shown.
enum class PanelPlace {
    docked,   ///< beside the canvas, full height
    overlay,  ///< collapsed, and opened: over the canvas, full height
    closed,   ///< collapsed and not opened: only its toggle shows
    hidden,   ///< canvas only (Tab): nothing
};

const char* panel_place_name(PanelPlace place);

struct LayoutRequest {
    float width = 0.0f, height = 0.0f;  ///< the window, in ImGui's units (points)
    float scale = 1.0f;                 ///< the UI scale
    bool canvas_only = false;           ///< Tab: the canvas fills the window, no panels
    bool controls_open = false;         ///< a collapsed controls panel is opened
    bool plots_open = false;            ///< a collapsed plots panel is opened
};

struct Layout {
    Rect canvas;           ///< the scene (and what a recording holds)
    Rect controls, plots;  ///< empty unless docked or overlay
    PanelPlace controls_place = PanelPlace::docked, plots_place = PanelPlace::docked;
    /// Whether both panels may be open as overlays at once (they fit side by side).
    bool overlays_fit_together = true;
};

/// The layout for a request. When both overlays are asked for and do not fit side by
/// side, the plots win (the caller keeps the request exclusive; see Viewer).
Layout make_layout(const LayoutRequest& request);

}  // namespace staples::ui
