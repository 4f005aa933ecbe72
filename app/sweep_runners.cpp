// Running the grid's points: one point prepared, spawned as a child `staples run` and
// finished (sweep_grid.hpp), the local runner (`jobs` at a time) and the Slurm job array.
#include "sweep_grid.hpp"
#include "sweep_internal.hpp"

#include "staples/checkpoint_info.hpp"
#include "staples/error.hpp"
#include "staples/io.hpp"
#include "staples/team.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

namespace staples::cli {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> sweep_stop{false};
extern "C" void on_sweep_signal(int) { sweep_stop.store(true); }

// SIGINT and SIGTERM set sweep_stop and interrupt a blocking waitpid (no SA_RESTART), so
// that the sweep forwards them to its runs at once.
void catch_stop_signals() {
    struct sigaction sa {};
    sa.sa_handler = on_sweep_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

// The last line of a run's log that says what went wrong.
std::string error_line(const fs::path& log) {
    std::ifstream in(log);
    std::string line, found, last;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        last = line;
        if (line.find("error") != std::string::npos) found = line;
    }
    return found.empty() ? last : found;
}

void write_exit(const fs::path& dir, int code, const std::string& error) {
    nlohmann::json j;
    j["exit_code"] = code;
    j["status"] = code == 0 ? "ok" : code == 130 ? "interrupted" : "failed";
    j["error"] = error;
    write_file_atomic(dir / "exit.json", j.dump(2) + "\n");
}

}  // namespace

// Gets point p ready to run: its directory locked, its scene loaded (a bad value is
// recorded as the point's failure), statepoint.json written, and the command chosen: a
// fresh run, or a resume where the directory holds a checkpoint of this same point. A
// stale point (its directory holds a run of another identity) is refused, or with
// --rerun-stale started afresh (--overwrite removes the files the old run listed).
std::optional<PointLaunch> prepare_point(const Sweep& sw, const Point& p) {
    std::error_code ec;
    fs::create_directories(p.dir, ec);
    if (ec) throw InputError(located(sw.file, 0, "out", "cannot create " + p.dir.string() + ": " + ec.message()));
    auto lock = std::make_shared<DirLock>(DirLock::acquire(p.dir, sw.file));
    const PointState st = point_state(sw, p);
    if (st.stale && !sw.rerun_stale) throw InputError(located(sw.file, 0, "", stale_message(p, st)));
    const PointIdentity& id = point_identity(sw, p);
    auto fail = [&](const std::string& what) {
        const std::string msg = "staples: error: " + what;
        write_file_atomic(p.dir / "log.txt", msg + "\n");
        write_exit(p.dir, 1, msg);
        return std::nullopt;
    };
    if (!id.loaded) return fail(id.error);
    // A checkpoint of an unfinished run of this same point is resumed; a bad one fails
    // the point (it is kept, not overwritten).
    bool resume = false;
    if (!st.stale && fs::exists(p.dir / "checkpoint", ec)) {
        try {
            const fs::path ck = p.dir / "checkpoint";
            resume = !read_checkpoint_info(read_file(ck), ck.string()).complete;
        } catch (const InputError& e) {
            return fail(e.what());
        }
    }
    nlohmann::json sp;
    sp["point"] = p.index;
    sp["name"] = p.name;
    sp["sweep"] = fs::absolute(sw.file).lexically_normal().string();
    sp["scene"] = fs::absolute(sw.scene).lexically_normal().string();
    sp["scene_hash"] = id.scene_hash;
    nlohmann::json grid = nlohmann::json::object();
    for (std::size_t a = 0; a < sw.axes.size(); ++a) grid[sw.axes[a].name] = p.labels[a];
    sp["grid"] = grid;
    sp["overrides"] = id.overrides;
    sp["identity"] = {{"version", PointIdentity::format},
                      {"scene_hash", id.scene_hash},
                      {"state_hash", id.state_hash},
                      {"seed", id.seed},
                      {"overrides", id.overrides}};
    write_file_atomic(p.dir / "statepoint.json", sp.dump(2) + "\n");
    fs::remove(p.dir / "exit.json", ec);

    PointLaunch l;
    l.resume = resume;
    l.lock = lock;
    if (l.resume) {
        l.args = {"run", "--resume", p.dir.string()};
    } else {
        l.args = {"run", sw.scene.string()};
        for (const auto& s : id.overrides) {
            l.args.push_back("--set");
            l.args.push_back(s);
        }
        l.args.insert(l.args.end(), {"--out", p.dir.string()});
    }
    // A fresh start replaces what an unfinished (or stale) attempt left (--overwrite
    // removes only the files that run wrote); log.txt gets a progress line every 30 s.
    if (!l.resume) l.args.push_back("--overwrite");
    l.args.insert(l.args.end(), {"--quiet", "--progress", "always"});
    // Threads given pin the run's count; else it has its share (STAPLES_THREADS, set by
    // local_command), a maximum it adapts under.
    if (sw.threads > 0) l.args.insert(l.args.end(), {"--threads", std::to_string(sw.threads)});
    return l;
}

