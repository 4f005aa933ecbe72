#pragma once
/// \file color.hpp
/// Colours and the colour maps of the colour modes, computed in the OKLab space so that
/// equal steps look equally different (no lookup tables to ship).

namespace staples::render {

/// A colour in display sRGB, components in [0, 1].
struct Rgba {
    float r = 0.0f;
    float g = 0.0f;
    float b = 0.0f;
    float a = 1.0f;
};

/// sRGB colour of OKLCh lightness L in [0, 1], chroma C, hue in degrees; the chroma is
/// reduced until the colour lies inside the sRGB gamut, so the hue and lightness hold.
Rgba oklch(double lightness, double chroma, double hue_degrees);

/// Per-staple colour of the `distinct` mode: hues a golden angle apart, three lightness
/// levels, so staples with nearby indices never look alike; deterministic in the index.
Rgba distinct_color(int staple_index);

/// Cyclic map of constant lightness for an angle; `turns` is taken modulo 1.
Rgba cyclic_color(double turns);

/// Sequential map, dark violet (0) to light yellow (1); clamped to [0, 1].
Rgba sequential_color(double fraction);

/// Diverging map: blue (0), near white (0.5), red (1); clamped to [0, 1].
Rgba diverging_color(double fraction);

/// Largest contact number the discrete map tells apart; larger ones share its colour.
inline constexpr int max_distinct_contact_number = 8;

/// Discrete map for contact numbers: grey for 0, then hues from blue (few)
/// through green and yellow to red (many); z >= max_distinct_contact_number share the last.
Rgba contact_number_color(int contact_number);

/// The same map stretched over the contact numbers `lowest` .. `highest` (lowest >= 1):
/// blue at `lowest`, red at `highest`, values outside clamped; 0 stays grey. Neighbouring
/// values alternate in lightness so they stay apart even when the range is wide.
Rgba contact_number_color(int contact_number, int lowest, int highest);

/// The same colour with each component scaled by `factor` (outlines are a darker fill).
Rgba darkened(Rgba color, float factor);

}  // namespace staples::render
