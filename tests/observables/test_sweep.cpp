// `staples sweep`: a grid of runs, resumable; a sweep interrupted and restarted runs
// only what is left.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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
                                     << "[[stage]]\nprotocol = \"shear\"\nrate = 0.01\nduration = " << steps * 0.02 << "\n"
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
    for (int i = 0; i < 600 && run_status(first) != "ok"; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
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