pid_t spawn_point(const Point& p, const PointLaunch& l) {
    std::vector<std::string> args = {"/proc/self/exe"};
    args.insert(args.end(), l.args.begin(), l.args.end());
    const std::string log = (p.dir / "log.txt").string();
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    // A resumed point appends to the log of its earlier part.
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | (l.resume ? O_APPEND : O_TRUNC), 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    // The child takes over the directory's lock: a descriptor of the same open file
    // (the lock belongs to it), named in its environment.
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e)
        if (std::strncmp(*e, lock_fd_env, std::strlen(lock_fd_env)) != 0 || (*e)[std::strlen(lock_fd_env)] != '=')
            env.push_back(*e);
    if (l.lock && l.lock->held()) {
        const int target = l.lock->fd() == 3 ? 4 : 3;
        posix_spawn_file_actions_adddup2(&fa, l.lock->fd(), target);
        env.push_back(std::string(lock_fd_env) + "=" + std::to_string(target));
    }
    std::vector<char*> envp;
    for (auto& e : env) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, dflt;
    sigemptyset(&none);
    sigemptyset(&dflt);
    sigaddset(&dflt, SIGINT);
    sigaddset(&dflt, SIGTERM);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &dflt);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, &attr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw std::runtime_error("cannot start `staples run` for " + p.name + ": " + std::strerror(rc));
    return pid;
}

int finish_point(const Point& p, int wait_status) {
    const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
    const std::string st = run_status(p.dir);
    // A run stopped by a signal checkpoints and says "interrupted": resumable, not failed.
    const int recorded = st == "ok" ? 0 : st == "interrupted" ? 130 : (code == 0 ? 1 : code);
    write_exit(p.dir, recorded, recorded == 0 || recorded == 130 ? std::string() : error_line(p.dir / "log.txt"));
    return recorded;
}

namespace {

// The indices as Slurm's --array takes them: "0-3,5,7-9".
std::string index_ranges(const std::vector<std::size_t>& idx) {
    std::string out;
    for (std::size_t i = 0; i < idx.size();) {
        std::size_t j = i;
        while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
        if (!out.empty()) out += ",";
        out += std::to_string(idx[i]);
        if (j > i) out += "-" + std::to_string(idx[j]);
        i = j + 1;
    }
    return out;
}

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string self_executable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("staples") : p.string();
}

}  // namespace

