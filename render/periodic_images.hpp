#pragma once
/// \file periodic_images.hpp
/// Which periodic images of an object fall inside the view, under Lees-Edwards
/// boundaries (docs/physics.md: the image of the box at y +- L is shifted by +- gamma L along x).

#include "view_transform.hpp"

#include <Eigen/Core>
#include <vector>

namespace staples::render {

/// The Lees-Edwards shift S = (gamma mod 1) L with floor-mod, so S is in [0, L) for any
/// strain, as in docs/physics.md's state files.
double lees_edwards_shift(double box_side, double strain);

/// Offsets (k_x L + k_y S, k_y L) of every image, the original (0, 0) included, of an
/// object with bounding box `bounds` that overlaps `visible`. Empty when none does.
std::vector<Eigen::Vector2d> periodic_image_offsets(const PlaneRect& bounds, const PlaneRect& visible, double box_side,
                                                    double strain);

}  // namespace staples::render
