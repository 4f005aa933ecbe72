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
        if (lo > hi) { lo = 0.0f; hi = 1.0f; }
        if (hi - lo < 1e-12f * std::max(1.0f, std::abs(hi))) { lo -= 0.5f; hi += 0.5f; }
    }
};

}  // namespace

void plot_xy(const char* title, const std::vector<Curve>& curves, const std::vector<ReferenceLine>& lines,
             float height, const char* x_label) {
    Range xr, yr;
    for (const Curve& c : curves) {
        for (float v : c.x) xr.include(v);
        for (float v : c.y) yr.include(v);
    }
    for (const ReferenceLine& l : lines) yr.include(l.y);
    xr.settle();
    yr.settle();

    ImGui::TextUnformatted(title);
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float width = ImGui::GetContentRegionAvail().x;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 corner(origin.x + width, origin.y + height);
    draw->AddRectFilled(origin, corner, ImGui::GetColorU32(ImGuiCol_FrameBg));
    auto to_screen = [&](float x, float y) {
        return ImVec2(origin.x + (x - xr.lo) / (xr.hi - xr.lo) * width,
                      corner.y - (y - yr.lo) / (yr.hi - yr.lo) * height);
    };
    draw->PushClipRect(origin, corner, true);
    // Labels of the reference lines sit above their lines at the right end, each moved
    // left past any label (or the x-axis text at the bottom right) it would overlap.
    char x_text[64];
    std::snprintf(x_text, sizeof x_text, "%s %.3g .. %.3g", x_label, xr.lo, xr.hi);
    const float font = ImGui::GetFontSize();
    std::vector<ImVec4> taken = {ImVec4(corner.x - ImGui::CalcTextSize(x_text).x - 2, corner.y - font, corner.x,
                                        corner.y)};
    for (const ReferenceLine& l : lines) {
        const float y = to_screen(xr.lo, l.y).y;
        draw->AddLine(ImVec2(origin.x, y), ImVec2(corner.x, y), l.color, 1.0f);
        if (l.label.empty()) continue;
        const float w = ImGui::CalcTextSize(l.label.c_str()).x;
        const float top = std::clamp(y - font, origin.y, corner.y - font);
        float x = corner.x - w - 2;
        for (bool moved = true; moved;) {
            moved = false;
            for (const ImVec4& r : taken)
                if (top < r.w && top + font > r.y && x < r.z && x + w > r.x) {
                    x = r.x - w - 0.5f * font;
                    moved = true;
                }
        }
        draw->AddText(ImVec2(x, top), l.color, l.label.c_str());
        taken.emplace_back(x, top, x + w, top + font);
    }
    std::vector<ImVec2> points;
    for (const Curve& c : curves) {
        points.clear();
        for (std::size_t k = 0; k < std::min(c.x.size(), c.y.size()); ++k)
            if (std::isfinite(c.x[k]) && std::isfinite(c.y[k])) points.push_back(to_screen(c.x[k], c.y[k]));
        if (points.size() >= 2) draw->AddPolyline(points.data(), int(points.size()), c.color, ImDrawFlags_None, 1.5f);
    }
    draw->PopClipRect();
    char text[64];
    std::snprintf(text, sizeof text, "%.3g", yr.hi);
    draw->AddText(ImVec2(origin.x + 2, origin.y), 0xFFC0C0C0, text);
    std::snprintf(text, sizeof text, "%.3g", yr.lo);
    draw->AddText(ImVec2(origin.x + 2, corner.y - ImGui::GetFontSize()), 0xFFC0C0C0, text);
    draw->AddText(ImVec2(corner.x - ImGui::CalcTextSize(x_text).x - 2, corner.y - ImGui::GetFontSize()), 0xFFC0C0C0,
                  x_text);
    ImGui::Dummy(ImVec2(width, height));
}

void plot_histogram_with_curve(const char* title, const std::vector<float>& values,
                               const std::vector<float>& overlay, float height) {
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
