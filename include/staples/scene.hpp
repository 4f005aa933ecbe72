#pragma once
/// \file scene.hpp
/// Scene files (TOML): the system, the integrator, the protocol stages and the outputs.
/// Unknown keys, wrong types and bad values are errors naming file, line and key (an
/// unknown key names the nearest valid one). Every key, with type, default, unit and
/// meaning, is in the table of scene_keys.hpp, which the parser takes its keys from and
/// docs/scenes.md is generated from.
///
/// [system]      N, A, drag ("thin_rod" | "area"), phi0, seed, or state = "file.xyz"
/// [integrator]  method ("euler" | "heun" | "rk4" | "heun_adaptive"), dt (the fixed step, or
///               the first step of heun_adaptive), max_displacement, and for heun_adaptive:
///               tolerance, dt_min, dt_max
/// [neighbours]  skin
/// [[stage]]     protocol ("relax" | "compress" | "shear"), rate, and one of
///               until_phi (compress), strain (shear), duration (any); or, as the scene's
///               only stage, "minimize" or "quasistatic" (phi_step, phi_tolerance,
///               until_phi, dof; energy_run.hpp)
/// [minimizer]   FIRE's parameters and stopping rules (minimize.hpp), for those stages
/// [output]      dir, every, trajectory_every, columns,
///               trajectory_format ("xyz" | "gsd" | "ovito" or an array: files made
///               from trajectory.xyz at the end of the run, trajectory_export.hpp),
///               checkpoint_every (wall-clock seconds between checkpoints, default 600,
///               0: none), checkpoint_every_time (simulation time between checkpoints,
///               default 0: none). A checkpoint (DIR/checkpoint, checkpoint.hpp) is also
///               written when the run starts, on SIGINT/SIGTERM and when it completes;
///               `staples run --resume DIR` continues from it and writes the same
///               measurements.csv, trajectory.xyz and final.xyz as an uninterrupted run.
/// [render]      handed to the renderer as it is
/// [observables] handed to the observables module as it is
/// [view]        color, contacts: how `staples view` shows the scene at first

#include "integrator.hpp"
#include "minimize.hpp"
#include "shape.hpp"
#include "staple.hpp"

#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace staples {

/// The protocols a stage can run.
enum class Protocol {
    relax,        ///< overdamped dynamics in a fixed box
    compress,     ///< box shrunk at rate epsilon
    shear,        ///< Lees-Edwards shear at rate gamma-dot
    minimize,     ///< FIRE to an energy minimum (energy_run.hpp)
    quasistatic,  ///< compression by steps with FIRE after each, bisection for phi_J
};

/// One [[stage]] entry.
struct Stage {
    Protocol protocol = Protocol::relax;  ///< what the stage runs
    double rate = 0.0;                    ///< epsilon (compress) or gamma-dot (shear)
    std::optional<double> until_phi;      ///< compress until this packing fraction
    std::optional<double> strain;         ///< shear for this much strain (magnitude)
    std::optional<double> duration;       ///< run for this long
    std::optional<double> phi_step;       ///< quasistatic: the first compression steps' delta phi
    std::optional<double> phi_tolerance;  ///< quasistatic: precision of phi_J
    std::optional<int> dof;               ///< minimize, quasistatic: degrees of freedom for rattlers
    int line = 0;                         ///< where it was written, for messages
};

/// The names of the measurement columns a scene may ask for.
const std::vector<std::string>& measurement_columns();
/// Columns a scene may ask for by name that are not among the default (all) columns:
/// the overlap distribution, overlap_gt_0.1, overlap_gt_0.3, overlap_gt_0.5.
const std::vector<std::string>& optional_measurement_columns();

/// A parsed, validated scene.
struct Scene {
    std::string file;           ///< the scene's path as given ("<built-in demo>" for the demo)
    std::filesystem::path dir;  ///< directory relative paths are resolved against

    int N = 0;                                ///< number of particles
    double A = 4.0;                           ///< rod axis length
    DragModel drag = DragModel::thin_rod;     ///< drag model (defines r_i)
    ShapeKind shape = ShapeKind::staple;      ///< [system] shape
    std::vector<double> diameters{1.0};       ///< disks: species' diameters
    std::vector<double> fractions{1.0};       ///< disks: number fractions
    std::vector<std::array<double, 4>> rods;  ///< composite: rod axes in the input frame
    /// The shape of [system] (shape.hpp's make_shape of it).
    ShapeSpec shape_spec() const;
    double phi0 = 0.2;                                ///< packing fraction of the random placement
    std::uint64_t seed = 1;                           ///< seed of the placement and the sizes
    std::optional<std::filesystem::path> state_file;  ///< [system] state: the state file to start from

    Method method = Method::heun;   ///< integrator method
    double dt = 0.02;               ///< time step (heun_adaptive: the first)
    double max_displacement = 1.0;  ///< largest non-affine rod-end move in one step before the run stops
    double skin = 0.5;              ///< Verlet skin of the neighbour list, in D
    double tolerance = 1e-4;        ///< heun_adaptive: local error per step, in D
    double dt_min = 1e-9;           ///< heun_adaptive: smallest step before giving up
    double dt_max = 1.0;            ///< heun_adaptive: largest step

    std::vector<Stage> stages;  ///< the protocol, in order
    FireSettings minimizer;     ///< [minimizer]: FIRE, for minimize and quasistatic stages

    std::filesystem::path out_dir;       ///< [output] dir: where the run writes
    double every = 0.0;                  ///< time between measurement rows (0: stage ends only)
    double trajectory_every = 0.0;       ///< 0: no trajectory
    bool trajectory_omega = false;       ///< trajectory frames carry theta-dot_i (omega column)
    std::vector<std::string> columns;    ///< measurement columns, in order
    double checkpoint_every = 600.0;     ///< wall-clock seconds between checkpoints (0: none)
    double checkpoint_every_time = 0.0;  ///< simulation time between checkpoints (0: none)
    /// Trajectory files made from trajectory.xyz when the run ends: "gsd"
    /// (trajectory.gsd), "ovito" (trajectory.ovito.xyz); from [output] trajectory_format.
    std::vector<std::string> trajectory_formats;

    std::optional<toml::table> render;       ///< the [render] table, if any
    std::optional<toml::table> observables;  ///< the [observables] table, if any
    /// [view]: how `staples view` first shows the scene (`staples run` ignores it).
    std::optional<std::string> view_color;  ///< view.color, a colour mode
    bool view_contacts = false;             ///< view.contacts: draw the contact network
    toml::table as_run;                     ///< the table after --set overrides
    std::set<std::string> overridden;       ///< keys set on the command line

    /// True when a measurement column needs the contact pass.
    bool needs_contacts() const;
    /// Where a key came from, for messages: "--set" or the file.
    std::string origin(const std::string& key) const;
};

/// Applies one "key.path=value" override to a table (value parsed as TOML, else a
/// string; numeric path parts index arrays, e.g. stage.0.rate). Throws InputError.
void apply_override(toml::table& root, const std::string& assignment);

/// Parses scene text. `file` names it in messages; `dir` resolves relative paths.
Scene parse_scene(const std::string& text, const std::string& file, const std::filesystem::path& dir,
                  const std::vector<std::string>& overrides = {});

/// Loads a scene file, applying overrides.
Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});

/// The built-in demo scene (assets/scenes/demo.toml, embedded), output under the
/// current directory.
Scene demo_scene(const std::vector<std::string>& overrides = {});

/// Text of the built-in demo scene.
const char* demo_scene_text();

}  // namespace staples
