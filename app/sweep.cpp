#include "sweep.hpp"
#include "sweep_grid.hpp"

#include "staples/error.hpp"
#include "staples/io.hpp"
#include "staples/checkpoint_info.hpp"
#include "staples/scene.hpp"
#include "staples/team.hpp"
#include "staples/scene_keys.hpp"
#include "staples/run.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <spawn.h>
#include <sys/wait.h>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <thread>
#include <unistd.h>

namespace staples::cli {
namespace {

namespace fs = std::filesystem;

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

std::string toml_text(const toml::node& n) {
    std::ostringstream os;
    if (auto s = n.as_string())
        os << '"' << s->get() << '"';
    else if (auto i = n.as_integer())
        os << i->get();
    else if (auto f = n.as_floating_point()) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", f->get());
        std::string t = buf;
        if (t.find_first_of(".eEn") == std::string::npos) t += ".0";  // stay a float in TOML
        os << t;
    } else if (auto b = n.as_boolean())
        os << (b->get() ? "true" : "false");
    else
        n.visit([&os](const auto& v) { os << v; });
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

// "" when `key` names a scene key as --set takes it ("system.N", "stage.0.rate",
// "render.png"), else why not, with the nearest valid key.
std::string scene_key_problem(const std::string& key) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
        const std::size_t dot = key.find('.', start);
        parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    const bool indexed = parts.size() == 3 && parts[0] == "stage" && !parts[1].empty() &&
                         parts[1].find_first_not_of("0123456789") == std::string::npos;
    const std::string index = indexed ? parts[1] : "0";
    std::vector<std::string> candidates;
    std::string wanted;
    for (const SceneKey& k : scene_keys()) {
        const std::string section = k.section;
        if (section.empty())
            candidates.push_back(k.name);
        else if (section == "stage")
            candidates.push_back("stage." + index + "." + k.name);
        else
            candidates.push_back(section + "." + k.name);
    }
    if (parts.size() == 1 || parts.size() == 2 || indexed)
        if (std::find(candidates.begin(), candidates.end(), key) != candidates.end()) return "";
    if (parts.size() == 2 && parts[0] == "stage")
        return "unknown scene key (a stage key needs the stage's index, e.g. stage.0." + parts[1] + ")";
    return "unknown scene key" + did_you_mean(key, candidates);
}

}  // namespace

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
    const std::vector<std::string> known = {"title",   "description", "scene", "out", "jobs",
                                            "threads", "set",         "alias", "grid"};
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
    sw.scene_line = static_cast<int>(root.get("scene")->source().begin.line);
    const fs::path out = string("out", true);
    sw.out = (out.is_absolute() ? out : dir / out).lexically_normal();
    sw.jobs = integer("jobs", 1, 1024);
    sw.threads = integer("threads", 1, 1024);  // 0: not given (sweep_command decides)
    if (const toml::node* n = root.get("set")) {
        const toml::array* a = n->as_array();
        if (!a) fail(n, "set", "expected an array of \"key=value\" strings");
        for (const auto& e : *a) {
            auto s = e.as_string();
            if (!s || s->get().find('=') == std::string::npos) fail(&e, "set", "expected \"key=value\" strings");
            sw.sets.push_back(s->get());
            sw.keys.push_back({s->get().substr(0, s->get().find('=')), static_cast<int>(e.source().begin.line), "set"});
        }
    }
    std::map<std::string, std::vector<std::string>> alias;
    if (const toml::node* n = root.get("alias")) {
        const toml::table* t = n->as_table();
        if (!t) fail(n, "alias", "expected a table");
        for (auto&& [k, v] : *t) {
            std::vector<std::string> keys;
            if (auto s = v.as_string())
                keys.push_back(s->get());
            else if (auto a = v.as_array()) {
                for (const auto& e : *a) {
                    auto s = e.as_string();
                    if (!s) fail(&e, "alias." + std::string(k.str()), "expected scene keys as strings");
                    keys.push_back(s->get());
                    sw.keys.push_back(
                        {s->get(), static_cast<int>(e.source().begin.line), "alias." + std::string(k.str())});
                }
            }
            if (auto s = v.as_string())
                sw.keys.push_back({s->get(), static_cast<int>(v.source().begin.line), "alias." + std::string(k.str())});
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
        if (it == alias.end()) sw.keys.push_back({axis.name, static_cast<int>(v.source().begin.line), key});
        // Labels for directory names.
        std::vector<std::string> labels;
        for (const auto& e : *a) labels.push_back(label_text(e));
        axis.values.insert(axis.values.end(), labels.begin(), labels.end());  // second half: labels
        sw.axes.push_back(std::move(axis));
    }
    // Every scene key it sets must be one: found now, before any point runs.
    for (const KeyRef& k : sw.keys)
        if (const std::string problem = scene_key_problem(k.key); !problem.empty())
            throw InputError(located(sw.file, k.line, k.where, k.key + ": " + problem));
    return sw;
}

