#include "layout.hpp"

#include <algorithm>

namespace staples::ui {

const char* panel_place_name(PanelPlace place) {
    switch (place) {
        case PanelPlace::docked: return "docked";
        case PanelPlace::overlay: return "overlay";
        case PanelPlace::closed: return "closed";
        case PanelPlace::hidden: return "hidden";
    }
    return "?";
}

Layout make_layout(const LayoutRequest& r) {
    Layout l;
    const float w = r.width, h = r.height;
    l.canvas = {0.0f, 0.0f, w, h};
    if (r.canvas_only) {
        l.controls_place = l.plots_place = PanelPlace::hidden;
        return l;
    }
    // Scaled widths; an overlay is never wider than the window.
    const float controls = std::min(base_controls_width * r.scale, w);
    const float plots = std::min(base_plots_width * r.scale, w);
    const float budget = (1.0f - min_canvas_share) * w;
    const bool dock_controls = controls <= budget;
    const bool dock_plots = dock_controls && controls + plots <= budget;
    l.overlays_fit_together = controls + plots <= w;
    if (dock_controls) {
        l.controls_place = PanelPlace::docked;
        l.controls = {0.0f, 0.0f, controls, h};
        l.canvas.x0 = controls;
    } else {
        l.controls_place = r.controls_open ? PanelPlace::overlay : PanelPlace::closed;
    }
    if (dock_plots) {
        l.plots_place = PanelPlace::docked;
        l.canvas.x1 = w - plots;
    } else {
        l.plots_place = r.plots_open ? PanelPlace::overlay : PanelPlace::closed;
    }
    // Two overlays that would overlap: the plots stay, the controls close.
    if (l.controls_place == PanelPlace::overlay && l.plots_place == PanelPlace::overlay && !l.overlays_fit_together)
        l.controls_place = PanelPlace::closed;
    if (l.controls_place == PanelPlace::overlay) l.controls = {0.0f, 0.0f, controls, h};
    if (l.plots_place == PanelPlace::docked || l.plots_place == PanelPlace::overlay) l.plots = {w - plots, 0.0f, w, h};
    return l;
}

}  // namespace staples::ui
