// Every scene the project ships (assets/scenes/, the viewer's presets among them, and
// bench/scenes/) is run, not only parsed: a step through `staples run`'s driver, which
// then stops as on a signal, and a few steps of its protocol through the Stepper.
// Sweep files (a `scene =` key naming the scene they vary) are left to the sweep tests.
// Minimize and quasistatic scenes (energy_run.hpp) have no time steps: they start,
// stop as on a signal within their first minimisation, and leave their files.
#include "energy_run.hpp"
#include "helpers.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "stepper.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace staples {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shipped_scenes() {
    std::vector<fs::path> files;
    for (const char* dir : {"assets/scenes", "bench/scenes"})
        for (const auto& entry : fs::recursive_directory_iterator(fs::path(STAPLES_SOURCE_DIR) / dir)) {
            if (entry.path().extension() != ".toml") continue;
            if (entry.path().string().find("/out/") != std::string::npos) continue;
            std::ifstream in(entry.path());
            std::stringstream text;
            text << in.rdbuf();
            if (text.str().find("\nscene = ") != std::string::npos) continue;  // a sweep
            files.push_back(entry.path());
        }
    std::sort(files.begin(), files.end());
    return files;
}

TEST(ShippedScenes, TheViewerPresetsAreAmongThem) {
    const auto files = shipped_scenes();
    const auto presets = std::count_if(files.begin(), files.end(),
                                       [](const fs::path& f) { return f.parent_path().filename() == "viewer"; });
    EXPECT_EQ(presets, 4);
    EXPECT_GE(files.size(), 15u);
}

TEST(ShippedScenes, EachRunsAFewSteps) {
    const auto dir = test::scratch_dir("shipped");
    int k = 0;
    for (const fs::path& file : shipped_scenes()) {
        SCOPED_TRACE(file.string());
        Scene scene = load_scene(file);
        // Through run_scene: the start, one step, then a stop as on SIGINT.
        scene.out_dir = dir / std::to_string(k++);
        std::atomic<bool> stop{true};
        RunOptions options;
        options.stop = &stop;
        const RunSummary summary = run_scene(scene, options);
        if (is_energy_scene(scene)) {
            EXPECT_EQ(summary.status, "interrupted");
            EXPECT_TRUE(fs::exists(scene.out_dir / "final.xyz"));
            EXPECT_TRUE(fs::exists(scene.out_dir / "summary.json"));
            EXPECT_EQ(summary.final_state.size(), scene.N);
            continue;
        }
        EXPECT_EQ(summary.status, "interrupted");
        EXPECT_EQ(summary.steps, 1);
        EXPECT_TRUE(fs::exists(scene.out_dir / "checkpoint"));
        // A few more steps of its protocol through the Stepper.
        State state = summary.final_state;
        Stepper stepper(state.shape, StepperSettings::of(scene));
        stepper.set_protocol(scene_legs(scene, state), state);
        const double t0 = state.time;
        for (int n = 0; n < 5 && !stepper.finished(); ++n) stepper.step(state);
        EXPECT_GT(state.time, t0);
        for (int i = 0; i < state.size(); ++i) ASSERT_TRUE(std::isfinite(state.theta[i]));
    }
}

}  // namespace
}  // namespace staples
