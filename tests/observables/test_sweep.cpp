// `staples sweep`: a grid of runs, resumable; a sweep interrupted and restarted runs
// only what is left.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string run_status(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    if (!in) return "";
    const auto j = nlohmann::json::parse(in, nullptr, false);
    return j.is_object() ? j.value("status", "") : "";
}

// Runs `staples sweep` with extra arguments; returns the exit status and stderr.
int sweep(const fs::path& file, const std::string& extra, std::string* err = nullptr) {
    const fs::path log = file.parent_path() / "sweep.log";
    const std::string cmd = std::string(STAPLES_BIN) + " sweep " + file.string() + " " + extra + " 2> " + log.string();
    const int rc = std::system(cmd.c_str());
    if (err) *err = slurp(log);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path make_sweep(const std::string& name, int steps) {
    const fs::path dir = fs::path(STAPLES_TEST_TMP) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.toml") << "title = \"tiny\"\n[system]\nN = 16\nphi0 = 0.3\nseed = 1\n"
                                     << "[[stage]]\nprotocol = \"shear\"\nrate = 0.01\nduration = " << steps * 0.02
                                     << "\n"
                                     << "[output]\nevery = 1.0\n"
                                     << "[observables]\nevery = 0.2\nselect = [\"order\", \"stress\", \"omega\"]\n";
    std::ofstream(dir / "sweep.toml") << "scene = \"base.toml\"\nout = \"runs\"\njobs = 2\n"
                                      << "set = [\"observables.block=2\"]\n"
                                      << "[alias]\nseed = \"system.seed\"\n"
                                      << "[grid]\nseed = [1, 2, 3]\n\"stage.0.rate\" = [0.01, 0.02]\n";
    return dir;
}

}  // namespace

TEST(Sweep, RestartRunsOnlyTheRemainingRuns) {
    const fs::path dir = make_sweep("sweep_resume", 200);
    std::string err;
    ASSERT_EQ(sweep(dir / "sweep.toml", "--max-runs 2", &err), 0) << err;
    std::vector<fs::path> runs;
    for (const auto& e : fs::directory_iterator(dir / "runs"))
        if (e.is_directory()) runs.push_back(e.path());
    std::sort(runs.begin(), runs.end());
    ASSERT_EQ(runs.size(), 2u);
    EXPECT_EQ(runs[0].filename(), "0000_seed-1_stage.0.rate-0.01");
    EXPECT_EQ(runs[1].filename(), "0001_seed-1_stage.0.rate-0.02");
    const std::string first = slurp(runs[0] / "summary.json"), second = slurp(runs[1] / "summary.json");
    EXPECT_EQ(run_status(runs[0]), "ok");

    // A run left "interrupted" is redone, as are those never started.
    ASSERT_EQ(sweep(dir / "sweep.toml", "--max-runs 1", &err), 0) << err;
    const fs::path third = dir / "runs" / "0002_seed-2_stage.0.rate-0.01";
    ASSERT_EQ(run_status(third), "ok");
    {
        auto j = nlohmann::json::parse(slurp(third / "summary.json"));
        j["status"] = "interrupted";
        std::ofstream(third / "summary.json") << j.dump(2);
    }
    ASSERT_EQ(sweep(dir / "sweep.toml", "", &err), 0) << err;
    EXPECT_NE(err.find("6 runs, 2 already done, 4 to run now"), std::string::npos) << err;
    EXPECT_EQ(slurp(runs[0] / "summary.json"), first);  // untouched
    EXPECT_EQ(slurp(runs[1] / "summary.json"), second);
    EXPECT_EQ(run_status(third), "ok");

    // Everything done: nothing runs.
    ASSERT_EQ(sweep(dir / "sweep.toml", "", &err), 0) << err;
    EXPECT_NE(err.find("6 runs, 6 already done, 0 to run now"), std::string::npos) << err;

    // The combined table: one row per run, the grid values, the final state, observables.
    const std::string csv = slurp(dir / "runs" / "sweep.csv");
    std::stringstream ss(csv);
    std::string header, line;
    std::getline(ss, header);
    EXPECT_EQ(header.rfind("run,seed,stage.0.rate,status,final_phi,", 0), 0u) << header;
    EXPECT_NE(header.find("obs_S2"), std::string::npos);
    EXPECT_NE(header.find("obs_p_err"), std::string::npos);
    int rows = 0;
    while (std::getline(ss, line))
        if (!line.empty()) {
            ++rows;
            EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
        }
    EXPECT_EQ(rows, 6);
    // The runs' seeds differ as asked.
    const std::string s5 = slurp(dir / "runs" / "0005_seed-3_stage.0.rate-0.02" / "scene.toml");
    EXPECT_NE(s5.find("seed = 3"), std::string::npos);
    EXPECT_NE(s5.find("rate = 0.02"), std::string::npos);
}

