// The web page's simulation (web/session.hpp), natively: what the browser tests check
// through the page, here without a browser, so that every build runs it.
#include "session.hpp"

#include "staples/io.hpp"
#include "staples/scene.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace staples::web {
namespace {

const char* small_scene = R"(title = "small"
[system]
N = 24
phi0 = 0.2
seed = 3
[[stage]]
protocol = "compress"
rate = 1e-2
until_phi = 0.22
[output]
dir = "out"
)";

TEST(WebSession, StartsWithTheFirstTeachingPreset) {
    Session session;
    EXPECT_EQ(presets().size(), 4u);
    EXPECT_EQ(std::string(presets().front().file), "1-jamming-by-compression.toml");
    EXPECT_EQ(session.state().size(), 256);
    EXPECT_EQ(session.drive(), "compress");
    EXPECT_GT(session.advance(1e9, 3), 0);
    EXPECT_EQ(session.steps(), 3);
}

TEST(WebSession, EveryPresetLoads) {
    Session session;
    for (const PresetText& p : presets()) EXPECT_EQ(session.load_scene(p.text, p.file), "") << p.file;
}

TEST(WebSession, CompressionLandsOnTheTargetAndHolds) {
    Session session;
    ASSERT_EQ(session.load_scene(small_scene, "small.toml"), "");
    ASSERT_EQ(session.set_drive("compress", "0.01", "0.26"), "");
    EXPECT_GT(session.run_stages(100000), 0);
    EXPECT_TRUE(session.stages_done());
    EXPECT_NEAR(session.state().packing_fraction(), 0.26, 1e-9 * 0.26);
    session.advance(1e9, 100);
    EXPECT_NEAR(session.state().packing_fraction(), 0.26, 1e-9 * 0.26);
    EXPECT_EQ(session.drive(), "relax");
}

TEST(WebSession, DecompressionRunsAtMinusEpsilon) {
    Session session;
    ASSERT_EQ(session.load_scene(small_scene, "small.toml"), "");
    ASSERT_EQ(session.set_drive("decompress", "0.01", "0.15"), "");
    EXPECT_EQ(session.drive(), "decompress");
    EXPECT_DOUBLE_EQ(session.scene().stages.front().rate, -0.01);
    session.run_stages(100000);
    EXPECT_NEAR(session.state().packing_fraction(), 0.15, 1e-9 * 0.15);
}

TEST(WebSession, HostileValuesChangeNothing) {
    Session session;
    ASSERT_EQ(session.load_scene(small_scene, "small.toml"), "");
    session.advance(1e9, 5);
    const std::string before = session.state_xyz();
    const std::string drive = session.drive();
    const double rate = session.stepper().flow().compression_rate;

    EXPECT_NE(session.reset({"system.N=-1"}).find("system.N: must be > 0"), std::string::npos);
    EXPECT_NE(session.set_drive("compress", "0.001", "2").find("stage.0.until_phi: must be in (0, 1)"),
              std::string::npos);
    EXPECT_NE(session.set_drive("compress", "NaN", "0.5").find("stage.0.rate"), std::string::npos);
    EXPECT_NE(session.set_drive("shear", "inf", "0.5").find("must be finite"), std::string::npos);
    EXPECT_NE(session.set_drive("sideways", "0.1", "0.5").find("unknown drive"), std::string::npos);
    EXPECT_NE(session.load_scene("[system]\nN = 0\n", "bad.toml").find("bad.toml:2: system.N"), std::string::npos);

    EXPECT_EQ(session.state_xyz(), before);
    EXPECT_EQ(session.drive(), drive);
    EXPECT_EQ(session.stepper().flow().compression_rate, rate);
    EXPECT_EQ(session.error(), "");
    EXPECT_GT(session.advance(1e9, 5), 0);
}

TEST(WebSession, SavedSceneAndStateAreWhatStaplesRunReads) {
    Session session;
    ASSERT_EQ(session.load_scene(small_scene, "small.toml"), "");
    ASSERT_EQ(session.set_drive("shear", "0.02", "0.5"), "");
    session.advance(1e9, 20);
    const Scene saved = parse_scene(session.scene_toml(), "saved.toml", ".");
    ASSERT_EQ(saved.stages.size(), 1u);
    EXPECT_EQ(saved.stages[0].protocol, Protocol::shear);
    EXPECT_EQ(saved.stages[0].rate, 0.02);
    EXPECT_EQ(saved.N, 24);
    EXPECT_EQ(saved.seed, 3u);
    const std::vector<State> frames = parse_frames(session.state_xyz(), "state.xyz", std::nullopt, 1);
    ASSERT_EQ(frames.size(), 1u);
    ASSERT_EQ(frames[0].size(), 24);
    // x is written in the sheared cell of state files (io.hpp's cell_x); y and theta as they are.
    for (int i = 0; i < 24; ++i) {
        EXPECT_EQ(frames[0].position[i].y(), session.state().position[i].y());
        EXPECT_EQ(frames[0].theta[i], session.state().theta[i]);
    }
    EXPECT_EQ(frames[0].strain, session.state().strain);
}

TEST(WebSession, PThetaIsADensity) {
    Session session;
    ASSERT_EQ(session.load_scene(presets()[2].text, presets()[2].file), "");  // the isolated staple
    session.advance(1e9, 200);
    double integral = 0.0;
    for (double p : session.orientation_density()) integral += p * 2.0 * std::numbers::pi / orientation_bins;
    EXPECT_NEAR(integral, 1.0, 1e-12);
    EXPECT_GT(session.mean_abs_rotation_ratio(), 0.0);
}

}  // namespace
}  // namespace staples::web
