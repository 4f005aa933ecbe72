#pragma once
/// \file image_compare.hpp
/// Comparing rendered frames within what llvmpipe's rounding allows, and reading pixels
/// at plane coordinates.

#include "rgba_image.hpp"
#include "view_transform.hpp"
#include "color.hpp"

#include <array>
#include <string>

namespace staples::render::testing {

/// How far two images of the same size are apart.
struct ImageDifference {
    double mean_abs = 0.0;            ///< mean |difference| over all channels (0..255)
    int max_abs = 0;                  ///< largest channel difference
    double fraction_different = 0.0;  ///< pixels with a channel differing by more than 24
};

/// The difference of `a` and `b` (same size required; else max_abs = 256).
ImageDifference compare_images(const RgbaImage& a, const RgbaImage& b);

/// RGB of the pixel that covers plane point (x, y) in `view`.
std::array<int, 3> pixel_at(const RgbaImage& image, const ViewTransform& view, double x, double y);

/// `color` as 8-bit RGB.
std::array<int, 3> as_bytes(const Rgba& color);

/// Whether two RGB triples agree within `tolerance` per channel.
bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance = 3);

/// Golden directory and the switch to rewrite goldens (STAPLES_UPDATE_GOLDEN=1).
std::string golden_directory();
/// True when the goldens are to be rewritten instead of compared.
bool updating_goldens();

/// Writes the image a failed golden comparison produced as NAME_actual.png under the
/// test program's scratch directory (never the working or source directory); its path.
std::string keep_actual_image(const std::string& name, const RgbaImage& image);

}  // namespace staples::render::testing
