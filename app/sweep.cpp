#include "sweep.hpp"
#include "sweep_grid.hpp"
#include "sweep_internal.hpp"

#include "staples/error.hpp"
#include "staples/team.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace staples::cli {
namespace {

namespace fs = std::filesystem;

int sweep_command(const SweepArgs& args) {
    const int modes = (args.point >= 0) + args.slurm + args.collect + args.mpi;
    if (modes > 1)
        throw InputError(located("--point", 0, "", "--point, --slurm, --collect and --mpi exclude each other"));
    if (args.submit && !args.slurm) throw InputError(located("--submit", 0, "", "goes with --slurm"));
    if (!args.sbatch.empty() && !args.slurm) throw InputError(located("--sbatch", 0, "", "goes with --slurm"));
    Sweep sw = read_sweep(args.file);
    if (args.jobs > 0) sw.jobs = args.jobs;
    if (sw.jobs <= 0 && !args.slurm) sw.jobs = available_cpus();
    if (args.threads > 0) sw.threads = args.threads;
    // Off this machine's share (a Slurm task, an MPI rank, one --point) a run has one
    // thread unless the file or --threads says otherwise.
    if (sw.threads <= 0 && (args.slurm || args.mpi || args.point >= 0 || args.collect)) sw.threads = 1;
    sw.rerun_stale = args.rerun_stale;
    const std::vector<Point> points = grid_points(sw);
    std::error_code ec;
    fs::create_directories(sw.out, ec);
    if (ec) throw InputError(located(sw.file, 0, "out", "cannot create " + sw.out.string() + ": " + ec.message()));
    if (args.point >= 0) {
        if (args.point >= static_cast<long>(points.size()))
            throw InputError(located("--point", 0, "",
                                     std::to_string(args.point) + " is past the grid's last point (" +
                                         std::to_string(points.size() - 1) + ")"));
        const Point& p = points[static_cast<std::size_t>(args.point)];
        if (args.dry_run) {
            // What --point K would do, run nothing.
            const PointState st = point_state(sw, p);
            std::printf("%s", p.name.c_str());
            for (const auto& o : p.overrides) std::printf(" --set %s", o.c_str());
            if (st.stale)
                std::printf("  # stale%s: %s\n",
                            sw.rerun_stale ? " (runs again from the start)" : ", not run without --rerun-stale",
                            st.why.c_str());
            else
                std::printf("  # %s\n", st.kind == PointState::finished      ? "finished: nothing to do"
                                        : st.kind == PointState::interrupted ? "resumes from its checkpoint"
                                                                             : "starts");
            return 0;
        }
        return run_point(sw, p, args.quiet);
    }
    // A stale point is refused before anything runs (--dry-run and --collect show it).
    if (!args.collect && !args.dry_run) refuse_stale(sw, points);
    if (args.slurm) return slurm_command(sw, points, args);
    if (args.collect) return collect_command(sw, points);
    if (args.mpi) return sweep_mpi(sw, points, args.quiet);
    return local_command(sw, points, args);
}

}  // namespace

void add_sweep_subcommand(CLI::App& app) {
    auto args = std::make_shared<SweepArgs>();
    CLI::App* sw =
        app.add_subcommand("sweep", "Run a grid of scenes (SWEEP.toml), resumably, and tabulate their summaries");
    sw->add_option("sweep", args->file, "Sweep file (TOML)")->required();
    sw->add_option("--jobs,-j", args->jobs,
                   "Runs at once (default: the file's jobs, else all cores; with --slurm the array's throttle)")
        ->check(CLI::Range(1, 1024));
    sw->add_option("--threads", args->threads,
                   "Threads of each run, pinned (default: the file's threads, else the CPUs shared among the runs "
                   "at once; with --slurm, --mpi or --point one)")
        ->check(CLI::Range(1, 1024));
    sw->add_option("--max-runs", args->max_runs, "Start at most this many runs now (the rest on a later call)")
        ->check(CLI::Range(0L, 1L << 40));
    sw->add_option("--point", args->point, "Run only point K of the grid (0-based, the grid's fixed order); idempotent")
        ->check(CLI::Range(0L, 1L << 40));
    sw->add_flag("--slurm", args->slurm, "Write OUT/sweep.sbatch, a Slurm job array over the unfinished points");
    sw->add_flag("--submit", args->submit, "With --slurm: submit it with sbatch and print the job id");
    sw->add_option("--sbatch", args->sbatch,
                   "With --slurm: an extra #SBATCH option, e.g. --sbatch=--time=4:00:00 (repeatable)")
        ->expected(1);
    sw->add_flag("--collect", args->collect,
                 "Write OUT/sweep.csv from the finished points; list the missing and failed ones");
    sw->add_flag("--mpi", args->mpi, "Under mpirun: hand the points out to the ranks; rank 0 writes sweep.csv");
    sw->add_flag(
        "--rerun-stale", args->rerun_stale,
        "Run again, from the start, the points whose directories hold a run of another identity (another scene, "
        "state file, seed or overrides); without it such a point is refused");
    sw->add_flag("--dry-run", args->dry_run, "List the runs still to do and their overrides; run nothing");
    sw->add_flag("--quiet,-q", args->quiet, "No progress lines");
    sw->callback([args]() { throw CLI::RuntimeError(sweep_command(*args)); });
}

}  // namespace staples::cli
