#pragma once
/// \file capsule_instances.hpp
/// A snapshot turned into the capsules the GPU draws, one instanced quad each, in
/// drawing order: staples (outline, then fill, per staple and image), the contact
/// network, the box outline.

#include "color.hpp"
#include "scene_style.hpp"
#include "snapshot.hpp"
#include "view_transform.hpp"

#include <vector>

namespace staples::render {

/// One capsule as the vertex shader reads it: axis from -> to, radius, colour.
struct CapsuleInstance {
    float from_x, from_y, to_x, to_y;
    float radius;
    float red, green, blue, alpha;
};

/// Builds the capsules of `snapshot` under `style` as seen in `view`; `fill` holds one
/// colour per staple.
std::vector<CapsuleInstance> build_capsule_instances(const Snapshot& snapshot,
                                                     const SceneStyle& style,
                                                     const ViewTransform& view,
                                                     const std::vector<Rgba>& fill);

}  // namespace staples::render
