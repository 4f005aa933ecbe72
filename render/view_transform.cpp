#include "view_transform.hpp"

#include <algorithm>

namespace staples::render {

ViewTransform make_view_transform(double box_side, int width, int height, const std::optional<ViewWindow>& window) {
    ViewTransform view;
    view.width = width;
    view.height = height;
    double center_x = 0.0, center_y = 0.0;
    if (window) {
        center_x = window->center_x;
        center_y = window->center_y;
        view.pixels_per_unit = width / window->width;
    } else {
        const double shown = box_side * (1.0 + 2.0 * whole_box_margin);
        view.pixels_per_unit = std::min(width, height) / shown;
    }
    const double half_width = 0.5 * width / view.pixels_per_unit;
    const double half_height = 0.5 * height / view.pixels_per_unit;
    view.visible = {center_x - half_width, center_y - half_height, center_x + half_width, center_y + half_height};
    return view;
}

}  // namespace staples::render
