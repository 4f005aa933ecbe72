#include "scene_style.hpp"

namespace staples::render {
namespace {

struct NamedMode {
    std::string_view name;
    ColorMode mode;
};

constexpr NamedMode named_modes[] = {{"distinct", ColorMode::distinct},
                                     {"orientation", ColorMode::orientation},
                                     {"contacts", ColorMode::contacts},
                                     {"omega", ColorMode::omega},
                                     {"energy", ColorMode::energy}};

}  // namespace

std::optional<ColorMode> parse_color_mode(std::string_view name) {
    for (const auto& named : named_modes)
        if (named.name == name) return named.mode;
    return std::nullopt;
}

std::string color_mode_name(ColorMode mode) {
    for (const auto& named : named_modes)
        if (named.mode == mode) return std::string(named.name);
    return "?";
}

std::string color_mode_names() {
    std::string names;
    for (const auto& named : named_modes) {
        if (!names.empty()) names += ", ";
        names += named.name;
    }
    return names;
}

bool color_mode_needs_contacts(ColorMode mode) {
    return mode == ColorMode::contacts || mode == ColorMode::energy || mode == ColorMode::omega;  // omega: the torques
}

}  // namespace staples::render
