#pragma once
/// \file capsule_instances.hpp
/// A snapshot turned into the capsules the GPU draws, one instanced quad per rod, in
/// drawing order: staples (three rods per staple and image, shaded as one body with a
/// darker edge; a composite of more rods as two passes of lone capsules, its edges then
/// its fills), the contact network, the box outline.

#include "color.hpp"
#include "scene_style.hpp"
#include "staples/snapshot.hpp"
#include "view_transform.hpp"

#include <vector>

namespace staples::render {

/// One rod's quad as the vertex shader reads it. `axes` are the body's three rod axes
/// (from.x, from.y, to.x, to.y each; a lone capsule repeats its axis); the quad is drawn
/// around axes[own] and shades the pixels nearest to that axis: `fill` inside
/// `fill_radius`, `edge` out to `radius`.
struct CapsuleInstance {
    float axes[3][4];
    float own, radius, fill_radius;
    Rgba fill, edge;
};

/// Builds the capsules of `snapshot` under `style` as seen in `view`; `fill` holds one
/// colour per staple.
std::vector<CapsuleInstance> build_capsule_instances(const Snapshot& snapshot, const SceneStyle& style,
                                                     const ViewTransform& view, const std::vector<Rgba>& fill);

}  // namespace staples::render