// A real interruption: SIGINT while the first runs are going; the restart redoes only
// the runs that did not finish.
TEST(Sweep, SignalThenRestart) {
    const fs::path dir = make_sweep("sweep_signal", 6000);
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string file = (dir / "sweep.toml").string();
        const std::string log = (dir / "first.log").string();
        freopen(log.c_str(), "w", stderr);
        execl(STAPLES_BIN, STAPLES_BIN, "sweep", file.c_str(), "--jobs", "1", static_cast<char*>(nullptr));
        _exit(127);
    }
    // Wait until the first run has finished, then interrupt the second.
    const fs::path first = dir / "runs" / "0000_seed-1_stage.0.rate-0.01";
    for (int i = 0; i < 600 && run_status(first) != "ok"; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_EQ(run_status(first), "ok");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    kill(pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 130) << slurp(dir / "first.log");
    int ok = 0;
    for (const auto& e : fs::directory_iterator(dir / "runs"))
        if (e.is_directory() && run_status(e.path()) == "ok") ++ok;
    ASSERT_GE(ok, 1);
    ASSERT_LT(ok, 6);
    const std::string before = slurp(first / "summary.json");
    std::string err;
    ASSERT_EQ(sweep(dir / "sweep.toml", "", &err), 0) << err;
    EXPECT_NE(err.find("6 runs, " + std::to_string(ok) + " already done, " + std::to_string(6 - ok) + " to run now"),
              std::string::npos)
        << err;
    EXPECT_EQ(slurp(first / "summary.json"), before);
}

