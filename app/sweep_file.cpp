// The sweep file: its keys read and checked, the base scene found, and the grid's
// points in their fixed order (sweep_grid.hpp).
#include "sweep.hpp"
#include "sweep_grid.hpp"
#include "sweep_internal.hpp"

#include "staples/error.hpp"
#include "staples/io.hpp"
#include "staples/scene_keys.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace staples::cli {

namespace fs = std::filesystem;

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

namespace {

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

// Throws InputError for the sweep file at n's line (0 without n), under `key`.
[[noreturn]] void fail_at(const Sweep& sw, const toml::node* n, const std::string& key, const std::string& msg) {
    throw InputError(located(sw.file, n ? static_cast<int>(n->source().begin.line) : 0, key, msg));
}

// `set`: the overrides applied to every run.
void read_set(const toml::table& root, Sweep& sw) {
    const toml::node* n = root.get("set");
    if (!n) return;
    const toml::array* a = n->as_array();
    if (!a) fail_at(sw, n, "set", "expected an array of \"key=value\" strings");
    for (const auto& e : *a) {
        auto s = e.as_string();
        if (!s || s->get().find('=') == std::string::npos) fail_at(sw, &e, "set", "expected \"key=value\" strings");
        sw.sets.push_back(s->get());
        sw.keys.push_back({s->get().substr(0, s->get().find('=')), static_cast<int>(e.source().begin.line), "set"});
    }
}

// `[alias]`: each short name with the scene keys it stands for.
std::map<std::string, std::vector<std::string>> read_alias(const toml::table& root, Sweep& sw) {
    std::map<std::string, std::vector<std::string>> alias;
    const toml::node* n = root.get("alias");
    if (!n) return alias;
    const toml::table* t = n->as_table();
    if (!t) fail_at(sw, n, "alias", "expected a table");
    for (auto&& [k, v] : *t) {
        std::vector<std::string> keys;
        if (auto s = v.as_string())
            keys.push_back(s->get());
        else if (auto a = v.as_array()) {
            for (const auto& e : *a) {
                auto s = e.as_string();
                if (!s) fail_at(sw, &e, "alias." + std::string(k.str()), "expected scene keys as strings");
                keys.push_back(s->get());
                sw.keys.push_back({s->get(), static_cast<int>(e.source().begin.line), "alias." + std::string(k.str())});
            }
        }
        if (auto s = v.as_string())
            sw.keys.push_back({s->get(), static_cast<int>(v.source().begin.line), "alias." + std::string(k.str())});
        if (keys.empty()) fail_at(sw, &v, "alias." + std::string(k.str()), "expected a scene key or an array of them");
        alias[std::string(k.str())] = keys;
    }
    return alias;
}

// `[grid]`: one axis per key, its values then their labels.
void read_grid(const toml::table& root, const std::map<std::string, std::vector<std::string>>& alias, Sweep& sw) {
    const toml::node* g = root.get("grid");
    if (!g || !g->as_table() || g->as_table()->empty())
        fail_at(sw, g, "grid", "expected a non-empty table of value arrays");
    for (auto&& [k, v] : *g->as_table()) {
        Axis axis;
        axis.name = std::string(k.str());
        const std::string key = "grid." + axis.name;
        const toml::array* a = v.as_array();
        if (!a || a->empty()) fail_at(sw, &v, key, "expected a non-empty array of values");
        for (const auto& e : *a) {
            if (e.is_array() || e.is_table())
                fail_at(sw, &e, key, "expected plain values (numbers, strings, booleans)");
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
    auto fail = [&](const toml::node* n, const std::string& key, const std::string& msg) { fail_at(sw, n, key, msg); };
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
    read_set(root, sw);
    const auto alias = read_alias(root, sw);
    read_grid(root, alias, sw);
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

std::size_t expand_sweep(const std::string& text, const std::string& file) {
    return grid_points(parse_sweep(text, file)).size();
}

}  // namespace staples::cli