// OUT/sweep.sbatch: a job array over the unfinished points, each task one `--point`.
int slurm_command(const Sweep& sw, const std::vector<Point>& points, const SweepArgs& args) {
    std::vector<std::size_t> todo;
    for (const Point& p : points) {
        const PointState st = point_state(sw, p);
        if (st.kind != PointState::finished || st.stale) todo.push_back(p.index);
    }
    std::error_code ec;
    fs::create_directories(sw.out / "slurm", ec);
    if (ec)
        throw InputError(
            located(sw.file, 0, "out", "cannot create " + (sw.out / "slurm").string() + ": " + ec.message()));
    const fs::path script = sw.out / "sweep.sbatch";
    if (todo.empty()) {
        std::fprintf(stderr, "staples sweep: all %zu points are finished; nothing to submit\n", points.size());
        if (!args.collect) write_combined(sw, points);
        return 0;
    }
    const int throttle = args.jobs > 0 ? args.jobs : (sw.jobs > 0 ? sw.jobs : static_cast<int>(todo.size()));
    const std::string out = fs::absolute(sw.out).lexically_normal().string();
    const std::string file = fs::absolute(sw.file).lexically_normal().string();
    std::string name = fs::path(sw.file).stem().string();
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
    std::string t;
    t += "#!/bin/bash\n";
    t += "# Written by `staples sweep " + file + " --slurm`: one array task per unfinished point\n";
    t += "# (" + std::to_string(todo.size()) + " of " + std::to_string(points.size()) +
         "). Run that command again to resubmit what is still unfinished or failed;\n";
    t += "# finished points are skipped, interrupted ones resume from their checkpoint.\n";
    t += "#SBATCH --job-name=staples-" + name.substr(0, 40) + "\n";
    t += "#SBATCH --array=" + index_ranges(todo) + "%" + std::to_string(throttle) + "\n";
    t += "#SBATCH --ntasks=1\n";
    t += "#SBATCH --cpus-per-task=" + std::to_string(sw.threads) + "\n";
    t += "#SBATCH --output=" + out + "/slurm/%A_%a.log\n";
    t += "#SBATCH --open-mode=append\n";
    t += "# Two minutes before the time limit Slurm sends USR1: the point checkpoints, stops\n";
    t += "# and the task is requeued to resume. Preemption (SIGTERM) checkpoints too.\n";
    t += "#SBATCH --signal=B:USR1@120\n";
    t += "#SBATCH --requeue\n";
    for (const auto& o : args.sbatch) t += "#SBATCH " + o + "\n";
    t += "\n";
    t += "staples=" + shell_quote(self_executable()) + "\n";
    t += "\"$staples\" sweep " + shell_quote(file) + " --point \"$SLURM_ARRAY_TASK_ID\"" +
         (sw.rerun_stale ? " --rerun-stale" : "") + " &\n";
    t += "child=$!\n";
    t += "requeue=0\n";
    t += "trap 'requeue=1; kill -TERM \"$child\" 2>/dev/null' USR1\n";
    t += "trap 'kill -TERM \"$child\" 2>/dev/null' TERM INT\n";
    t += "# wait returns early when a trapped signal arrives: wait again until the point has stopped\n";
    t += "while :; do wait \"$child\"; rc=$?; kill -0 \"$child\" 2>/dev/null || break; done\n";
    t += "if [ \"$requeue\" = 1 ] && [ \"$rc\" = 130 ]; then\n";
    t += "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n";
    t += "fi\n";
    t += "exit \"$rc\"\n";
    write_file_atomic(script, t);
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add, ec);
    if (!args.quiet)
        std::fprintf(stderr, "staples sweep: wrote %s (%zu of %zu points, at most %d at once)\n",
                     script.string().c_str(), todo.size(), points.size(), throttle);
    if (!args.submit) return 0;
    const std::string cmd = "sbatch --parsable " + shell_quote(script.string());
    std::FILE* f = popen(cmd.c_str(), "r");
    if (!f) throw InputError(located("--submit", 0, "", "cannot run sbatch"));
    std::string reply;
    char buf[256];
    while (std::fgets(buf, sizeof buf, f)) reply += buf;
    const int rc = pclose(f);
    while (!reply.empty() && (reply.back() == '\n' || reply.back() == '\r')) reply.pop_back();
    if (rc != 0 || reply.empty())
        throw InputError(located("--submit", 0, "",
                                 "sbatch failed (exit " + std::to_string(WIFEXITED(rc) ? WEXITSTATUS(rc) : rc) + ")" +
                                     (reply.empty() ? std::string() : ": " + reply)));
    const std::string job = reply.substr(0, reply.find(';'));
    std::printf("%s\n", job.c_str());
    if (!args.quiet) std::fprintf(stderr, "staples sweep: submitted job array %s\n", job.c_str());
    return 0;
}

