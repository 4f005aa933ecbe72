#pragma once
/// \file team.hpp
/// One team of threads for a whole integrator step. A step hands one job to a pool of
/// persistent threads; the force passes, the integrator's loops and the rebuild test run
/// in it as shares of fixed index ranges with barriers between them, so no loop pays for
/// waking threads. Every result is a function of the index ranges, never of the thread
/// count: each thread writes its own slots, and reductions combine per-thread values
/// that are order-free (max) or sum in a fixed order.
///
/// The team degrades gracefully on a shared machine (docs/performance-threads.md): the
/// leader measures what it loses waiting for the other members at the hand-offs, and
/// when they are off their cores (more threads than cores, a busy neighbour, a CPU
/// quota) the team shrinks, down to the caller alone, and probes growing back now and
/// then while a CPU it may use is idle. Since no result depends on the team's size, it may change at any job. A
/// waiting member spins for a few microseconds, then yields, then sleeps (a futex);
/// once the team has seen contention it sleeps at once.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace staples {

/// Below this many staples a step runs on one thread: its work is too small to pay for
/// the barriers (measured with bench/bench_engine's BM_HeunStepTeam, README "Speed").
inline constexpr int default_parallel_min_staples = 512;
/// The threshold in use (default_parallel_min_staples unless set).
int parallel_min_staples();
/// Sets the threshold (benchmarks; 0 always uses max_threads()); a negative value goes
/// back to the default.
void set_parallel_min_staples(int n);

/// The CPUs this process may use: the number of CPUs in its affinity mask
/// (sched_getaffinity), capped by its cgroup's CPU quota rounded up (cgroup v2 cpu.max,
/// v1 cpu.cfs_quota_us / cpu.cfs_period_us, the smallest along the cgroup's ancestors);
/// at least 1. Every default thread count in Staples is this number, or derived from it.
int available_cpus();

/// Threads the engine may use: set_threads() if called, else STAPLES_THREADS or
/// OMP_NUM_THREADS from the environment, else available_cpus(). A team never has more
/// members; it may have fewer while the cores are contended (adaptive_threads()).
int max_threads();
/// Sets the threads the engine may use; 0 goes back to the default. With pin (an explicit
/// `--threads N`) teams keep exactly that many members (no adaptation); without it the
/// count is a maximum that teams adapt under, like a default.
void set_threads(int threads, bool pin = true);
/// Threads for work on n staples: max_threads() from parallel_min_staples on, else one.
inline int team_size(int n) { return n >= parallel_min_staples() ? max_threads() : 1; }

/// Whether teams adapt their size to contended cores: yes, unless set_threads() pinned the
/// count, set_adaptive_threads(false) was called or STAPLES_ADAPTIVE_THREADS=0 is set.
bool adaptive_threads();
/// Turns adaptation on or off for every team (a pin from set_threads() still wins).
void set_adaptive_threads(bool on);
/// Caps the size of every team below what it would be (tests that change the size at
/// chosen jobs; the adaptation pauses meanwhile); 0 removes the cap.
void set_team_size_limit(int limit);

/// Parsers of the CPU limits (pure: the text of the files, for tests).
namespace cpu_limits {
/// CPUs a quota allows: ceil(quota / period); 0 for no limit (a negative quota, as v1's
/// -1, or a non-positive period).
int from_quota(long long quota, long long period);
/// cgroup v2 cpu.max ("max 100000" or "150000 100000"): 0 for no limit or text that is
/// not a quota.
int from_cpu_max(std::string_view text);
/// cgroup v1 cpu.cfs_quota_us and cpu.cfs_period_us: 0 for no limit or unreadable text.
int from_cfs(std::string_view quota, std::string_view period);
/// The process's cgroup from /proc/self/cgroup's text: the v2 path (the "0::" line),
/// or the v1 path of the cpu controller; empty when there is none.
std::string v2_path(std::string_view proc_self_cgroup);
/// The v1 path of the cpu controller from the same text; empty when there is none.
std::string v1_cpu_path(std::string_view proc_self_cgroup);
/// The CPU quota of the process's cgroup, the smallest along its ancestors, read through
/// `read` (a file's text, or nothing when it cannot be read) from /proc/self/cgroup and
/// the cgroup file systems under /sys/fs/cgroup; 0 for no limit.
int cgroup_quota(const std::function<std::optional<std::string>(const std::string&)>& read);
/// The default thread count from an affinity count and a quota's CPUs (0: none).
inline int combine(int affinity, int quota) {
    const int a = std::max(1, affinity);
    return quota > 0 ? std::min(a, quota) : a;
}
/// Idle seconds of the listed CPUs from the text of /proc/stat: the idle and iowait
/// columns of their "cpuN" lines, counted in ticks of `ticks_per_second`; NaN when none
/// of them is listed.
double idle_seconds(std::string_view proc_stat, const std::function<bool(int)>& listed, long ticks_per_second);
/// Idle seconds so far of the CPUs this process may use (/proc/stat); NaN when that
/// cannot be read.
double idle_cpu_seconds();
}  // namespace cpu_limits