Sweep read_sweep(const fs::path& path) {
    Sweep sw = parse_sweep(read_file(path), path);
    // The base scene must be there before anything runs.
    std::error_code ec;
    errno = 0;
    std::ifstream in(sw.scene);
    if (fs::is_directory(sw.scene, ec) || !in)
        throw InputError(located(sw.file, sw.scene_line, "scene",
                                 "cannot read the base scene " + sw.scene.string() + ": " +
                                     (fs::is_directory(sw.scene, ec) ? std::string("it is a directory")
                                      : errno                        ? os_reason()
                                                                     : std::string("unreadable"))));
    return sw;
}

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
        p.index = points.size();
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

namespace {

std::string run_status(const fs::path& dir) {
    std::ifstream in(dir / "summary.json");
    if (!in) return "";
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_object() || !j.contains("status") || !j["status"].is_string()) return "";
    return j["status"].get<std::string>();
}

nlohmann::json read_json(const fs::path& path) {
    std::ifstream in(path);
    if (!in) return nlohmann::json();
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    return j.is_discarded() ? nlohmann::json() : j;
}

}  // namespace

namespace {

// A TOML value as text, floats in their shortest exact form (for comparing and messages).
std::string value_text(const toml::node& n) {
    if (auto f = n.as_floating_point()) {
        char buf[64];
        const auto r = std::to_chars(buf, buf + sizeof buf, f->get());
        std::string t(buf, r.ptr);
        if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
        return t;
    }
    if (n.is_array()) {
        std::string t = "[";
        bool first = true;
        for (const auto& e : *n.as_array()) {
            t += (first ? "" : ", ") + value_text(e);
            first = false;
        }
        return t + "]";
    }
    return toml_text(n);
}

// Every leaf of a scene as key path -> value text ("stage.0.rate" -> "0.01").
void flatten(const toml::node& n, const std::string& prefix, std::map<std::string, std::string>& out) {
    if (const toml::table* t = n.as_table()) {
        if (t->empty() && !prefix.empty()) out[prefix] = "{}";
        for (auto&& [k, v] : *t)
            flatten(v, prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str()), out);
    } else if (n.is_array_of_tables()) {
        std::size_t i = 0;
        for (const auto& e : *n.as_array()) flatten(e, prefix + "." + std::to_string(i++), out);
    } else {
        out[prefix] = value_text(n);
    }
}

// The keys in which a run's scene.toml differs from the scene as run now ("system.N: 64
// -> 32, ..."); "" when they are the same scene.
std::string scene_difference(const std::string& recorded, const std::string& now) {
    const std::size_t eol = recorded.find('\n');
    if (eol != std::string::npos && recorded.compare(eol + 1, std::string::npos, now + "\n") == 0) return "";
    std::map<std::string, std::string> a, b;
    try {
        flatten(toml::parse(recorded), "", a);
        flatten(toml::parse(now), "", b);
    } catch (const toml::parse_error&) {
        return "its scene.toml does not parse";
    }
    std::vector<std::string> changes;
    std::set<std::string> keys;
    for (const auto& [k, v] : a) keys.insert(k);
    for (const auto& [k, v] : b) keys.insert(k);
    for (const std::string& k : keys) {
        const auto x = a.find(k), y = b.find(k);
        const std::string from = x == a.end() ? "(unset)" : x->second, to = y == b.end() ? "(unset)" : y->second;
        if (from != to) changes.push_back(k + ": " + from + " -> " + to);
    }
    if (changes.empty()) return "";
    std::string text;
    for (std::size_t i = 0; i < changes.size() && i < 3; ++i) text += (i ? ", " : "") + changes[i];
    if (changes.size() > 3) text += ", and " + std::to_string(changes.size() - 3) + " more";
    return text;
}

std::string list_text(const std::vector<std::string>& v) {
    std::string t = "[";
    for (std::size_t i = 0; i < v.size(); ++i) t += (i ? ", " : "") + v[i];
    return t + "]";
}

bool holds_run(const fs::path& dir) {
    std::error_code ec;
    for (const char* f : {"manifest.json", "summary.json", "checkpoint", "scene.toml"})
        if (fs::exists(dir / f, ec)) return true;
    return false;
}

