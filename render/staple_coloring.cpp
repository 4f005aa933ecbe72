#include "staple_coloring.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace staples::render {
namespace {

ColorScale default_scale(const Snapshot& snapshot, ColorMode mode) {
    switch (mode) {
        case ColorMode::orientation: return {0.0, 2.0 * std::numbers::pi, "θ mod 2π"};
        case ColorMode::omega: {
            double largest = 0.0;
            for (double omega : snapshot.angular_velocity)
                if (std::isfinite(omega)) largest = std::max(largest, std::abs(omega));
            if (largest == 0.0) largest = 1e-12;
            return {-largest, largest, "ω = dθ/dt"};
        }
        case ColorMode::energy: {
            double largest = 0.0;
            for (double energy : snapshot.energy)
                if (std::isfinite(energy)) largest = std::max(largest, energy);
            if (largest == 0.0) largest = 1e-12;
            return {0.0, largest, "energy"};
        }
        default: return {};
    }
}

double fraction_of(double value, const ColorScale& scale) {
    return (value - scale.lower) / (scale.upper - scale.lower);
}

}  // namespace

Rgba unknown_value_color() { return oklch(0.8, 0.0, 0.0); }

Rgba color_map_at(ColorMode mode, double fraction) {
    switch (mode) {
        case ColorMode::orientation: return cyclic_color(fraction);
        case ColorMode::omega: return diverging_color(fraction);
        case ColorMode::energy: return sequential_color(fraction);
        default: return unknown_value_color();
    }
}

StapleColors color_staples(const Snapshot& snapshot, ColorMode mode,
                           const std::optional<std::array<double, 2>>& range) {
    StapleColors colors;
    const auto count = static_cast<std::size_t>(snapshot.N);
    colors.fill.assign(count, unknown_value_color());
    if (mode == ColorMode::distinct) {
        for (std::size_t i = 0; i < count; ++i) colors.fill[i] = distinct_color(int(i));
        return colors;
    }
    if (mode == ColorMode::contacts) {
        int lowest = 0, highest = 0;
        if (range) {
            lowest = int(std::lround((*range)[0]));
            highest = int(std::lround((*range)[1]));
        } else if (snapshot.contact_number.size() == count) {
            for (const int z : snapshot.contact_number)
                if (z > 0) {
                    lowest = lowest == 0 ? z : std::min(lowest, z);
                    highest = std::max(highest, z);
                }
        }
        lowest = std::max(1, lowest);
        highest = std::max(lowest, highest);
        colors.contact_range = std::array<int, 2>{lowest, highest};
        if (snapshot.contact_number.size() == count)
            for (std::size_t i = 0; i < count; ++i)
                colors.fill[i] = contact_number_color(snapshot.contact_number[i], lowest, highest);
        return colors;
    }
    ColorScale scale = default_scale(snapshot, mode);
    if (range && mode != ColorMode::orientation) {
        scale.lower = (*range)[0];
        scale.upper = (*range)[1];
    }
    const std::vector<double>* values = nullptr;
    if (mode == ColorMode::orientation) values = &snapshot.theta;
    if (mode == ColorMode::omega) values = &snapshot.angular_velocity;
    if (mode == ColorMode::energy) values = &snapshot.energy;
    if (values->size() == count)
        for (std::size_t i = 0; i < count; ++i) colors.fill[i] = color_map_at(mode, fraction_of((*values)[i], scale));
    colors.scale = scale;
    return colors;
}

}  // namespace staples::render
