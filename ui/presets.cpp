#include "presets.hpp"

#include <algorithm>
#include <cmath>
#include <system_error>

namespace staples::ui {
namespace {

Controls drive(Drive d, double rate, double target_phi = 0.5) {
    Controls c;
    c.drive = d;
    if (d == Drive::shear) c.shear_rate = rate;
    else if (d != Drive::relax) c.compression_rate = std::abs(rate);
    c.target_phi = target_phi;
    return c;
}

}  // namespace

std::vector<Preset> teaching_presets() {
    std::vector<Preset> presets;
    {
        Preset p;
        p.name = "jamming by compression";
        p.description = "256 staples compressed from phi = 0.2 at epsilon = 1e-3 to 0.6: <z> crosses 6 "
                        "and p rises from zero near phi_J = 0.49";
        p.system = {256, 4.0, DragModel::thin_rod, 0.2, 1};
        p.programme = {{drive(Drive::compress, 1e-3, 0.6), {true, {}, {}}}};
        p.color = render::ColorMode::contacts;
        p.contact_network = true;
        p.plot_against_phi = true;
        presets.push_back(p);
    }
    {
        Preset p;
        p.name = "shear flow";
        p.description = "256 staples at phi = 0.3 sheared at gamma-dot = 1e-2: they tumble, "
                        "omega-bar/gamma-dot near 1/2";
        p.system = {256, 4.0, DragModel::thin_rod, 0.3, 1};
        p.programme = {{drive(Drive::shear, 1e-2), {}}};
        p.color = render::ColorMode::orientation;
        presets.push_back(p);
    }
    {
        Preset p;
        p.name = "isolated staple";
        p.description = "one staple in a large box sheared at gamma-dot = 0.05: P(theta) follows "
                        "omega-bar/(2 pi gamma-dot f(theta)) and <|theta-dot|>/gamma-dot = sqrt(1-C^2)/2";
        p.system = {1, 4.0, DragModel::thin_rod, 0.02, 1};
        p.programme = {{drive(Drive::shear, 0.05), {}}};
        p.color = render::ColorMode::orientation;
        p.isolated_staple = true;
        presets.push_back(p);
    }
    {
        Preset p;
        p.name = "dense sheared state";
        p.description = "256 staples compressed at epsilon = 3e-3 to phi = 0.56, then sheared at "
                        "gamma-dot = 1e-3: a jammed, sheared contact network";
        p.system = {256, 4.0, DragModel::thin_rod, 0.3, 2};
        p.programme = {{drive(Drive::compress, 3e-3, 0.56), {true, {}, {}}}, {drive(Drive::shear, 1e-3), {}}};
        p.color = render::ColorMode::contacts;
        p.contact_network = true;
        presets.push_back(p);
    }
    return presets;
}

Preset preset_from_scene(const Scene& scene) {
    Preset p;
    p.name = scene.file;
    p.description = "scene file " + scene.file;
    p.system = {scene.N, scene.A, scene.drag, scene.phi0, scene.seed};
    p.scene = scene;
    for (const Stage& stage : scene.stages) {
        ProgrammeStage ps;
        Controls& c = ps.controls;
        c.method = scene.method;
        c.dt = scene.dt;
        if (stage.protocol == Protocol::shear) {
            c.drive = Drive::shear;
            c.shear_rate = stage.rate;
        } else if (stage.protocol == Protocol::compress) {
            c.drive = stage.rate > 0 ? Drive::compress : Drive::decompress;
            c.compression_rate = std::abs(stage.rate);
            // A compression of fixed duration runs towards the densest (or sparsest) state.
            c.target_phi = stage.until_phi ? *stage.until_phi : (stage.rate > 0 ? 0.99 : 1e-3);
        }
        ps.end.at_target = stage.until_phi.has_value();
        ps.end.strain = stage.strain;
        ps.end.duration = stage.duration;
        p.programme.push_back(ps);
        if (stage.until_phi) p.plot_against_phi = true;
    }
    if (p.programme.empty()) p.programme.push_back({});
    p.programme.back().controls.method = scene.method;
    p.programme.back().controls.dt = scene.dt;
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
