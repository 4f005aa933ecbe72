#include "overlay_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace staples::render {
namespace {

const Rgba panel_color{1.0f, 1.0f, 1.0f, 0.8f};
const Rgba text_color{0.08f, 0.08f, 0.1f, 1.0f};
const Rgba frame_color{0.2f, 0.2f, 0.22f, 1.0f};
constexpr int color_bar_steps = 64;

class OverlayBuilder {
public:
    explicit OverlayBuilder(const GlyphAtlas& atlas) : atlas_(atlas) {}

    void rectangle(float x0, float y0, float x1, float y1, Rgba top, Rgba bottom) {
        const OverlayVertex a{x0, y0, -1, -1, top.r, top.g, top.b, top.a};
        const OverlayVertex b{x1, y0, -1, -1, top.r, top.g, top.b, top.a};
        const OverlayVertex c{x0, y1, -1, -1, bottom.r, bottom.g, bottom.b, bottom.a};
        const OverlayVertex d{x1, y1, -1, -1, bottom.r, bottom.g, bottom.b, bottom.a};
        vertices_.insert(vertices_.end(), {a, b, c, b, d, c});
    }
    void rectangle(float x0, float y0, float x1, float y1, Rgba color) { rectangle(x0, y0, x1, y1, color, color); }
    void frame(float x0, float y0, float x1, float y1) {
        rectangle(x0 - 1, y0 - 1, x1 + 1, y0, frame_color);
        rectangle(x0 - 1, y1, x1 + 1, y1 + 1, frame_color);
        rectangle(x0 - 1, y0, x0, y1, frame_color);
        rectangle(x1, y0, x1 + 1, y1, frame_color);
    }
    void text(const std::string& line, float x, float baseline) {
        for (const GlyphQuad& q : atlas_.layout(line, x, baseline)) {
            const Rgba c = text_color;
            const OverlayVertex a{q.x0, q.y0, q.u0, q.v0, c.r, c.g, c.b, c.a};
            const OverlayVertex b{q.x1, q.y0, q.u1, q.v0, c.r, c.g, c.b, c.a};
            const OverlayVertex d{q.x0, q.y1, q.u0, q.v1, c.r, c.g, c.b, c.a};
            const OverlayVertex e{q.x1, q.y1, q.u1, q.v1, c.r, c.g, c.b, c.a};
            vertices_.insert(vertices_.end(), {a, b, d, b, e, d});
        }
    }
    std::vector<OverlayVertex> take() { return std::move(vertices_); }

private:
    const GlyphAtlas& atlas_;
    std::vector<OverlayVertex> vertices_;
};

std::string formatted(const char* format, double value) {
    char text[64];
    std::snprintf(text, sizeof text, format, value);
    return text;
}

std::vector<std::string> state_lines(const Snapshot& snapshot) {
    std::vector<std::string> lines = {
        "t = " + formatted("%.6g", snapshot.time),
        "φ = " + formatted("%.4f", snapshot.packing_fraction),
        "γ = " + formatted("%.4g", snapshot.strain),
    };
    if (snapshot.has_contacts) {
        lines.push_back("p = " + formatted("%.3g", snapshot.pressure));
        lines.push_back("⟨z⟩ = " + formatted("%.3f", snapshot.mean_contact_number));
    }
    return lines;
}

void add_text_panel(OverlayBuilder& builder, const GlyphAtlas& atlas, const std::vector<std::string>& lines,
                    float margin) {
    float widest = 0.0f;
    for (const auto& line : lines) widest = std::max(widest, atlas.text_width(line));
    const float pad = 0.4f * atlas.line_height();
    builder.rectangle(margin, margin, margin + widest + 2 * pad,
                      margin + lines.size() * atlas.line_height() + 2 * pad * 0.6f, panel_color);
    float baseline = margin + 0.6f * pad + atlas.ascent();
    for (const auto& line : lines) {
        builder.text(line, margin + pad, baseline);
        baseline += atlas.line_height();
    }
}

void add_color_bar(OverlayBuilder& builder, const GlyphAtlas& atlas, ColorMode mode, const ColorScale& scale, int width,
                   int height, float margin) {
    const std::string upper = formatted("%.3g", scale.upper), lower = formatted("%.3g", scale.lower);
    const float line = atlas.line_height();
    const float bar_width = std::max(8.0f, 0.8f * line), bar_height = 0.32f * height;
    const float labels = std::max({atlas.text_width(upper), atlas.text_width(lower)});
    const float panel_width = std::max(bar_width + 0.4f * line + labels, atlas.text_width(scale.label)) + 0.8f * line;
    const float x0 = width - margin - panel_width, y0 = margin;
    builder.rectangle(x0, y0, width - margin, y0 + bar_height + 2.0f * line, panel_color);
    builder.text(scale.label, x0 + 0.4f * line, y0 + 0.2f * line + atlas.ascent());
    const float bar_x = x0 + 0.4f * line, bar_top = y0 + 1.4f * line;
    for (int step = 0; step < color_bar_steps; ++step) {
        // The top of the bar is the upper end of the scale.
        const double f_top = 1.0 - double(step) / color_bar_steps;
        const double f_bottom = 1.0 - double(step + 1) / color_bar_steps;
        const float top = bar_top + bar_height * step / color_bar_steps;
        const float bottom = bar_top + bar_height * (step + 1) / color_bar_steps;
        builder.rectangle(bar_x, top, bar_x + bar_width, bottom, color_map_at(mode, f_top),
                          color_map_at(mode, f_bottom));
    }
    builder.frame(bar_x, bar_top, bar_x + bar_width, bar_top + bar_height);
    const float label_x = bar_x + bar_width + 0.3f * line;
    builder.text(upper, label_x, bar_top + atlas.ascent() * 0.8f);
    builder.text(lower, label_x, bar_top + bar_height);
}

// Rows of the contacts legend: 0 (grey), then the range the map spans; a wide range is
// shown in steps so the legend stays within a dozen rows.
std::vector<int> contact_legend_values(const std::array<int, 2>& range) {
    constexpr int most_rows = 12;
    std::vector<int> values = {0};
    const int count = range[1] - range[0] + 1;
    const int step = (count + most_rows - 1) / most_rows;
    for (int z = range[0]; z < range[1]; z += step) values.push_back(z);
    values.push_back(range[1]);
    return values;
}

void add_contact_legend(OverlayBuilder& builder, const GlyphAtlas& atlas, const std::array<int, 2>& range, int width,
                        float margin) {
    const float line = atlas.line_height();
    const std::string title = "z";
    const std::vector<int> values = contact_legend_values(range);
    float widest = atlas.text_width(title);
    for (const int z : values) widest = std::max(widest, atlas.text_width(std::to_string(z)));
    const float swatch = 0.75f * line;
    const float panel_width = swatch + widest + 1.2f * line;
    const float x0 = width - margin - panel_width, y0 = margin;
    const int rows = int(values.size());
    builder.rectangle(x0, y0, width - margin, y0 + (rows + 1.4f) * line, panel_color);
    builder.text(title, x0 + 0.4f * line, y0 + 0.2f * line + atlas.ascent());
    for (int row = 0; row < rows; ++row) {
        const int z = values[row];
        const float top = y0 + (1.2f + row) * line + 0.125f * line;
        builder.rectangle(x0 + 0.4f * line, top, x0 + 0.4f * line + swatch, top + swatch,
                          contact_number_color(z, range[0], range[1]));
        builder.frame(x0 + 0.4f * line, top, x0 + 0.4f * line + swatch, top + swatch);
        builder.text(std::to_string(z), x0 + 0.4f * line + swatch + 0.3f * line, top + 0.8f * swatch);
    }
}

}  // namespace

float overlay_font_pixels(int width, int height) {
    return std::clamp(std::round(std::min(width, height) / 38.0f), 10.0f, 32.0f);
}

std::vector<OverlayVertex> build_overlay(const Snapshot& snapshot, const SceneStyle& style, const StapleColors& colors,
                                         const GlyphAtlas& atlas, int width, int height) {
    OverlayBuilder builder(atlas);
    const float margin = std::max(4.0f, 0.5f * atlas.line_height());
    add_text_panel(builder, atlas, state_lines(snapshot), margin);
    if (colors.scale) add_color_bar(builder, atlas, style.color, *colors.scale, width, height, margin);
    if (colors.contact_range) add_contact_legend(builder, atlas, *colors.contact_range, width, margin);
    return builder.take();
}

}  // namespace staples::render