// Issue 25: identity, not names, decides "done". A tiny two-point sweep (seeds 1 and 2)
// over base.toml with `system.N = n`.
namespace {

fs::path make_small_sweep(const std::string& name, int n, const std::string& alias = "\"system.seed\"") {
    const fs::path dir = fs::path(STAPLES_TEST_TMP) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.toml") << "[system]\nN = " << n << "\nphi0 = 0.2\nseed = 1\n"
                                     << "[[stage]]\nprotocol = \"relax\"\nduration = 0.4\n[output]\nevery = 0.2\n";
    std::ofstream(dir / "sweep.toml") << "scene = \"base.toml\"\nout = \"runs\"\njobs = 2\n"
                                      << "[alias]\nseed = " << alias << "\n[grid]\nseed = [1, 2]\n";
    return dir;
}

void set_n(const fs::path& dir, int n) {
    std::ofstream(dir / "base.toml") << "[system]\nN = " << n << "\nphi0 = 0.2\nseed = 1\n"
                                     << "[[stage]]\nprotocol = \"relax\"\nduration = 0.4\n[output]\nevery = 0.2\n";
}

// Runs `staples sweep` keeping stdout too.
int sweep_out(const fs::path& file, const std::string& extra, std::string* out, std::string* err) {
    const fs::path o = file.parent_path() / "sweep.out", e = file.parent_path() / "sweep.log";
    const std::string cmd =
        std::string(STAPLES_BIN) + " sweep " + file.string() + " " + extra + " > " + o.string() + " 2> " + e.string();
    const int rc = std::system(cmd.c_str());
    *out = slurp(o);
    *err = slurp(e);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

int lines_of(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(Sweep, EditedBaseSceneMakesPointsStaleUntilRerunStale) {
    const fs::path dir = make_small_sweep("sweep_stale", 16);
    const fs::path p0 = dir / "runs" / "0000_seed-1";
    std::string out, err;
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    ASSERT_EQ(run_status(p0), "ok");
    const auto sp = nlohmann::json::parse(slurp(p0 / "statepoint.json"));
    EXPECT_EQ(sp["identity"]["version"], 1);
    EXPECT_EQ(sp["identity"]["seed"], 1);
    EXPECT_FALSE(fs::exists(p0 / ".lock")) << "the lock file stayed behind";
    const std::string summary = slurp(p0 / "summary.json");

    set_n(dir, 8);
    // A plain rerun refuses, naming what changed; nothing runs.
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
    EXPECT_EQ(lines_of(err), 1) << err;
    EXPECT_NE(
        err.find("point 0 (0000_seed-1) is stale: its scene differs from what the sweep runs now (system.N: 16 -> 8)"),
        std::string::npos)
        << err;
    EXPECT_NE(err.find("rerun it with --rerun-stale"), std::string::npos) << err;
    EXPECT_NE(err.find("2 points are stale"), std::string::npos) << err;
    EXPECT_EQ(slurp(p0 / "summary.json"), summary);
    // So do --point and --slurm.
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--point 1", &out, &err), 1) << err;
    EXPECT_NE(err.find("point 1 (0001_seed-2) is stale"), std::string::npos) << err;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--slurm", &out, &err), 1) << err;
    EXPECT_NE(err.find("is stale"), std::string::npos) << err;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--point 0 --dry-run", &out, &err), 0) << err;
    EXPECT_NE(out.find("0000_seed-1 --set system.seed=1  # stale, not run without --rerun-stale: its scene differs"),
              std::string::npos)
        << out;
    // --dry-run and --collect show them; sweep.csv says stale, with no values.
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--dry-run", &out, &err), 0) << err;
    EXPECT_NE(err.find("2 runs, 0 already done, 2 stale, 0 to run now"), std::string::npos) << err;
    EXPECT_NE(out.find("0000_seed-1  # stale, not run without --rerun-stale: its scene differs"), std::string::npos)
        << out;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--collect", &out, &err), 3) << err;
    EXPECT_NE(out.find("0 of 2 points finished"), std::string::npos) << out;
    EXPECT_NE(out.find("stale: 0000_seed-1: its scene differs from what the sweep runs now (system.N: 16 -> 8)"),
              std::string::npos)
        << out;
    const std::string csv = slurp(dir / "runs" / "sweep.csv");
    EXPECT_NE(csv.find("0000_seed-1,1,stale,nan"), std::string::npos) << csv;
    EXPECT_EQ(csv.find(",ok,"), std::string::npos) << csv;

    // --slurm --rerun-stale: an array over the stale points whose tasks rerun them.
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "--slurm --rerun-stale -q", &out, &err), 0) << err;
    const std::string sbatch = slurp(dir / "runs" / "sweep.sbatch");
    EXPECT_NE(sbatch.find("#SBATCH --array=0-1%"), std::string::npos) << sbatch;
    EXPECT_NE(sbatch.find("--point \"$SLURM_ARRAY_TASK_ID\" --rerun-stale &"), std::string::npos) << sbatch;
    // --rerun-stale runs them again, from the start, into clean directories.
    std::ofstream(p0 / "notes.txt") << "mine\n";
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "--rerun-stale", &out, &err), 0) << err;
    EXPECT_NE(err.find("2 runs, 0 already done, 2 stale (run again from the start), 2 to run now"), std::string::npos)
        << err;
    EXPECT_NE(slurp(p0 / "scene.toml").find("N = 8"), std::string::npos);
    EXPECT_EQ(nlohmann::json::parse(slurp(p0 / "summary.json"))["N"], 8);
    EXPECT_TRUE(fs::exists(p0 / "notes.txt")) << "--overwrite removed a file the old run did not write";
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    EXPECT_NE(err.find("2 runs, 2 already done, 0 to run now"), std::string::npos) << err;
    EXPECT_EQ(slurp(dir / "runs" / "sweep.csv").find("stale"), std::string::npos);
}

