#include "sweep.hpp"

#include "error.hpp"
#include "io.hpp"
#include "scene.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace staples::cli {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> sweep_stop{false};
extern "C" void on_sweep_signal(int) { sweep_stop.store(true); }

struct Axis {
    std::string name;                 // as written in [grid]
    std::vector<std::string> keys;    // scene keys it sets
    std::vector<std::string> values;  // TOML text of each value
};

struct Sweep {
    std::string file;
    fs::path scene;
    fs::path out;
    int jobs = 0;
    int threads = 1;
    std::vector<std::string> sets;
    std::vector<Axis> axes;
};

struct Point {
    std::string name;                        // directory name
    std::vector<std::string> labels;         // value per axis, as text
    std::vector<std::string> overrides;      // --set strings
    fs::path dir;
};

std::string toml_text(const toml::node& n) {
    std::ostringstream os;
    if (auto s = n.as_string()) os << '"' << s->get() << '"';
    else if (auto i = n.as_integer()) os << i->get();
    else if (auto f = n.as_floating_point()) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", f->get());
        std::string t = buf;
        if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stay a float in TOML
        os << t;
    } else if (auto b = n.as_boolean()) os << (b->get() ? "true" : "false");
    else n.visit([&os](const auto& v) { os << v; });
    return os.str();
}

std::string label_text(const toml::node& n) {
    if (auto s = n.as_string()) return s->get();
    if (auto f = n.as_floating_point()) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.6g", f->get());
        return buf;
    }
    return toml_text(n);
}

std::string sanitize(const std::string& s) {
    std::string out;
    for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') ? c : '_';
    return out;
}

Sweep parse_sweep(const std::string& text, const fs::path& path) {
    Sweep sw;
    sw.file = path.string();
    toml::table root;
    try {
        root = toml::parse(text, std::string_view(sw.file));
    } catch (const toml::parse_error& e) {
        throw InputError(located(sw.file, static_cast<int>(e.source().begin.line), "", std::string(e.description())));
    }
    auto fail = [&](const toml::node* n, const std::string& key, const std::string& msg) {
        throw InputError(located(sw.file, n ? static_cast<int>(n->source().begin.line) : 0, key, msg));
    };
    const std::vector<std::string> known = {"title", "description", "scene", "out", "jobs", "threads", "set", "alias", "grid"};
    for (auto&& [k, v] : root)
        if (std::find(known.begin(), known.end(), std::string(k.str())) == known.end())
            fail(&v, std::string(k.str()), "unknown key" + did_you_mean(std::string(k.str()), known));
    fs::path dir = path.parent_path();
    if (dir.empty()) dir = ".";
    auto string = [&](const char* key, bool required) -> std::string {
        const toml::node* n = root.get(key);
        if (!n) {
            if (required) fail(nullptr, key, "missing");
            return {};
        }
        auto s = n->as_string();
        if (!s || s->get().empty()) fail(n, key, "expected a non-empty string");
        return s->get();
    };
    auto integer = [&](const char* key, int lo, int hi) -> int {
        const toml::node* n = root.get(key);
        if (!n) return 0;
        auto i = n->as_integer();
        if (!i || i->get() < lo || i->get() > hi)
            fail(n, key, "expected an integer between " + std::to_string(lo) + " and " + std::to_string(hi));
        return static_cast<int>(i->get());
    };
    const fs::path scene = string("scene", true);
    sw.scene = scene.is_absolute() ? scene : dir / scene;
    const fs::path out = string("out", true);
    sw.out = out.is_absolute() ? out : dir / out;
    sw.jobs = integer("jobs", 1, 1024);
    sw.threads = integer("threads", 1, 1024);
    if (sw.threads == 0) sw.threads = 1;
    if (const toml::node* n = root.get("set")) {
        const toml::array* a = n->as_array();
        if (!a) fail(n, "set", "expected an array of \"key=value\" strings");
        for (const auto& e : *a) {
            auto s = e.as_string();
            if (!s || s->get().find('=') == std::string::npos) fail(&e, "set", "expected \"key=value\" strings");
            sw.sets.push_back(s->get());
        }
    }
    std::map<std::string, std::vector<std::string>> alias;
    if (const toml::node* n = root.get("alias")) {
        const toml::table* t = n->as_table();
        if (!t) fail(n, "alias", "expected a table");
        for (auto&& [k, v] : *t) {
            std::vector<std::string> keys;
            if (auto s = v.as_string()) keys.push_back(s->get());
            else if (auto a = v.as_array()) {
                for (const auto& e : *a) {
                    auto s = e.as_string();
                    if (!s) fail(&e, "alias." + std::string(k.str()), "expected scene keys as strings");
                    keys.push_back(s->get());
                }
            }
            if (keys.empty()) fail(&v, "alias." + std::string(k.str()), "expected a scene key or an array of them");
            alias[std::string(k.str())] = keys;
        }
    }
    const toml::node* g = root.get("grid");
    if (!g || !g->as_table() || g->as_table()->empty()) fail(g, "grid", "expected a non-empty table of value arrays");
    for (auto&& [k, v] : *g->as_table()) {
        Axis axis;
        axis.name = std::string(k.str());
        const std::string key = "grid." + axis.name;
        const toml::array* a = v.as_array();
        if (!a || a->empty()) fail(&v, key, "expected a non-empty array of values");
        for (const auto& e : *a) {
            if (e.is_array() || e.is_table()) fail(&e, key, "expected plain values (numbers, strings, booleans)");
            axis.values.push_back(toml_text(e));
        }
        auto it = alias.find(axis.name);
        axis.keys = it != alias.end() ? it->second : std::vector<std::string>{axis.name};
        // Labels for directory names.
        std::vector<std::string> labels;
        for (const auto& e : *a) labels.push_back(label_text(e));
        axis.values.insert(axis.values.end(), labels.begin(), labels.end());  // second half: labels
        sw.axes.push_back(std::move(axis));
    }
    return sw;
}