// Why the run in p's directory is not the run the sweep would make of p now; "" when it
// is (or when the directory holds no run). The run's own files decide (scene.toml, the
// manifest's hash of scene and state file), then statepoint.json's identity: a
// statepoint of an older staples (scene_hash and overrides only) is read as far as it goes.
std::string stale_reason(const Sweep& sw, const Point& p) {
    if (!holds_run(p.dir)) return "";
    const PointIdentity& now = point_identity(sw, p);
    if (!now.loaded) return "its scene no longer loads (" + now.error + ")";
    std::error_code ec;
    const nlohmann::json sp = read_json(p.dir / "statepoint.json");
    const nlohmann::json id = sp.is_object() && sp.contains("identity") ? sp["identity"] : nlohmann::json();
    const std::string scene_change = "its scene differs from what the sweep runs now (";
    if (fs::exists(p.dir / "scene.toml", ec)) {
        std::string text;
        try {
            text = read_file(p.dir / "scene.toml");
        } catch (const InputError& e) {
            return std::string("its scene.toml cannot be read (") + e.what() + ")";
        }
        if (const std::string d = scene_difference(text, now.as_run); !d.empty()) return scene_change + d + ")";
    } else if (sp.is_object() && sp.contains("scene_hash") && sp["scene_hash"] != now.scene_hash) {
        return scene_change + "scene hash " + sp["scene_hash"].dump() + " -> \"" + now.scene_hash + "\")";
    }
    if (id.is_object()) {
        if (!id.contains("version") || id["version"] != PointIdentity::format)
            return "its identity was recorded in format " +
                   (id.contains("version") ? id["version"].dump() : std::string("?")) +
                   " (this staples writes format " + std::to_string(PointIdentity::format) + ")";
        const std::string was = id.value("state_hash", std::string());
        if (was != now.state_hash)
            return was.empty() ? "it read no state file; the sweep's scene now reads one"
                   : now.state_hash.empty()
                       ? "it read a state file; the sweep's scene now reads none"
                       : "its state file's contents differ from the one the sweep reads now (hash " + was + " -> " +
                             now.state_hash + ")";
    }
    if (const std::optional<Manifest> m = [&]() -> std::optional<Manifest> {
            try {
                return read_manifest(p.dir);
            } catch (const InputError&) {
                return std::nullopt;
            }
        }()) {
        if (m->identity.seed != now.seed)
            return "its seed differs (" + std::to_string(m->identity.seed) + " -> " + std::to_string(now.seed) + ")";
        if (m->identity.hash != now.run_hash)
            return now.state_hash.empty()
                       ? "its manifest's run identity differs (scene hash " + m->identity.hash + " -> " + now.run_hash +
                             ")"
                       : "its state file's contents differ from the one the sweep reads now (run hash " +
                             m->identity.hash + " -> " + now.run_hash + ")";
    }
    if (id.is_object() && id.contains("seed") && id["seed"] != now.seed)
        return "its seed differs (" + id["seed"].dump() + " -> " + std::to_string(now.seed) + ")";
    const nlohmann::json& o = id.is_object() ? id : sp;
    if (o.is_object() && o.contains("overrides") && o["overrides"] != nlohmann::json(now.overrides)) {
        std::vector<std::string> was;
        if (o["overrides"].is_array())
            for (const auto& e : o["overrides"]) was.push_back(e.is_string() ? e.get<std::string>() : e.dump());
        return "its overrides differ (" + list_text(was) + " -> " + list_text(now.overrides) + ")";
    }
    return "";
}

}  // namespace

const PointIdentity& point_identity(const Sweep& sw, const Point& p) {
    if (p.identity) return *p.identity;
    auto id = std::make_shared<PointIdentity>();
    id->overrides = sw.sets;
    id->overrides.insert(id->overrides.end(), p.overrides.begin(), p.overrides.end());
    try {
        const Scene scene = load_scene(sw.scene, id->overrides);
        std::ostringstream os;
        os << scene.as_run;
        id->as_run = os.str();
        id->scene_hash = hex64(fnv1a64(id->as_run));
        id->seed = scene.seed;
        std::error_code ec;
        if (scene.state_file && fs::exists(*scene.state_file, ec))
            id->state_hash = hex64(fnv1a64(read_file(*scene.state_file)));
        id->run_hash = run_identity(scene).hash;
        id->loaded = true;
    } catch (const InputError& e) {
        id->error = e.what();
    }
    p.identity = id;
    return *id;
}

