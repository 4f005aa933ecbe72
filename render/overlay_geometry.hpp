#pragma once
/// \file overlay_geometry.hpp
/// The overlay in pixel coordinates: a panel with t, phi, strain, p and <z>, and a
/// colour bar (or, for contact numbers, a legend of swatches).

#include "glyph_atlas.hpp"
#include "scene_style.hpp"
#include "staples/snapshot.hpp"
#include "staple_coloring.hpp"

#include <vector>

namespace staples::render {

/// One overlay vertex as the overlay shader reads it; u < 0 means a plain colour.
struct OverlayVertex {
    float x, y;
    float u, v;
    float red, green, blue, alpha;
};

/// Overlay font size in pixels for an image of this size (readable, never dominant).
float overlay_font_pixels(int width, int height);

/// Triangles of the overlay of `snapshot` for a `width` x `height` image.
std::vector<OverlayVertex> build_overlay(const Snapshot& snapshot, const SceneStyle& style, const StapleColors& colors,
                                         const GlyphAtlas& atlas, int width, int height);

}  // namespace staples::render
