// The staples binary: `eval` against a hand computation, `run` on bad input, on a run
// that goes numerically bad, and on a normal run (final.xyz, summary.json), `info`.
#include "helpers.hpp"
#include "io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

namespace staples {
namespace {

using Result = test::CliResult;
using test::count_lines;

Result run(const std::filesystem::path& dir, const std::string& args, const std::string& env = "") {
    return test::run_cli(dir, args, env);
}

// Two staples in L = 20: staple 0 at the origin, barbs down; staple 1 upside down right
// above it, so its spine is parallel to 0's at gap 0.6 and its barbs' ends sit 0.6 above
// 0's barbs' ends, collinear. Three contacts at d = 0.6, each U = 0.4^2/2 = 0.08 and
// F = 0.4 along -y on staple 0; torques cancel by symmetry. Spine to barb-end distances
// are sqrt(1 + 0.36) > 1: no other contact.
std::string two_staples(double c) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "2\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Time=0 Strain=0 A=4 D=1 "
                  "Drag=thin_rod\nSt 0 0 0 0\nSt 0 %.17g 0 3.141592653589793\n",
                  2 * c + 0.6);
    return buf;
}

TEST(Cli, EvalMatchesHandComputation) {
    const auto dir = test::scratch_dir("eval");
    const double c = 8.0 / 7.0;
    test::write_text(dir / "two.xyz", two_staples(c));
    for (const char* drag : {"", "area"}) {
        const Result r = run(dir, std::string("eval two.xyz") + (*drag ? std::string(" --drag ") + drag : ""));
        ASSERT_EQ(r.code, 0) << r.err;
        const auto j = nlohmann::json::parse(r.out);
        // With --drag area the rods stay where they are: r_i move by -+(c_thin - c_area)
        // along y, so the separation is 2 c_area + 0.6.
        const double cc = *drag ? 4.0 / 3.0 : c;
        SCOPED_TRACE(*drag ? "area" : "thin_rod");
        EXPECT_EQ(j["N"], 2);
        EXPECT_EQ(j["contacts"], 3);
        EXPECT_EQ(j["crossings"], 0);
        EXPECT_NEAR(j["energy"].get<double>(), 3 * 0.5 * 0.4 * 0.4, 1e-12);
        EXPECT_NEAR(j["max_overlap"].get<double>(), 0.4, 1e-12);
        EXPECT_NEAR(j["z"].get<double>(), 3.0, 1e-15);
        EXPECT_NEAR(j["phi"].get<double>(), 2 * 3 * (4 + test::pi / 4) / 400, 1e-12);
        EXPECT_NEAR(j["force"][0][0].get<double>(), 0.0, 1e-12);
        EXPECT_NEAR(j["force"][0][1].get<double>(), -1.2, 1e-12);
        EXPECT_NEAR(j["force"][1][0].get<double>(), 0.0, 1e-12);
        EXPECT_NEAR(j["force"][1][1].get<double>(), 1.2, 1e-12);
        EXPECT_NEAR(j["torque"][0].get<double>(), 0.0, 1e-12);
        EXPECT_NEAR(j["torque"][1].get<double>(), 0.0, 1e-12);
        // P_yy = -(1/L^2) sum (r_j - r_i)_y F_y = 3 * 0.4 (2c + 0.6) / 400.
        const double pyy = 1.2 * (2 * cc + 0.6) / 400.0;
        EXPECT_NEAR(j["stress"][1][1].get<double>(), pyy, 1e-12);
        EXPECT_NEAR(j["stress"][0][0].get<double>(), 0.0, 1e-12);
        EXPECT_NEAR(j["stress"][0][1].get<double>(), 0.0, 1e-12);
        EXPECT_NEAR(j["stress"][1][0].get<double>(), 0.0, 1e-12);
        EXPECT_NEAR(j["pressure"].get<double>(), 0.5 * pyy, 1e-12);
    }
}

TEST(Cli, EvalBadFile) {
    const auto dir = test::scratch_dir("evalbad");
    test::write_text(dir / "bad.xyz",
                     "2\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n");
    const Result r = run(dir, "eval bad.xyz");
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("bad.xyz:4"), std::string::npos) << r.err;
    // A box below 8.2111 is refused.
    test::write_text(dir / "small.xyz",
                     "1\nLattice=\"8 0 0 0 8 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1\nSt 0 0 0 0\n");
    const Result s = run(dir, "eval small.xyz");
    EXPECT_NE(s.code, 0);
    EXPECT_EQ(count_lines(s.err), 1) << s.err;
}

TEST(Cli, RunWithBadInputExitsWithOneLine) {
    const auto dir = test::scratch_dir("runbad");
    test::write_text(
        dir / "scene.toml",
        "[system]\nN = 4\nphi0 = 0.1\n[integrator]\ndt = -1\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n");
    Result r = run(dir, "run scene.toml --quiet");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("scene.toml:5: integrator.dt"), std::string::npos) << r.err;
    r = run(dir, "run scene.toml --quiet --set system.N=0");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--set"), std::string::npos) << r.err;
    r = run(dir, "run missing.toml --quiet");
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("missing.toml"), std::string::npos) << r.err;
}