TEST(Sweep, MissingBaseSceneAndUnknownKeysAreErrorsBeforeAnythingRuns) {
    std::string out, err;
    {
        const fs::path dir = make_small_sweep("sweep_no_base", 16);
        fs::remove(dir / "base.toml");
        EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
        EXPECT_EQ(lines_of(err), 1) << err;
        EXPECT_NE(err.find("sweep.toml:1: scene: cannot read the base scene"), std::string::npos) << err;
        EXPECT_NE(err.find("No such file"), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(dir / "runs"));
    }
    {
        const fs::path dir = make_small_sweep("sweep_bad_alias", 16, "\"system.sed\"");
        EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
        EXPECT_EQ(lines_of(err), 1) << err;
        EXPECT_NE(err.find("sweep.toml:5: alias.seed: system.sed: unknown scene key; did you mean `system.seed`?"),
                  std::string::npos)
            << err;
        EXPECT_FALSE(fs::exists(dir / "runs"));
        // In an alias's array, a grid key and `set` too.
        std::ofstream(dir / "sweep.toml")
            << "scene = \"base.toml\"\nout = \"runs\"\n[alias]\nr = [\"stage.0.duration\",\n"
            << "  \"stage.0.rte\"]\n[grid]\nr = [1, 2]\n";
        EXPECT_EQ(sweep_out(dir / "sweep.toml", "--dry-run", &out, &err), 1) << err;
        EXPECT_NE(err.find("sweep.toml:5: alias.r: stage.0.rte: unknown scene key; did you mean `stage.0.rate`?"),
                  std::string::npos)
            << err;
        std::ofstream(dir / "sweep.toml")
            << "scene = \"base.toml\"\nout = \"runs\"\nset = [\"system.N=8\", \"output.evry=1\"]\n"
            << "[grid]\n\"system.seed\" = [1, 2]\n";
        EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
        EXPECT_NE(err.find("sweep.toml:3: set: output.evry: unknown scene key; did you mean `output.every`?"),
                  std::string::npos)
            << err;
        std::ofstream(dir / "sweep.toml") << "scene = \"base.toml\"\nout = \"runs\"\n[grid]\n\"stage.rate\" = [1, 2]\n";
        EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
        EXPECT_NE(err.find("sweep.toml:4: grid.stage.rate: stage.rate: unknown scene key"), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(dir / "runs"));
    }
}

// Points written by an earlier staples (statepoint.json with scene_hash and overrides,
// no identity) are still done when nothing changed, and stale when something did.
TEST(Sweep, PointsOfTheEarlierStatepointFormatStillCount) {
    const fs::path dir = make_small_sweep("sweep_legacy", 16);
    std::string out, err;
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    for (const char* p : {"0000_seed-1", "0001_seed-2"}) {
        auto sp = nlohmann::json::parse(slurp(dir / "runs" / p / "statepoint.json"));
        sp.erase("identity");
        std::ofstream(dir / "runs" / p / "statepoint.json") << sp.dump(2) << "\n";
    }
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    EXPECT_NE(err.find("2 runs, 2 already done, 0 to run now"), std::string::npos) << err;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--point 0", &out, &err), 0) << err;
    EXPECT_NE(err.find("is finished; nothing to do"), std::string::npos) << err;
    set_n(dir, 12);
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
    EXPECT_NE(err.find("(system.N: 16 -> 12)"), std::string::npos) << err;
}

