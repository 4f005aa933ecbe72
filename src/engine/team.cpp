#include "team.hpp"

#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace staples {

namespace cpu_limits {
namespace {

std::string_view trim(std::string_view t) {
    while (!t.empty() && (t.front() == ' ' || t.front() == '\t' || t.front() == '\n' || t.front() == '\r'))
        t.remove_prefix(1);
    while (!t.empty() && (t.back() == ' ' || t.back() == '\t' || t.back() == '\n' || t.back() == '\r'))
        t.remove_suffix(1);
    return t;
}

bool parse_integer(std::string_view t, long long& out) {
    t = trim(t);
    if (t.empty()) return false;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
    return ec == std::errc() && end == t.data() + t.size();
}

// The lines of /proc/self/cgroup: "hierarchy:controllers:path".
template <class F>
void for_each_line(std::string_view text, F&& f) {
    while (!text.empty()) {
        const std::size_t nl = text.find('\n');
        f(text.substr(0, nl));
        if (nl == std::string_view::npos) break;
        text.remove_prefix(nl + 1);
    }
}

// "/a/b" -> "/a" -> "" (the root).
std::string parent(const std::string& path) {
    const std::size_t at = path.rfind('/');
    return at == std::string::npos || at == 0 ? std::string() : path.substr(0, at);
}

}  // namespace

int from_quota(long long quota, long long period) {
    if (quota <= 0 || period <= 0) return 0;
    const long long cpus = (quota + period - 1) / period;
    return static_cast<int>(std::min<long long>(std::max<long long>(cpus, 1), 1 << 20));
}

int from_cpu_max(std::string_view text) {
    text = trim(text);
    const std::size_t space = text.find_first_of(" \t");
    const std::string_view quota = text.substr(0, space);
    if (quota == "max") return 0;
    long long q = 0, p = 100000;  // the kernel's default period when only the quota is written
    if (!parse_integer(quota, q)) return 0;
    if (space != std::string_view::npos && !parse_integer(text.substr(space), p)) return 0;
    return from_quota(q, p);
}

int from_cfs(std::string_view quota, std::string_view period) {
    long long q = 0, p = 0;
    if (!parse_integer(quota, q) || !parse_integer(period, p)) return 0;
    return from_quota(q, p);
}

std::string v2_path(std::string_view proc_self_cgroup) {
    std::string found;
    for_each_line(proc_self_cgroup, [&](std::string_view line) {
        if (line.substr(0, 3) == "0::") found = std::string(trim(line.substr(3)));
    });
    return found;
}

std::string v1_cpu_path(std::string_view proc_self_cgroup) {
    std::string found;
    for_each_line(proc_self_cgroup, [&](std::string_view line) {
        const std::size_t a = line.find(':');
        if (a == std::string_view::npos) return;
        const std::size_t b = line.find(':', a + 1);
        if (b == std::string_view::npos) return;
        std::string_view controllers = line.substr(a + 1, b - a - 1);
        for (;;) {
            const std::size_t comma = controllers.find(',');
            if (controllers.substr(0, comma) == "cpu") {
                found = std::string(trim(line.substr(b + 1)));
                return;
            }
            if (comma == std::string_view::npos) break;
            controllers.remove_prefix(comma + 1);
        }
    });
    return found;
}

int cgroup_quota(const std::function<std::optional<std::string>(const std::string&)>& read) {
    const std::optional<std::string> self = read("/proc/self/cgroup");
    if (!self) return 0;
    int best = 0;
    auto consider = [&](int cpus) {
        if (cpus > 0 && (best == 0 || cpus < best)) best = cpus;
    };
    // Each level from the process's cgroup up to the root of the mount: a quota of an
    // ancestor limits its descendants. (Inside a container the path may name a cgroup
    // outside the mounted tree; the walk then finds the container's own at the root.)
    auto walk = [](std::string path, auto&& at) {
        if (path == "/") path.clear();
        for (;;) {
            at(path);
            if (path.empty()) break;
            path = parent(path);
        }
    };
    if (self->find("0::") != std::string::npos) {
        const std::string path = v2_path(*self);
        for (const char* root : {"/sys/fs/cgroup", "/sys/fs/cgroup/unified"})
            walk(path, [&](const std::string& p) {
                if (const auto t = read(std::string(root) + p + "/cpu.max")) consider(from_cpu_max(*t));
            });
    }
    const std::string v1 = v1_cpu_path(*self);
    if (!v1.empty()) {
        for (const char* root : {"/sys/fs/cgroup/cpu", "/sys/fs/cgroup/cpu,cpuacct", "/sys/fs/cgroup/cpuacct,cpu"})
            walk(v1, [&](const std::string& p) {
                const auto q = read(std::string(root) + p + "/cpu.cfs_quota_us");
                const auto t = q ? read(std::string(root) + p + "/cpu.cfs_period_us") : std::nullopt;
                if (q && t) consider(from_cfs(*q, *t));
            });
    }
    return best;
}

double idle_seconds(std::string_view proc_stat, const std::function<bool(int)>& listed, long ticks_per_second) {
    if (ticks_per_second <= 0) return NAN;
    long long ticks = 0;
    int found = 0;
    for_each_line(proc_stat, [&](std::string_view line) {
        // "cpuN user nice system idle iowait irq ..." (the total line "cpu " has no N)
        if (line.substr(0, 3) != "cpu" || line.size() < 4 || line[3] < '0' || line[3] > '9') return;
        const std::size_t space = line.find(' ');
        long long cpu = -1;
        if (space == std::string_view::npos || !parse_integer(line.substr(3, space - 3), cpu)) return;
        if (cpu > (1 << 20) || !listed(static_cast<int>(cpu))) return;
        std::string_view rest = line.substr(space);
        long long column[5] = {};
        for (long long& c : column) {
            rest = trim(rest);
            const std::size_t end = rest.find(' ');
            if (!parse_integer(rest.substr(0, end), c)) return;
            rest = end == std::string_view::npos ? std::string_view() : rest.substr(end);
        }
        ticks += column[3] + column[4];
        ++found;
    });
    return found ? static_cast<double>(ticks) / static_cast<double>(ticks_per_second) : NAN;
}

}  // namespace cpu_limits

