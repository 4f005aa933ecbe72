// The viewer's physics thread drives the engine's Stepper: a heun_adaptive scene runs
// adaptive, a scene's skin is honoured, a compression lands on its target, and the
// statistics restart (with a note) when the rate changes. No display is needed.
#include "physics_thread.hpp"
#include "presets.hpp"
#include "scene.hpp"
#include "staples/observables_angles.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

namespace staples::ui {
namespace {

// Waits until the thread has published a frame satisfying `ready` (at most 60 s).
template <class Ready>
ViewFrame wait_for(PhysicsThread& physics, Ready&& ready) {
    ViewFrame frame;
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
        physics.latest(frame);
        if (frame.serial > 0 && ready(frame)) return frame;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ADD_FAILURE() << "no such frame within 60 s";
    return frame;
}

Scene scene_with(const std::string& integrator) {
    const std::string text = "[system]\nN = 32\nA = 4.0\nphi0 = 0.3\nseed = 2\n[integrator]\n" + integrator +
                             "\n[[stage]]\nprotocol = \"shear\"\nrate = 0.01\nduration = 1.0\n";
    return parse_scene(text, "test.toml", ".");
}

Controls paused_shear(const Scene& scene) {
    Controls c;
    c.paused = true;
    c.drive = Drive::shear;
    c.shear_rate = 0.01;
    set_integration(c, scene);
    return c;
}

// Time after `steps` single steps of a loaded scene.
double time_after_steps(const Scene& scene, int steps) {
    PhysicsThread physics(paused_shear(scene), SystemSpec{});
    physics.push(LoadScene{scene});
    physics.push(SetControls{paused_shear(scene)});
    for (int k = 0; k < steps; ++k) physics.push(StepOnce{});
    return wait_for(physics, [&](const ViewFrame& f) { return f.steps >= steps; }).snapshot.time;
}

TEST(PhysicsThread, AHeunAdaptiveSceneRunsAdaptive) {
    const int steps = 20;
    // Fixed Heun takes 20 steps of dt; heun_adaptive grows its step from dt.
    EXPECT_NEAR(time_after_steps(scene_with("method = \"heun\"\ndt = 0.001"), steps), steps * 0.001, 1e-12);
    EXPECT_GT(time_after_steps(scene_with("method = \"heun_adaptive\"\ndt = 0.001\ntolerance = 0.01"), steps),
              3 * steps * 0.001);
}

TEST(PhysicsThread, TheScenesSkinIsHonoured) {
    auto rebuilds = [](const std::string& skin) {
        const Scene scene = parse_scene(
            "[system]\nN = 32\nphi0 = 0.3\nseed = 2\n[integrator]\ndt = 0.05\n[neighbours]\nskin = " + skin +
                "\n[[stage]]\nprotocol = \"shear\"\nrate = 0.5\nduration = 1.0\n",
            "test.toml", ".");
        PhysicsThread physics(paused_shear(scene), SystemSpec{});
        Controls c = paused_shear(scene);
        c.shear_rate = 0.5;
        physics.push(LoadScene{scene});
        physics.push(SetControls{c});
        for (int k = 0; k < 200; ++k) physics.push(StepOnce{});
        return wait_for(physics, [](const ViewFrame& f) { return f.steps >= 200; }).neighbour_rebuilds;
    };
    EXPECT_GT(rebuilds("0.05"), 3 * rebuilds("2.0"));
}

TEST(PhysicsThread, CompressionLandsOnTheTargetAndTheStatisticsRestart) {
    Controls c;
    c.drive = Drive::compress;
    c.compression_rate = 0.05;
    c.target_phi = 0.32;
    c.stepping.dt = 0.02;
    PhysicsThread physics(c, SystemSpec{24, 4.0, DragModel::thin_rod, 0.3, 1});
    const ViewFrame held = wait_for(physics, [](const ViewFrame& f) { return f.holding && f.statistics_steps > 5; });
    EXPECT_NEAR(held.snapshot.packing_fraction, 0.32, 1e-9);
    // Counted from the arrival, not from the start of the compression.
    EXPECT_LT(held.statistics_steps, held.steps);
    EXPECT_NE(held.statistics_note.find("target phi reached"), std::string::npos);
    c.drive = Drive::shear;
    c.shear_rate = 0.02;
    physics.push(SetControls{c});
    const ViewFrame sheared = wait_for(physics, [](const ViewFrame& f) {
        return f.statistics_note.find("protocol or rate changed") != std::string::npos && f.statistics_steps > 0;
    });
    EXPECT_LT(sheared.statistics_steps, sheared.steps - held.steps + 1);
}

// A programme's stages are legs of the protocol, landed exactly in the physics thread:
// after "compress to phi = 0.31, then shear for strain 0.05, then relax" the strain is
// 0.05 to rounding (relaxing does not change it), not 0.05 plus whatever a batch of steps
// between two published frames overshot, and phi is the target.
TEST(PhysicsThread, ProgrammeStagesLandExactlyOnTheirEnds) {
    Controls c;
    c.stepping.dt = 0.02;
    c.speed = 10.0;  // simulated time per wall second: the shear stage lasts ~0.2 s of frames
    ProgrammeStage compress;
    compress.controls = c;
    compress.controls.drive = Drive::compress;
    compress.controls.compression_rate = 0.05;
    compress.controls.target_phi = 0.31;
    compress.end.at_target = true;
    ProgrammeStage shear;
    shear.controls = c;
    shear.controls.drive = Drive::shear;
    shear.controls.shear_rate = 0.03;
    shear.end.strain = 0.05;
    PhysicsThread physics(c, SystemSpec{24, 4.0, DragModel::thin_rod, 0.3, 1});
    physics.push(RunProgramme{{compress, shear}, 7, {}});
    const ViewFrame shearing =
        wait_for(physics, [](const ViewFrame& f) { return f.programme_id == 7 && f.programme_stage == 1; });
    EXPECT_EQ(shearing.controls.drive, Drive::shear);
    EXPECT_NEAR(shearing.snapshot.packing_fraction, 0.31, 1e-9);
    const ViewFrame done = wait_for(physics, [](const ViewFrame& f) { return f.programme_done && f.steps > 0; });
    EXPECT_EQ(done.controls.drive, Drive::relax);
    EXPECT_NEAR(done.snapshot.strain, 0.05, 1e-12);
    EXPECT_NEAR(done.snapshot.packing_fraction, 0.31, 1e-9);
    EXPECT_NE(done.statistics_note.find("programme over"), std::string::npos);
    // A stage ended by time lands on it exactly too: shear for t = 0.5 at rate 0.03.
    ProgrammeStage timed = shear;
    timed.end.strain.reset();
    timed.end.duration = 0.5;
    const double strain0 = done.snapshot.strain;
    physics.push(RunProgramme{{timed}, 8, {}});
    const ViewFrame timed_done =
        wait_for(physics, [](const ViewFrame& f) { return f.programme_id == 8 && f.programme_done; });
    EXPECT_NEAR(timed_done.snapshot.strain - strain0, 0.03 * 0.5, 1e-12);
}

// The viewer's statistics are the observables' own: after one step, P(theta)'s counts are
// the bins add_angle_counts gives the published angles (one count per staple), S_2 is
// order_parameter(theta, 2) of the same angles, and omega-bar / gamma-dot is |<theta-dot_i>|
// over the rate, all to the last bit.
TEST(PhysicsThread, StatisticsAreTheObservablesOwn) {
    const Scene scene = scene_with("method = \"heun\"\ndt = 0.01");
    PhysicsThread physics(paused_shear(scene), SystemSpec{});
    physics.push(LoadScene{scene});
    physics.push(SetControls{paused_shear(scene)});
    physics.push(StepOnce{});
    const ViewFrame f = wait_for(physics, [](const ViewFrame& v) { return v.statistics_steps == 1; });
    std::vector<Sample> samples;
    physics.drain_samples(samples);
    ASSERT_FALSE(samples.empty());
    const Sample& s = samples.back();
    ASSERT_EQ(s.time, f.snapshot.time);
    const std::vector<double>& theta = f.snapshot.theta;
    ASSERT_EQ(theta.size(), 32u);
    std::vector<double> counts(orientation_bins, 0.0);
    add_angle_counts(theta, counts);
    EXPECT_EQ(f.orientation_counts, counts);
    double total = 0;
    for (double c : f.orientation_counts) total += c;
    EXPECT_EQ(total, 32.0);
    EXPECT_EQ(s.nematic_order, order_parameter(theta, 2).S);
    EXPECT_GT(s.nematic_order, 0.0);
    double mean = 0;
    for (double w : f.snapshot.angular_velocity) mean += w;
    mean /= 32;
    EXPECT_DOUBLE_EQ(s.rotation_ratio, std::abs(mean / 0.01));
    EXPECT_GT(s.rotation_ratio, 0.0);
}

// A scene's programme runs the scene's own legs (scene_legs, as `staples run`): a
// compression of fixed duration ends where its duration says, phi0 e^{2 epsilon T}, with
// no target of the viewer's, and the shear after it ends on its strain.
TEST(PhysicsThread, AScenesProgrammeRunsTheScenesOwnLegs) {
    const Scene scene = parse_scene(
        "[system]\nN = 24\nA = 4.0\nphi0 = 0.3\nseed = 1\n[integrator]\ndt = 0.02\n"
        "[[stage]]\nprotocol = \"compress\"\nrate = 0.05\nduration = 1.0\n"
        "[[stage]]\nprotocol = \"shear\"\nrate = 0.03\nstrain = 0.05\n",
        "test.toml", ".");
    const Preset preset = preset_from_scene(scene);
    Controls c = preset.programme.front().controls;
    c.drive = Drive::relax;  // phi stays where the placement put it until the programme runs
    c.speed = 10.0;
    PhysicsThread physics(c, SystemSpec{24, 4.0, DragModel::thin_rod, 0.3, 1});
    const ViewFrame start = wait_for(physics, [](const ViewFrame&) { return true; });
    const double phi0 = start.snapshot.packing_fraction;
    physics.push(RunProgramme{preset.programme, 9, scene});
    const ViewFrame done =
        wait_for(physics, [](const ViewFrame& f) { return f.programme_id == 9 && f.programme_done; });
    EXPECT_TRUE(done.error.empty()) << done.error;
    EXPECT_NEAR(done.snapshot.packing_fraction, phi0 * std::exp(2.0 * 0.05 * 1.0), 1e-9);
    EXPECT_NEAR(done.snapshot.strain, 0.05, 1e-12);
}

}  // namespace
}  // namespace staples::ui
