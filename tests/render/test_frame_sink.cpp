// The [render] table as a FrameSink: every bad input fails at creation with
// "file:line: key: message", cadence, PNG output, summary.
#include "staple_fixture.hpp"

#include "error.hpp"
#include "frame_writer.hpp"
#include "png_writer.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <filesystem>
#include <sstream>
#include <string>

#include <unistd.h>

namespace staples::render {
namespace {

// A scratch directory of this test program under the build tree (never the source tree).
std::filesystem::path sink_dir(const std::string& name) {
    return std::filesystem::path(STAPLES_TEST_TMP) / ("frame_sink." + std::to_string(::getpid())) / name;
}

// Creates a sink from the [render] table of `scene` and returns the InputError's message.
std::string creation_error(const std::string& scene, const std::filesystem::path& out_dir = sink_dir("errors")) {
    const toml::table parsed = toml::parse(std::string_view(scene), std::string_view("scene.toml"));
    try {
        make_frame_sink(*parsed["render"].as_table(), "scene.toml", out_dir);
    } catch (const InputError& error) {
        return error.what();
    }
    return "no error";
}

TEST(FrameSinkErrors, NameFileLineAndKey) {
    // The whole message: where, which key, and the nearest valid key.
    EXPECT_EQ(creation_error("[render]\nevery = 1.0\npng = 'f_%03d.png'\ncolour = 'distinct'\n"),
              "scene.toml:4: render.colour: unknown key; did you mean `color`?");
    // The same table spelled right makes a sink.
    EXPECT_EQ(creation_error("[render]\nevery = 1.0\npng = 'f_%03d.png'\ncolor = 'distinct'\ngl = 'osmesa'\n",
                             sink_dir("spelled_right")),
              "no error");
    EXPECT_NE(creation_error("[render]\nevery = 1.0\npng = 'f_%03d.png'\ncolour = 'distinct'\n")
                  .find("scene.toml:4: render.colour: unknown key"),
              std::string::npos);
    EXPECT_NE(creation_error("[render]\nevery = 1.0\npng = 'f_%03d.png'\ncolor = 'rainbow'\n")
                  .find("scene.toml:4: render.color: unknown colour mode 'rainbow'"),
              std::string::npos);
}

TEST(FrameSinkErrors, CoverEveryCheck) {
    const int contexts_before = gl_contexts_created();
    const std::pair<const char*, const char*> cases[] = {
        {"[render]\nevery = 1.0\nvideo = 'm.mp4'\nwidth = 255\n", "scene.toml:4: render.width: H.264 needs an even"},
        {"[render]\nevery = 1.0\nvideo = 'm.mpg'\nfps = 10\n", "scene.toml:4: render.fps: mpeg1video refuses"},
        {"[render]\nevery = 1.0\nvideo = 'm.avi'\n", "scene.toml:3: render.video: must end in .mp4"},
        {"[render]\npng = 'f_%03d.png'\n", "scene.toml:1: render: needs a cadence"},
        {"[render]\nevery = 1.0\n", "scene.toml:1: render: nothing to write"},
        {"[render]\nevery = 1.0\nevery_strain = 0.1\npng = 'f%d.png'\n",
         "scene.toml:3: render.every_strain: give only one"},
        {"[render]\nevery = -1.0\npng = 'f%d.png'\n", "scene.toml:2: render.every: must be positive"},
        {"[render]\nevery = 1.0\npng = 'frame.png'\n",
         "scene.toml:3: render.png: pattern 'frame.png' needs exactly one"},
        {"[render]\nevery = 1.0\npng = 'f%d.png'\ngl = 'vulkan'\n",
         "scene.toml:4: render.gl: must be auto, osmesa or egl"},
        {"[render]\nevery = 1.0\npng = 'f%d.png'\nwindow = [0, 0]\n",
         "scene.toml:4: render.window: must be an array of 3"},
        {"[render]\nevery = 1.0\npng = 'f%d.png'\ncontacts = 1\n",
         "scene.toml:4: render.contacts: must be true or false"},
        {"[render]\nevery = 1.0\nvideo = 'm.mp4'\ncrf = 60\n", "scene.toml:4: render.crf: must be in 0..51"},
    };
    for (const auto& [scene, expected] : cases)
        EXPECT_NE(creation_error(scene).find(expected), std::string::npos)
            << "scene:\n"
            << scene << "gave: " << creation_error(scene);
    EXPECT_EQ(gl_contexts_created(), contexts_before) << "a failed creation made a GL context";
}

TEST(FrameSinkErrors, UnwritableOutputs) {
    const std::filesystem::path nowhere = "/proc/staples_cannot_write_here";
    EXPECT_NE(creation_error("[render]\nevery = 1.0\npng = 'f%d.png'\n", nowhere).find("scene.toml:3: render.png:"),
              std::string::npos);
    EXPECT_NE(creation_error("[render]\nevery = 1.0\nvideo = 'm.mp4'\n", nowhere).find("scene.toml:3: render.video:"),
              std::string::npos);
}

TEST(FrameSinkCadence, TakesFramesOnTheClockGrid) {
    const toml::table table{{"every", 1.0}, {"png", "f%d.png"}, {"gl", "osmesa"}};
    auto sink = make_frame_sink(table, "scene.toml", sink_dir("cadence"));
    int frames = 0;
    for (int step = 0; step <= 500; ++step)  // t = 0 .. 10 in steps of 0.02
        if (sink->due(5.0 + 0.02 * step, 0.0, 0.3)) ++frames;
    EXPECT_EQ(frames, 11);  // t = 5, 6, ..., 15
}

TEST(FrameSinkCadence, SavedCadenceGoesOnAfterLoad) {
    // A sink restored from a checkpoint keeps the frame grid (no extra "first" frame)
    // and numbers its PNGs on.
    const std::filesystem::path out_dir = sink_dir("resume");
    std::filesystem::remove_all(out_dir);
    const toml::table table{{"every", 1.0}, {"png", "f_%03d.png"}, {"width", 32}, {"height", 32}, {"gl", "osmesa"}};
    const Snapshot snapshot = testing::golden_scene();
    std::ostringstream saved;
    {
        auto sink = make_frame_sink(table, "scene.toml", out_dir);
        for (double t : {5.0, 5.5, 6.0, 6.5})
            if (sink->due(t, 0.0, 0.3)) sink->consume(snapshot);  // frames at t = 5 and 6
        sink->save(saved);
        sink->finish();
    }
    auto resumed = make_frame_sink(table, "scene.toml", out_dir);
    std::istringstream in(saved.str());
    resumed->load(in);
    EXPECT_FALSE(resumed->due(6.7, 0.0, 0.3));
    ASSERT_TRUE(resumed->due(7.0, 0.0, 0.3));
    resumed->consume(snapshot);
    resumed->finish();
    EXPECT_TRUE(std::filesystem::exists(out_dir / "f_002.png"));
    EXPECT_FALSE(std::filesystem::exists(out_dir / "f_003.png"));
    EXPECT_EQ(nlohmann::json::parse(resumed->summary_json())["frames"], 3);
    // A checkpoint written before sinks saved anything: the cadence starts afresh.
    auto fresh = make_frame_sink(table, "scene.toml", out_dir);
    std::istringstream empty("");
    fresh->load(empty);
    EXPECT_TRUE(fresh->due(100.0, 0.0, 0.3));
}

TEST(FrameSinkCadence, FollowsStrainAndPackingFraction) {
    const toml::table by_strain{{"every_strain", 0.5}, {"png", "f%d.png"}, {"gl", "osmesa"}};
    auto sink = make_frame_sink(by_strain, "scene.toml", sink_dir("strain"));
    EXPECT_TRUE(sink->due(0.0, 1.0, 0.3));
    EXPECT_FALSE(sink->due(100.0, 1.4, 0.3));
    EXPECT_TRUE(sink->due(101.0, 1.5, 0.3));
    const toml::table by_phi{{"every_phi", 0.01}, {"png", "f%d.png"}, {"gl", "osmesa"}};
    auto compressing = make_frame_sink(by_phi, "scene.toml", sink_dir("phi"));
    EXPECT_TRUE(compressing->due(0.0, 0.0, 0.30));
    EXPECT_FALSE(compressing->due(1.0, 0.0, 0.305));
    EXPECT_TRUE(compressing->due(2.0, 0.0, 0.3101));
}

TEST(FrameSinkOutput, WritesNumberedPngsAndSummary) {
    const std::filesystem::path out_dir = sink_dir("png");
    std::filesystem::remove_all(out_dir);
    const toml::table table{{"every", 1.0},        {"png", "frames/frame_%05d.png"},
                            {"width", 96},         {"height", 64},
                            {"color", "contacts"}, {"gl", "osmesa"}};
    auto sink = make_frame_sink(table, "scene.toml", out_dir);
    EXPECT_TRUE(sink->needs_contacts());
    const Snapshot snapshot = testing::golden_scene();
    for (int k = 0; k < 3; ++k) sink->consume(snapshot);
    sink->finish();
    for (const char* name : {"frame_00000.png", "frame_00001.png", "frame_00002.png"}) {
        const RgbaImage image = read_png(out_dir / "frames" / name);
        EXPECT_EQ(image.width, 96);
        EXPECT_EQ(image.height, 64);
    }
    const nlohmann::json summary = nlohmann::json::parse(sink->summary_json());
    EXPECT_EQ(summary["frames"], 3);
    EXPECT_EQ(summary["gl_backend"], "osmesa");
    EXPECT_GE(summary["gl_contexts_created"].get<int>(), 1);
    EXPECT_NE(summary["gl_renderer"].get<std::string>().find("llvmpipe"), std::string::npos) << summary["gl_renderer"];
    EXPECT_TRUE(summary["video"].is_null());
}

}  // namespace
}  // namespace staples::render