namespace {

std::optional<std::string> read_small_file(const std::string& path) {
    std::ifstream in(path);
    if (!in) return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return std::nullopt;
    return text.str();
}

int affinity_cpus() {
#if defined(__EMSCRIPTEN__)
    return 1;  // the browser build runs on the page's one thread
#else
    for (int cpus = 1024; cpus <= (1 << 16); cpus *= 4) {
        cpu_set_t* set = CPU_ALLOC(cpus);
        if (!set) break;
        const std::size_t bytes = CPU_ALLOC_SIZE(cpus);
        CPU_ZERO_S(bytes, set);
        const int rc = sched_getaffinity(0, bytes, set);
        const int error = errno;
        const int count = rc == 0 ? CPU_COUNT_S(bytes, set) : 0;
        CPU_FREE(set);
        if (rc == 0 && count > 0) return count;
        if (rc == 0 || error != EINVAL) break;  // EINVAL: the kernel's mask is larger
    }
    return static_cast<int>(std::thread::hardware_concurrency());
#endif
}

std::atomic<int> threads_set{0};
std::atomic<bool> threads_pinned{false};
std::atomic<bool> adaptive_on{true};
std::atomic<int> size_limit{0};

int threads_from_environment() {
    for (const char* name : {"STAPLES_THREADS", "OMP_NUM_THREADS"}) {
        if (const char* v = std::getenv(name)) {
            const int n = std::atoi(v);
            if (n >= 1) return n;
        }
    }
    return available_cpus();
}

bool adaptive_from_environment() {
    const char* v = std::getenv("STAPLES_ADAPTIVE_THREADS");
    return !(v && (std::string_view(v) == "0" || std::string_view(v) == "off" || std::string_view(v) == "no"));
}

bool team_log() {
    static const bool on = [] {
        const char* v = std::getenv("STAPLES_TEAM_LOG");
        return v && *v && std::string_view(v) != "0";
    }();
    return on;
}

void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
}

