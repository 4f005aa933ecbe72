#pragma once
/// \file presets.hpp
/// What the viewer can start from: the scene files of assets/scenes/ (read with
/// staples::load_scene, as `staples run` reads them) and the teaching presets. Either
/// becomes a system, the look of the scene and a programme of drives run one after another.

#include "controls.hpp"
#include "scene_style.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace staples::ui {

/// A starting point: the system, the drives in order, and how to show it.
struct Preset {
    std::string name;
    std::string description;
    SystemSpec system;
    std::optional<Scene> scene;             ///< set for scene files (their initial state)
    std::vector<ProgrammeStage> programme;  ///< never empty
    render::ColorMode color = render::ColorMode::distinct;
    bool contact_network = false;
    bool isolated_staple = false;   ///< shows the analytic P(theta) and <|theta-dot|>
    bool plot_against_phi = false;  ///< compression plots p, <z> against phi
};

/// The teaching presets: the scenes in assets/scenes/viewer/ (jamming by compression,
/// shear flow, isolated staple, dense sheared state), by file name.
std::vector<Preset> teaching_presets();
/// Where the teaching presets' scene files are.
std::filesystem::path teaching_scenes_dir();

/// A preset from a parsed scene: its system, integrator and stages.
Preset preset_from_scene(const Scene& scene);
/// Copies the scene's [integrator] and [neighbours] settings into the viewer's controls,
/// as the stepper takes them (StepperSettings::of).
void set_integration(Controls& c, const Scene& scene);

/// The scene files (*.toml) in the project's assets/scenes/, sorted by name.
std::vector<std::filesystem::path> scene_files();

}  // namespace staples::ui