Sweep read_sweep(const fs::path& path) { return parse_sweep(read_file(path), path); }

std::vector<Point> grid_points(const Sweep& sw) {
    // A grid is the product of its axes: refuse one too large to be meant.
    double total = 1;
    for (const Axis& ax : sw.axes) total *= static_cast<double>(ax.values.size() / 2);
    if (total > 100000) throw InputError(located(sw.file, 0, "grid", "more than 100000 runs"));
    std::vector<Point> points;
    std::vector<std::size_t> index(sw.axes.size(), 0);
    for (;;) {
        Point p;
        std::string name;
        char num[16];
        std::snprintf(num, sizeof num, "%04zu", points.size());
        name = num;
        for (std::size_t a = 0; a < sw.axes.size(); ++a) {
            const Axis& ax = sw.axes[a];
            const std::size_t n = ax.values.size() / 2;
            const std::string& value = ax.values[index[a]];
            const std::string& label = ax.values[n + index[a]];
            for (const auto& key : ax.keys) p.overrides.push_back(key + "=" + value);
            p.labels.push_back(label);
            name += "_" + sanitize(ax.name) + "-" + sanitize(label);
        }
        p.name = name;
        p.dir = sw.out / name;
        points.push_back(std::move(p));
        // Odometer, last axis fastest.
        std::size_t a = sw.axes.size();
        while (a > 0) {
            --a;
            if (++index[a] < sw.axes[a].values.size() / 2) break;
            index[a] = 0;
            if (a == 0) return points;
        }
        if (sw.axes.empty()) return points;
    }
}

std::string run_status(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    if (!in) return "";
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_object() || !j.contains("status") || !j["status"].is_string()) return "";
    return j["status"].get<std::string>();
}