namespace {

// What --dry-run prints: each run still to do with its overrides, then the stale points
// left alone without --rerun-stale.
void print_dry_run(const Sweep& sw, const std::vector<const Point*>& todo,
                   const std::vector<std::pair<const Point*, std::string>>& stale) {
    auto why = [&](const Point* p) -> std::string {
        for (const auto& [q, w] : stale)
            if (q == p) return w;
        return "";
    };
    for (const Point* p : todo) {
        std::printf("%s", p->name.c_str());
        for (const auto& o : p->overrides) std::printf(" --set %s", o.c_str());
        if (const std::string w = why(p); !w.empty()) std::printf("  # stale: %s", w.c_str());
        std::printf("\n");
    }
    if (!sw.rerun_stale)
        for (const auto& [p, w] : stale)
            std::printf("%s  # stale, not run without --rerun-stale: %s\n", p->name.c_str(), w.c_str());
}

}  // namespace

int local_command(const Sweep& sw, const std::vector<Point>& points, const SweepArgs& args) {
    std::vector<const Point*> todo;
    std::vector<std::pair<const Point*, std::string>> stale;  // why, for --dry-run
    long skipped = 0;
    for (const Point& p : points) {
        const PointState st = point_state(sw, p);
        if (st.stale) stale.emplace_back(&p, st.why);
        if (st.kind == PointState::finished && !st.stale)
            ++skipped;
        else if (!st.stale || sw.rerun_stale)
            todo.push_back(&p);
    }
    if (args.max_runs >= 0 && static_cast<long>(todo.size()) > args.max_runs) todo.resize(args.max_runs);
    // Threads not given: each run at once has its share of the CPUs, as a maximum.
    const int at_once = std::max(1, std::min(sw.jobs, static_cast<int>(todo.size())));
    const int threads = sw.threads > 0 ? sw.threads : std::max(1, available_cpus() / at_once);
    if (sw.threads <= 0) setenv("STAPLES_THREADS", std::to_string(threads).c_str(), 1);
    if (!args.quiet) {
        const std::string each = std::to_string(threads) + (threads == 1 ? " thread" : " threads") + " each";
        if (stale.empty())
            std::fprintf(stderr, "staples sweep: %zu runs, %ld already done, %zu to run now, %d at once, %s\n",
                         points.size(), skipped, todo.size(), sw.jobs, each.c_str());
        else
            std::fprintf(stderr,
                         "staples sweep: %zu runs, %ld already done, %zu stale%s, %zu to run now, %d at once, %s\n",
                         points.size(), skipped, stale.size(), sw.rerun_stale ? " (run again from the start)" : "",
                         todo.size(), sw.jobs, each.c_str());
    }
    if (args.dry_run) {
        print_dry_run(sw, todo, stale);
        return 0;
    }

    catch_stop_signals();
    std::map<pid_t, std::pair<const Point*, PointLaunch>> running;
    std::size_t next = 0;
    long ran = 0, failed = 0;
    bool forwarded = false;
    while (next < todo.size() || !running.empty()) {
        if (sweep_stop.load() && !forwarded) {
            for (const auto& [pid, entry] : running) kill(pid, SIGTERM);
            forwarded = true;
        }
        while (!sweep_stop.load() && next < todo.size() && static_cast<int>(running.size()) < sw.jobs) {
            const Point* p = todo[next++];
            std::optional<PointLaunch> l;
            try {
                l = prepare_point(sw, *p);
            } catch (const InputError& e) {
                // Another process writes there (or it went stale meanwhile): left alone.
                ++failed;
                std::fprintf(stderr, "staples sweep: %s: not run: %s\n", p->name.c_str(), e.what());
                continue;
            }
            if (!l) {
                ++ran;
                ++failed;
                if (!args.quiet)
                    std::fprintf(stderr, "staples sweep: %s: failed: %s\n", p->name.c_str(),
                                 point_state(sw, *p).error.c_str());
                continue;
            }
            running.emplace(spawn_point(*p, *l), std::make_pair(p, *l));
            if (!args.quiet)
                std::fprintf(stderr, "staples sweep: %s %s\n", l->resume ? "resumed" : "started", p->name.c_str());
        }
        if (running.empty()) break;
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            break;
        }
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const Point* p = it->second.first;
        ++ran;
        const int code = finish_point(*p, status);
        running.erase(it);  // the point's lock goes with it, exit.json written
        if (code != 0) ++failed;
        if (!args.quiet) {
            const PointState st = point_state(sw, *p);
            std::fprintf(stderr, "staples sweep: %s: %s\n", p->name.c_str(),
                         code == 0     ? "ok"
                         : code == 130 ? "interrupted"
                                       : ("failed (exit " + std::to_string(code) + "): " + st.error).c_str());
        }
        write_combined(sw, points);
    }
    write_combined(sw, points);
    if (!args.quiet)
        std::fprintf(stderr, "staples sweep: ran %ld, skipped %ld, not ok %ld; table in %s\n", ran, skipped, failed,
                     (sw.out / "sweep.csv").string().c_str());
    if (sweep_stop.load()) return 130;
    return failed ? 3 : 0;
}

