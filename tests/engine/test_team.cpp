// The thread team's adaptation (issue 28): the sizing policy as a pure function of
// measured jobs (a fake clock: the tests say how long each job took and how long the
// leader waited), the CPU-limit parsers on fixture text, and the pool's wiring (a
// member that stalls in every job makes the team shrink).
#include "team.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <utility>
#include <string>
#include <thread>
#include <vector>

namespace staples {
namespace {

TeamSizer::Params quick() {
    TeamSizer::Params p;
    p.window_jobs = 4;
    p.window_seconds = 0.0;
    p.settle_jobs = 1;
    p.probe_first = 0.01;
    p.probe_longest = 0.08;
    return p;
}

// Feeds `jobs` jobs of wall time `wall` in which the leader waited `wait`; returns the
// largest size seen.
int feed(TeamSizer& s, int jobs, double wall, double wait) {
    int largest = s.size();
    for (int k = 0; k < jobs; ++k) {
        s.record(wall, wait);
        largest = std::max(largest, s.size());
    }
    return largest;
}

// Jobs in which the leader waits 90 % of the time, until the size is `size`.
void shrink_to(TeamSizer& s, int size) {
    for (int k = 0; k < 10000 && s.size() > size; ++k) s.record(1e-3, 0.9e-3);
    ASSERT_EQ(s.size(), size);
}

TEST(TeamSizer, StartsAtItsMaximumAndSpins) {
    const TeamSizer s(4, quick());
    EXPECT_EQ(s.size(), 4);
    EXPECT_EQ(s.max_size(), 4);
    EXPECT_TRUE(s.spin());
}

TEST(TeamSizer, ShrinkAndGrowThresholds) {
    const TeamSizer s(16, quick());
    EXPECT_DOUBLE_EQ(s.shrink_threshold(2), 0.25);  // (T - 1) / T^2
    EXPECT_DOUBLE_EQ(s.shrink_threshold(3), 2.0 / 9.0);
    EXPECT_DOUBLE_EQ(s.shrink_threshold(16), 0.1);  // the floor
    EXPECT_DOUBLE_EQ(s.grow_threshold(2), 0.125);
    EXPECT_GT(s.shrink_threshold(1), 1.0);  // a team of one never shrinks
}

TEST(TeamSizer, PersistentWaitsMuchLargerThanWorkShrinkToOne) {
    TeamSizer s(4, quick());
    // The leader waits 80 % of every job: members are off their cores.
    feed(s, 200, 1e-3, 0.8e-3);
    EXPECT_LE(s.size(), 2);  // one, or a probe at two that fails at its window's end
    // Probes to two keep failing: the size is back at one after each, and they get rarer.
    feed(s, 2000, 1e-3, 0.8e-3);
    EXPECT_LE(s.size(), 2);
    EXPECT_DOUBLE_EQ(s.probe_interval(), quick().probe_longest);
}

TEST(TeamSizer, ShrinksOneMemberAfterTwoWindowsAndStopsSpinning) {
    TeamSizer s(4, quick());
    feed(s, 1, 1e-3, 0.0);  // the settle job
    feed(s, 3, 1e-3, 0.9e-3);
    EXPECT_EQ(s.size(), 4);  // the window is not complete
    s.record(1e-3, 0.9e-3);
    EXPECT_EQ(s.size(), 4);  // one window of contention is not enough
    feed(s, 3, 1e-3, 0.9e-3);
    EXPECT_EQ(s.size(), 4);
    s.record(1e-3, 0.9e-3);  // the second in a row
    EXPECT_EQ(s.size(), 3);
    EXPECT_FALSE(s.spin());
    EXPECT_FALSE(s.probing());
}

TEST(TeamSizer, GrowsBackToTheMaximumWhenTheStallEnds) {
    TeamSizer s(4, quick());
    shrink_to(s, 1);
    // The cores are free again: alone the leader never waits, and the probes see no waits.
    const int largest = feed(s, 2000, 1e-3, 0.0);
    EXPECT_EQ(s.size(), 4);
    EXPECT_EQ(largest, 4);  // never above the maximum
    EXPECT_TRUE(s.spin());
    EXPECT_DOUBLE_EQ(s.probe_interval(), quick().probe_first);  // a kept probe resets the back-off
}

TEST(TeamSizer, ProbesWaitForTheirInterval) {
    TeamSizer::Params p = quick();
    p.probe_first = 0.5;  // seconds of (fake) wall time
    TeamSizer s(2, p);
    shrink_to(s, 1);
    // 0.4 s alone: no probe yet.
    for (int k = 0; k < 400; ++k) {
        s.record(1e-3, 0.0);
        ASSERT_EQ(s.size(), 1) << "probed after " << k + 1 << " ms";
    }
    feed(s, 200, 1e-3, 0.0);
    EXPECT_EQ(s.size(), 2);
}

TEST(TeamSizer, AFailedProbeGoesBackAndDoublesTheInterval) {
    TeamSizer s(2, quick());
    shrink_to(s, 1);
    const double first = s.probe_interval();
    int k = 0;
    while (s.size() == 1 && k++ < 1000) s.record(1e-3, 0.0);
    ASSERT_EQ(s.size(), 2);
    ASSERT_TRUE(s.probing());
    feed(s, 5, 1e-3, 0.5e-3);  // the settle job and a window of large waits
    EXPECT_EQ(s.size(), 1);
    EXPECT_DOUBLE_EQ(s.probe_interval(), 2 * first);
}

// Jobs whose wall time and wait depend on the size they run at (a machine where some
// sizes are faster than others): size -> {wall, wait}. Returns the smallest size seen.
template <class Job>
int feed_by_size(TeamSizer& s, int jobs, Job&& job) {
    int smallest = s.size();
    for (int k = 0; k < jobs; ++k) {
        const auto [wall, wait] = job(s.size());
        s.record(wall, wait);
        smallest = std::min(smallest, s.size());
    }
    return smallest;
}

// This machine's quiet case: two threads wait 30 % of each job (over the 25 % trigger)
// and still do it in 0.7 of one thread's time.
std::pair<double, double> two_wait_but_pay(int size) {
    return size == 1 ? std::pair{1e-3, 0.0} : std::pair{0.7e-3, 0.3 * 0.7e-3};
}

TEST(TeamSizer, ATeamFasterThanOneFewerKeepsItsSizeDespiteItsWaits) {
    TeamSizer s(2, quick());
    // Nothing is known of one thread yet: the waits make it shrink once, and measure.
    ASSERT_EQ(feed_by_size(s, 200, two_wait_but_pay), 1);
    EXPECT_NEAR(s.seconds_per_job(1), 1e-3, 1e-15);
    // The probe back waits as long, and is faster by more than the margin: kept.
    for (int k = 0; k < 1000 && (s.size() == 1 || s.probing()); ++k) feed_by_size(s, 1, two_wait_but_pay);
    ASSERT_EQ(s.size(), 2);
    EXPECT_FALSE(s.probing());
    EXPECT_DOUBLE_EQ(s.probe_interval(), quick().probe_first);
    // From then on the same waits never shrink it (a second of jobs).
    EXPECT_EQ(feed_by_size(s, 1500, two_wait_but_pay), 2);
    EXPECT_NEAR(s.seconds_per_job(2), 0.7e-3, 1e-15);
}

TEST(TeamSizer, AProbeThatIsSlowerGoesBackDespiteSmallWaits) {
    TeamSizer s(2, quick());
    shrink_to(s, 1);
    // One member more waits little but takes longer (a member without a core of its own
    // that the waits do not show, memory bandwidth): the probe fails and backs off.
    auto slower = [](int size) { return size == 1 ? std::pair{1e-3, 0.0} : std::pair{1.3e-3, 0.02e-3}; };
    const double first = s.probe_interval();
    int k = 0;
    while (s.size() == 1 && k++ < 1000) feed_by_size(s, 1, slower);
    ASSERT_TRUE(s.probing());
    feed_by_size(s, 5, slower);  // the settle job and the probe's window
    EXPECT_EQ(s.size(), 1);
    EXPECT_DOUBLE_EQ(s.probe_interval(), 2 * first);
    // Not slower (within the margin) with small waits: kept, as without speeds.
    auto even = [](int size) { return size == 1 ? std::pair{1e-3, 0.0} : std::pair{1.05e-3, 0.02e-3}; };
    feed_by_size(s, 2000, even);
    EXPECT_EQ(s.size(), 2);
}

TEST(TeamSizer, ContentionStillShrinksATeamSlowerThanOneFewer) {
    TeamSizer s(2, quick());
    feed_by_size(s, 200, two_wait_but_pay);
    feed_by_size(s, 500, two_wait_but_pay);
    ASSERT_EQ(s.size(), 2);
    ASSERT_FALSE(s.probing());
    // A busy neighbour arrives: the team of two now takes longer than one thread did.
    auto contended = [](int size) { return size == 1 ? std::pair{1e-3, 0.0} : std::pair{1.4e-3, 0.5 * 1.4e-3}; };
    feed_by_size(s, 8, contended);  // two windows of it
    EXPECT_EQ(s.size(), 1);
}

TEST(TeamSizer, ASizesSpeedIsForgottenAfterItsTime) {
    TeamSizer::Params p = quick();
    p.remember = 0.5;  // seconds of (fake) jobs
    TeamSizer s(2, p);
    feed_by_size(s, 200, two_wait_but_pay);
    feed_by_size(s, 300, two_wait_but_pay);
    ASSERT_EQ(s.size(), 2);
    ASSERT_FALSE(std::isnan(s.seconds_per_job(1)));
    // 0.6 s at two members: one thread's speed is no longer known, so the waits shrink
    // the team once to measure it again (and the probe brings it back).
    const int smallest = feed_by_size(s, 900, two_wait_but_pay);
    EXPECT_EQ(smallest, 1);
    feed_by_size(s, 300, two_wait_but_pay);
    EXPECT_EQ(s.size(), 2);
    EXPECT_TRUE(std::isnan(s.seconds_per_job(3)));  // beyond the maximum
    EXPECT_TRUE(std::isnan(s.seconds_per_job(0)));
}

// A fake CPU clock: the time is the sum of the jobs' wall times fed so far, and the idle
// CPUs are whatever the test says now.
struct FakeCpus {
    double now = 0.0, idle = 0.0, idle_cpus = 0.0;
    void advance(double wall) {
        now += wall;
        idle += idle_cpus * wall;
    }
};

// Jobs as feed(), advancing the fake clock with each.
int feed_timed(TeamSizer& s, FakeCpus& cpus, int jobs, double wall, double wait) {
    int largest = s.size();
    for (int k = 0; k < jobs; ++k) {
        cpus.advance(wall);
        s.record(wall, wait);
        largest = std::max(largest, s.size());
    }
    return largest;
}

TEST(TeamSizer, NoProbeWhileNoCpuIsIdle) {
    FakeCpus cpus;
    TeamSizer s(2, quick());
    s.set_cpu_clock([&] { return TeamSizer::CpuSample{cpus.idle, cpus.now}; });
    for (int k = 0; k < 10000 && s.size() > 1; ++k) feed_timed(s, cpus, 1, 1e-3, 0.9e-3);
    ASSERT_EQ(s.size(), 1);
    // Busy neighbours keep every CPU busy: ten seconds alone, never a probe.
    EXPECT_EQ(feed_timed(s, cpus, 10000, 1e-3, 0.0), 1);
    EXPECT_FALSE(s.probing());
    EXPECT_NEAR(s.free_cpus(), 0.0, 1e-12);
    // A tenth of a CPU idle is still no room.
    cpus.idle_cpus = 0.1;
    EXPECT_EQ(feed_timed(s, cpus, 2000, 1e-3, 0.0), 1);
    EXPECT_NEAR(s.free_cpus(), 0.1, 1e-9);
    // The neighbours leave: a CPU is idle, and the team grows back within a few spans.
    cpus.idle_cpus = 1.0;
    feed_timed(s, cpus, 400, 1e-3, 0.0);
    EXPECT_EQ(s.size(), 2);
    EXPECT_DOUBLE_EQ(s.probe_interval(), quick().probe_first);
}

TEST(TeamSizer, IdleCpusAreMeasuredAnewAfterEachChange) {
    FakeCpus cpus;
    cpus.idle_cpus = 1.0;
    TeamSizer::Params p = quick();
    p.free_span = 0.05;
    TeamSizer s(2, p);
    s.set_cpu_clock([&] { return TeamSizer::CpuSample{cpus.idle, cpus.now}; });
    for (int k = 0; k < 10000 && s.size() > 1; ++k) feed_timed(s, cpus, 1, 1e-3, 0.9e-3);
    ASSERT_EQ(s.size(), 1);
    EXPECT_TRUE(std::isnan(s.free_cpus()));  // nothing measured at the new size yet
    // The first span of the new size must pass before the first probe.
    for (int k = 0; k < 45; ++k) {
        feed_timed(s, cpus, 1, 1e-3, 0.0);
        ASSERT_EQ(s.size(), 1) << "probed after " << k + 1 << " ms, before a span was measured";
    }
    feed_timed(s, cpus, 200, 1e-3, 0.0);
    EXPECT_EQ(s.size(), 2);
}

TEST(TeamSizer, AnUnreadableCpuClockProbesAsWithout) {
    TeamSizer s(2, quick());
    s.set_cpu_clock([] { return TeamSizer::CpuSample{}; });  // NaN: /proc/stat unreadable
    shrink_to(s, 1);
    feed(s, 2000, 1e-3, 0.0);
    EXPECT_EQ(s.size(), 2);
}

TEST(CpuLimits, IdleSecondsOfTheListedCpus) {
    const std::string stat =
        "cpu  100 0 50 9000 20 0 3 0 0 0\n"
        "cpu0 50 0 25 4000 10 0 1 0 0 0\n"
        "cpu1 50 0 25 5000 10 0 2 0 0 0\n"
        "cpu12 1 0 1 700 3 0 0 0 0 0\n"
        "intr 12345 0 0\n"
        "ctxt 999\n";
    const auto only = [](std::vector<int> cpus) {
        return [cpus](int c) { return std::find(cpus.begin(), cpus.end(), c) != cpus.end(); };
    };
    // idle + iowait of each listed CPU, in ticks of 100 per second
    EXPECT_DOUBLE_EQ(cpu_limits::idle_seconds(stat, only({0}), 100), 40.10);
    EXPECT_DOUBLE_EQ(cpu_limits::idle_seconds(stat, only({1, 12}), 100), 50.10 + 7.03);
    EXPECT_DOUBLE_EQ(cpu_limits::idle_seconds(stat, only({0, 1, 12}), 1000), (4010 + 5010 + 703) / 1000.0);
    EXPECT_TRUE(std::isnan(cpu_limits::idle_seconds(stat, only({2}), 100)));          // not listed
    EXPECT_TRUE(std::isnan(cpu_limits::idle_seconds("cpu0 1 2\n", only({0}), 100)));  // too few columns
    EXPECT_TRUE(std::isnan(cpu_limits::idle_seconds(stat, only({0}), 0)));
    // This machine's: finite and growing, or NaN where /proc/stat cannot be read.
    const double a = cpu_limits::idle_cpu_seconds();
    if (!std::isnan(a)) EXPECT_GE(cpu_limits::idle_cpu_seconds(), a);
}

TEST(TeamSizer, NoiseBelowTheThresholdChangesNothing) {
    for (const double waited : {0.0, 0.05, 0.12, 0.2, 0.24}) {
        TeamSizer s(2, quick());
        feed(s, 1000, 1e-3, waited * 1e-3);
        EXPECT_EQ(s.size(), 2) << "waits " << waited;
    }
    // Between the thresholds nothing changes at a smaller size either: no probe.
    TeamSizer s(3, quick());
    shrink_to(s, 2);
    const int largest = feed(s, 1000, 1e-3, 0.2e-3);  // 20 %: under 25 %, over 12.5 %
    EXPECT_EQ(s.size(), 2);
    EXPECT_EQ(largest, 2);
}

TEST(TeamSizer, NeverLeavesOneToItsMaximum) {
    std::uint64_t x = 88172645463325252ull;
    auto next = [&] {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        return static_cast<double>(x >> 11) / 9007199254740992.0;
    };
    for (int max : {1, 2, 3, 8}) {
        TeamSizer s(max, quick());
        for (int k = 0; k < 20000; ++k) {
            const double wall = 1e-4 + 1e-3 * next();
            s.record(wall, next() < 0.5 ? 0.0 : wall * next());
            ASSERT_GE(s.size(), 1);
            ASSERT_LE(s.size(), max);
        }
    }
    TeamSizer one(1, quick());
    feed(one, 100, 1e-3, 1e-3);
    EXPECT_EQ(one.size(), 1);
}

TEST(TeamSizer, BadMeasurementsAreClamped) {
    TeamSizer s(2, quick());
    feed(s, 100, 1e-3, 5e-3);  // a wait longer than the job counts as the whole job
    EXPECT_EQ(s.size(), 1);
    TeamSizer t(2, quick());
    feed(t, 100, std::numeric_limits<double>::quiet_NaN(), -1.0);
    EXPECT_EQ(t.size(), 2);
}

TEST(CpuLimits, CgroupV2CpuMax) {
    EXPECT_EQ(cpu_limits::from_cpu_max("max 100000"), 0);
    EXPECT_EQ(cpu_limits::from_cpu_max("max 100000\n"), 0);
    EXPECT_EQ(cpu_limits::from_cpu_max("150000 100000"), 2);
    EXPECT_EQ(cpu_limits::from_cpu_max("50000 100000"), 1);
    EXPECT_EQ(cpu_limits::from_cpu_max("100000 100000\n"), 1);
    EXPECT_EQ(cpu_limits::from_cpu_max("400000 100000"), 4);
    EXPECT_EQ(cpu_limits::from_cpu_max("1000 100000"), 1);
    EXPECT_EQ(cpu_limits::from_cpu_max("200000"), 2);  // the default period
    EXPECT_EQ(cpu_limits::from_cpu_max(""), 0);
    EXPECT_EQ(cpu_limits::from_cpu_max("lots 100000"), 0);
    EXPECT_EQ(cpu_limits::from_cpu_max("150000 0"), 0);
}

TEST(CpuLimits, CgroupV1Cfs) {
    EXPECT_EQ(cpu_limits::from_cfs("-1\n", "100000\n"), 0);
    EXPECT_EQ(cpu_limits::from_cfs("250000\n", "100000\n"), 3);
    EXPECT_EQ(cpu_limits::from_cfs("50000", "100000"), 1);
    EXPECT_EQ(cpu_limits::from_cfs("x", "100000"), 0);
    EXPECT_EQ(cpu_limits::from_quota(150000, 100000), 2);
    EXPECT_EQ(cpu_limits::from_quota(-1, 100000), 0);
}

TEST(CpuLimits, CombineTakesTheSmaller) {
    EXPECT_EQ(cpu_limits::combine(8, 0), 8);
    EXPECT_EQ(cpu_limits::combine(8, 2), 2);
    EXPECT_EQ(cpu_limits::combine(2, 4), 2);
    EXPECT_EQ(cpu_limits::combine(0, 0), 1);
}

TEST(CpuLimits, ProcSelfCgroup) {
    EXPECT_EQ(cpu_limits::v2_path("0::/user.slice/session-1.scope\n"), "/user.slice/session-1.scope");
    EXPECT_EQ(cpu_limits::v2_path("0::/\n"), "/");
    EXPECT_EQ(cpu_limits::v2_path("4:cpu,cpuacct:/docker/abc\n"), "");
    const char* hybrid = "9:name=systemd:/\n4:memory:/x\n2:cpuacct:/\n1:cpu:/batch/job7\n0::/\n";
    EXPECT_EQ(cpu_limits::v1_cpu_path(hybrid), "/batch/job7");
    EXPECT_EQ(cpu_limits::v1_cpu_path("3:cpuacct,cpu:/a\n"), "/a");
    EXPECT_EQ(cpu_limits::v1_cpu_path("3:cpuacct:/a\n"), "");
}

using Files = std::map<std::string, std::string>;
auto reader(const Files& files) {
    return [&files](const std::string& path) -> std::optional<std::string> {
        const auto it = files.find(path);
        if (it == files.end()) return std::nullopt;
        return it->second;
    };
}

TEST(CpuLimits, TheSmallestQuotaAlongTheCgroupsAncestors) {
    const Files v2 = {{"/proc/self/cgroup", "0::/a/b\n"},
                      {"/sys/fs/cgroup/a/b/cpu.max", "max 100000\n"},
                      {"/sys/fs/cgroup/a/cpu.max", "150000 100000\n"}};
    EXPECT_EQ(cpu_limits::cgroup_quota(reader(v2)), 2);
    const Files container = {{"/proc/self/cgroup", "0::/docker/abc\n"}, {"/sys/fs/cgroup/cpu.max", "50000 100000\n"}};
    EXPECT_EQ(cpu_limits::cgroup_quota(reader(container)), 1);
    const Files v1 = {{"/proc/self/cgroup", "4:cpu,cpuacct:/slurm/job1\n0::/\n"},
                      {"/sys/fs/cgroup/cpu,cpuacct/slurm/job1/cpu.cfs_quota_us", "300000\n"},
                      {"/sys/fs/cgroup/cpu,cpuacct/slurm/job1/cpu.cfs_period_us", "100000\n"},
                      {"/sys/fs/cgroup/cpu,cpuacct/cpu.cfs_quota_us", "-1\n"},
                      {"/sys/fs/cgroup/cpu,cpuacct/cpu.cfs_period_us", "100000\n"}};
    EXPECT_EQ(cpu_limits::cgroup_quota(reader(v1)), 3);
    const Files none = {{"/proc/self/cgroup", "0::/\n"}, {"/sys/fs/cgroup/cpu.max", "max 100000\n"}};
    EXPECT_EQ(cpu_limits::cgroup_quota(reader(none)), 0);
    EXPECT_EQ(cpu_limits::cgroup_quota(reader(Files{})), 0);
}

TEST(CpuLimits, AvailableCpusIsWithinTheMachine) {
    const int cpus = available_cpus();
    EXPECT_GE(cpus, 1);
    const int machine = static_cast<int>(std::thread::hardware_concurrency());
    if (machine > 0) EXPECT_LE(cpus, machine);
}

// The pool tells the sizer about its jobs: a member that sleeps through every job leaves
// the leader waiting nearly all of it, whatever else the machine does, and the team
// shrinks to the caller alone. (Sleeps make the stall, not a timing: the assertion holds
// on any machine.)
TEST(TeamPool, AMemberThatStallsShrinksTheTeam) {
    if (!adaptive_threads()) GTEST_SKIP() << "adaptation is off (STAPLES_ADAPTIVE_THREADS)";
    TeamSizer::Params p = quick();
    p.probe_first = p.probe_longest = 1e9;  // no probe back in this test
    set_team_sizer_params(p);
    int size = 0;
    for (int job = 0; job < 40; ++job) {
        run_team(2, [&](const Team& team) {
            if (team.rank() == 1) std::this_thread::sleep_for(std::chrono::milliseconds(2));
            team.barrier();
            if (team.leader()) size = team.size();
        });
    }
    EXPECT_EQ(size, 1);
    EXPECT_EQ(active_team_size(2), 1);
    set_team_sizer_params(TeamSizer::Params{});  // starts again at the maximum
    EXPECT_EQ(active_team_size(2), 2);
}

TEST(TeamPool, APinnedCountDoesNotAdapt) {
    set_threads(2);  // as --threads 2
    EXPECT_FALSE(adaptive_threads());
    set_team_sizer_params(quick());
    int smallest = 2;
    for (int job = 0; job < 20; ++job) {
        run_team(2, [&](const Team& team) {
            if (team.rank() == 1) std::this_thread::sleep_for(std::chrono::milliseconds(1));
            team.barrier();
            if (team.leader()) smallest = std::min(smallest, team.size());
        });
    }
    EXPECT_EQ(smallest, 2);
    set_threads(2, false);  // a default, not a pin
    EXPECT_EQ(max_threads(), 2);
    set_threads(0);
    set_team_sizer_params(TeamSizer::Params{});
}

TEST(TeamPool, TheSizeLimitCapsEveryTeam) {
    set_team_size_limit(1);
    int size = 0;
    run_team(2, [&](const Team& team) { size = team.size(); });
    EXPECT_EQ(size, 1);
    set_team_size_limit(0);
    set_adaptive_threads(false);
    run_team(2, [&](const Team& team) {
        if (team.leader()) size = team.size();
    });
    EXPECT_EQ(size, 2);
    set_adaptive_threads(true);
}

}  // namespace
}  // namespace staples