// How a waiting thread waits: it spins briefly (the members of a busy team arrive a few
// microseconds apart), then yields its core in a loop (on an idle core a yield returns at
// once; on a shared one it lets a descheduled member, or another program, run), and only
// after that sleeps until woken. A team that has seen contention sleeps at once.
constexpr std::chrono::microseconds spin_time{5};
constexpr std::chrono::microseconds yield_time{2000};

// Waits until word != seen.
void wait_for_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen, std::atomic<int>& sleepers,
                     bool spin) {
    if (spin) {
        const auto start = std::chrono::steady_clock::now();
        for (int k = 0;; ++k) {
            if (word.load(std::memory_order_acquire) != seen) return;
            pause();
            if ((k & 63) == 63 && std::chrono::steady_clock::now() - start > spin_time) break;
        }
        for (int k = 0;; ++k) {
            if (word.load(std::memory_order_acquire) != seen) return;
            std::this_thread::yield();
            if ((k & 15) == 15 && std::chrono::steady_clock::now() - start > yield_time) break;
        }
    }
    sleepers.fetch_add(1, std::memory_order_seq_cst);
    while (word.load(std::memory_order_seq_cst) == seen) word.wait(seen, std::memory_order_seq_cst);
    sleepers.fetch_sub(1, std::memory_order_relaxed);
}

void change(std::atomic<std::uint32_t>& word, std::atomic<int>& sleepers) {
    word.fetch_add(1, std::memory_order_seq_cst);
    if (sleepers.load(std::memory_order_seq_cst) > 0) word.notify_all();
}

}  // namespace

int available_cpus() {
    static const int cpus = cpu_limits::combine(affinity_cpus(), cpu_limits::cgroup_quota(read_small_file));
    return cpus;
}

double cpu_limits::idle_cpu_seconds() {
#if defined(__EMSCRIPTEN__)
    return NAN;
#else
    // Read into one buffer per thread, kept between calls: the team's leader reads this at
    // the end of a window, inside steps that allocate nothing.
    thread_local std::string text;
    if (text.capacity() < (1u << 16)) text.reserve(1u << 16);
    const int fd = ::open("/proc/stat", O_RDONLY | O_CLOEXEC);
    if (fd < 0) return NAN;
    text.resize(text.capacity());
    std::size_t used = 0;
    for (;;) {
        if (used == text.size()) text.resize(2 * text.size());
        const ssize_t got = ::read(fd, text.data() + used, text.size() - used);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        used += static_cast<std::size_t>(got);
    }
    ::close(fd);
    cpu_set_t mask;
    CPU_ZERO(&mask);
    const bool masked = sched_getaffinity(0, sizeof mask, &mask) == 0;
    const auto listed = [&](int cpu) { return !masked || cpu >= CPU_SETSIZE || CPU_ISSET(cpu, &mask); };
    return idle_seconds(std::string_view(text.data(), used), listed, sysconf(_SC_CLK_TCK));
#endif
}

int max_threads() {
    const int set = threads_set.load(std::memory_order_relaxed);
    static const int from_environment = threads_from_environment();
    return set > 0 ? set : from_environment;
}

void set_threads(int threads, bool pin) {
    threads = std::max(0, threads);
    threads_set.store(threads, std::memory_order_relaxed);
    threads_pinned.store(threads > 0 && pin, std::memory_order_relaxed);
}

bool adaptive_threads() {
    static const bool from_environment = adaptive_from_environment();
    return from_environment && adaptive_on.load(std::memory_order_relaxed) &&
           !threads_pinned.load(std::memory_order_relaxed);
}

void set_adaptive_threads(bool on) { adaptive_on.store(on, std::memory_order_relaxed); }

void set_team_size_limit(int limit) { size_limit.store(std::max(0, limit), std::memory_order_relaxed); }

TeamSizer::TeamSizer(int max_size, Params params) : params_(params) { reset(max_size); }

