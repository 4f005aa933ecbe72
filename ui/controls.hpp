#pragma once
/// \file controls.hpp
/// What the viewer's widgets (and its scripts) set: the drive of the physics thread and
/// the system a reset builds. Edits travel to the physics thread as whole values.

#include "staples/integrator.hpp"
#include "staples/scene.hpp"
#include "staples/stepper.hpp"
#include "staples/staple.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace staples::ui {

/// The protocols of the viewer; decompress is compress at rate -|epsilon|, as in scene files.
enum class Drive { relax, compress, decompress, shear };

/// "relax", "compress", "decompress", "shear".
const char* drive_name(Drive drive);
/// Parses a drive name; false when unknown.
bool parse_drive(const std::string& text, Drive& out);

/// The drive and integration of the physics thread.
struct Controls {
    Drive drive = Drive::relax;
    double target_phi = 0.5;         ///< compress / decompress run towards it, then hold
    double compression_rate = 1e-3;  ///< |epsilon|; the drive gives the sign
    double shear_rate = 1e-3;        ///< gamma-dot, signed
    StepperSettings stepping;        ///< method, dt, skin, the guard, heun_adaptive's controller
    double speed = 0.0;              ///< simulated time per wall second; 0: as fast as possible
    bool paused = false;

    /// The signed epsilon this drive compresses at (0 unless compressing or decompressing).
    double signed_compression_rate() const {
        if (drive == Drive::compress) return compression_rate;
        if (drive == Drive::decompress) return -compression_rate;
        return 0.0;
    }
};

/// When a programme stage is over (its leg of the Stepper's protocol ends there exactly).
struct StageEnd {
    bool at_target = false;          ///< compress / decompress reached the target phi
    std::optional<double> strain;    ///< this much strain (magnitude) since the stage began
    std::optional<double> duration;  ///< this much simulated time since the stage began
};

/// One drive of a programme and its end.
struct ProgrammeStage {
    Controls controls;
    StageEnd end;
};

/// The system a reset builds by random sequential addition.
struct SystemSpec {
    int N = 256;
    double A = 4.0;
    DragModel drag = DragModel::thin_rod;
    double phi0 = 0.2;
    std::uint64_t seed = 1;
    /// staple, rod (axis A), disk (1 : 1.4, 50:50) or composite (an L of two arms of length A).
    ShapeKind shape = ShapeKind::staple;
};

/// Replaces the drive; the flow is re-anchored at the current state. A programme running
/// stops (an edit by hand).
struct SetControls {
    Controls controls;
};
/// Changes only the speed and the pause (a programme goes on).
struct SetPace {
    double speed = 0.0;
    bool paused = false;
};
/// Runs the stages one after another, each a leg of the Stepper's protocol that ends
/// exactly where its StageEnd says (the physics thread moves on between two steps); then
/// relaxes. With `scene` (the stages are that scene's), the legs are the scene's own,
/// scene_legs (stepper.hpp) from the state the programme starts at, as `staples run`
/// runs them; the stages' controls then show them. `id` comes back in
/// ViewFrame::programme_id. The stages' speed and paused are replaced by the current ones.
struct RunProgramme {
    std::vector<ProgrammeStage> stages;
    long id = 0;
    std::optional<Scene> scene;
};
/// One step while paused.
struct StepOnce {};
/// A new random sequential addition.
struct ResetSystem {
    SystemSpec system;
};
/// The initial state of a scene (its state file or random sequential addition).
struct LoadScene {
    Scene scene;
};
/// Forgets the accumulated P(theta) and <|theta-dot|>.
struct ClearStatistics {};

/// One queued edit, applied by the physics thread between steps.
using Edit = std::variant<SetControls, SetPace, RunProgramme, StepOnce, ResetSystem, LoadScene, ClearStatistics>;

}  // namespace staples::ui