pid_t launch(const Sweep& sw, const Point& p) {
    std::vector<std::string> args = {"/proc/self/exe", "run", sw.scene.string()};
    for (const auto& s : sw.sets) { args.push_back("--set"); args.push_back(s); }
    for (const auto& s : p.overrides) { args.push_back("--set"); args.push_back(s); }
    // The point's directory is the sweep's: a run that did not finish is replaced (its
    // files removed first), and log.txt gets a progress line every 30 s.
    args.insert(args.end(), {"--out", p.dir.string(), "--quiet", "--progress", "always", "--overwrite", "--threads",
                             std::to_string(sw.threads)});
    std::error_code ec;
    fs::create_directories(p.dir, ec);
    const std::string log = (p.dir / "log.txt").string();
    // Resolve our own executable before forking ("/proc/self/exe" in the child is the same binary).
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) { dup2(fd, 1); dup2(fd, 2); close(fd); }
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv("/proc/self/exe", argv.data());
        std::fprintf(stderr, "staples sweep: cannot exec /proc/self/exe\n");
        _exit(127);
    }
    return pid;
}

// Last row of measurements.csv as column -> value.
std::map<std::string, std::string> last_measurement(const fs::path& dir) {
    std::map<std::string, std::string> out;
    std::ifstream in(dir / "measurements.csv");
    std::string header, line, last;
    if (!std::getline(in, header)) return out;
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    std::vector<std::string> h, v;
    auto split = [](const std::string& s, std::vector<std::string>& parts) {
        std::stringstream ss(s);
        std::string item;
        while (std::getline(ss, item, ',')) parts.push_back(item);
    };
    split(header, h);
    split(last, v);
    for (std::size_t k = 0; k < h.size() && k < v.size(); ++k) out[h[k]] = v[k];
    return out;
}

void write_combined(const Sweep& sw, const std::vector<Point>& points) {
    std::vector<std::map<std::string, std::string>> rows;
    std::set<std::string> obs_keys;
    for (const Point& p : points) {
        std::map<std::string, std::string> r;
        r["status"] = run_status(p.dir);
        std::ifstream in(p.dir / "summary.json");
        nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
        if (s.is_object() && s.contains("final")) {
            for (const char* k : {"phi", "strain", "time"})
                if (s["final"].contains(k)) r[std::string("final_") + k] = s["final"][k].dump();
        }
        const auto m = last_measurement(p.dir);
        for (const char* k : {"p", "z", "energy", "Pxy"})
            if (m.count(k)) r[std::string("final_") + k] = m.at(k);
        std::ifstream oin(p.dir / "observables.json");
        nlohmann::json o = nlohmann::json::parse(oin, nullptr, false);
        if (o.is_object())
            for (auto it = o.begin(); it != o.end(); ++it)
                if (it.value().is_number() || it.value().is_null()) {
                    r["obs_" + it.key()] = it.value().is_null() ? "nan" : it.value().dump();
                    obs_keys.insert("obs_" + it.key());
                }
        rows.push_back(std::move(r));
    }
    std::vector<std::string> cols = {"final_phi", "final_strain", "final_time", "final_p", "final_z", "final_energy", "final_Pxy"};
    cols.insert(cols.end(), obs_keys.begin(), obs_keys.end());
    std::string text = "run";
    for (const auto& ax : sw.axes) text += "," + ax.name;
    text += ",status";
    for (const auto& c : cols) text += "," + c;
    text += "\n";
    for (std::size_t i = 0; i < points.size(); ++i) {
        text += points[i].name;
        for (const auto& l : points[i].labels) text += "," + l;
        std::string st = rows[i]["status"];
        for (char& ch : st) if (ch == ',') ch = ';';
        text += "," + (st.empty() ? std::string("missing") : st);
        for (const auto& c : cols) text += "," + (rows[i].count(c) ? rows[i][c] : std::string("nan"));
        text += "\n";
    }
    write_file_atomic(sw.out / "sweep.csv", text);
}

struct SweepArgs {
    std::string file;
    int jobs = 0;
    long max_runs = -1;
    bool dry_run = false;
    bool quiet = false;
};