void TeamSizer::reset(int max_size) {
    max_ = std::max(1, max_size);
    size_ = max_;
    spin_ = true;
    probing_ = false;
    interval_ = params_.probe_first;
    since_change_ = 0.0;
    skip_ = params_.settle_jobs;
    jobs_ = 0;
    wall_ = wait_ = last_fraction_ = 0.0;
    mark_ = CpuSample{};
    free_ = NAN;
    clock_works_ = false;
    elapsed_ = 0.0;
    per_job_.assign(static_cast<std::size_t>(max_) + 1, NAN);
    measured_at_.assign(static_cast<std::size_t>(max_) + 1, NAN);
}

double TeamSizer::seconds_per_job(int size) const {
    if (size < 1 || size > max_) return NAN;
    const std::size_t at = static_cast<std::size_t>(size);
    if (!(elapsed_ - measured_at_[at] <= params_.remember)) return NAN;  // (NaN: never measured)
    return per_job_[at];
}

bool TeamSizer::faster_than_one_fewer(int size) const {
    const double t = seconds_per_job(size), fewer = seconds_per_job(size - 1);
    return t * (1.0 + params_.faster) < fewer;  // false if either is NaN
}

bool TeamSizer::slower_than_one_fewer(int size) const {
    const double t = seconds_per_job(size), fewer = seconds_per_job(size - 1);
    return t > fewer * (1.0 + params_.faster);
}

double TeamSizer::shrink_threshold(int members) const {
    if (members <= 1) return INFINITY;
    const double t = static_cast<double>(members);
    return std::max(params_.floor, (t - 1.0) / (t * t));
}

void TeamSizer::change_to(int size) {
    size_ = std::clamp(size, 1, max_);
    skip_ = params_.settle_jobs;
    jobs_ = 0;
    wall_ = wait_ = 0.0;
    since_change_ = 0.0;
    // The idle CPUs are measured anew at each size: those seen before the change are the
    // old size's.
    mark_ = CpuSample{};
    free_ = NAN;
}

void TeamSizer::read_clock() {
    if (!clock_ || size_ >= max_) return;
    const CpuSample now = clock_();
    clock_works_ = std::isfinite(now.idle) && std::isfinite(now.at);
    if (!clock_works_) return;
    if (!std::isfinite(mark_.at) || now.at < mark_.at) {
        mark_ = now;
        return;
    }
    if (now.at - mark_.at < params_.free_span) return;
    free_ = std::max(0.0, now.idle - mark_.idle) / (now.at - mark_.at);
    mark_ = now;
}

bool TeamSizer::room_to_grow() const {
    if (!clock_ || !clock_works_) return true;
    return std::isfinite(free_) && free_ >= params_.probe_free;
}

void TeamSizer::record(double wall, double wait) {
    wall = std::isfinite(wall) ? std::max(0.0, wall) : 0.0;
    wait = std::isfinite(wait) ? std::clamp(wait, 0.0, wall) : 0.0;
    since_change_ += wall;
    elapsed_ += wall;
    if (skip_ > 0) {
        --skip_;
        return;
    }
    ++jobs_;
    wall_ += wall;
    wait_ += wait;
    if (jobs_ < params_.window_jobs || wall_ < params_.window_seconds) return;
    const double waited = wall_ > 0.0 ? wait_ / wall_ : 0.0;
    last_fraction_ = waited;
    per_job_[static_cast<std::size_t>(size_)] = wall_ / static_cast<double>(jobs_);
    measured_at_[static_cast<std::size_t>(size_)] = elapsed_;
    jobs_ = 0;
    wall_ = wait_ = 0.0;
    read_clock();
    if (probing_) {
        // One window at one member more: kept if its jobs were faster, or if the leader
        // waited less than makes a team shrink and its jobs were not slower.
        probing_ = false;
        if (faster_than_one_fewer(size_) || (waited <= shrink_threshold(size_) && !slower_than_one_fewer(size_))) {
            interval_ = params_.probe_first;
            spin_ = true;
            since_change_ = 0.0;
        } else {
            interval_ = std::min(2.0 * interval_, params_.probe_longest);
            change_to(size_ - 1);
            spin_ = false;
        }
        return;
    }
    // Contention must last two windows in a row: one slow window (a page fault, the
    // first touch of a buffer, a neighbour's burst) is not a reason to shrink; nor are
    // waits of a team measured faster than one member fewer.
    if (size_ > 1 && waited > shrink_threshold(size_) && !faster_than_one_fewer(size_)) {
        if (++over_ < 2) return;
        over_ = 0;
        change_to(size_ - 1);
        spin_ = false;
        return;
    }
    over_ = 0;
    if (waited <= grow_threshold(size_)) {
        spin_ = true;
        if (size_ < max_ && since_change_ >= interval_ && room_to_grow()) {
            // The probe's members spin: waking a sleeping member costs more than a step's
            // hand-off, and would fail every probe on a machine whose cores are free.
            probing_ = true;
            change_to(size_ + 1);
        }
    }
}

