#pragma once
/// \file scene_style.hpp
/// What a frame shows and how: colour mode, contact network, periodic images, view, overlay.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace staples::render {

/// How staples are coloured.
enum class ColorMode {
    distinct,     ///< a distinct colour per staple, as in the paper's snapshot figure
    orientation,  ///< theta mod 2 pi on a cyclic map
    contacts,     ///< contact number z_i on a discrete map
    omega,        ///< angular velocity theta-dot_i on a diverging map
    energy,       ///< elastic energy of the staple on a sequential map
};

/// The mode named `name`, or nothing when no mode has that name.
std::optional<ColorMode> parse_color_mode(std::string_view name);

/// The name of a mode as written in scene files and on the command line.
std::string color_mode_name(ColorMode mode);

/// "distinct, orientation, contacts, omega, energy", for error messages.
std::string color_mode_names();

/// Whether the mode needs the contact pass: z_i, per-staple energies or the torques of
/// theta-dot_i (Snapshot::has_contacts).
bool color_mode_needs_contacts(ColorMode mode);

/// A square window onto the plane: centre and width in units of D (the height follows
/// from the image's aspect ratio).
struct ViewWindow {
    double center_x = 0.0;
    double center_y = 0.0;
    double width = 0.0;
};

/// Everything that decides what a frame looks like, apart from its size in pixels.
struct SceneStyle {
    ColorMode color = ColorMode::distinct;
    bool contact_network = false;                      ///< force-weighted branches through each contact
    bool periodic_images = true;                       ///< draw the images of staples that cross the box edge
    bool overlay = true;                               ///< t, phi, strain, p, <z> and a colour bar
    std::optional<ViewWindow> window;                  ///< nothing: the whole box
    std::optional<std::array<double, 2>> color_range;  ///< fixed [lo, hi] of continuous modes
    float overlay_scale = 1.0f;                        ///< the overlay's font size relative to the frame's default
};

}  // namespace staples::render
