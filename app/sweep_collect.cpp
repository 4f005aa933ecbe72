// OUT/sweep.csv from the points' directories, and `staples sweep --collect`.
#include "sweep_grid.hpp"
#include "sweep_internal.hpp"

#include "staples/io.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace staples::cli {

namespace fs = std::filesystem;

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

}  // namespace staples::cli
