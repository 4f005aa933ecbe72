#include "color.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace staples::render {
namespace {

struct LinearRgb {
    double r, g, b;
};

// OKLab to linear sRGB (Björn Ottosson's published matrices).
LinearRgb oklab_to_linear(double lightness, double a, double b) {
    const double l_root = lightness + 0.3963377774 * a + 0.2158037573 * b;
    const double m_root = lightness - 0.1055613458 * a - 0.0638541728 * b;
    const double s_root = lightness - 0.0894841775 * a - 1.2914855480 * b;
    const double l = l_root * l_root * l_root;
    const double m = m_root * m_root * m_root;
    const double s = s_root * s_root * s_root;
    return {4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s,
            -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s,
            -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s};
}

bool in_gamut(const LinearRgb& c) {
    constexpr double slack = 1e-6;
    return c.r >= -slack && c.r <= 1 + slack && c.g >= -slack && c.g <= 1 + slack && c.b >= -slack && c.b <= 1 + slack;
}

float encode_srgb(double linear) {
    const double x = std::clamp(linear, 0.0, 1.0);
    const double encoded = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
    return static_cast<float>(encoded);
}

double clamp01(double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; }

}  // namespace

Rgba oklch(double lightness, double chroma, double hue_degrees) {
    const double hue = hue_degrees * std::numbers::pi / 180.0;
    auto at_chroma = [&](double c) { return oklab_to_linear(lightness, c * std::cos(hue), c * std::sin(hue)); };
    LinearRgb color = at_chroma(chroma);
    if (!in_gamut(color)) {
        double inside = 0.0, outside = chroma;
        for (int step = 0; step < 24; ++step) {
            const double middle = 0.5 * (inside + outside);
            (in_gamut(at_chroma(middle)) ? inside : outside) = middle;
        }
        color = at_chroma(inside);
    }
    return {encode_srgb(color.r), encode_srgb(color.g), encode_srgb(color.b), 1.0f};
}

Rgba distinct_color(int staple_index) {
    constexpr double golden_angle = 137.50776405003785;
    constexpr double lightness[] = {0.74, 0.63, 0.84};
    const double hue = std::fmod(25.0 + golden_angle * staple_index, 360.0);
    return oklch(lightness[staple_index % 3], 0.13, hue);
}

Rgba cyclic_color(double turns) {
    const double wrapped = turns - std::floor(turns);
    return oklch(0.72, 0.125, 360.0 * wrapped + 20.0);
}

Rgba sequential_color(double fraction) {
    const double t = clamp01(fraction);
    // Lightness rises steadily while the hue turns from violet through red to yellow.
    return oklch(0.22 + 0.72 * t, 0.10 + 0.08 * std::sin(std::numbers::pi * t), 300.0 - 200.0 * t);
}

Rgba diverging_color(double fraction) {
    const double t = clamp01(fraction);
    const double strength = std::abs(2.0 * t - 1.0);
    const double hue = t < 0.5 ? 255.0 : 28.0;
    return oklch(0.97 - 0.45 * strength, 0.19 * std::sqrt(strength), hue);
}

Rgba contact_number_color(int contact_number) {
    return contact_number_color(contact_number, 1, max_distinct_contact_number);
}

Rgba contact_number_color(int contact_number, int lowest, int highest) {
    if (contact_number <= 0) return oklch(0.86, 0.0, 0.0);
    lowest = std::max(1, lowest);
    highest = std::max(lowest, highest);
    const int z = std::clamp(contact_number, lowest, highest);
    const double t = highest == lowest ? 0.0 : (z - lowest) / double(highest - lowest);
    const double lightness = (z % 2 == 0) ? 0.66 : 0.76;
    return oklch(lightness, 0.15, 255.0 - 250.0 * t);
}

Rgba darkened(Rgba color, float factor) { return {color.r * factor, color.g * factor, color.b * factor, color.a}; }

}  // namespace staples::render