/// The adaptation policy of one team, a pure function of the jobs it is told about:
/// each job's wall time (the leader's, from handing the job out to the team's last
/// member finishing it) and the leader's wait in it (the time it spent at hand-offs
/// waiting for the other members). Over a window of jobs it compares the waits with the
/// wall time: a team whose leader waits a large part of the time in two windows in a row
/// may have members off their cores, and the size drops by one (down to 1, the caller
/// alone), unless the team was measured faster than one member fewer (each size's mean
/// job time is remembered: a team of two on free cores can wait a third of the time and
/// still be 1.4 times as fast as one thread). Below its maximum, after a probe interval
/// (doubling after each failed probe, up to probe_longest), it tries one member more for
/// one window and keeps it if that window's jobs were faster by the margin, or its waits
/// were small and its jobs not slower. Between the two thresholds nothing changes. Given a CPU clock
/// (set_cpu_clock), a probe also needs free CPUs: at least Params::probe_free of the
/// CPUs the process may use idle, measured while the team ran below its maximum (a team
/// beside busy neighbours then never pays for a probe that must fail).
class TeamSizer {
public:
    /// The policy's constants.
    struct Params {
        int window_jobs = 32;          ///< a decision needs at least this many jobs
        double window_seconds = 0.05;  ///< and at least this much wall time
        int settle_jobs = 1;           ///< jobs not counted after a change (sleeping members wake)
        double probe_first = 0.1;      ///< seconds below the maximum before the first probe
        double probe_longest = 10.0;   ///< the longest interval between probes
        double floor = 0.1;            ///< the shrink threshold never goes below this
        double probe_free = 0.5;       ///< with a CPU clock: idle CPUs a probe needs
        double free_span = 0.1;        ///< seconds of CPU clock over which idle CPUs are measured
        double faster = 0.1;           ///< a size is faster than another when its jobs take this much less
        double remember = 30.0;        ///< seconds of jobs for which a size's speed is remembered
    };
    /// One reading of a CPU clock: idle seconds so far of the CPUs the process may use
    /// (NaN: unknown) and the time of the reading (seconds from any fixed origin).
    struct CpuSample {
        double idle = NAN;  ///< idle CPU seconds so far
        double at = NAN;    ///< when read
    };
    /// A source of CpuSample readings (the machine's: /proc/stat and the steady clock).
    using CpuClock = std::function<CpuSample()>;
    /// A sizer for teams of at most max_size members, starting at max_size.
    explicit TeamSizer(int max_size, Params params);
    /// The same with the default Params.
    explicit TeamSizer(int max_size = 1) : TeamSizer(max_size, Params{}) {}

    /// The size for the next job.
    int size() const { return size_; }
    /// The largest size it may choose.
    int max_size() const { return max_; }
    /// Whether waiting members may spin: no contention seen at this size (else they sleep
    /// at once, leaving the core to whoever needs it).
    bool spin() const { return spin_; }
    /// Whether the current window tries one member more.
    bool probing() const { return probing_; }
    /// The current interval between probes (seconds).
    double probe_interval() const { return interval_; }
    /// The leader's wait as a fraction of the wall time in the last whole window.
    double last_wait_fraction() const { return last_fraction_; }
    /// One job at size(), its wall time and the leader's wait in it (seconds).
    void record(double wall, double wait);
    /// A new maximum (and size).
    void reset(int max_size);
    /// Its constants.
    const Params& params() const { return params_; }
    /// Reads idle CPUs from `clock` when below the maximum (none: probes need no free CPUs).
    void set_cpu_clock(CpuClock clock) { clock_ = std::move(clock); }
    /// Idle CPUs in the last measured span below the maximum; NaN when none is measured.
    double free_cpus() const { return free_; }
    /// The mean wall time of a job in the last whole window at `size` members, if that
    /// window ended within Params::remember seconds of jobs; NaN otherwise.
    double seconds_per_job(int size) const;

    /// The leader's wait, as a fraction of the wall time, above which the team may be
    /// contended: (T - 1) / T^2 with T members, never below Params::floor. It is a
    /// trigger, not the break-even: a team of two on free cores may wait a third of the
    /// time and be 1.4 times as fast as one thread, and the leader cannot see the CPU time
    /// it loses itself to a neighbour, so the remembered speeds decide (seconds_per_job()).
    double shrink_threshold(int members) const;
    /// Below this fraction (half the shrink threshold) the waits count as small.
    double grow_threshold(int members) const { return 0.5 * shrink_threshold(members); }

private:
    /// Sets the size and starts a new window after settle_jobs jobs.
    void change_to(int size);
    /// Reads the CPU clock at a window's end and updates free_cpus().
    void read_clock();
    /// Whether the CPUs leave room for one member more (always, without a working clock).
    bool room_to_grow() const;
    /// Whether `size` members were measured faster (slower) than size - 1 by the margin
    /// Params::faster; false when either is not remembered.
    bool faster_than_one_fewer(int size) const;
    bool slower_than_one_fewer(int size) const;

