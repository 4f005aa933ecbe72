#include "plots.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace staples::ui {
namespace {

struct Range {
    float lo = std::numeric_limits<float>::max();
    float hi = std::numeric_limits<float>::lowest();
    void include(float v) {
        if (!std::isfinite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    void settle() {
        if (lo > hi) {
            lo = 0.0f;
            hi = 1.0f;
        }
        if (hi - lo < 1e-12f * std::max(1.0f, std::abs(hi))) {
            lo -= 0.5f;
            hi += 0.5f;
        }
    }
};

}  // namespace

void plot_xy(const char* title, const std::vector<Curve>& curves, const std::vector<ReferenceLine>& lines, float height,
             const char* x_label, bool x_range) {
    Range xr, yr;
    for (const Curve& c : curves) {
        for (float v : c.x) xr.include(v);
        for (float v : c.y) yr.include(v);
    }
    for (const ReferenceLine& l : lines) yr.include(l.y);
    xr.settle();
    yr.settle();

    // The title, then a legend of the reference lines on its row (wrapped to the next
    // rows when the panel is narrow): a dash in the line's colour and its label. The
    // labels stay outside the plot area, so they cover neither each other nor a curve.
    ImGui::TextUnformatted(title);
    const float font = ImGui::GetFontSize();
    for (const ReferenceLine& l : lines) {
        if (l.label.empty()) continue;
        const float dash = 1.2f * font, gap = 0.3f * font;
        const float w = dash + gap + ImGui::CalcTextSize(l.label.c_str()).x;
        ImGui::SameLine(0.0f, font);
        if (ImGui::GetContentRegionAvail().x < w) ImGui::NewLine();
        const ImVec2 at = ImGui::GetCursorScreenPos();
        const float mid = at.y + 0.5f * ImGui::GetTextLineHeight();
        ImGui::GetWindowDrawList()->AddLine(ImVec2(at.x, mid), ImVec2(at.x + dash, mid), l.color,
                                            std::max(1.0f, font / 8.0f));
        ImGui::Dummy(ImVec2(dash + gap, ImGui::GetTextLineHeight()));
        ImGui::SameLine(0.0f, 0.0f);
        ImGui::PushStyleColor(ImGuiCol_Text, l.color);
        ImGui::TextUnformatted(l.label.c_str());
        ImGui::PopStyleColor();
    }
    // The y range's numbers in a gutter left of the plot area, the x range on a line
    // below it: no text lies over a curve or a reference line, at any UI scale.
    char y_hi[32], y_lo[32], x_lo[32], x_hi[32];
    std::snprintf(y_hi, sizeof y_hi, "%.3g", yr.hi);
    std::snprintf(y_lo, sizeof y_lo, "%.3g", yr.lo);
    std::snprintf(x_lo, sizeof x_lo, "%.3g", xr.lo);
    std::snprintf(x_hi, sizeof x_hi, "%.3g", xr.hi);
    const ImU32 text_color = 0xFFC0C0C0;
    // The numbers are a little smaller than the text, so two fit beside a short plot.
    ImFont* face = ImGui::GetFont();
    const float size = range_text_scale * font, gap = 0.3f * font;
    auto extent = [&](const char* text) { return face->CalcTextSizeA(size, 1e9f, 0.0f, text).x; };
    auto label = [&](ImVec2 at, const char* text) {
        ImGui::GetWindowDrawList()->AddText(face, size, at, text_color, text);
    };
    const float gutter = std::max(extent(y_hi), extent(y_lo)) + gap;
    height = std::max(height, shortest_plot_height(font));
    const ImVec2 start = ImGui::GetCursorScreenPos();
    const float full_width = ImGui::GetContentRegionAvail().x;
    const ImVec2 origin(start.x + gutter, start.y);
    const float width = std::max(8.0f, full_width - gutter);
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 corner(origin.x + width, origin.y + height);
    draw->AddRectFilled(origin, corner, ImGui::GetColorU32(ImGuiCol_FrameBg));
    auto to_screen = [&](float x, float y) {
        return ImVec2(origin.x + (x - xr.lo) / (xr.hi - xr.lo) * width,
                      corner.y - (y - yr.lo) / (yr.hi - yr.lo) * height);
    };
    draw->PushClipRect(origin, corner, true);
    for (const ReferenceLine& l : lines) {
        const float y = to_screen(xr.lo, l.y).y;
        draw->AddLine(ImVec2(origin.x, y), ImVec2(corner.x, y), l.color, 1.0f);
    }
    std::vector<ImVec2> points;
    for (const Curve& c : curves) {
        points.clear();
        for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
            if (std::isfinite(c.x[k]) && std::isfinite(c.y[k])) points.push_back(to_screen(c.x[k], c.y[k]));
        if (points.size() >= 2) draw->AddPolyline(points.data(), int(points.size()), c.color, ImDrawFlags_None, 1.5f);
    }
    draw->PopClipRect();
    label(ImVec2(origin.x - gap - extent(y_hi), origin.y), y_hi);
    label(ImVec2(origin.x - gap - extent(y_lo), corner.y - size), y_lo);
    ImGui::Dummy(ImVec2(full_width, height));
    if (!x_range) return;
    // The x range under the area: its ends at the area's ends, the axis' name between.
    const ImVec2 below = ImGui::GetCursorScreenPos();
    const float hi_width = extent(x_hi), name_width = extent(x_label);
    label(ImVec2(origin.x, below.y), x_lo);
    label(ImVec2(corner.x - hi_width, below.y), x_hi);
    const float name_x = origin.x + 0.5f * (width - name_width);
    if (name_x > origin.x + extent(x_lo) + gap && name_x + name_width < corner.x - hi_width - gap)
        label(ImVec2(name_x, below.y), x_label);
    ImGui::Dummy(ImVec2(full_width, size));
}

void plot_histogram_with_curve(const char* title, const std::vector<float>& values, const std::vector<float>& overlay,
                               float height) {
    float top = 0.0f;
    for (float v : values) top = std::max(top, v);
    for (float v : overlay) top = std::max(top, v);
    top = top > 0.0f ? 1.1f * top : 1.0f;
    ImGui::TextUnformatted(title);
    const ImVec2 start = ImGui::GetCursorPos();
    const ImVec2 size(ImGui::GetContentRegionAvail().x, height);
    ImGui::PlotHistogram("##histogram", values.data(), int(values.size()), 0, nullptr, 0.0f, top, size);
    if (overlay.size() < 2) return;
    // The analytic curve on the same scale, over the histogram's frame.
    const ImVec2 after = ImGui::GetCursorPos();
    ImGui::SetCursorPos(start);
    ImGui::PushStyleColor(ImGuiCol_FrameBg, IM_COL32(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_PlotLines, IM_COL32(230, 60, 60, 255));
    ImGui::PlotLines("##analytic", overlay.data(), int(overlay.size()), 0, nullptr, 0.0f, top, size);
    ImGui::PopStyleColor(2);
    ImGui::SetCursorPos(after);
}

}  // namespace staples::ui