TEST(Cli, RunThatGoesBadStopsAndKeepsTheLastGoodState) {
    const auto dir = test::scratch_dir("runblowup");
    std::mt19937_64 rng(91);
    const State dense = test::random_state(StapleShape::make(4.0, DragModel::thin_rod), 20, 12.0, 12.0, rng);
    write_state(dir / "dense.xyz", dense);
    test::write_text(dir / "scene.toml",
                     "[system]\nstate = \"dense.xyz\"\n[integrator]\ndt = 5\n[[stage]]\nprotocol = \"relax\"\n"
                     "duration = 100\n[output]\ndir = \"out\"\n");
    const Result r = run(dir, "run scene.toml");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    for (const char* name : {"final.xyz", "last_good.xyz"}) {
        ASSERT_TRUE(std::filesystem::exists(dir / "out" / name)) << name;
        const State s = read_state(dir / "out" / name);  // refuses NaN and inf
        ASSERT_EQ(s.size(), 20);
        for (int i = 0; i < 20; ++i) {
            EXPECT_TRUE(s.position[i].allFinite());
            EXPECT_TRUE(std::isfinite(s.theta[i]));
        }
    }
    const auto j = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
    EXPECT_EQ(j["status"].get<std::string>().rfind("failed", 0), 0u) << j["status"];
}

TEST(Cli, NormalRunWritesFinalStateAndSummary) {
    const auto dir = test::scratch_dir("runok");
    test::write_text(dir / "scene.toml",
                     "[system]\nN = 4\nphi0 = 0.1\nseed = 5\n[[stage]]\nprotocol = \"relax\"\nduration = 1\n"
                     "[output]\ndir = \"out\"\nevery = 0.5\n");
    const Result r = run(dir, "run scene.toml --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const State s = read_state(dir / "out" / "final.xyz");
    EXPECT_EQ(s.size(), 4);
    EXPECT_NEAR(s.time, 1.0, 1e-12);
    EXPECT_NEAR(s.packing_fraction(), 0.1, 1e-12);
    const auto j = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["steps"], 50);
    EXPECT_EQ(j["N"], 4);
    EXPECT_EQ(j["integrator"], "heun");
    EXPECT_NEAR(j["final"]["time"].get<double>(), 1.0, 1e-12);
    // measurements.csv: a header and rows at t = 0, 0.5, 1.
    const std::string csv = test::slurp(dir / "out" / "measurements.csv");
    EXPECT_EQ(count_lines(csv), 4) << csv;
}

// The version in summary.json (and checkpoints) is git describe of the source tree as
// the build found it, not as CMake's configure step did: a commit made after configuring
// shows in the next build.
TEST(Cli, VersionIsTheSourceTreesCommit) {
    const auto dir = test::scratch_dir("version");
    const std::string cmd =
        "git -C '" STAPLES_SOURCE_DIR "' rev-parse --short=7 HEAD > '" + (dir / "head.txt").string() + "' 2>/dev/null";
    if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "not a git checkout";
    std::string head = test::slurp(dir / "head.txt");
    while (!head.empty() && (head.back() == '\n' || head.back() == '\r')) head.pop_back();
    ASSERT_GE(head.size(), 7u);
    test::write_text(dir / "scene.toml",
                     "[system]\nN = 2\nphi0 = 0.05\nseed = 5\n[[stage]]\nprotocol = \"relax\"\nduration = 0.1\n"
                     "[output]\ndir = \"out\"\n");
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0);
    const auto j = nlohmann::json::parse(test::slurp(dir / "out" / "summary.json"));
    const std::string version = j["version"];
    EXPECT_NE(version.find(head.substr(0, 7)), std::string::npos) << version << " is not commit " << head;
    EXPECT_NE(test::slurp(dir / "out" / "checkpoint").find(version), std::string::npos);
}

