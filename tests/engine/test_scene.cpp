// Scene files: every bad input is an InputError naming file, line and key; --set
// overrides reach nested keys and array entries, and their errors name "--set".
#include "error.hpp"
#include "helpers.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "scene_keys.hpp"
#include "shape.hpp"
#include "stepper.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>

namespace staples {
namespace {

// A valid scene; line numbers matter to the tests below.
const std::vector<std::string> base_lines = {
    "[system]",                 // 1
    "N = 4",                    // 2
    "phi0 = 0.1",               // 3
    "seed = 3",                 // 4
    "[integrator]",             // 5
    "method = \"heun\"",        // 6
    "dt = 0.02",                // 7
    "[[stage]]",                // 8
    "protocol = \"compress\"",  // 9
    "rate = 1e-3",              // 10
    "until_phi = 0.2",          // 11
    "[[stage]]",                // 12
    "protocol = \"shear\"",     // 13
    "rate = 1e-3",              // 14
    "strain = 0.5",             // 15
};

// The base scene with line `line` (1-based) replaced by `text` (empty: deleted).
std::string with_line(int line, const std::string& text) {
    std::string out;
    for (int k = 0; k < static_cast<int>(base_lines.size()); ++k) {
        if (k + 1 == line) {
            if (!text.empty()) out += text + "\n";
        } else {
            out += base_lines[k] + "\n";
        }
    }
    return out;
}

std::string base() { return with_line(0, ""); }

Scene parse(const std::string& text, const std::vector<std::string>& sets = {}) {
    return parse_scene(text, "scene.toml", test::scratch_dir("scene"), sets);
}

// Expects an InputError from parsing whose message matches `pattern` at its start.
void expect_error(const std::string& text, const std::string& pattern, const std::vector<std::string>& sets = {}) {
    try {
        parse(text, sets);
        ADD_FAILURE() << "accepted:\n" << text;
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_TRUE(std::regex_search(msg, std::regex("^" + pattern))) << "expected /" << pattern << "/, got: " << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(Scene, BaseSceneParses) {
    const Scene s = parse(base());
    EXPECT_EQ(s.N, 4);
    EXPECT_EQ(s.phi0, 0.1);
    EXPECT_EQ(s.seed, 3u);
    EXPECT_EQ(s.method, Method::heun);
    EXPECT_EQ(s.dt, 0.02);
    ASSERT_EQ(s.stages.size(), 2u);
    EXPECT_EQ(s.stages[0].protocol, Protocol::compress);
    EXPECT_EQ(s.stages[0].rate, 1e-3);
    EXPECT_EQ(*s.stages[0].until_phi, 0.2);
    EXPECT_EQ(s.stages[1].protocol, Protocol::shear);
    EXPECT_EQ(*s.stages[1].strain, 0.5);
    EXPECT_EQ(s.drag, DragModel::thin_rod);
    EXPECT_EQ(s.A, 4.0);
}

// shape = "rod" with diameters: bidisperse rods of one aspect ratio; bad sizes name the key.
TEST(Scene, BidisperseRodKeys) {
    const Scene s =
        parse(with_line(4, "seed = 3\nshape = \"rod\"\nA = 2.0\ndiameters = [1.0, 1.4]\nfractions = [0.5, 0.5]"));
    const StapleShape shape = make_shape(s.shape_spec());
    EXPECT_TRUE(shape.sized());
    EXPECT_EQ(shape.species_D, (std::vector<double>{1.0, 1.4}));
    EXPECT_DOUBLE_EQ(shape.max_len, 2.8);
    expect_error(with_line(4, "seed = 3\nshape = \"rod\"\ndiameters = [1.0, 1.4]\nfractions = [0.5, 0.4]"),
                 R"(scene\.toml:7: system\.fractions: )");
    expect_error(with_line(4, "seed = 3\nshape = \"rod\"\nfractions = [0.5, 0.5]"),
                 R"(scene\.toml:6: system\.fractions: needs diameters)");
    expect_error(with_line(4, "seed = 3\ndiameters = [1.0, 1.4]"), R"(scene\.toml:5: system\.diameters: only for)");
}

// shape = "composite": up to eight rods; a ninth names the file, the line of the key and
// the key, on one line.
TEST(Scene, CompositeRodCount) {
    auto rods = [](int n) {
        std::string t = "seed = 3\nshape = \"composite\"\nrods = [";
        for (int k = 0; k < n; ++k) t += (k ? ", [" : "[") + std::to_string(k) + ", 0, " + std::to_string(k) + ", 2]";
        return t + "]";
    };
    const Scene s = parse(with_line(4, rods(8)));
    ASSERT_EQ(s.rods.size(), 8u);
    const StapleShape shape = make_shape(s.shape_spec());
    EXPECT_EQ(shape.rods, 8);
    EXPECT_EQ(shape.body_to[7].x() - shape.body_from[7].x(), 0.0);  // the last rod is upright too
    expect_error(with_line(4, rods(9)), R"(scene\.toml:6: system\.rods: expected 1 to 8 rods)");
    expect_error(with_line(4, rods(0)), R"(scene\.toml:6: system\.rods: )");
}

TEST(Scene, UnknownKeys) {
    expect_error(with_line(4, "seeed = 3"), R"(scene\.toml:4: system\.seeed: )");
    expect_error(with_line(1, "colour = 1\n[system]"), R"(scene\.toml:1: colour: )");
    expect_error(with_line(7, "dtt = 0.02"), R"(scene\.toml:7: integrator\.dtt: )");
    expect_error(with_line(15, "strains = 0.5"), R"(scene\.toml:15: stage\.1\.strains: )");
}

TEST(Scene, WrongTypes) {
    expect_error(with_line(2, "N = \"four\""), R"(scene\.toml:2: system\.N: )");
    expect_error(with_line(2, "N = 4.5"), R"(scene\.toml:2: system\.N: )");
    expect_error(with_line(7, "dt = \"fast\""), R"(scene\.toml:7: integrator\.dt: )");
    expect_error(with_line(6, "method = 2"), R"(scene\.toml:6: integrator\.method: )");
    expect_error(with_line(10, "rate = [1, 2]"), R"(scene\.toml:10: stage\.0\.rate: )");
    expect_error(with_line(3, "phi0 = true"), R"(scene\.toml:3: system\.phi0: )");
}

TEST(Scene, OutOfRangeValues) {
    for (const char* n : {"N = 0", "N = -2"}) expect_error(with_line(2, n), R"(scene\.toml:2: system\.N: )");
    for (const char* p : {"phi0 = 0", "phi0 = 1", "phi0 = 1.5", "phi0 = -0.1"})
        expect_error(with_line(3, p), R"(scene\.toml:3: system\.phi0: )");
    for (const char* d : {"dt = 0", "dt = -0.01"}) expect_error(with_line(7, d), R"(scene\.toml:7: integrator\.dt: )");
    expect_error(with_line(11, "until_phi = 1.2"), R"(scene\.toml:11: stage\.0\.until_phi: )");
    expect_error(with_line(15, "strain = -1"), R"(scene\.toml:15: stage\.1\.strain: )");
    expect_error(with_line(10, "rate = 0"), R"(scene\.toml:10: stage\.0\.rate: )");
}

TEST(Scene, NonFiniteNumbers) {
    expect_error(with_line(7, "dt = inf"), R"(scene\.toml:7: integrator\.dt: )");
    expect_error(with_line(7, "dt = nan"), R"(scene\.toml:7: integrator\.dt: )");
    expect_error(with_line(10, "rate = nan"), R"(scene\.toml:10: stage\.0\.rate: )");
    expect_error(with_line(3, "phi0 = -inf"), R"(scene\.toml:3: system\.phi0: )");
    expect_error(with_line(15, "strain = inf"), R"(scene\.toml:15: stage\.1\.strain: )");
}

TEST(Scene, UnknownIntegratorAndProtocol) {
    expect_error(with_line(6, "method = \"leapfrog\""), R"(scene\.toml:6: integrator\.method: .*leapfrog)");
    expect_error(with_line(9, "protocol = \"squash\""), R"(scene\.toml:9: stage\.0\.protocol: .*squash)");
}

TEST(Scene, StageWithoutEndCondition) {
    // Reported at the stage's table.
    expect_error(with_line(11, ""), R"(scene\.toml:(8|9|10): stage\.0\.)");
    expect_error(with_line(15, ""), R"(scene\.toml:(12|13|14): stage\.1\.)");
}

TEST(Scene, SyntaxError) { expect_error(with_line(5, "[integrator"), R"(scene\.toml:5: )"); }

TEST(Scene, BoxTooSmallForTheStaples) {
    // N = 1 at phi0 = 0.5 gives L = 5.36 < 8.2111: refused before any step, with the
    // scene's file, line and key.
    const auto dir = test::scratch_dir("small");
    std::string text = with_line(2, "N = 1");
    text.replace(text.find("phi0 = 0.1"), 10, "phi0 = 0.5");
    // Refused when the scene is read (or, for a state file, when the run starts).
    RunOptions opt;
    try {
        const Scene scene = parse_scene(text, "scene.toml", dir);
        run_scene(scene, opt);
        ADD_FAILURE() << "a box below 8.2111 was accepted";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_TRUE(std::regex_search(msg, std::regex(R"(^scene\.toml:(2|3): system\.(phi0|N): )"))) << msg;
        EXPECT_NE(msg.find("8.2111"), std::string::npos) << msg;
    }
}

TEST(Scene, CompressionThatWouldReachTheSmallestBox) {
    // N = 1 from phi 0.1 to 0.3: L would end at 6.9 < 8.2111.
    const auto dir = test::scratch_dir("shrink");
    std::string text = with_line(2, "N = 1");
    text.replace(text.find("until_phi = 0.2"), 15, "until_phi = 0.3");
    const Scene scene = parse_scene(text, "scene.toml", dir);
    RunOptions opt;
    try {
        run_scene(scene, opt);
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_TRUE(std::regex_search(msg, std::regex(R"(^scene\.toml:\d+: stage\.0\.until_phi: )"))) << msg;
        EXPECT_NE(msg.find("8.2111"), std::string::npos) << msg;
    }
}

TEST(Scene, OverridesSetNestedKeysAndArrayEntries) {
    const Scene s = parse(base(), {"stage.0.rate=2e-3", "system.N=7", "integrator.method=rk4", "stage.1.strain=2",
                                   "stage.2.protocol=\"relax\"", "stage.2.duration=5", "neighbours.skin=0.75"});
    EXPECT_EQ(s.N, 7);
    EXPECT_EQ(s.method, Method::rk4);
    ASSERT_EQ(s.stages.size(), 3u);
    EXPECT_EQ(s.stages[0].rate, 2e-3);
    EXPECT_EQ(*s.stages[1].strain, 2.0);
    EXPECT_EQ(s.stages[2].protocol, Protocol::relax);
    EXPECT_EQ(*s.stages[2].duration, 5.0);
    EXPECT_EQ(s.skin, 0.75);
    EXPECT_EQ(s.origin("stage.0.rate"), "--set");
    EXPECT_EQ(s.origin("system.phi0"), "scene.toml");
    // The table as run carries the overrides.
    EXPECT_EQ(s.as_run.at_path("stage[0].rate").value<double>(), 2e-3);
    EXPECT_EQ(s.as_run.at_path("system.N").value<long long>(), 7);
}

TEST(Scene, ApplyOverrideValueTypes) {
    toml::table t;
    apply_override(t, "a.b.c=3");
    apply_override(t, "a.f=1.5");
    apply_override(t, "a.flag=true");
    apply_override(t, "a.list=[1, 2, 3]");
    apply_override(t, "a.word=hello");
    apply_override(t, "arr.0.x=1");
    apply_override(t, "arr.1.x=2");
    apply_override(t, "a.b.c=4");  // replaces
    EXPECT_EQ(t.at_path("a.b.c").value<long long>(), 4);
    EXPECT_EQ(t.at_path("a.f").value<double>(), 1.5);
    EXPECT_EQ(t.at_path("a.flag").value<bool>(), true);
    ASSERT_TRUE(t.at_path("a.list").as_array());
    EXPECT_EQ(t.at_path("a.list").as_array()->size(), 3u);
    EXPECT_EQ(t.at_path("a.word").value<std::string>(), "hello");
    ASSERT_TRUE(t.at_path("arr").as_array());
    EXPECT_EQ(t.at_path("arr").as_array()->size(), 2u);
    EXPECT_EQ(t.at_path("arr[1].x").value<long long>(), 2);
}

TEST(Scene, OverrideErrorsNameSet) {
    // Malformed assignments.
    for (const char* bad : {"nokey", "=3", "a..b=1", "stage.7.rate=1", "system.N.x=1", "stage.x.rate=1"}) {
        toml::table t = toml::parse(base());
        try {
            apply_override(t, bad);
            ADD_FAILURE() << bad << " accepted";
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.what()).rfind("--set", 0), 0u) << bad << ": " << e.what();
        }
    }
    // Bad values given on the command line name --set and the key, not the file.
    expect_error(base(), R"(--set: system\.N: )", {"system.N=-1"});
    expect_error(base(), R"(--set: integrator\.dt: )", {"integrator.dt=0"});
    expect_error(base(), R"(--set: stage\.0\.rate: )", {"stage.0.rate=nan"});
    expect_error(base(), R"(--set: stage\.0\.colour: )", {"stage.0.colour=1"});
    expect_error(base(), R"(--set: integrator\.method: )", {"integrator.method=leapfrog"});
}

TEST(Scene, BoxTooSmallThroughSetNamesSet) {
    const auto dir = test::scratch_dir("small_set");
    RunOptions opt;
    try {
        const Scene scene = parse_scene(base(), "scene.toml", dir, {"system.N=1", "system.phi0=0.5"});
        run_scene(scene, opt);
        ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(std::string(e.what()).rfind("--set", 0), 0u) << e.what();
    }
}

TEST(Scene, DemoSceneParses) {
    const Scene s = demo_scene();
    EXPECT_EQ(s.N, 256);
    EXPECT_EQ(s.stages.size(), 2u);
    EXPECT_EQ(demo_scene({"system.N=16"}).N, 16);
}

// Every scene the project ships (assets/scenes, bench/scenes) parses, and the state
// files they start from exist and read back.
TEST(Scene, ShippedScenesParse) {
    const std::filesystem::path root = std::filesystem::path(STAPLES_TEST_DATA).parent_path().parent_path();
    int count = 0;
    for (const char* dir : {"assets/scenes", "bench/scenes"}) {
        for (const auto& entry : std::filesystem::recursive_directory_iterator(root / dir)) {
            if (entry.path().extension() != ".toml" || entry.path().string().find("/out/") != std::string::npos)
                continue;
            // Sweep files ([grid] over a base scene) are checked by Cli.ShippedSweepsExpand.
            if (test::slurp(entry.path()).find("\n[grid]") != std::string::npos) continue;
            SCOPED_TRACE(entry.path().string());
            Scene scene;
            ASSERT_NO_THROW(scene = load_scene(entry.path()));
            EXPECT_FALSE(scene.stages.empty());
            if (scene.state_file) {
                EXPECT_TRUE(std::filesystem::exists(*scene.state_file)) << scene.state_file->string();
                EXPECT_NO_THROW(initial_state(scene));
            }
            ++count;
        }
    }
    EXPECT_GE(count, 10);
}

}  // namespace
}  // namespace staples