int run_point(const Sweep& sw, const Point& p, bool quiet) {
    const PointState st = point_state(sw, p);
    if (st.stale && !sw.rerun_stale) throw InputError(located(sw.file, 0, "", stale_message(p, st)));
    if (st.kind == PointState::finished && !st.stale) {
        if (!quiet)
            std::fprintf(stderr, "staples sweep: point %zu (%s) is finished; nothing to do\n", p.index, p.name.c_str());
        return 0;
    }
    const std::optional<PointLaunch> l = prepare_point(sw, p);
    if (!l) {
        std::fprintf(stderr, "staples sweep: point %zu (%s) failed: %s\n", p.index, p.name.c_str(),
                     point_state(sw, p).error.c_str());
        return 1;
    }
    if (!quiet)
        std::fprintf(stderr, "staples sweep: point %zu (%s): %s\n", p.index, p.name.c_str(),
                     l->resume ? "resuming" : "starting");
    catch_stop_signals();
    const pid_t pid = spawn_point(p, *l);
    bool forwarded = false;
    int status = 0;
    for (;;) {
        if (sweep_stop.load() && !forwarded) {
            kill(pid, SIGTERM);
            forwarded = true;
        }
        const pid_t r = waitpid(pid, &status, 0);
        if (r == pid) break;
        if (r < 0 && errno != EINTR) throw std::runtime_error("waitpid failed for " + p.name);
    }
    const int code = finish_point(p, status);
    if (!quiet)
        std::fprintf(stderr, "staples sweep: point %zu (%s): %s\n", p.index, p.name.c_str(),
                     code == 0     ? "ok"
                     : code == 130 ? "interrupted (run the same command to resume)"
                                   : ("failed: " + point_state(sw, p).error).c_str());
    return code;
}

#if !STAPLES_HAVE_MPI
int sweep_mpi(const Sweep&, const std::vector<Point>&, bool) {
    throw InputError(located("--mpi", 0, "", "this build has no MPI (install libopenmpi-dev and configure again)"));
}
#endif

}  // namespace staples::cli