namespace {
std::atomic<int> parallel_threshold{default_parallel_min_staples};
}

int parallel_min_staples() { return parallel_threshold.load(std::memory_order_relaxed); }

void set_parallel_min_staples(int n) {
    parallel_threshold.store(n < 0 ? default_parallel_min_staples : n, std::memory_order_relaxed);
}

// The persistent workers of one calling thread, as many as its largest team needs: a job
// of `size` members wakes workers 1 .. size-1 (each waits on a word of its own for a new
// value), they run it and meet the caller at the job's end; the others sleep on. A worker
// counts the jobs it was given, so none misses one or takes one twice, and a team that
// changes its size creates no thread.
class TeamPool {
public:
    explicit TeamPool(int capacity) : capacity_(capacity), slots_(static_cast<std::size_t>(capacity)) {
        for (int rank = 1; rank < capacity; ++rank) workers_.emplace_back([this, rank] { work(rank); });
    }
    ~TeamPool() {
        stop_ = true;
        for (int rank = 1; rank < capacity_; ++rank)
            change(slots_[static_cast<std::size_t>(rank)].start, slots_[static_cast<std::size_t>(rank)].sleepers);
        for (auto& w : workers_) w.join();
    }
    int capacity() const { return capacity_; }

    struct Timing {
        double wall = 0.0, wait = 0.0;  // seconds
    };

    // Runs the job on `size` members; with `measure`, times it and the leader's waits at
    // its hand-offs.
    Timing run(const std::function<void(const Team&)>& job, int size, bool spin, bool measure) {
        using clock = std::chrono::steady_clock;
        job_ = &job;
        size_ = size;
        spin_.store(spin, std::memory_order_relaxed);
        measure_ = measure;
        leader_wait_ = clock::duration::zero();
        const clock::time_point start = measure ? clock::now() : clock::time_point();
        for (int rank = 1; rank < size; ++rank)
            change(slots_[static_cast<std::size_t>(rank)].start, slots_[static_cast<std::size_t>(rank)].sleepers);
        run_member(Team(0, size, this));
        barrier(0);  // the job's end: every member has finished
        Timing t;
        if (measure) {
            t.wall = std::chrono::duration<double>(clock::now() - start).count();
            t.wait = std::chrono::duration<double>(leader_wait_).count();
        }
        return t;
    }

    // A centralised barrier: the last to arrive opens the next phase. The leader (rank 0)
    // adds the time it waits for the others to leader_wait_.
    void barrier(int rank) {
        // (size_ read before arriving: once all have arrived the caller may set the next job's)
        const int size = size_;
        const std::uint32_t phase = phase_.load(std::memory_order_acquire);
        const bool spin = spin_.load(std::memory_order_relaxed);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size) {
            arrived_.store(0, std::memory_order_relaxed);
            change(phase_, sleepers_);
        } else if (rank == 0 && measure_) {
            const auto from = std::chrono::steady_clock::now();
            wait_for_change(phase_, phase, sleepers_, spin);
            leader_wait_ += std::chrono::steady_clock::now() - from;
        } else {
            wait_for_change(phase_, phase, sleepers_, spin);
        }
    }

