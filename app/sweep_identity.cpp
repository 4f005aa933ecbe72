// A point's identity and where it stands: finished, failed, interrupted, missing, and
// stale when its directory holds a run of another identity (sweep_grid.hpp).
#include "sweep_grid.hpp"
#include "sweep_internal.hpp"

#include "staples/checkpoint_info.hpp"
#include "staples/error.hpp"
#include "staples/io.hpp"
#include "staples/run.hpp"
#include "staples/scene.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

namespace staples::cli {

namespace fs = std::filesystem;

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

}  // namespace staples::cli
