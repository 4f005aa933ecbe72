// `staples sweep`'s threads per run (issue 28): each run at once gets its share of the
// CPUs the process may use unless the sweep file's `threads` or `--threads` says.
#include "team.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

namespace fs = std::filesystem;

namespace {

// `staples sweep FILE EXTRA --dry-run`: the exit status and stderr.
int dry_run(const fs::path& file, const std::string& extra, std::string& err, const std::string& prefix = "") {
    const fs::path log = file.parent_path() / "sweep.log";
    const std::string cmd = prefix + std::string(STAPLES_BIN) + " sweep " + file.string() + " " + extra +
                            " --dry-run > /dev/null 2> " + log.string();
    const int rc = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream s;
    s << in.rdbuf();
    err = s.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

fs::path make_sweep(const std::string& name, const std::string& extra_keys) {
    const fs::path dir = fs::path(STAPLES_TEST_TMP) / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "base.toml") << "[system]\nN = 16\nphi0 = 0.3\n[[stage]]\nprotocol = \"shear\"\nrate = 0.01\n"
                                     << "duration = 0.1\n";
    std::ofstream(dir / "sweep.toml") << "scene = \"base.toml\"\nout = \"runs\"\n"
                                      << extra_keys << "[grid]\n\"system.seed\" = [1, 2, 3, 4]\n";
    return dir / "sweep.toml";
}

std::string each(int threads) {
    return ", " + std::to_string(threads) + (threads == 1 ? " thread each" : " threads each");
}

TEST(SweepThreads, EachRunAtOnceGetsItsShareOfTheCpus) {
    const int cpus = staples::available_cpus();
    std::string err;
    const fs::path file = make_sweep("sweep_threads_share", "jobs = 2\n");
    ASSERT_EQ(dry_run(file, "", err), 0) << err;
    EXPECT_NE(err.find("2 at once" + each(std::max(1, cpus / 2))), std::string::npos) << err;
    ASSERT_EQ(dry_run(file, "--jobs 1", err), 0) << err;
    EXPECT_NE(err.find("1 at once" + each(cpus)), std::string::npos) << err;
    // Fewer runs than jobs: the runs that do run share the CPUs.
    ASSERT_EQ(dry_run(file, "--jobs 8 --max-runs 1", err), 0) << err;
    EXPECT_NE(err.find("8 at once" + each(cpus)), std::string::npos) << err;
}

// The CPUs are those of the affinity mask, not the machine's: under `taskset -c 0` one.
TEST(SweepThreads, TheAffinityMaskBoundsTheShare) {
    if (std::system("taskset -c 0 true > /dev/null 2>&1") != 0) GTEST_SKIP() << "no taskset";
    std::string err;
    const fs::path file = make_sweep("sweep_threads_affinity", "jobs = 1\n");
    ASSERT_EQ(dry_run(file, "", err, "taskset -c 0 "), 0) << err;
    EXPECT_NE(err.find("1 at once" + each(1)), std::string::npos) << err;
    // Jobs not given: as many as the CPUs.
    const fs::path no_jobs = make_sweep("sweep_threads_affinity_jobs", "");
    ASSERT_EQ(dry_run(no_jobs, "", err, "taskset -c 0 "), 0) << err;
    EXPECT_NE(err.find("1 at once" + each(1)), std::string::npos) << err;
}

TEST(SweepThreads, TheFileOrTheFlagSetsThem) {
    std::string err;
    const fs::path file = make_sweep("sweep_threads_file", "jobs = 2\nthreads = 3\n");
    ASSERT_EQ(dry_run(file, "", err), 0) << err;
    EXPECT_NE(err.find(each(3)), std::string::npos) << err;
    ASSERT_EQ(dry_run(file, "--threads 5", err), 0) << err;
    EXPECT_NE(err.find(each(5)), std::string::npos) << err;
    EXPECT_EQ(dry_run(file, "--threads 0", err), 1);
    EXPECT_NE(err.find("--threads"), std::string::npos) << err;
}

}  // namespace
