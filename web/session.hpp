#pragma once
/// \file session.hpp
/// The simulation behind the web page (docs/web.md): one scene, one state and the
/// engine's Stepper, driven one animation frame at a time from JavaScript. Everything the
/// page lets a student set goes through the engine's scene parser (parse_scene with
/// `--set`-style overrides), so a value the engine refuses is refused with its message,
/// and the running simulation is left as it was. Engine only: no GL, no thread, no file.

#include "staples/forces.hpp"
#include "staples/scene.hpp"
#include "staples/snapshot.hpp"
#include "staples/state.hpp"
#include "staples/stepper.hpp"

#include <memory>
#include <string>
#include <vector>

namespace staples::web {

/// Observables at one instant, for the live plots.
struct Sample {
    double time = 0.0;
    double strain = 0.0;
    double packing_fraction = 0.0;
    double pressure = 0.0;
    double mean_contact_number = 0.0;
    double rotation_ratio = 0.0;  ///< |<theta-dot_i>| / |gamma-dot| (0 without shear)
};

/// Number of bins of the accumulated P(theta) over [0, 2 pi).
inline constexpr int orientation_bins = 48;

/// The drives the page offers; decompress is compress at -|epsilon|, as in scene files.
inline const std::vector<std::string>& drive_names() {
    static const std::vector<std::string> names{"relax", "compress", "decompress", "shear"};
    return names;
}

class Session {
public:
    /// Starts with the first teaching preset. One thread (the page has no workers).
    Session();

    /// Loads a scene (TOML text; `name` names it in messages): its system, integrator
    /// and stages, run one after another, then an open-ended relaxation. Returns "" or the
    /// engine's one-line message, and then nothing has changed.
    std::string load_scene(const std::string& text, const std::string& name);
    /// A new initial state of the current scene with `overrides` (e.g. "system.N=64")
    /// applied; its stages start again. "" or the message (nothing changed).
    std::string reset(const std::vector<std::string>& overrides);
    /// Replaces the stages by one drive from the current state: "relax", "compress" /
    /// "decompress" at epsilon = `rate` to `target_phi`, "shear" at gamma-dot = `rate`.
    /// The numbers are given as typed and parsed as the engine parses `--set` values.
    /// "" or the message (nothing changed).
    std::string set_drive(const std::string& drive, const std::string& rate, const std::string& target_phi);

    /// Steps for at most `budget_ms` of wall time and `max_steps` steps, and while the
    /// simulated time advanced stays below `max_time` (<= 0: no limit). Returns the steps
    /// taken. A step the engine refuses stops and sets error().
    long advance(double budget_ms, long max_steps, double max_time = 0.0);
    /// Steps until the scene's own stages are over (or `max_steps`); returns the steps.
    long run_stages(long max_steps);
    /// True when the scene's stages are over (the open-ended relaxation runs).
    bool stages_done() const;

    /// What a drawing needs, with contacts and theta-dot_i (a contact pass of the
    /// stepper's force field; its results do not depend on when it is called).
    Snapshot snapshot();
    /// The observables of a snapshot of the current state.
    Sample sample(const Snapshot& snapshot) const;
    /// The accumulated P(theta) (normalised to a density over [0, 2 pi)).
    std::vector<double> orientation_density() const;
    /// <|theta-dot|> / |gamma-dot| accumulated with P(theta) (0 without shear).
    double mean_abs_rotation_ratio() const;
    /// Steps whose P(theta) is accumulated, since the drive last changed.
    long statistics_steps() const { return statistics_steps_; }

    /// The state as an extended-XYZ frame, as `staples run` writes final.xyz.
    std::string state_xyz() const;
    /// The current settings as a scene file `staples run` accepts (checked by parsing it).
    std::string scene_toml() const;

    const Scene& scene() const { return scene_; }
    const State& state() const { return state_; }
    const Stepper& stepper() const { return *stepper_; }
    long steps() const { return steps_; }
    const std::string& error() const { return error_; }
    /// The drive the page shows: "relax", "compress", "decompress", "shear".
    std::string drive() const;
    /// Stage (0-based) of the scene running now; stages().size() when they are over.
    std::size_t stage() const { return stepper_->leg(); }

private:
    long advance_until(double budget_ms, long max_steps, double max_time, bool stages_end);
    void adopt(Scene scene, State state);
    void clear_statistics();

    Scene scene_;
    State state_;
    std::unique_ptr<Stepper> stepper_;
    std::size_t scene_legs_ = 0;  // legs of the scene's stages (the open relaxation after them)
    long steps_ = 0;
    std::string error_;
    std::vector<double> orientation_counts_ = std::vector<double>(orientation_bins, 0.0);
    double abs_rate_sum_ = 0.0;
    long statistics_steps_ = 0;
};

/// The teaching presets (assets/scenes/viewer/, embedded): file name and text.
struct PresetText {
    const char* file;
    const char* text;
};
const std::vector<PresetText>& presets();

}  // namespace staples::web
