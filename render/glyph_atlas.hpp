#pragma once
/// \file glyph_atlas.hpp
/// Text for the overlay: a TrueType font rasterised once by stb_truetype into a
/// single-channel atlas, laid out as textured quads (ImGui cannot run under OSMesa).

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace staples::render {

/// One glyph's quad: pixel rectangle (y down) and its atlas texture coordinates.
struct GlyphQuad {
    float x0, y0, x1, y1;
    float u0, v0, u1, v1;
};

/// The font file used when none is named (Debian's fonts-dejavu-core).
std::filesystem::path default_font_file();

/// Printable ASCII plus the Greek letters and brackets the overlay writes (φ γ θ ω π ⟨ ⟩).
class GlyphAtlas {
public:
    /// Rasterises the font at `pixel_height`; throws std::runtime_error when the file
    /// cannot be read or is not a font.
    GlyphAtlas(const std::filesystem::path& font_file, float pixel_height);

    /// Atlas width in texels.
    int width() const { return atlas_width_; }
    /// Atlas height in texels.
    int height() const { return atlas_height_; }
    /// Row-major glyph coverage, one byte per texel.
    const std::vector<std::uint8_t>& coverage() const { return coverage_; }
    /// Distance from the baseline to the top of the tallest glyphs, in pixels.
    float ascent() const { return ascent_; }
    /// Baseline-to-baseline distance, in pixels.
    float line_height() const { return line_height_; }

    /// Quads of UTF-8 `text` with its baseline starting at (x, baseline), in pixels.
    std::vector<GlyphQuad> layout(std::string_view text, float x, float baseline) const;
    /// Advance width of `text` in pixels.
    float text_width(std::string_view text) const;

private:
    struct PackedGlyph {
        std::uint16_t x0, y0, x1, y1;
        float xoff, yoff, xadvance, xoff2, yoff2;
    };
    const PackedGlyph* find(char32_t codepoint) const;

    int atlas_width_ = 512;
    int atlas_height_ = 512;
    std::vector<std::uint8_t> coverage_;
    std::vector<char32_t> codepoints_;  // sorted, parallel to glyphs_
    std::vector<PackedGlyph> glyphs_;
    float ascent_ = 0.0f;
    float line_height_ = 0.0f;
};

}  // namespace staples::render