    Params params_;                                         ///< the constants
    int max_ = 1, size_ = 1;                                ///< the largest size, the size now
    bool spin_ = true, probing_ = false;                    ///< spin(), probing()
    double interval_ = 0.0, since_change_ = 0.0;            ///< probe interval; wall time since the last change
    int skip_ = 0, jobs_ = 0, over_ = 0;                    ///< jobs still to skip, jobs in the window, windows over
    double wall_ = 0.0, wait_ = 0.0, last_fraction_ = 0.0;  ///< the window's wall and wait; last_wait_fraction()
    CpuClock clock_;                                        ///< set_cpu_clock()
    CpuSample mark_;                                        ///< the reading that starts the span
    double free_ = NAN;                                     ///< free_cpus()
    bool clock_works_ = false;                              ///< its last reading was known
    double elapsed_ = 0.0;                                  ///< wall time of every job recorded
    std::vector<double> per_job_, measured_at_;             ///< by size: seconds_per_job(), and when (elapsed_)
};

/// The calling thread's team sizer (tests, diagnostics): set_team_sizer_params() replaces
/// its parameters (and starts it again at its maximum).
void set_team_sizer_params(const TeamSizer::Params& params);
/// The size the calling thread's next team job of `threads` members at most would have.
int active_team_size(int threads);

/// A half-open index range.
struct IndexRange {
    std::size_t begin = 0, end = 0;  ///< first index, one past the last
};

/// The threads that run team jobs (team.cpp).
class TeamPool;

/// The calling thread's place in the team running the current job.
class Team {
public:
    /// A team of one (no job).
    Team() = default;

    /// This thread's member number, 0 .. size() - 1.
    int rank() const { return rank_; }
    /// Number of members.
    int size() const { return size_; }
    /// Whether this thread is member 0 (the caller of run_job).
    bool leader() const { return rank_ == 0; }

    /// This thread's contiguous share of 0..n: equal blocks, each a multiple of `grain`
    /// except the last, so that vector loops keep whole vectors.
    IndexRange share(std::size_t n, std::size_t grain = 1) const {
        const std::size_t blocks = (n + grain - 1) / grain;
        const std::size_t members = static_cast<std::size_t>(size_);
        const std::size_t per = (blocks + members - 1) / members;
        const std::size_t r = static_cast<std::size_t>(rank_);
        const std::size_t b = std::min(n, r * per * grain), e = std::min(n, (r + 1) * per * grain);
        return {b, e};
    }

    /// Waits for the whole team; what a member wrote before is visible to all after.
    void barrier() const;

private:
    friend class TeamPool;  ///< makes the members of its jobs
    /// Member `rank` of a team of `size` run by `pool`.
    Team(int rank, int size, TeamPool* pool) : rank_(rank), size_(size), pool_(pool) {}
    int rank_ = 0, size_ = 1;   ///< rank(), size()
    TeamPool* pool_ = nullptr;  ///< the pool whose barrier it waits at; null: a team of one
};

/// Runs job(team) on a team of at most `threads` threads of this thread's pool (this
/// thread being member 0; fewer while adaptive_threads() finds the cores contended), or
/// as a member of the current team when called inside a job. The
/// job must not throw (a worker could not pass an exception on): it records failures
/// and the caller reports them after the job.
void run_job(int threads, const std::function<void(const Team&)>& job);

/// run_job for any callable.
template <class Body>
void run_team(int threads, Body&& body) {
    run_job(threads, std::function<void(const Team&)>(std::ref(body)));
}

/// One value per thread on its own cache line: each thread writes its slot, and after a
/// barrier every thread reads all of them in rank order.
template <class T>
class PerThread {
public:
    /// One slot per thread, for `threads` threads.
    void resize(int threads) { slots_.resize(static_cast<std::size_t>(threads)); }
    /// Thread `rank`'s value.
    T& operator[](int rank) { return slots_[static_cast<std::size_t>(rank)].value; }
    /// Thread `rank`'s value.
    const T& operator[](int rank) const { return slots_[static_cast<std::size_t>(rank)].value; }
    /// Number of slots.
    int size() const { return static_cast<int>(slots_.size()); }

private:
    /// A value alone on its cache line.
    struct alignas(64) Slot {
        T value{};  ///< the thread's value
    };
    std::vector<Slot> slots_;  ///< one per thread, in rank order
};

}  // namespace staples