private:
    void work(int rank) {
        Slot& slot = slots_[static_cast<std::size_t>(rank)];
        std::uint32_t seen = 0;
        for (;;) {
            wait_for_change(slot.start, seen, slot.sleepers, spin_.load(std::memory_order_relaxed));
            ++seen;  // the caller gives this worker its next job only after this one's end
            if (stop_) return;
            run_member(Team(rank, size_, this));
            barrier(rank);
        }
    }

    void run_member(const Team& team);

    struct alignas(64) Slot {
        std::atomic<std::uint32_t> start{0};
        std::atomic<int> sleepers{0};
    };

    const int capacity_;
    std::vector<Slot> slots_;
    std::vector<std::thread> workers_;
    // Written by the caller before it wakes the job's workers, read by them after.
    const std::function<void(const Team&)>* job_ = nullptr;
    int size_ = 1;
    bool stop_ = false;
    bool measure_ = false;                               // the leader's own
    std::chrono::steady_clock::duration leader_wait_{};  // the leader's own
    alignas(64) std::atomic<bool> spin_{true};
    alignas(64) std::atomic<std::uint32_t> phase_{0};
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<int> sleepers_{0};
};

namespace {
// The team the calling thread is a member of while it runs a job.
thread_local const Team* current_team = nullptr;

// A calling thread's pool and the sizer that adapts its teams.
// The machine's CPU clock: the idle time of the CPUs the process may use.
TeamSizer::CpuSample machine_cpus() {
    const double at = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    return {cpu_limits::idle_cpu_seconds(), at};
}

struct Teams {
    Teams() { sizer.set_cpu_clock(machine_cpus); }
    std::unique_ptr<TeamPool> pool;
    TeamSizer sizer;
};

Teams& my_teams() {
    thread_local Teams teams;
    return teams;
}

void log_change(const TeamSizer& sizer, int before) {
    if (!team_log() || sizer.size() == before) return;
    std::fprintf(stderr, "staples: team: %d -> %d threads (%s; the leader waited %.0f %% of the last window)\n", before,
                 sizer.size(),
                 sizer.probing()         ? "probe"
                 : sizer.size() < before ? "contended"
                                         : "probe kept",
                 100.0 * sizer.last_wait_fraction());
}
}  // namespace

void TeamPool::run_member(const Team& team) {
    const Team* outer = current_team;
    current_team = &team;
    (*job_)(team);
    current_team = outer;
}

void Team::barrier() const {
    if (size_ > 1) pool_->barrier(rank_);
}

void set_team_sizer_params(const TeamSizer::Params& params) {
    Teams& t = my_teams();
    t.sizer = TeamSizer(t.sizer.max_size(), params);
    t.sizer.set_cpu_clock(machine_cpus);
}

int active_team_size(int threads) {
    if (threads <= 1) return 1;
    int size = threads;
    const int limit = size_limit.load(std::memory_order_relaxed);
    if (limit > 0) return std::min(size, limit);
    if (adaptive_threads()) {
        const TeamSizer& sizer = my_teams().sizer;
        if (sizer.max_size() == threads) size = sizer.size();
    }
    return size;
}

void run_job(int threads, const std::function<void(const Team&)>& job) {
    if (current_team) {
        job(*current_team);
        return;
    }
    auto alone = [&] {
        const Team one;
        current_team = &one;
        job(one);
        current_team = nullptr;
    };
    if (threads <= 1) {
        alone();
        return;
    }
    Teams& t = my_teams();
    const int limit = size_limit.load(std::memory_order_relaxed);
    const bool adapt = limit == 0 && adaptive_threads();
    if (t.sizer.max_size() != threads) t.sizer.reset(threads);  // a new maximum starts at it
    int size = threads;
    bool spin = true;
    if (adapt) {
        size = t.sizer.size();
        spin = t.sizer.spin();
    }
    if (limit > 0) size = std::min(size, limit);
    const int before = t.sizer.size();
    if (size <= 1) {
        // The caller alone: timed, so that the sizer's probes start on time.
        const auto start = adapt ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point();
        alone();
        if (adapt) {
            t.sizer.record(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.0);
            log_change(t.sizer, before);
        }
        return;
    }
    if (!t.pool || t.pool->capacity() != threads) {
        t.pool.reset();
        t.pool = std::make_unique<TeamPool>(threads);
    }
    const TeamPool::Timing timing = t.pool->run(job, size, spin, adapt);
    if (adapt) {
        t.sizer.record(timing.wall, timing.wait);
        log_change(t.sizer, before);
    }
}

}  // namespace staples
