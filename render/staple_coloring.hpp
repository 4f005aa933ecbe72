#pragma once
/// \file staple_coloring.hpp
/// The fill colour of each staple under a colour mode, and the scale a colour bar shows.

#include "color.hpp"
#include "scene_style.hpp"
#include "staples/snapshot.hpp"

#include <string>
#include <vector>

namespace staples::render {

/// The values a continuous colour mode maps onto its colour map.
struct ColorScale {
    double lower = 0.0;  ///< value at the start of the map
    double upper = 1.0;  ///< value at its end
    std::string label;   ///< quantity shown, e.g. "θ mod 2π"
};

/// Fill colours, one per staple, and the scale used (none for distinct and contacts).
struct StapleColors {
    std::vector<Rgba> fill;
    std::optional<ColorScale> scale;
    /// Contacts mode: the contact numbers the map spans, lowest (>= 1) to highest.
    std::optional<std::array<int, 2>> contact_range;
};

/// Colours the staples of `snapshot`. Without a fixed `range` continuous modes span the
/// snapshot's values: omega symmetric about 0, energy from 0 to its maximum, contacts from
/// the smallest nonzero z_i present to the largest (0 is always grey). Staples whose
/// value the snapshot lacks (no angular velocities, no contacts) are grey.
StapleColors color_staples(const Snapshot& snapshot, ColorMode mode, const std::optional<std::array<double, 2>>& range);

/// The colour of a continuous mode's map at `fraction` in [0, 1] (for the colour bar).
Rgba color_map_at(ColorMode mode, double fraction);

/// The neutral grey of staples whose value is unknown.
Rgba unknown_value_color();

}  // namespace staples::render
