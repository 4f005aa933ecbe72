#pragma once
/// \file plots.hpp
/// Small plots drawn with ImGui's draw list: y against a non-uniform x (phi, strain),
/// which PlotLines cannot do, with optional reference lines.

#include <optional>
#include <string>
#include <vector>

namespace staples::ui {

/// The size of a plot's range numbers, as a fraction of the font's.
inline constexpr float range_text_scale = 0.8f;
/// The least height of a plot area: its two y-range numbers one above the other.
inline float shortest_plot_height(float font_size) { return 2.0f * range_text_scale * font_size + 2.0f; }

/// One curve of an XY plot.
struct Curve {
    std::vector<float> x;
    std::vector<float> y;
    unsigned color = 0xFF3AA0FF;  ///< ImGui colour (ABGR)
};

/// A horizontal line at a fixed y (e.g. z = 6).
struct ReferenceLine {
    float y = 0.0f;
    unsigned color = 0xFF4040E0;
    std::string label;
};

/// Draws `curves` in a frame of the current window's width and `height` pixels (at least
/// two text lines), ranges from the data (and the reference lines), under `title` and the
/// reference lines' legend: the y range's ends in a gutter at the frame's left and, with
/// `x_range`, the x range's ends and `x_label` on a line under it (plots stacked on one
/// x axis show it under the last), so no text covers a curve.
void plot_xy(const char* title, const std::vector<Curve>& curves, const std::vector<ReferenceLine>& lines, float height,
             const char* x_label, bool x_range = true);

/// Draws `values` as a histogram (PlotHistogram) with `overlay` on the same scale as a
/// line on top (the analytic curve, one value per bin edge: values.size() + 1 of them),
/// both over [0, max].
void plot_histogram_with_curve(const char* title, const std::vector<float>& values, const std::vector<float>& overlay,
                               float height);

}  // namespace staples::ui
