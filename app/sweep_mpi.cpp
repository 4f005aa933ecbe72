// `staples sweep SWEEP.toml --mpi` under mpirun: the points are handed out to the ranks
// as they free up (rank 0 hands them out and runs points itself between messages), one
// point per rank at a time, each as a child `staples run` in its own directory, so the
// engine never sees MPI. Rank 0 writes sweep.csv at the end.
#include "sweep_grid.hpp"

#include "staples/error.hpp"

#include <mpi.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>
#include <sys/wait.h>
#include <thread>

namespace staples::cli {
namespace {

constexpr int tag_request = 1;  // worker -> 0: [last point, its exit code] (point -1: none yet)
constexpr int tag_assign = 2;   // 0 -> worker: the point to run, or -1: stop

volatile std::sig_atomic_t mpi_stop = 0;
extern "C" void on_mpi_signal(int) { mpi_stop = 1; }

// One rank's own point at a time, polled so that rank 0 can answer requests meanwhile.
struct Slot {
    pid_t pid = -1;
    const Point* point = nullptr;
    std::shared_ptr<DirLock> lock;  // the point directory's, until its exit.json is written
    bool forwarded = false;

    bool busy() const { return pid > 0; }
    // Starts p; false if it failed before starting (recorded in its directory).
    bool start(const Sweep& sw, const Point& p, bool quiet, int rank) {
        std::optional<PointLaunch> l;
        try {
            l = prepare_point(sw, p);
        } catch (const InputError& e) {
            // Another process writes there (or it went stale meanwhile): left alone.
            std::fprintf(stderr, "staples sweep [rank %d]: %s: not run: %s\n", rank, p.name.c_str(), e.what());
            return false;
        }
        if (!l) {
            if (!quiet)
                std::fprintf(stderr, "staples sweep [rank %d]: %s: failed: %s\n", rank, p.name.c_str(),
                             point_state(sw, p).error.c_str());
            return false;
        }
        pid = spawn_point(p, *l);
        lock = l->lock;
        point = &p;
        forwarded = false;
        if (!quiet)
            std::fprintf(stderr, "staples sweep [rank %d]: %s %s\n", rank, l->resume ? "resumed" : "started",
                         p.name.c_str());
        return true;
    }
    // The finished point's exit code, or nullopt while it runs.
    std::optional<int> poll(bool quiet, int rank) {
        if (mpi_stop && !forwarded) {
            kill(pid, SIGTERM);
            forwarded = true;
        }
        int status = 0;
        const pid_t r = waitpid(pid, &status, WNOHANG);
        if (r != pid) return std::nullopt;
        const int code = finish_point(*point, status);
        lock.reset();
        if (!quiet) std::fprintf(stderr, "staples sweep [rank %d]: %s: exit %d\n", rank, point->name.c_str(), code);
        pid = -1;
        return code;
    }
};

void nap() { std::this_thread::sleep_for(std::chrono::milliseconds(20)); }

}  // namespace

int sweep_mpi(const Sweep& sw, const std::vector<Point>& points, bool quiet) {
    MPI_Init(nullptr, nullptr);
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    std::signal(SIGINT, on_mpi_signal);
    std::signal(SIGTERM, on_mpi_signal);
    long failed = 0;
    Slot slot;

    if (rank == 0) {
        std::vector<std::size_t> todo;
        for (const Point& p : points) {
            const PointState st = point_state(sw, p);
            if (st.kind != PointState::finished || st.stale) todo.push_back(p.index);  // stale: only with --rerun-stale
        }
        if (!quiet)
            std::fprintf(stderr, "staples sweep: %zu points, %zu to run, on %d ranks\n", points.size(), todo.size(),
                         ranks);
        std::size_t next = 0;
        int stopped = 0;  // workers told to stop
        while (stopped < ranks - 1 || slot.busy() || (next < todo.size() && !mpi_stop)) {
            bool idle = true;
            // Rank 0's own point.
            if (slot.busy()) {
                if (auto code = slot.poll(quiet, 0)) {
                    failed += *code != 0;
                    idle = false;
                }
            }
            while (!slot.busy() && next < todo.size() && !mpi_stop) {
                idle = false;
                if (slot.start(sw, points[todo[next++]], quiet, 0)) break;
                ++failed;
            }
            // Requests from the other ranks.
            int flag = 0;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, tag_request, MPI_COMM_WORLD, &flag, &st);
            if (flag) {
                idle = false;
                long msg[2];
                MPI_Recv(msg, 2, MPI_LONG, st.MPI_SOURCE, tag_request, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                if (msg[0] >= 0 && msg[1] != 0) ++failed;
                long assign = -1;
                if (next < todo.size() && !mpi_stop)
                    assign = static_cast<long>(todo[next++]);
                else
                    ++stopped;
                MPI_Send(&assign, 1, MPI_LONG, st.MPI_SOURCE, tag_assign, MPI_COMM_WORLD);
            }
            if (idle) nap();
        }
        write_combined(sw, points);
        if (!quiet)
            std::fprintf(stderr, "staples sweep: done, %ld not ok; table in %s\n", failed,
                         (sw.out / "sweep.csv").string().c_str());
    } else {
        long msg[2] = {-1, 0};
        for (;;) {
            MPI_Send(msg, 2, MPI_LONG, 0, tag_request, MPI_COMM_WORLD);
            long assign = -1;
            MPI_Recv(&assign, 1, MPI_LONG, 0, tag_assign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            if (assign < 0) break;
            const Point& p = points[static_cast<std::size_t>(assign)];
            msg[0] = assign;
            msg[1] = 1;
            if (slot.start(sw, p, quiet, rank)) {
                std::optional<int> code;
                while (!(code = slot.poll(quiet, rank))) nap();
                msg[1] = *code;
            }
        }
    }
    // Everyone learns whether any point failed or was interrupted.
    long mine = rank == 0 ? failed : 0, total = 0;
    MPI_Allreduce(&mine, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    int stop = mpi_stop ? 1 : 0, any_stop = 0;
    MPI_Allreduce(&stop, &any_stop, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    if (any_stop) return 130;
    return total ? 3 : 0;
}

}  // namespace staples::cli
