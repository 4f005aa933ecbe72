#include "presets.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>

namespace staples::ui {

void set_integration(Controls& c, const Scene& scene) { c.stepping = StepperSettings::of(scene); }

std::vector<Preset> teaching_presets() {
    // The presets are scenes like any other (assets/scenes/viewer/, which `staples run`
    // accepts too), in the order of their file names.
    std::vector<std::filesystem::path> files;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(teaching_scenes_dir(), error))
        if (entry.path().extension() == ".toml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    std::vector<Preset> presets;
    for (const auto& file : files) presets.push_back(preset_from_scene(load_scene(file)));
    return presets;
}

std::filesystem::path teaching_scenes_dir() { return std::filesystem::path(STAPLES_SCENES_DIR) / "viewer"; }

Preset preset_from_scene(const Scene& scene) {
    Preset p;
    p.name = scene.as_run["title"].value_or(scene.file);
    p.description = scene.as_run["description"].value_or("scene file " + scene.file);
    p.system = {scene.N, scene.A, scene.drag, scene.phi0, scene.seed, scene.shape};
    p.scene = scene;
    if (scene.view_color)
        if (auto mode = render::parse_color_mode(*scene.view_color)) p.color = *mode;
    p.contact_network = scene.view_contacts;
    p.isolated_staple = scene.N == 1;
    for (const Stage& stage : scene.stages) {
        ProgrammeStage ps;
        Controls& c = ps.controls;
        set_integration(c, scene);
        if (stage.protocol == Protocol::shear) {
            c.drive = Drive::shear;
            c.shear_rate = stage.rate;
        } else if (stage.protocol == Protocol::compress) {
            c.drive = stage.rate > 0 ? Drive::compress : Drive::decompress;
            c.compression_rate = std::abs(stage.rate);
            // The physics thread runs the scene's own legs (RunProgramme::scene): a
            // compression of fixed duration needs no target.
            if (stage.until_phi) c.target_phi = *stage.until_phi;
        }
        ps.end.at_target = stage.until_phi.has_value();
        ps.end.strain = stage.strain;
        ps.end.duration = stage.duration;
        p.programme.push_back(ps);
        if (stage.until_phi) p.plot_against_phi = true;
    }
    if (p.programme.empty()) p.programme.push_back({});
    set_integration(p.programme.back().controls, scene);
    return p;
}

std::vector<std::filesystem::path> scene_files() {
    std::vector<std::filesystem::path> files;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(STAPLES_SCENES_DIR, error))
        if (entry.path().extension() == ".toml") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    return files;
}

}  // namespace staples::ui
