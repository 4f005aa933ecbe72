#include "scene_export.hpp"

#include "staples/io.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace staples::ui {
namespace {

std::string number(double x) {
    char text[40];
    std::snprintf(text, sizeof text, "%.17g", x);
    std::string s = text;
    // TOML needs a decimal point or exponent for a float.
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

}  // namespace

Scene save_scene(const std::filesystem::path& scene_file, const Snapshot& snapshot, const StapleShape& shape,
                 const Controls& controls, bool holding) {
    State state;
    state.shape = shape;
    state.L = snapshot.L;
    state.strain = snapshot.strain;
    state.time = snapshot.time;
    state.position = snapshot.position;
    state.theta = snapshot.theta;
    std::filesystem::path state_file = scene_file;
    state_file.replace_extension(".xyz");
    write_state(state_file, state);

    std::ostringstream toml;
    toml << "# Saved by `staples view` at t = " << snapshot.time << "; run with `staples run "
         << scene_file.filename().string() << "`.\n";
    toml << "title = \"saved from staples view\"\n\n";
    toml << "[system]\nstate = \"" << state_file.filename().string() << "\"\n";
    // The state file carries the shape; a scene names it (A only where the shape has one).
    if (shape.kind != ShapeKind::staple) toml << "shape = \"" << to_string(shape.kind) << "\"\n";
    if (shape.kind == ShapeKind::staple || shape.kind == ShapeKind::rod) toml << "A = " << number(shape.A) << "\n";
    toml << "drag = \"" << to_string(shape.drag) << "\"\n\n";
    toml << "[integrator]\nmethod = \"" << to_string(controls.stepping.method)
         << "\"\ndt = " << number(controls.stepping.dt) << "\n\n";
    toml << "[[stage]]\n";
    const double phi = snapshot.packing_fraction;
    const bool compressing = (controls.drive == Drive::compress || controls.drive == Drive::decompress) && !holding;
    if (controls.drive == Drive::shear && controls.shear_rate != 0.0) {
        toml << "protocol = \"shear\"\nrate = " << number(controls.shear_rate) << "\nstrain = 1.0\n";
    } else if (compressing && std::abs(controls.target_phi - phi) > 1e-9) {
        toml << "protocol = \"" << drive_name(controls.drive) << "\"\nrate = " << number(controls.compression_rate)
             << "\nuntil_phi = " << number(controls.target_phi) << "\n";
    } else {
        toml << "protocol = \"relax\"\nduration = 100.0\n";
    }
    toml << "\n[output]\ndir = \"out/" << scene_file.stem().string() << "\"\nevery = 10.0\n";
    write_file_atomic(scene_file, toml.str());
    return load_scene(scene_file);
}

}  // namespace staples::ui
