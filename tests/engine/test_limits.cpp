// Bounded work and inputs checked at the door (issue 25): the estimate of a run's memory
// and outputs against a machine's (injected through STAPLES_MEMORY_AVAILABLE and
// STAPLES_DISK_AVAILABLE, so the tests do not depend on this machine), the stop flag
// polled inside placement, phi0 beyond what random placement reaches, state-file
// coordinates far outside the box, and `--set` naming itself for a table it made.
#include "budget.hpp"
#include "error.hpp"
#include "helpers.hpp"
#include "placement.hpp"
#include "run.hpp"
#include "scene.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <cstdlib>
#include <regex>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace staples {
namespace {

using Result = test::CliResult;
using test::count_lines;

Result run(const std::filesystem::path& dir, const std::string& args, const std::string& env = "") {
    return test::run_cli(dir, args, env);
}

const char* const scene_text = R"([system]
N = 64
phi0 = 0.2
seed = 3

[[stage]]
protocol = "compress"
rate = 0.01
until_phi = 0.3

[output]
dir = "out"
every = 1.0
trajectory_every = 1.0
checkpoint_every = 0
)";

TEST(Budget, EstimateGrowsWithNAndFrames) {
    const Scene scene = parse_scene(scene_text, "scene.toml", ".");
    const StapleShape shape = make_shape(scene.shape_spec());
    auto estimate = [&](int N) {
        const double L = shape.box_side(N, 0.2);
        return estimate_run(scene, shape, N, L, scene_legs(scene, shape, N, L));
    };
    const RunEstimate small = estimate(1000), large = estimate(10000000);
    EXPECT_GT(large.memory_bytes(), 1e9);  // 1e7 staples: gigabytes
    EXPECT_GT(large.memory_bytes(), 100 * small.memory_bytes());
    // The compression lasts ln(1.5)/0.02 = 20.3 time units: 22 frames of 1e7 lines.
    double trajectory = 0;
    for (const auto& o : large.outputs)
        if (o.what.rfind("trajectory.xyz", 0) == 0) trajectory = o.bytes;
    EXPECT_GT(trajectory, 22 * 1e7 * 50);
    EXPECT_LT(trajectory, 22 * 1e7 * 200);
}

TEST(Budget, RefusesWhatDoesNotFitWithTheEstimate) {
    const Scene scene = parse_scene(scene_text, "scene.toml", ".", {"system.N=10000000"});
    const StapleShape shape = make_shape(scene.shape_spec());
    const double L = shape.box_side(scene.N, 0.2);
    const RunEstimate e = estimate_run(scene, shape, scene.N, L, scene_legs(scene, shape, scene.N, L));
    Resources machine{1e9, "test", 1e15, "test"};
    try {
        check_budget(scene, e, machine);
        FAIL() << "1e7 staples should not fit 1 GB";
    } catch (const InputError& ex) {
        const std::string msg = ex.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        EXPECT_EQ(msg.rfind("--set: system.N: the run needs about ", 0), 0u) << msg;
        EXPECT_NE(msg.find("GB of memory"), std::string::npos) << msg;
        EXPECT_NE(msg.find("neighbour list"), std::string::npos) << msg;
        EXPECT_NE(msg.find("1.0 GB is available"), std::string::npos) << msg;
        EXPECT_NE(msg.find("--force"), std::string::npos) << msg;
    }
    // Enough memory, too little disk: the trajectory is named.
    machine = Resources{1e15, "test", 1e6, "/somewhere"};
    try {
        check_budget(scene, e, machine);
        FAIL() << "gigabytes of trajectory should not fit 1 MB";
    } catch (const InputError& ex) {
        const std::string msg = ex.what();
        EXPECT_NE(msg.find("scene.toml:14: output.trajectory_every: the run would write about"), std::string::npos)
            << msg;
        EXPECT_NE(msg.find("trajectory.xyz (22 frames"), std::string::npos) << msg;
        EXPECT_NE(msg.find("1.0 MB is free (/somewhere)"), std::string::npos) << msg;
    }
    // Within both (the trajectory is about 22 GB), and past the 100 GiB cap on outputs.
    machine = Resources{1e15, "test", 1e15, "/somewhere"};
    EXPECT_NO_THROW(check_budget(scene, e, machine));
    const Scene often =
        parse_scene(scene_text, "scene.toml", ".", {"system.N=10000000", "output.trajectory_every=0.01"});
    const RunEstimate big = estimate_run(often, shape, often.N, L, scene_legs(often, shape, often.N, L));
    try {
        check_budget(often, big, machine);
        FAIL() << "2 TB of trajectory should be past the cap";
    } catch (const InputError& ex) {
        EXPECT_NE(std::string(ex.what()).find("runs are limited to 107 GB of outputs"), std::string::npos) << ex.what();
    }
}