// Each default is stated once, in the key table: the parser reads it from there, and the
// in-code defaults of Scene and StepperSettings (what a scene built in code starts from)
// are the table's numbers.
TEST(SceneDefaults, StructsMatchTheKeyTable) {
    const staples::Scene s;
    EXPECT_EQ(s.A, staples::key_default("system.A"));
    EXPECT_EQ(s.phi0, staples::key_default("system.phi0"));
    EXPECT_EQ(s.dt, staples::key_default("integrator.dt"));
    EXPECT_EQ(s.max_displacement, staples::key_default("integrator.max_displacement"));
    EXPECT_EQ(s.tolerance, staples::key_default("integrator.tolerance"));
    EXPECT_EQ(s.dt_min, staples::key_default("integrator.dt_min"));
    EXPECT_EQ(s.dt_max, staples::key_default("integrator.dt_max"));
    EXPECT_EQ(s.skin, staples::key_default("neighbours.skin"));
    EXPECT_EQ(s.every, staples::key_default("output.every"));
    EXPECT_EQ(s.trajectory_every, staples::key_default("output.trajectory_every"));
    EXPECT_EQ(s.checkpoint_every, staples::key_default("output.checkpoint_every"));
    EXPECT_EQ(s.checkpoint_every_time, staples::key_default("output.checkpoint_every_time"));
    const staples::StepperSettings st;
    EXPECT_EQ(st.dt, staples::key_default("integrator.dt"));
    EXPECT_EQ(st.skin, staples::key_default("neighbours.skin"));
    EXPECT_EQ(st.max_displacement, staples::key_default("integrator.max_displacement"));
    EXPECT_EQ(st.tolerance, staples::key_default("integrator.tolerance"));
    EXPECT_EQ(st.dt_min, staples::key_default("integrator.dt_min"));
    EXPECT_EQ(st.dt_max, staples::key_default("integrator.dt_max"));
}

TEST(SceneDefaults, KeyDefaultRefusesWhatIsNotANumber) {
    EXPECT_THROW(staples::key_default("system.drag"), std::logic_error);
    EXPECT_THROW(staples::key_default("system.nonsense"), std::logic_error);
    EXPECT_EQ(staples::key_default("integrator.dt_min"), 1e-9);
}
