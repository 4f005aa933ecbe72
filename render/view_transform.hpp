#pragma once
/// \file view_transform.hpp
/// The map from the simulation plane (units of D, y up) to an image's pixels (y down).

#include "scene_style.hpp"

namespace staples::render {

/// An axis-aligned rectangle in the plane.
struct PlaneRect {
    double x_min = 0.0;
    double y_min = 0.0;
    double x_max = 0.0;
    double y_max = 0.0;
};

/// The part of the plane an image shows, with square pixels.
struct ViewTransform {
    PlaneRect visible;             ///< plane rectangle covering the whole image
    double pixels_per_unit = 1.0;  ///< pixels per D
    int width = 0;                 ///< image width in pixels
    int height = 0;                ///< image height in pixels

    /// Pixel column (0 at the left edge) of plane coordinate x.
    double pixel_x(double x) const { return (x - visible.x_min) * pixels_per_unit; }
    /// Pixel row (0 at the top edge) of plane coordinate y.
    double pixel_y(double y) const { return (visible.y_max - y) * pixels_per_unit; }
};

/// Fraction of the box side left as margin around the box in the whole-box view, so
/// that the box outline and the edge of the images stay visible.
inline constexpr double whole_box_margin = 0.03;

/// The view of a `width` x `height` image onto a box of side `box_side`: the whole box
/// centred with a margin, or `window` when given.
ViewTransform make_view_transform(double box_side, int width, int height, const std::optional<ViewWindow>& window);

}  // namespace staples::render