TEST(Budget, CliRefusesALargeNBeforeWritingAnything) {
    const auto dir = test::scratch_dir("budget_cli");
    test::write_text(dir / "scene.toml", scene_text);
    const Result r = run(dir, "run scene.toml --set system.N=10000000 --quiet", "STAPLES_MEMORY_AVAILABLE=2e9");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("staples: error: --set: system.N: the run needs about ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("2.0 GB is available (STAPLES_MEMORY_AVAILABLE)"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    // Outputs: a trajectory every 1e-3 of 20 time units at N = 64 is 20000 frames, ~100 MB.
    const Result d =
        run(dir, "run scene.toml --set output.trajectory_every=1e-3 --quiet", "STAPLES_DISK_AVAILABLE=1e6");
    EXPECT_EQ(d.code, 1) << d.err;
    EXPECT_NE(d.err.find("--set: output.trajectory_every: the run would write about"), std::string::npos) << d.err;
    EXPECT_NE(d.err.find("is free (STAPLES_DISK_AVAILABLE)"), std::string::npos) << d.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    // A small run fits, and --force goes on whatever the estimate.
    const Result ok = run(dir, "run scene.toml --quiet --out small --force", "STAPLES_DISK_AVAILABLE=10");
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "small" / "final.xyz"));
    const Result bad = run(dir, "run scene.toml --quiet --out bad", "STAPLES_DISK_AVAILABLE=lots");
    EXPECT_EQ(bad.code, 1) << bad.err;
    EXPECT_NE(bad.err.find("STAPLES_DISK_AVAILABLE: expected a number of bytes"), std::string::npos) << bad.err;
}

TEST(Placement, PollsTheStopFlag) {
    const StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);
    // A stop already requested when placement begins is the run loop's (the start and one
    // step, then the stop): placement finishes.
    std::atomic<bool> stop{true};
    EXPECT_EQ(random_sequential_addition(shape, 100, 0.2, 1, &stop).size(), 100);
    set_stop_flag(&stop);
    EXPECT_EQ(random_sequential_addition(shape, 100, 0.2, 1).size(), 100);
    set_stop_flag(nullptr);
    // One that arrives during a long placement stops it, through the argument and through
    // the run's flag (set_stop_flag). 2e5 staples take seconds to place; the flag is set
    // 50 ms in.
    for (const bool through_run : {false, true}) {
        std::atomic<bool> late{false};
        if (through_run) set_stop_flag(&late);
        std::thread setter([&late] {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            late = true;
        });
        EXPECT_THROW(random_sequential_addition(shape, 200000, 0.2, 1, through_run ? nullptr : &late), Interrupted);
        setter.join();
        set_stop_flag(nullptr);
    }
}

