#include "glyph_atlas.hpp"

#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <stdexcept>

#ifndef STAPLES_FONT_FILE
#define STAPLES_FONT_FILE "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
#endif

namespace staples::render {
namespace {

constexpr char32_t first_ascii = 32;
constexpr int ascii_count = 95;
constexpr char32_t overlay_symbols[] = {U'·', U'γ', U'θ', U'π', U'φ', U'ω', U'−', U'⟨', U'⟩'};

// Decodes one UTF-8 sequence at text[at], advancing `at`; malformed bytes give U+FFFD.
char32_t next_codepoint(std::string_view text, std::size_t& at) {
    const auto lead = static_cast<unsigned char>(text[at++]);
    int continuation = lead < 0x80 ? 0 : lead >= 0xF0 ? 3 : lead >= 0xE0 ? 2 : lead >= 0xC0 ? 1 : -1;
    if (continuation < 0) return U'\uFFFD';
    char32_t codepoint = continuation == 0 ? lead : lead & (0x3F >> continuation);
    for (; continuation > 0; --continuation) {
        if (at >= text.size()) return U'\uFFFD';
        codepoint = (codepoint << 6) | (static_cast<unsigned char>(text[at++]) & 0x3F);
    }
    return codepoint;
}

std::vector<unsigned char> read_file(const std::filesystem::path& path) {
    std::ifstream stream(path, std::ios::binary);
    if (!stream) throw std::runtime_error("cannot read font file " + path.string());
    return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

}  // namespace

std::filesystem::path default_font_file() { return STAPLES_FONT_FILE; }

GlyphAtlas::GlyphAtlas(const std::filesystem::path& font_file, float pixel_height) {
    const std::vector<unsigned char> font_data = read_file(font_file);
    stbtt_fontinfo font;
    if (!stbtt_InitFont(&font, font_data.data(), stbtt_GetFontOffsetForIndex(font_data.data(), 0)))
        throw std::runtime_error("not a TrueType font: " + font_file.string());
    const float scale = stbtt_ScaleForPixelHeight(&font, pixel_height);
    int ascent = 0, descent = 0, line_gap = 0;
    stbtt_GetFontVMetrics(&font, &ascent, &descent, &line_gap);
    ascent_ = scale * ascent;
    line_height_ = scale * (ascent - descent + line_gap);

    std::vector<int> symbols(std::begin(overlay_symbols), std::end(overlay_symbols));
    std::vector<stbtt_packedchar> ascii(ascii_count), extra(symbols.size());
    stbtt_pack_range ranges[2] = {};
    ranges[0].font_size = pixel_height;
    ranges[0].first_unicode_codepoint_in_range = int(first_ascii);
    ranges[0].num_chars = ascii_count;
    ranges[0].chardata_for_range = ascii.data();
    ranges[1].font_size = pixel_height;
    ranges[1].array_of_unicode_codepoints = symbols.data();
    ranges[1].num_chars = int(symbols.size());
    ranges[1].chardata_for_range = extra.data();

    coverage_.assign(std::size_t(atlas_width_) * atlas_height_, 0);
    stbtt_pack_context packer;
    if (!stbtt_PackBegin(&packer, coverage_.data(), atlas_width_, atlas_height_, 0, 1, nullptr))
        throw std::runtime_error("stb_truetype: cannot start packing glyphs");
    stbtt_PackSetOversampling(&packer, 2, 1);  // sharper horizontal positioning of small text
    const int packed = stbtt_PackFontRanges(&packer, font_data.data(), 0, ranges, 2);
    stbtt_PackEnd(&packer);
    if (!packed) throw std::runtime_error("stb_truetype: glyphs do not fit the atlas");

    std::vector<std::pair<char32_t, stbtt_packedchar>> all;
    for (int k = 0; k < ascii_count; ++k) all.emplace_back(first_ascii + char32_t(k), ascii[k]);
    for (std::size_t k = 0; k < symbols.size(); ++k) all.emplace_back(char32_t(symbols[k]), extra[k]);
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [codepoint, c] : all) {
        codepoints_.push_back(codepoint);
        glyphs_.push_back({c.x0, c.y0, c.x1, c.y1, c.xoff, c.yoff, c.xadvance, c.xoff2, c.yoff2});
    }
}

const GlyphAtlas::PackedGlyph* GlyphAtlas::find(char32_t codepoint) const {
    const auto at = std::lower_bound(codepoints_.begin(), codepoints_.end(), codepoint);
    if (at == codepoints_.end() || *at != codepoint) return find(U'?');
    return &glyphs_[std::size_t(at - codepoints_.begin())];
}

std::vector<GlyphQuad> GlyphAtlas::layout(std::string_view text, float x, float baseline) const {
    std::vector<GlyphQuad> quads;
    const float u_scale = 1.0f / atlas_width_, v_scale = 1.0f / atlas_height_;
    for (std::size_t at = 0; at < text.size();) {
        const PackedGlyph* glyph = find(next_codepoint(text, at));
        const float left = std::round(x);
        quads.push_back({left + glyph->xoff, baseline + glyph->yoff, left + glyph->xoff2, baseline + glyph->yoff2,
                         glyph->x0 * u_scale, glyph->y0 * v_scale, glyph->x1 * u_scale, glyph->y1 * v_scale});
        x += glyph->xadvance;
    }
    return quads;
}

float GlyphAtlas::text_width(std::string_view text) const {
    float width = 0.0f;
    for (std::size_t at = 0; at < text.size();) width += find(next_codepoint(text, at))->xadvance;
    return width;
}

}  // namespace staples::render