int sweep_command(const SweepArgs& args) {
    Sweep sw = read_sweep(args.file);
    if (args.jobs > 0) sw.jobs = args.jobs;
    if (sw.jobs <= 0) sw.jobs = std::max(1u, std::thread::hardware_concurrency());
    const std::vector<Point> points = grid_points(sw);
    // Every point is checked before anything runs, so a bad value fails fast.
    for (const Point& p : points) {
        std::vector<std::string> all = sw.sets;
        all.insert(all.end(), p.overrides.begin(), p.overrides.end());
        try {
            (void)load_scene(sw.scene, all);
        } catch (const InputError& e) {
            throw InputError(located(sw.file, 0, "run " + p.name, e.what()));
        }
    }
    std::error_code ec;
    fs::create_directories(sw.out, ec);
    if (ec) throw InputError(located(sw.file, 0, "out", "cannot create " + sw.out.string()));

    std::vector<const Point*> todo;
    long skipped = 0;
    for (const Point& p : points) {
        if (run_status(p.dir) == "ok") ++skipped;
        else todo.push_back(&p);
    }
    if (args.max_runs >= 0 && static_cast<long>(todo.size()) > args.max_runs) todo.resize(args.max_runs);
    if (!args.quiet)
        std::fprintf(stderr, "staples sweep: %zu runs, %ld already done, %zu to run now, %d at once\n", points.size(), skipped,
                     todo.size(), sw.jobs);
    if (args.dry_run) {
        for (const Point* p : todo) {
            std::printf("%s", p->name.c_str());
            for (const auto& o : p->overrides) std::printf(" --set %s", o.c_str());
            std::printf("\n");
        }
        return 0;
    }

    std::signal(SIGINT, on_sweep_signal);
    std::signal(SIGTERM, on_sweep_signal);
    std::map<pid_t, const Point*> running;
    std::size_t next = 0;
    long ran = 0, failed = 0;
    bool forwarded = false;
    while (next < todo.size() || !running.empty()) {
        if (sweep_stop.load() && !forwarded) {
            for (const auto& [pid, p] : running) kill(pid, SIGTERM);
            forwarded = true;
        }
        while (!sweep_stop.load() && next < todo.size() && static_cast<int>(running.size()) < sw.jobs) {
            const Point* p = todo[next++];
            running[launch(sw, *p)] = p;
            if (!args.quiet) std::fprintf(stderr, "staples sweep: started %s\n", p->name.c_str());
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
        const Point* p = it->second;
        running.erase(it);
        ++ran;
        const std::string st = run_status(p->dir);
        if (st != "ok") ++failed;
        if (!args.quiet)
            std::fprintf(stderr, "staples sweep: %s: %s\n", p->name.c_str(), st.empty() ? "no summary (see log.txt)" : st.c_str());
        write_combined(sw, points);
    }
    write_combined(sw, points);
    if (!args.quiet)
        std::fprintf(stderr, "staples sweep: ran %ld, skipped %ld, not ok %ld; table in %s\n", ran, skipped, failed,
                     (sw.out / "sweep.csv").string().c_str());
    if (sweep_stop.load()) return 130;
    return failed ? 3 : 0;
}

}  // namespace

std::size_t expand_sweep(const std::string& text, const std::string& file) {
    return grid_points(parse_sweep(text, file)).size();
}

void add_sweep_subcommand(CLI::App& app) {
    auto args = std::make_shared<SweepArgs>();
    CLI::App* sw = app.add_subcommand("sweep", "Run a grid of scenes (SWEEP.toml), resumably, and tabulate their summaries");
    sw->add_option("sweep", args->file, "Sweep file (TOML)")->required();
    sw->add_option("--jobs,-j", args->jobs, "Runs at once (default: the file's jobs, else all cores)")->check(CLI::Range(1, 1024));
    sw->add_option("--max-runs", args->max_runs, "Start at most this many runs now (the rest on a later call)")
        ->check(CLI::Range(0L, 1L << 40));
    sw->add_flag("--dry-run", args->dry_run, "List the runs still to do and their overrides; run nothing");
    sw->add_flag("--quiet,-q", args->quiet, "No progress lines");
    sw->callback([args]() { throw CLI::RuntimeError(sweep_command(*args)); });
}

}  // namespace staples::cli
