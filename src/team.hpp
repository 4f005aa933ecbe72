#pragma once
/// \file team.hpp
/// One team of threads for a whole integrator step (OpenMP underneath). A step opens one
/// parallel region; the force passes, the integrator's loops and the rebuild test run
/// in it as shares of fixed index ranges with barriers between them, so no loop pays
/// for waking threads. Every result is a function of the index ranges, never of the
/// thread count: each thread writes its own slots, and reductions combine per-thread
/// values that are order-free (max) or sum in a fixed order.

#include <algorithm>
#include <cstddef>
#include <omp.h>
#include <vector>

namespace staples {

/// Below this many staples a step runs on one thread: its work is too small to pay for
/// the barriers (measured with bench/bench_engine, README "Speed").
inline constexpr int parallel_min_staples = 192;

/// Threads the engine uses for n staples: all that OpenMP offers (OMP_NUM_THREADS,
/// `--threads`) from parallel_min_staples on, else one.
inline int team_size(int n) { return n >= parallel_min_staples ? omp_get_max_threads() : 1; }

/// A half-open index range.
struct IndexRange {
    std::size_t begin = 0, end = 0;
};

/// The calling thread's place in the team of the enclosing parallel region.
class Team {
public:
    /// A team of one (no parallel region).
    Team() = default;
    /// The team of the enclosing OpenMP region.
    static Team current() { return Team(omp_get_thread_num(), omp_get_num_threads()); }

    int rank() const { return rank_; }
    int size() const { return size_; }
    bool leader() const { return rank_ == 0; }

    /// This thread's contiguous share of 0..n: equal blocks, each a multiple of `grain`
    /// except the last, so that vector loops keep whole vectors.
    IndexRange share(std::size_t n, std::size_t grain = 1) const {
        const std::size_t blocks = (n + grain - 1) / grain;
        const std::size_t per = (blocks + static_cast<std::size_t>(size_) - 1) / static_cast<std::size_t>(size_);
        const std::size_t r = static_cast<std::size_t>(rank_);
        const std::size_t b = std::min(n, r * per * grain), e = std::min(n, (r + 1) * per * grain);
        return {b, e};
    }

    /// Waits for the whole team.
    void barrier() const {
        if (size_ > 1) {
#pragma omp barrier
        }
    }

private:
    Team(int rank, int size) : rank_(rank), size_(size) {}
    int rank_ = 0, size_ = 1;
};

/// Runs body(team) on `threads` threads, or as a member of the current team when called
/// inside one. body must not throw (a parallel region cannot pass an exception on):
/// it records failures and the caller reports them after the region.
template <class Body>
void run_team(int threads, Body&& body) {
    if (omp_in_parallel()) {
        body(Team::current());
    } else if (threads <= 1) {
        body(Team());
    } else {
#pragma omp parallel num_threads(threads)
        body(Team::current());
    }
}

/// One value per thread on its own cache line: each thread writes its slot, and after a
/// barrier every thread reads all of them in rank order.
template <class T>
class PerThread {
public:
    void resize(int threads) { slots_.resize(static_cast<std::size_t>(threads)); }
    T& operator[](int rank) { return slots_[static_cast<std::size_t>(rank)].value; }
    const T& operator[](int rank) const { return slots_[static_cast<std::size_t>(rank)].value; }
    int size() const { return static_cast<int>(slots_.size()); }

private:
    struct alignas(64) Slot {
        T value{};
    };
    std::vector<Slot> slots_;
};

}  // namespace staples