// Where a point stands, from the files in its directory (sweep_grid.hpp).
PointState point_state(const Sweep& sw, const Point& p) {
    PointState st;
    const fs::path& dir = p.dir;
    st.why = stale_reason(sw, p);
    st.stale = !st.why.empty();
    if (run_status(dir) == "ok") {
        st.kind = PointState::finished;
        return st;
    }
    const nlohmann::json e = read_json(dir / "exit.json");
    if (e.is_object() && e.value("exit_code", 0) != 0 && e.value("exit_code", 0) != 130) {
        st.kind = PointState::failed;
        st.exit_code = e.value("exit_code", 1);
        st.error = e.value("error", std::string());
        return st;
    }
    std::error_code ec;
    st.kind = fs::exists(dir / "checkpoint", ec) ? PointState::interrupted : PointState::missing;
    return st;
}

std::string stale_message(const Point& p, const PointState& st) {
    return "point " + std::to_string(p.index) + " (" + p.name + ") is stale: " + st.why +
           "; rerun it with --rerun-stale";
}

void refuse_stale(const Sweep& sw, const std::vector<Point>& points) {
    if (sw.rerun_stale) return;
    const Point* first = nullptr;
    PointState first_state;
    long stale = 0;
    for (const Point& p : points) {
        const PointState st = point_state(sw, p);
        if (!st.stale) continue;
        if (!first) {
            first = &p;
            first_state = st;
        }
        ++stale;
    }
    if (!first) return;
    std::string msg = stale_message(*first, first_state);
    if (stale > 1)
        msg +=
            " (" + std::to_string(stale) + " points are stale; `staples sweep " + sw.file + " --collect` lists them)";
    throw InputError(located(sw.file, 0, "", msg));
}

namespace {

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

}  // namespace

void write_combined(const Sweep& sw, const std::vector<Point>& points) {
    std::vector<std::map<std::string, std::string>> rows;
    std::set<std::string> obs_keys;
    for (const Point& p : points) {
        std::map<std::string, std::string> r;
        const PointState ps = point_state(sw, p);
        r["status"] = ps.stale                             ? "stale"
                      : ps.kind == PointState::finished    ? "ok"
                      : ps.kind == PointState::failed      ? "failed"
                      : ps.kind == PointState::interrupted ? "interrupted"
                                                           : "missing";
        if (ps.stale) {  // not the sweep's run now: no values from it
            rows.push_back(std::move(r));
            continue;
        }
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
    std::vector<std::string> cols = {"final_phi", "final_strain", "final_time", "final_p",
                                     "final_z",   "final_energy", "final_Pxy"};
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
        for (char& ch : st)
            if (ch == ',') ch = ';';
        text += "," + (st.empty() ? std::string("missing") : st);
        for (const auto& c : cols) text += "," + (rows[i].count(c) ? rows[i][c] : std::string("nan"));
        text += "\n";
    }
    write_file_atomic(sw.out / "sweep.csv", text);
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

struct SweepArgs {
    std::string file;
    int jobs = 0;
    int threads = 0;
    long max_runs = -1;
    long point = -1;
    bool dry_run = false;
    bool quiet = false;
    bool slurm = false;
    bool submit = false;
    bool collect = false;
    bool mpi = false;
    bool rerun_stale = false;
    std::vector<std::string> sbatch;
};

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

// sweep.csv, and the points that are not finished with their error lines.
int collect_command(const Sweep& sw, const std::vector<Point>& points) {
    write_combined(sw, points);
    long finished = 0;
    std::vector<std::string> lines;
    for (const Point& p : points) {
        const PointState st = point_state(sw, p);
        if (st.stale) {
            lines.push_back("stale: " + p.name + ": " + st.why + "; --rerun-stale runs it again");
            continue;
        }
        switch (st.kind) {
            case PointState::finished: ++finished; break;
            case PointState::failed:
                lines.push_back("failed (exit " + std::to_string(st.exit_code) + "): " + p.name + ": " + st.error);
                break;
            case PointState::interrupted: lines.push_back("interrupted (resumable): " + p.name); break;
            case PointState::missing: lines.push_back("missing: " + p.name); break;
        }
    }
    std::printf("%ld of %zu points finished; table in %s\n", finished, points.size(),
                (sw.out / "sweep.csv").string().c_str());
    for (const auto& l : lines) std::printf("  %s\n", l.c_str());
    return finished == static_cast<long>(points.size()) ? 0 : 3;
}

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

std::size_t expand_sweep(const std::string& text, const std::string& file) {
    return grid_points(parse_sweep(text, file)).size();
}

#if !STAPLES_HAVE_MPI
int sweep_mpi(const Sweep&, const std::vector<Point>&, bool) {
    throw InputError(located("--mpi", 0, "", "this build has no MPI (install libopenmpi-dev and configure again)"));
}
#endif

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