TEST(Placement, SigtermDuringALargePlacementStopsAtOnce) {
    // 3e6 staples take far more than the bound to place; SIGTERM 1.5 s in stops it within
    // a fraction of a second (the bound is generous for a loaded machine).
    const auto dir = test::scratch_dir("placement_sigterm");
    test::write_text(dir / "scene.toml", scene_text);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        if (chdir(dir.c_str()) != 0) _exit(99);
        const int fd = ::open("stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        execl(STAPLES_BIN, STAPLES_BIN, "run", "scene.toml", "--set", "system.N=3000000", "--set",
              "output.trajectory_every=0", "--force", "--quiet", static_cast<char*>(nullptr));
        _exit(98);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    const auto sent = std::chrono::steady_clock::now();
    kill(pid, SIGTERM);
    int status = 0;
    for (;;) {
        const pid_t w = waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (std::chrono::steady_clock::now() - sent > std::chrono::seconds(20)) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            FAIL() << "still running 20 s after SIGTERM";
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    EXPECT_LT(waited, 5.0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 130);
    const std::string err = test::slurp(dir / "stderr.txt");
    EXPECT_NE(err.find("interrupted during placement"), std::string::npos) << err;
    EXPECT_NE(err.find("nothing was written"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(Door, Phi0BeyondRandomPlacementIsAnInputError) {
    const auto dir = test::scratch_dir("door_phi0");
    test::write_text(dir / "scene.toml", scene_text);
    std::string text = scene_text;
    text.replace(text.find("phi0 = 0.2"), 10, "phi0 = 0.9");
    test::write_text(dir / "dense.toml", text);
    const Result r = run(dir, "run dense.toml --quiet");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("dense.toml:3: system.phi0: 0.9 is beyond what random sequential addition reaches"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("at most 0.6"), std::string::npos) << r.err;
    // Below the door but past what RSA reaches for a staple of A = 4: still an input error
    // naming system.phi0 and the phi it reached.
    const Result m = run(dir, "run scene.toml --set system.phi0=0.58 --set stage.0.until_phi=0.59 --quiet");
    EXPECT_EQ(m.code, 1) << m.err;
    EXPECT_EQ(count_lines(m.err), 1) << m.err;
    EXPECT_EQ(m.err.rfind("staples: error: --set: system.phi0: random sequential addition gave up", 0), 0u) << m.err;
    EXPECT_TRUE(std::regex_search(m.err, std::regex(R"(placed \d+ of 64 staples, phi = 0\.\d+)"))) << m.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(Door, StateCoordinatesFarOutsideTheBoxAreAnInputError) {
    const auto dir = test::scratch_dir("door_state");
    const std::string head =
        "2\nLattice=\"20 0 0 0 20 0 0 0 1\" Properties=species:S:1:pos:R:3:theta:R:1 Time=0 Strain=0 "
        "A=4 D=1 Drag=thin_rod\n";
    test::write_text(dir / "far.xyz", head + "X 0 0 0 0\nX 1e6 3 0 0\n");
    test::write_text(dir / "fary.xyz", head + "X 0 0 0 0\nX 3 -45 0 0\n");
    test::write_text(dir / "near.xyz", head + "X 0 0 0 0\nX 25 -28 0 0\n");  // within a box side: wrapped
    const Result r = run(dir, "eval far.xyz");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err,
              "staples: error: far.xyz:4: pos.x: column 2: 1e6 lies more than one box side (L = 20) outside the box\n");
    const Result y = run(dir, "eval fary.xyz");
    EXPECT_EQ(y.code, 1) << y.err;
    EXPECT_NE(y.err.find("fary.xyz:4: pos.y: column 3: -45 lies more than one box side"), std::string::npos) << y.err;
    EXPECT_EQ(run(dir, "eval near.xyz").code, 0);
}

TEST(Door, SetOfAnUnknownTableNamesSet) {
    const auto dir = test::scratch_dir("door_set");
    test::write_text(dir / "scene.toml", scene_text);
    const Result r = run(dir, "run scene.toml --set foo.bar=1 --quiet");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("staples: error: --set: foo: unknown key", 0), 0u) << r.err;
    // A table the file has is still the file's.
    std::string text = scene_text;
    text += "\n[foo]\nx = 1\n";
    test::write_text(dir / "foo.toml", text);
    const Result f = run(dir, "run foo.toml --set foo.bar=1 --quiet");
    EXPECT_EQ(f.err.rfind("staples: error: foo.toml:", 0), 0u) << f.err;
}

}  // namespace
}  // namespace staples
