#include "team.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace staples {
namespace {

std::atomic<int> threads_set{0};

int threads_from_environment() {
    for (const char* name : {"STAPLES_THREADS", "OMP_NUM_THREADS"}) {
        if (const char* v = std::getenv(name)) {
            const int n = std::atoi(v);
            if (n >= 1) return n;
        }
    }
    return std::max(1u, std::thread::hardware_concurrency());
}

void pause() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();
#endif
}

// How a waiting thread waits: it spins briefly (the members of a busy team arrive a few
// microseconds apart), then yields its core in a loop (on an idle core a yield returns at
// once; on a shared one it lets a descheduled member, or another program, run), and only
// after that sleeps until woken.
constexpr std::chrono::microseconds spin_time{5};
constexpr std::chrono::microseconds yield_time{2000};

// Waits until word != seen.
void wait_for_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen, std::atomic<int>& sleepers) {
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
    sleepers.fetch_add(1, std::memory_order_seq_cst);
    while (word.load(std::memory_order_seq_cst) == seen) word.wait(seen, std::memory_order_seq_cst);
    sleepers.fetch_sub(1, std::memory_order_relaxed);
}

void change(std::atomic<std::uint32_t>& word, std::atomic<int>& sleepers) {
    word.fetch_add(1, std::memory_order_seq_cst);
    if (sleepers.load(std::memory_order_seq_cst) > 0) word.notify_all();
}

}  // namespace

int max_threads() {
    const int set = threads_set.load(std::memory_order_relaxed);
    static const int from_environment = threads_from_environment();
    return set > 0 ? set : from_environment;
}

void set_threads(int threads) { threads_set.store(std::max(0, threads), std::memory_order_relaxed); }

namespace {
std::atomic<int> parallel_threshold{default_parallel_min_staples};
}

int parallel_min_staples() { return parallel_threshold.load(std::memory_order_relaxed); }

void set_parallel_min_staples(int n) {
    parallel_threshold.store(n < 0 ? default_parallel_min_staples : n, std::memory_order_relaxed);
}

// The persistent workers of one calling thread: they wait for a job (a new value of
// `start_`), run it as members 1.., and meet the caller at the job's end. Every worker
// takes part in every job (a job of another size builds a new pool), so no worker can
// miss one or take one twice.
class TeamPool {
public:
    explicit TeamPool(int size) : size_(size) {
        for (int rank = 1; rank < size; ++rank) workers_.emplace_back([this, rank] { work(rank); });
    }
    ~TeamPool() {
        stop_ = true;
        change(start_, sleepers_);
        for (auto& w : workers_) w.join();
    }
    int size() const { return size_; }

    void run(const std::function<void(const Team&)>& job) {
        job_ = &job;
        change(start_, sleepers_);
        run_member(Team(0, size_, this));
        barrier();  // the job's end: every member has finished
    }

    // A centralised barrier: the last to arrive opens the next phase.
    void barrier() {
        const std::uint32_t phase = phase_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size_) {
            arrived_.store(0, std::memory_order_relaxed);
            change(phase_, sleepers_);
        } else {
            wait_for_change(phase_, phase, sleepers_);
        }
    }

private:
    void work(int rank) {
        std::uint32_t seen = 0;
        for (;;) {
            wait_for_change(start_, seen, sleepers_);
            ++seen;  // the caller starts the next job only after this one's last barrier
            if (stop_) return;
            run_member(Team(rank, size_, this));
            barrier();
        }
    }

    void run_member(const Team& team);

    const int size_;
    std::vector<std::thread> workers_;
    const std::function<void(const Team&)>* job_ = nullptr;
    bool stop_ = false;
    alignas(64) std::atomic<std::uint32_t> start_{0};
    alignas(64) std::atomic<std::uint32_t> phase_{0};
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<int> sleepers_{0};
};

namespace {
// The team the calling thread is a member of while it runs a job.
thread_local const Team* current_team = nullptr;
}  // namespace

void TeamPool::run_member(const Team& team) {
    const Team* outer = current_team;
    current_team = &team;
    (*job_)(team);
    current_team = outer;
}

void Team::barrier() const {
    if (size_ > 1) pool_->barrier();
}

void run_job(int threads, const std::function<void(const Team&)>& job) {
    if (current_team) {
        job(*current_team);
        return;
    }
    if (threads <= 1) {
        const Team one;
        current_team = &one;
        job(one);
        current_team = nullptr;
        return;
    }
    thread_local std::unique_ptr<TeamPool> pool;
    if (!pool || pool->size() != threads) {
        pool.reset();
        pool = std::make_unique<TeamPool>(threads);
    }
    pool->run(job);
}

}  // namespace staples