// `staples render --color omega` draws theta-dot_i = tau_i / I - gamma-dot f(theta_i) as
// the in-run renderer does: the run writes it in the trajectory (trajectory_omega), and a
// sheared trajectory without it is refused rather than drawn without the shear term.
TEST(Cli, RenderedOmegaEqualsTheInRunFrames) {
    const auto dir = test::scratch_dir("omega");
    if (run(dir, "--version").out.find("renderer: yes") == std::string::npos)
        GTEST_SKIP() << "built without the renderer";
    const std::string scene =
        "[system]\nN = 40\nphi0 = 0.3\nseed = 3\n[[stage]]\nprotocol = \"shear\"\nrate = 0.2\nduration = 1\n"
        "[output]\ndir = \"out\"\ntrajectory_every = 0.5\ntrajectory_omega = true\n"
        "[render]\nevery = 0.5\nwidth = 64\nheight = 64\ncolor = \"omega\"\noverlay = false\n"
        "png = \"frames/f_%03d.png\"\ngl = \"osmesa\"\n";
    test::write_text(dir / "scene.toml", scene);
    ASSERT_EQ(run(dir, "run scene.toml --quiet").code, 0) << test::slurp(dir / "stderr.txt");
    const Result r = run(dir,
                         "render out/trajectory.xyz --out rendered --png f_%03d.png --size 64x64 --color omega "
                         "--no-overlay --gl osmesa");
    ASSERT_EQ(r.code, 0) << r.err;
    int frames = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir / "out" / "frames")) {
        const auto twin = dir / "rendered" / entry.path().filename();
        ASSERT_TRUE(std::filesystem::exists(twin)) << twin;
        EXPECT_EQ(test::slurp(entry.path()), test::slurp(twin)) << entry.path().filename();
        ++frames;
    }
    EXPECT_EQ(frames, 3);
    // The same run without the column: omega is refused, other colours are not.
    test::write_text(dir / "plain.toml",
                     "[system]\nN = 40\nphi0 = 0.3\nseed = 3\n[[stage]]\nprotocol = \"shear\"\n"
                     "rate = 0.2\nduration = 1\n[output]\ndir = \"plain\"\ntrajectory_every = 0.5\n");
    ASSERT_EQ(run(dir, "run plain.toml --quiet").code, 0);
    const Result refused = run(dir, "render plain/trajectory.xyz --out p --size 64x64 --color omega --gl osmesa");
    EXPECT_NE(refused.code, 0);
    EXPECT_NE(refused.err.find("trajectory_omega"), std::string::npos) << refused.err;
    EXPECT_EQ(run(dir, "render plain/trajectory.xyz --out q --size 64x64 --color orientation --gl osmesa").code, 0);
}

TEST(Cli, InfoPrintsTheTable) {
    const auto dir = test::scratch_dir("info");
    Result r = run(dir, "info");
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["area"].get<double>(), 14.3562, 0.5e-4);
    EXPECT_NEAR(j["I"].get<double>(), 8.17007, 0.5e-5);
    EXPECT_NEAR(j["C"].get<double>(), 0.573689, 0.5e-6);
    EXPECT_NEAR(j["isolated_rotation_ratio"].get<double>(), 0.409537, 0.5e-6);
    EXPECT_NEAR(j["strain_per_half_turn"].get<double>(), 7.671, 0.5e-3);
    EXPECT_NEAR(j["min_box"].get<double>(), 8.21110, 0.5e-5);
    r = run(dir, "info --drag area");
    ASSERT_EQ(r.code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j["I"].get<double>(), 8.88937, 0.5e-5);
    EXPECT_NEAR(j["C"].get<double>(), 0.505948, 0.5e-6);
    EXPECT_NEAR(j["isolated_rotation_ratio"].get<double>(), 0.431282, 0.5e-6);
    r = run(dir, "info --drag sticky");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
}

// Bidisperse spherocylinders of one aspect ratio: per species the axis alpha d and the
// area d^2 (alpha + pi/4); the mean area; a plain rod stays monodisperse.
TEST(Cli, InfoOfBidisperseRods) {
    const auto dir = test::scratch_dir("info_rods");
    Result r = run(dir, "info --shape rod --A 2 --diameters 1,1.4 --fractions 0.5,0.5");
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    const double pi = 3.14159265358979323846;
    EXPECT_NEAR(j["axis_per_species"][1].get<double>(), 2.8, 1e-14);
    EXPECT_NEAR(j["area_per_species"][0].get<double>(), 2 + pi / 4, 1e-14);
    EXPECT_NEAR(j["area_per_species"][1].get<double>(), 1.96 * (2 + pi / 4), 1e-13);
    EXPECT_NEAR(j["area"].get<double>(), 0.5 * 2.96 * (2 + pi / 4), 1e-13);
    EXPECT_NEAR(j["min_box"].get<double>(), 2.8 + 1.4, 1e-14);
    EXPECT_NEAR(j["aspect_ratio"].get<double>(), 2.0, 0.0);
    r = run(dir, "info --shape rod --A 2");
    ASSERT_EQ(r.code, 0) << r.err;
    j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j.contains("diameters"));
    EXPECT_NEAR(j["area"].get<double>(), 2 + pi / 4, 1e-14);
    r = run(dir, "info --shape rod --A 2 --diameters 1,1.4 --fractions 0.5,0.4");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--diameters"), std::string::npos) << r.err;
}

// Every sweep the project ships expands into its runs (base scene and overrides valid).
TEST(Cli, ShippedSweepsExpand) {
    const std::filesystem::path root = std::filesystem::path(STAPLES_TEST_DATA).parent_path().parent_path();
    const auto dir = test::scratch_dir("cli_sweeps");
    int count = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root / "assets/scenes")) {
        if (entry.path().extension() != ".toml" || test::slurp(entry.path()).find("\n[grid]") == std::string::npos)
            continue;
        const Result r = run(dir, "sweep '" + entry.path().string() + "' --dry-run");
        EXPECT_EQ(r.code, 0) << entry.path() << ": " << r.err;
        EXPECT_NE(r.err.find("staples sweep: "), std::string::npos) << entry.path() << ": " << r.err;
        EXPECT_EQ(r.err.find("staples sweep: 0 runs"), std::string::npos) << entry.path();
        ++count;
    }
    EXPECT_GE(count, 2);
}

}  // namespace
}  // namespace staples