// An interrupted point whose scene changed is not resumed: refused, or started afresh.
TEST(Sweep, InterruptedStalePointIsNotResumed) {
    const fs::path dir = make_small_sweep("sweep_stale_resume", 16);
    std::ofstream(dir / "base.toml") << "[system]\nN = 16\nphi0 = 0.2\nseed = 1\n"
                                     << "[[stage]]\nprotocol = \"relax\"\nduration = 1e6\n[output]\nevery = 0.2\n";
    const fs::path p0 = dir / "runs" / "0000_seed-1";
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string file = (dir / "sweep.toml").string(), log = (dir / "first.log").string();
        freopen(log.c_str(), "w", stderr);
        execl(STAPLES_BIN, STAPLES_BIN, "sweep", file.c_str(), "--point", "0", static_cast<char*>(nullptr));
        _exit(127);
    }
    for (int i = 0; i < 600 && !fs::exists(p0 / "checkpoint"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_TRUE(fs::exists(p0 / "checkpoint"));
    // While it runs, the point's directory is locked: a second --point is refused.
    std::string out, err;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--point 0", &out, &err), 1) << err;
    EXPECT_NE(err.find("another staples is writing there (pid "), std::string::npos) << err;
    kill(pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFEXITED(st));
    ASSERT_EQ(WEXITSTATUS(st), 130) << slurp(dir / "first.log");
    ASSERT_EQ(run_status(p0), "interrupted");
    std::ofstream(dir / "base.toml") << "[system]\nN = 16\nphi0 = 0.2\nseed = 1\n"
                                     << "[[stage]]\nprotocol = \"relax\"\nduration = 0.4\n[output]\nevery = 0.2\n";
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "--point 0", &out, &err), 1) << err;
    EXPECT_NE(err.find("(stage.0.duration: 1e+06 -> 0.4)"), std::string::npos) << err;
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "--point 0 --rerun-stale", &out, &err), 0) << err;
    EXPECT_NE(err.find("point 0 (0000_seed-1): starting"), std::string::npos) << err;
    const auto s = nlohmann::json::parse(slurp(p0 / "summary.json"));
    EXPECT_EQ(s["status"], "ok");
    EXPECT_EQ(s["resumed"], false);
}

// The bytes of the state file a point reads are part of its identity.
TEST(Sweep, EditedStateFileMakesPointsStale) {
    const fs::path dir = fs::path(STAPLES_TEST_TMP) / "sweep_state";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "gen.toml") << "[system]\nN = 8\nphi0 = 0.2\n[[stage]]\nprotocol = \"relax\"\nduration = 0.2\n";
    for (const char* seed : {"1", "2"}) {
        const std::string cmd = std::string(STAPLES_BIN) + " run " + (dir / "gen.toml").string() +
                                " --set system.seed=" + seed + " --out " +
                                (dir / ("gen" + std::string(seed))).string() + " --quiet";
        ASSERT_EQ(std::system(cmd.c_str()), 0);
    }
    fs::copy_file(dir / "gen1" / "final.xyz", dir / "start.xyz");
    std::ofstream(dir / "base.toml")
        << "[system]\nstate = \"start.xyz\"\n[[stage]]\nprotocol = \"relax\"\nduration = 0.4\n";
    std::ofstream(dir / "sweep.toml") << "scene = \"base.toml\"\nout = \"runs\"\n[grid]\n\"output.every\" = [0.2]\n";
    std::string out, err;
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    EXPECT_NE(err.find("1 runs, 1 already done, 0 to run now"), std::string::npos) << err;
    fs::copy_file(dir / "gen2" / "final.xyz", dir / "start.xyz", fs::copy_options::overwrite_existing);
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 1) << err;
    EXPECT_NE(err.find("is stale: its state file's contents differ from the one the sweep reads now"),
              std::string::npos)
        << err;
    ASSERT_EQ(sweep_out(dir / "sweep.toml", "--rerun-stale", &out, &err), 0) << err;
    EXPECT_EQ(sweep_out(dir / "sweep.toml", "", &out, &err), 0) << err;
    EXPECT_NE(err.find("1 runs, 1 already done, 0 to run now"), std::string::npos) << err;
}
