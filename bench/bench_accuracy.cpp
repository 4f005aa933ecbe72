// Work-precision benchmark (issue 6): wall time and force evaluations against the error
// of the trajectory and of the observables at the end, for euler, heun and rk4 over a
// range of fixed steps and heun_adaptive over a range of tolerances, on three scenes of
// N = 256 staples:
//   relax    a heavily overlapping packing (random positions, no rejection, phi = 0.7),
//            relaxed for t = 50;
//   compress random sequential addition at phi = 0.2, compressed to 0.6 at eps = 1e-4
//            (two stages, 0.2 -> 0.45 "dilute" and 0.45 -> 0.6 "dense");
//   shear    a packing at phi = 0.55 sheared at gamma-dot = 1e-3 to strain 2.
// Every run goes through run_scene, so heun_adaptive is measured with the controller the
// CLI uses. Errors are against a reference run (rk4 at a small dt):
//   trajectory: max over staples of |r - r_ref| and of |theta - theta_ref| after a short
//     horizon (relax: t = 1 from the overlapping start; compress and shear: t = 10 from
//     the phi = 0.55 packing, under the scene's flow), where the reference is meaningful;
//   observables: |p - p_ref|, |<z> - <z>_ref|, |e - e_ref| at the end of the whole scene,
//     and the same for their means over the scene's measurement window (compress: the
//     dense stage phi >= 0.45; shear: the second half of the strain; relax: the second
//     half of the time), measured every 1/200 of the scene.
// The end state of a many-body run depends on every step: a different step size takes
// it down a different but equally valid path once contacts open and close in another
// order. The bench therefore also runs the reference from a start perturbed by 1e-9 D
// (and 1e-9 rad): its differences from the reference (method "floor") are the noise
// floor below which no observable error means anything.
//
//   ./build/bench/bench_accuracy [--quick] [--out docs/accuracy] [--scene relax|compress|shear] [--filter REGEX]
//                                [--seeds K] [--first-seed S] [--no-floor] [--reuse] [--dt-max A,B]
//   /usr/bin/python3 tools/plot_accuracy.py docs/accuracy
//
// The scenes' stages are read from bench/scenes/accuracy-{relax,compress,shear}.toml.
// --quick shortens them (compress at eps = 1e-3, shear to strain 0.2) and the dt
// range, and finishes in a few minutes. Starts are cached in the output directory under
// names holding every parameter of their builder (cache_name below).
//
// Ensemble mode (issue 17; "Ensemble mode" below):
//   ./build/bench/bench_accuracy --ensemble M [--scene compress|shear] [--out DIR] [--first-seed S]
//                                [--dts 0.02,0.03] [--tolerances 0.01,0.03:0.04] [--filter REGEX]
//                                [--set key=value]...
//   /usr/bin/python3 tools/plot_ensemble.py DIR
// runs bench/scenes/ensemble-{compress,shear}.toml from M seeds with Heun at dt = 0.01
// (the reference), Heun at each fixed step of --dts (default 0.02) and heun_adaptive at
// each tolerance of --tolerances (TOL:CAP: with integrator.dt_max = CAP), and writes
// DIR/ensemble_SCENE.csv (one row per run), DIR/ensemble_SCENE_summary.csv and
// DIR/ensemble_SCENE.md (the bias of each setting in standard errors).
#include "staples/error.hpp"
#include "staples/forces.hpp"
#include "staples/integrator.hpp"
#include "staples/io.hpp"
#include "staples/packing.hpp"
#include "staples/placement.hpp"
#include "staples/run.hpp"
#include "staples/scene.hpp"
#include "staples/stepper.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace staples;

namespace {

constexpr int N = 256;

struct Config {
    bool quick = false;
    fs::path out = "docs/accuracy";
    std::string only;
    std::string filter;  // regex on the setting's label, e.g. "heun dt=0.02$|heun_adaptive"
    int seeds = 1;       // independent starts per scene (first_seed, first_seed + 1, ...)
    int first_seed = 11;
    bool floor = true;           // run the noise floor (off with --no-floor)
    bool reuse = false;          // take the reference runs from DIR/runs when their scene is the same (--reuse)
    std::vector<double> dt_max;  // heun_adaptive caps to add (--dt-max 0.1,0.2)
    int ensemble = 0;            // --ensemble M: the ensemble mode, M starts per setting
    std::vector<double> tolerances{0.003, 0.01, 0.03, 0.1};  // heun_adaptive's in the ensemble (--tolerances)
    std::vector<double> tolerance_caps;  // their dt_max (TOL:CAP), 0: the default; as long as tolerances
    std::vector<double> dts{0.02};       // fixed Heun steps in the ensemble besides the reference (--dts)
    std::vector<std::string> overrides;  // --set key=value on the ensemble scenes
};

// One integrator setting.
struct Setting {
    Method method;
    double dt;            // fixed step, or the first step of heun_adaptive
    double tolerance;     // heun_adaptive only
    double dt_max = 0.0;  // heun_adaptive's cap; 0: the default (1)
    std::string label() const {
        std::ostringstream s;
        s << to_string(method) << (method == Method::heun_adaptive ? " tol=" : " dt=")
          << (method == Method::heun_adaptive ? tolerance : dt);
        if (dt_max > 0) s << " dt_max=" << dt_max;
        return s.str();
    }
};

struct Observables {
    double p = NAN, z = NAN, energy = NAN;
};

Observables observe(const State& s) {
    ForceField field(s.shape, 0.5);
    const ContactReport rep = field.report(s.position, s.theta, s.box());
    return {rep.pressure(), rep.mean_contact_number(), rep.energy / s.size()};
}

// The measurement rows of a run (measurements.csv).
struct Series {
    std::vector<double> t, phi, strain, p, z, energy;
};

Series read_series(const fs::path& path) {
    Series s;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);  // header: t,phi,strain,p,z,energy
    while (std::getline(in, line)) {
        std::istringstream row(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
        if (v.size() != 6) continue;
        s.t.push_back(v[0]);
        s.phi.push_back(v[1]);
        s.strain.push_back(v[2]);
        s.p.push_back(v[3]);
        s.z.push_back(v[4]);
        s.energy.push_back(v[5]);
    }
    return s;
}

struct Outcome {
    std::string status;
    Series series;
    double wall = 0.0;
    long evaluations = 0;
    long steps = 0;
    State final_state;
    nlohmann::json stages;
};

std::string num(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

// What a run left in dir: summary.json (a non-object when missing) and the
// measurement rows; the counters and stage table of the Outcome come from it.
nlohmann::json read_outputs(const fs::path& dir, Outcome& o) {
    std::ifstream in(dir / "summary.json");
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    o.series = read_series(dir / "measurements.csv");
    if (j.is_object()) {
        o.wall = j.value("wall_seconds", 0.0);
        o.evaluations = j.value("force_evaluations", 0L);
        o.steps = j.value("steps", 0L);
        if (j.contains("stages")) o.stages = j["stages"];
    }
    return j;
}

// A finished run of the same scene in dir (its scene.toml, below the comment line, is
// the scene as run), read back instead of run again; nothing when there is none.
std::optional<Outcome> reused(const fs::path& dir, const Scene& scene) {
    std::ifstream toml(dir / "scene.toml");
    std::string first, rest, line;
    if (!std::getline(toml, first)) return std::nullopt;
    while (std::getline(toml, line)) rest += line + "\n";
    std::ostringstream as_run;
    as_run << scene.as_run << "\n";
    if (rest != as_run.str() || !fs::exists(dir / "final.xyz")) return std::nullopt;
    Outcome o;
    const nlohmann::json j = read_outputs(dir, o);
    if (!j.is_object() || j.value("status", std::string()) != "ok") return std::nullopt;
    o.status = "ok";
    o.final_state = read_state(dir / "final.xyz");
    return o;
}

// Runs one scene text (stages given) with one setting through run_scene.
Outcome run(const Config& cfg, const std::string& system, const std::string& stages, const Setting& set,
            const std::string& tag, double every = 0.0, bool reference = false) {
    std::ostringstream text;
    const fs::path dir = cfg.out / "runs" / tag;
    text << "[system]\n"
         << system << "\n[integrator]\nmethod = \"" << to_string(set.method) << "\"\ndt = " << num(set.dt) << "\n";
    if (set.method == Method::heun_adaptive) text << "tolerance = " << num(set.tolerance) << "\n";
    if (set.dt_max > 0) text << "dt_max = " << num(set.dt_max) << "\n";
    text << stages << "\n[output]\ndir = \"" << fs::absolute(dir).string()
         << "\"\ncolumns = [\"t\", \"phi\", \"strain\", \"p\", \"z\", \"energy\"]\ncheckpoint_every = 0\nevery = "
         << num(every) << "\n";
    Scene scene = parse_scene(text.str(), tag, fs::current_path());
    if (cfg.reuse && reference) {
        if (auto o = reused(dir, scene)) return *o;
    }
    RunOptions options;
    const RunSummary sum = run_scene(scene, options);
    Outcome o;
    read_outputs(dir, o);
    o.status = sum.status;
    o.wall = sum.wall_seconds;
    o.evaluations = sum.force_evaluations;
    o.steps = sum.steps;
    o.final_state = sum.final_state;
    return o;
}

// Largest position and angle difference between two states of the same staples
// (positions compared through the nearest image).
std::pair<double, double> difference(const State& a, const State& b) {
    if (a.size() != b.size()) return {INFINITY, INFINITY};
    double dr = 0.0, dth = 0.0;
    const Box box = b.box();
    for (int i = 0; i < a.size(); ++i) {
        dr = std::max(dr, box.nearest_image(a.position[i] - b.position[i]).norm());
        dth = std::max(dth, std::abs(a.theta[i] - b.theta[i]));
    }
    return {dr, dth};
}

// The three builders of the bench's starts, each with every parameter it depends on, so
// that a cached start is named by all of them (as bench_engine names its packings with
// packing_cache_name): a changed parameter, shape or builder never reuses an old file.
struct Builder {
    std::string kind;  // "overlapping", "rsa" or "compressed"
    double A = 4.0;
    DragModel drag = DragModel::thin_rod;
    int N = 256;
    double phi = 0.2;
    std::uint64_t seed = 11;
    double rate = 2e-3;        // compressed only
    double relax_time = 20.0;  // compressed only
};

// Bumped when the overlapping builder in build() changes (random_sequential_addition and
// compressed_packing are versioned by packing.hpp's compressed_packing_version, which
// covers the RSA start they share).
constexpr int overlapping_version = 1;

PackingRecipe recipe(const Builder& b) {
    PackingRecipe r;
    r.A = b.A;
    r.drag = b.drag;
    r.N = b.N;
    r.phi = b.phi;
    r.seed = b.seed;
    r.rate = b.rate;
    r.relax_time = b.relax_time;
    return r;
}

std::string cache_name(const Builder& b) {
    if (b.kind == "compressed") {
        // packing_cache_name's name, marked for the clock set back to 0 (build()).
        std::string name = packing_cache_name(recipe(b));
        return name.insert(name.size() - 4, "_clock0");
    }
    char name[256];
    const int version = b.kind == "rsa" ? compressed_packing_version : overlapping_version;
    std::snprintf(name, sizeof name, "%s_v%d_A%.17g_%s_N%d_phi%.17g_seed%llu.xyz", b.kind.c_str(), version, b.A,
                  to_string(b.drag).c_str(), b.N, b.phi, static_cast<unsigned long long>(b.seed));
    return name;
}

State build(const Builder& b) {
    const StapleShape shape = StapleShape::make(b.A, b.drag);
    if (b.kind == "rsa") return random_sequential_addition(shape, b.N, b.phi, b.seed);
    if (b.kind == "compressed") {
        // RSA at 0.2, compressed with Heun (dt = 0.02) at `rate` to phi and relaxed for
        // `relax_time`; the clock starts again at 0.
        State s = staples::compressed_packing(shape, b.N, b.phi, b.seed, b.rate, b.relax_time);
        s.time = 0.0;
        return s;
    }
    // Random positions and angles with no rejection: a heavily overlapping start.
    State s;
    s.shape = shape;
    s.L = s.shape.box_side(b.N, b.phi);
    std::mt19937_64 rng(b.seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < b.N; ++i) {
        s.position.emplace_back((u(rng) - 0.5) * s.L, (u(rng) - 0.5) * s.L);
        s.theta.push_back(2.0 * 3.14159265358979323846 * u(rng));
    }
    s.wrap_positions();
    return s;
}

// The builder's start, from cfg.out/cache_name(b) when that exists, else built and
// written there.
fs::path cached(const Config& cfg, const Builder& b) {
    const fs::path path = cfg.out / cache_name(b);
    if (!fs::exists(path)) write_state(path, build(b));
    return fs::absolute(path);
}

// The same state with every coordinate moved by up to 1e-9 (D or rad): the start of the
// noise-floor run.
fs::path perturbed(const fs::path& path) {
    State s = read_state(path);
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(-1e-9, 1e-9);
    for (int i = 0; i < s.size(); ++i) {
        s.position[i] += Eigen::Vector2d(u(rng), u(rng));
        s.theta[i] += u(rng);
    }
    s.wrap_positions();
    fs::path out = path;
    out.replace_extension(".perturbed.xyz");
    write_state(out, s);
    return out;
}

struct SceneDef {
    std::string name;
    std::uint64_t seed = 11;
    fs::path start;              // state file of the full scene
    std::string stages;          // [[stage]] tables of the full scene
    double duration = 0.0;       // of the full scene (sets the measurement cadence)
    std::string horizon_system;  // start of the trajectory-error run
    std::string horizon_stages;
    double horizon = 0.0;
    // The measurement window: rows with column(row) >= from.
    std::vector<double> Series::*column = &Series::t;
    double from = 0.0;
};

// The [[stage]] tables of a scene file in bench/scenes (with overrides, e.g. the quick
// rates), as text for the runs' scenes, and their length in time from `start`.
struct FileStages {
    std::string text;
    double duration = 0.0;
    // The first stage as a leg of fixed length `horizon`: the trajectory-error run.
    std::string horizon(double length) const { return horizon_head + "duration = " + num(length) + "\n"; }
    std::string horizon_head;
};

FileStages stages_from(const std::string& file, const std::vector<std::string>& overrides, const fs::path& start) {
    const Scene scene = load_scene(fs::path(STAPLES_BENCH_SCENES) / file, overrides);
    toml::table stages;
    stages.insert("stage", *scene.as_run["stage"].as_array());
    std::ostringstream text;
    text << stages << "\n";
    FileStages out;
    out.text = text.str();
    for (const Leg& leg : scene_legs(scene, read_state(start))) out.duration += leg.duration;
    const Stage& first = scene.stages.front();
    out.horizon_head = "[[stage]]\nprotocol = \"" +
                       std::string(first.protocol == Protocol::relax      ? "relax"
                                   : first.protocol == Protocol::compress ? "compress"
                                                                          : "shear") +
                       "\"\n" +
                       (first.protocol == Protocol::relax ? std::string() : "rate = " + num(first.rate) + "\n");
    return out;
}

std::vector<Setting> settings(const Config& cfg) {
    std::vector<Setting> out;
    const std::vector<double> dts =
        cfg.quick ? std::vector<double>{0.005, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.14, 0.2}
                  : std::vector<double>{0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.1, 0.14, 0.2};
    for (Method m : {Method::euler, Method::heun, Method::rk4})
        for (double dt : dts) out.push_back({m, dt, 0.0});
    for (double tol : {1e-3, 3e-3, 1e-2, 3e-2, 1e-1, 3e-1}) {
        out.push_back({Method::heun_adaptive, 0.02, tol});
        for (double cap : cfg.dt_max) out.push_back({Method::heun_adaptive, 0.02, tol, cap});
    }
    if (!cfg.filter.empty()) {
        const std::regex re(cfg.filter);
        std::erase_if(out, [&](const Setting& s) { return !std::regex_search(s.label(), re); });
    }
    return out;
}

// Means of p, <z> and e over the window rows of a run.
Observables window_mean(const SceneDef& sc, const Series& s) {
    const std::vector<double>& col = s.*sc.column;
    double p = 0, z = 0, e = 0;
    int n = 0;
    for (std::size_t k = 0; k < col.size(); ++k) {
        if (col[k] < sc.from - 1e-9) continue;
        p += s.p[k];
        z += s.z[k];
        e += s.energy[k];
        ++n;
    }
    if (n == 0) return {};
    return {p / n, z / n, e / n};
}

// One CSV row: errors against the reference at the end and over the window.
void write_row(std::ofstream& csv, const std::string& scene, std::uint64_t seed, const std::string& method,
               const Setting& set, const Outcome& f, const std::string& status, double dr, double dth,
               const Observables& o, const Observables& ref, const Observables& m, const Observables& ref_m,
               const std::string& dt_means, const std::string& dt_ranges) {
    csv << scene << "," << seed << "," << method << "," << set.dt << "," << set.tolerance << "," << set.dt_max << ","
        << f.wall << "," << f.evaluations << "," << f.steps << ",\"" << status << "\"," << num(dr) << "," << num(dth)
        << "," << num(o.p) << "," << num(o.z) << "," << num(o.energy) << "," << num(std::abs(o.p - ref.p)) << ","
        << num(std::abs(o.z - ref.z)) << "," << num(std::abs(o.energy - ref.energy)) << ","
        << num(std::abs(m.p - ref_m.p)) << "," << num(std::abs(m.z - ref_m.z)) << ","
        << num(std::abs(m.energy - ref_m.energy)) << "," << dt_means << "," << dt_ranges << "\n";
    csv.flush();
}

void bench_scene(const Config& cfg, const SceneDef& sc, std::ofstream& csv) {
    std::cerr << "== " << sc.name << " (seed " << sc.seed << ")\n";
    const double ref_dt_traj = 0.0025;
    const double ref_dt_full = cfg.quick ? 0.005 : (sc.name == "relax" ? 0.005 : 0.01);
    const double every = sc.duration / 200.0;
    const std::string system = "state = \"" + sc.start.string() + "\"\n";
    const Setting ref_traj{Method::rk4, ref_dt_traj, 0.0}, ref_full{Method::rk4, ref_dt_full, 0.0};
    const std::string base = sc.name + (sc.seed == 11 ? std::string() : "_seed" + std::to_string(sc.seed));
    const Outcome rt = run(cfg, sc.horizon_system, sc.horizon_stages, ref_traj, base + "_ref_horizon", 0.0, true);
    const Outcome rf = run(cfg, system, sc.stages, ref_full, base + "_ref", every, true);
    const Outcome fl = cfg.floor ? run(cfg, "state = \"" + perturbed(sc.start).string() + "\"\n", sc.stages, ref_full,
                                       base + "_floor", every, true)
                                 : rf;
    if (rt.status != "ok" || rf.status != "ok" || fl.status != "ok") {
        std::cerr << "reference failed: " << rt.status << " / " << rf.status << " / " << fl.status << "\n";
        return;
    }
    const Observables ref = observe(rf.final_state), ref_m = window_mean(sc, rf.series);
    std::cerr << "reference (rk4 dt=" << ref_dt_full << "): p=" << ref.p << " z=" << ref.z << " e=" << ref.energy
              << " wall=" << rf.wall << " s\n";
    write_row(csv, sc.name, sc.seed, "reference_rk4", ref_full, rf, "ok", 0, 0, ref, ref, ref_m, ref_m, "", "");
    const Observables fo = observe(fl.final_state), fm = window_mean(sc, fl.series);
    if (cfg.floor) write_row(csv, sc.name, sc.seed, "floor", ref_full, fl, "ok", NAN, NAN, fo, ref, fm, ref_m, "", "");
    if (cfg.floor)
        std::fprintf(
            stderr, "%-24s |dp| %-10.3g |dz| %-8.3g |de| %-10.3g  window: |dp| %-10.3g |dz| %-8.3g |de| %-10.3g\n",
            "floor (1e-9 perturbed)", std::abs(fo.p - ref.p), std::abs(fo.z - ref.z), std::abs(fo.energy - ref.energy),
            std::abs(fm.p - ref_m.p), std::abs(fm.z - ref_m.z), std::abs(fm.energy - ref_m.energy));
    Method unstable_from = Method::heun_adaptive;
    bool skip = false;
    for (const Setting& set : settings(cfg)) {
        if (set.method != unstable_from) skip = false;
        if (skip) continue;
        // An rk4 run at or below the reference's step is the reference.
        if (set.method == Method::rk4 && set.dt <= ref_dt_full) continue;
        std::ostringstream tag;
        tag << base << "_" << to_string(set.method) << "_"
            << (set.method == Method::heun_adaptive ? set.tolerance : set.dt);
        if (set.dt_max > 0) tag << "_dtmax" << set.dt_max;
        const Outcome h = run(cfg, sc.horizon_system, sc.horizon_stages, set, tag.str() + "_horizon");
        const Outcome f = run(cfg, system, sc.stages, set, tag.str(), every);
        const bool ok = h.status == "ok" && f.status == "ok";
        const auto [dr, dth] =
            h.status == "ok" ? difference(h.final_state, rt.final_state) : std::pair<double, double>{NAN, NAN};
        const Observables o = f.status == "ok" ? observe(f.final_state) : Observables{};
        const Observables m = f.status == "ok" ? window_mean(sc, f.series) : Observables{};
        // Step sizes per stage (heun_adaptive): dt_mean of each stage, ';'-separated.
        std::string dt_means, dt_ranges;
        for (const auto& st : f.stages) {
            dt_means += (dt_means.empty() ? "" : ";") + num(st.value("dt_mean", 0.0));
            dt_ranges +=
                (dt_ranges.empty() ? "" : ";") + num(st.value("dt_min", 0.0)) + "-" + num(st.value("dt_max", 0.0));
        }
        std::string status = ok ? "ok" : (f.status != "ok" ? f.status : h.status);
        std::replace(status.begin(), status.end(), ',', ';');
        std::replace(status.begin(), status.end(), '"', '\'');
        write_row(csv, sc.name, sc.seed, to_string(set.method), set, f, status, dr, dth, o, ref, m, ref_m, dt_means,
                  dt_ranges);
        std::fprintf(stderr,
                     "%-24s wall %8.2f s  evals %9ld  traj dr %-10.3g |dp| %-10.3g |dz| %-8.3g  window: |dp| %-10.3g "
                     "|dz| %-8.3g %s\n",
                     set.label().c_str(), f.wall, f.evaluations, dr, std::abs(o.p - ref.p), std::abs(o.z - ref.z),
                     std::abs(m.p - ref_m.p), std::abs(m.z - ref_m.z), ok ? "" : status.c_str());
        // Past the stability limit every larger dt of this method fails too.
        if (!ok && set.method != Method::heun_adaptive) {
            skip = true;
            unstable_from = set.method;
        }
    }
}

// ---------------------------------------------------------------------------------------
// Ensemble mode (--ensemble M, issue 17). A chaotic run started twice takes two different,
// equally valid paths, so a step size is judged by the statistics of many starts: every
// setting runs the scene of bench/scenes/ensemble-{compress,shear}.toml from M starts
// (system.seed = first_seed ... first_seed + M - 1; the scene builds its own start by random
// sequential addition and runs its preparation with the integrator under test too), and
// the window means of [observables] (observables.json: p, <z>, S2, theta2, omega-bar /
// gamma-dot in shear, energy per staple) are compared with the reference's (Heun at
// dt = 0.01): z = (mean_method - mean_ref) / sqrt(sd_method^2 / M + sd_ref^2 / M), the
// difference of the ensemble means in units of its standard error combined from both
// ensembles. A setting is "unbiased" when |z| <= 2 for every observable. Because every
// setting runs from the same M seeds, the paired z (the mean of the per-seed differences
// over its standard error) is written beside it; the unbiased verdict uses the combined z.
// Finished runs in DIR/runs (same scene as run, status ok) are read back, not run again,
// so an interrupted ensemble continues where it stopped.

struct EnsembleSetting {
    Method method;
    double dt;
    double tolerance = 0.0;
    double dt_max = 0.0;  // heun_adaptive's cap; 0: the scene's (default 1)
    std::string label() const {
        std::ostringstream s;
        if (method == Method::heun_adaptive)
            s << "heun_adaptive tol=" << tolerance;
        else
            s << to_string(method) << " dt=" << dt;
        if (dt_max > 0) s << " dt_max=" << dt_max;
        return s.str();
    }
    // The run's directory name; an uncapped setting keeps the name it had before caps existed.
    std::string tag() const {
        std::ostringstream s;
        s << to_string(method) << "_" << (method == Method::heun_adaptive ? tolerance : dt);
        if (dt_max > 0) s << "_dtmax" << dt_max;
        return s.str();
    }
};

// The observables compared, with their observables.json keys.
const std::vector<std::pair<std::string, std::string>>& ensemble_observables() {
    static const std::vector<std::pair<std::string, std::string>> obs = {{"p", "p"},
                                                                         {"z", "z"},
                                                                         {"S2", "S2"},
                                                                         {"theta2_deg", "theta2_deg"},
                                                                         {"omega_over_rate", "omega_bar_over_rate"},
                                                                         {"energy", "energy"}};
    return obs;
}

struct EnsembleRun {
    std::uint64_t seed = 0;
    std::string status;
    double wall = 0.0;
    long evaluations = 0, steps = 0;
    std::vector<double> obs;  // in the order of ensemble_observables(); NaN where absent
};

EnsembleRun ensemble_run(const Config& cfg, const fs::path& file, const std::string& scene_name,
                         const EnsembleSetting& set, std::uint64_t seed) {
    const fs::path dir =
        fs::absolute(cfg.out / "runs" / ("ensemble_" + scene_name + "_" + set.tag() + "_seed" + std::to_string(seed)));
    std::vector<std::string> overrides = cfg.overrides;
    overrides.push_back("integrator.method=" + to_string(set.method));
    overrides.push_back("integrator.dt=" + num(set.dt));
    if (set.method == Method::heun_adaptive) overrides.push_back("integrator.tolerance=" + num(set.tolerance));
    if (set.dt_max > 0) overrides.push_back("integrator.dt_max=" + num(set.dt_max));
    overrides.push_back("system.seed=" + std::to_string(seed));
    overrides.push_back("output.dir=\"" + dir.string() + "\"");
    Scene scene = load_scene(file, overrides);
    EnsembleRun r;
    r.seed = seed;
    if (auto o = reused(dir, scene)) {
        r.status = "ok";
        r.wall = o->wall;
        r.evaluations = o->evaluations;
        r.steps = o->steps;
    } else {
        RunOptions options;
        const RunSummary sum = run_scene(scene, options);
        r.status = sum.status;
        r.wall = sum.wall_seconds;
        r.evaluations = sum.force_evaluations;
        r.steps = sum.steps;
    }
    std::ifstream in(dir / "observables.json");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    for (const auto& [name, key] : ensemble_observables()) {
        double v = NAN;
        if (r.status == "ok" && j.is_object() && j.contains(key) && j[key].is_number()) v = j[key].get<double>();
        r.obs.push_back(v);
    }
    return r;
}

struct MeanSd {
    double mean = NAN, sd = NAN;
    int n = 0;
};

MeanSd mean_sd(const std::vector<double>& v) {
    MeanSd m;
    double s = 0.0;
    for (double x : v)
        if (std::isfinite(x)) {
            s += x;
            ++m.n;
        }
    if (m.n == 0) return m;
    m.mean = s / m.n;
    if (m.n < 2) return m;
    double q = 0.0;
    for (double x : v)
        if (std::isfinite(x)) q += (x - m.mean) * (x - m.mean);
    m.sd = std::sqrt(q / (m.n - 1));
    return m;
}

int ensemble_scene(const Config& cfg, const std::string& scene_name) {
    const fs::path file = fs::path(STAPLES_BENCH_SCENES) / ("ensemble-" + scene_name + ".toml");
    std::vector<EnsembleSetting> sets = {{Method::heun, 0.01}};
    for (double dt : cfg.dts)
        if (dt != 0.01) sets.push_back({Method::heun, dt});
    for (std::size_t k = 0; k < cfg.tolerances.size(); ++k)
        sets.push_back({Method::heun_adaptive, 0.02, cfg.tolerances[k],
                        k < cfg.tolerance_caps.size() ? cfg.tolerance_caps[k] : 0.0});
    if (!cfg.filter.empty()) {
        // The reference always runs; the filter picks among the others.
        const std::regex re(cfg.filter);
        std::erase_if(sets, [&](const EnsembleSetting& s) {
            return !(s.method == Method::heun && s.dt == 0.01) && !std::regex_search(s.label(), re);
        });
    }
    const auto& obs = ensemble_observables();
    const std::string stem = "ensemble_" + scene_name;
    std::ofstream csv(cfg.out / (stem + ".csv"));
    csv << "scene,seed,method,dt,tolerance,dt_max,wall_s,force_evaluations,steps,status";
    for (const auto& o : obs) csv << "," << o.first;
    csv << "\n";
    // Seeds outer, settings inner: the settings alternate, so a change of the machine's
    // load falls on all of them alike.
    std::vector<std::vector<EnsembleRun>> runs(sets.size());
    std::cerr << "== ensemble " << scene_name << ": " << cfg.ensemble << " starts from seed " << cfg.first_seed << ", "
              << file.string() << "\n";
    for (int k = 0; k < cfg.ensemble; ++k) {
        const auto seed = static_cast<std::uint64_t>(cfg.first_seed + k);
        for (std::size_t i = 0; i < sets.size(); ++i) {
            const EnsembleRun r = ensemble_run(cfg, file, scene_name, sets[i], seed);
            runs[i].push_back(r);
            std::string status = r.status;
            std::replace(status.begin(), status.end(), ',', ';');
            std::replace(status.begin(), status.end(), '"', '\'');
            csv << scene_name << "," << seed << "," << to_string(sets[i].method) << "," << sets[i].dt << ","
                << sets[i].tolerance << "," << sets[i].dt_max << "," << r.wall << "," << r.evaluations << "," << r.steps
                << ",\"" << status << "\"";
            for (double v : r.obs) csv << "," << num(v);
            csv << "\n";
            csv.flush();
            std::fprintf(stderr, "seed %-4llu %-26s wall %8.2f s  evals %9ld  p %-10.4g z %-8.4g %s\n",
                         static_cast<unsigned long long>(seed), sets[i].label().c_str(), r.wall, r.evaluations,
                         r.obs[0], r.obs[1], r.status == "ok" ? "" : r.status.c_str());
        }
    }
    // The comparison with the reference (sets[0]).
    std::ofstream sum(cfg.out / (stem + "_summary.csv"));
    std::ofstream md(cfg.out / (stem + ".md"));
    sum << "scene,method,dt,tolerance,dt_max,starts,ok,wall_mean_s,wall_speedup_vs_heun_0.02,evaluations_mean,"
           "evaluations_ratio_vs_heun_0.02";
    for (const auto& o : obs)
        sum << "," << o.first << "_mean," << o.first << "_sd," << o.first << "_diff," << o.first << "_se," << o.first
            << "_z," << o.first << "_z_paired";
    sum << ",max_abs_z,unbiased\n";
    md << "| setting | starts | wall (s, mean) | speed-up vs heun 0.02 | evaluations vs heun 0.02 |";
    for (const auto& o : obs) md << " z(" << o.first << ") |";
    md << " max abs z | unbiased |\n|---|---|---|---|---|";
    for (std::size_t k = 0; k < obs.size(); ++k) md << "---|";
    md << "---|---|\n";
    auto column = [&](std::size_t i, std::size_t o) {
        std::vector<double> v;
        for (const EnsembleRun& r : runs[i]) v.push_back(r.status == "ok" ? r.obs[o] : NAN);
        return v;
    };
    auto wall_evals = [&](std::size_t i) {
        double w = 0.0, e = 0.0;
        int n = 0;
        for (const EnsembleRun& r : runs[i])
            if (r.status == "ok") {
                w += r.wall;
                e += static_cast<double>(r.evaluations);
                ++n;
            }
        return n ? std::pair<double, double>{w / n, e / n} : std::pair<double, double>{NAN, NAN};
    };
    std::size_t heun02 = sets.size();
    for (std::size_t i = 0; i < sets.size(); ++i)
        if (sets[i].method == Method::heun && sets[i].dt == 0.02) heun02 = i;
    const auto [w02, e02] = heun02 < sets.size() ? wall_evals(heun02) : std::pair<double, double>{NAN, NAN};
    for (std::size_t i = 0; i < sets.size(); ++i) {
        int ok = 0;
        for (const EnsembleRun& r : runs[i]) ok += r.status == "ok";
        const auto [w, e] = wall_evals(i);
        sum << scene_name << "," << to_string(sets[i].method) << "," << sets[i].dt << "," << sets[i].tolerance << ","
            << sets[i].dt_max << "," << runs[i].size() << "," << ok << "," << num(w) << "," << num(w02 / w) << ","
            << num(e) << "," << num(e02 / e);
        char head[256];
        std::snprintf(head, sizeof head, "| %s | %d of %zu | %.1f | %.2fx | %.2fx |", sets[i].label().c_str(), ok,
                      runs[i].size(), w, w02 / w, e02 / e);
        md << head;
        double max_z = 0.0;
        bool any = false;
        for (std::size_t o = 0; o < obs.size(); ++o) {
            const std::vector<double> a = column(i, o), b = column(0, o);
            const MeanSd ma = mean_sd(a), mb = mean_sd(b);
            const double diff = ma.mean - mb.mean;
            const double se = std::sqrt(ma.sd * ma.sd / ma.n + mb.sd * mb.sd / mb.n);
            const double z = i == 0 ? 0.0 : diff / se;
            std::vector<double> d;
            for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) d.push_back(a[k] - b[k]);
            const MeanSd md_ = mean_sd(d);
            const double zp = i == 0 ? 0.0 : md_.mean / (md_.sd / std::sqrt(static_cast<double>(md_.n)));
            sum << "," << num(ma.mean) << "," << num(ma.sd) << "," << num(diff) << "," << num(se) << "," << num(z)
                << "," << num(zp);
            char cell[64];
            if (i == 0) {
                std::snprintf(cell, sizeof cell, " %s |", std::isfinite(ma.mean) ? "-" : "n/a");
            } else if (std::isfinite(z)) {
                std::snprintf(cell, sizeof cell, " %+.2f |", z);
                max_z = std::max(max_z, std::abs(z));
                any = true;
            } else {
                std::snprintf(cell, sizeof cell, " n/a |");
            }
            md << cell;
        }
        // Unbiased: every run of the setting finished and every observable within 2
        // standard errors of the reference's ensemble mean.
        const bool unbiased = ok == static_cast<int>(runs[i].size()) && any && max_z <= 2.0;
        sum << "," << num(any ? max_z : NAN) << "," << (i == 0 ? "reference" : unbiased ? "yes" : "no") << "\n";
        char tail[64];
        if (i == 0)
            std::snprintf(tail, sizeof tail, " - | reference |\n");
        else
            std::snprintf(tail, sizeof tail, " %.2f | %s |\n", max_z, unbiased ? "yes" : "no");
        md << tail;
    }
    sum.flush();
    md.flush();
    std::ifstream back(cfg.out / (stem + ".md"));
    std::cerr << back.rdbuf() << "wrote " << (cfg.out / (stem + ".csv")).string() << ", " << stem << "_summary.csv, "
              << stem << ".md\n";
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Config cfg;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--quick")
            cfg.quick = true;
        else if (a == "--out" && k + 1 < argc)
            cfg.out = argv[++k];
        else if (a == "--scene" && k + 1 < argc)
            cfg.only = argv[++k];
        else if (a == "--filter" && k + 1 < argc)
            cfg.filter = argv[++k];
        else if (a == "--no-floor")
            cfg.floor = false;
        else if (a == "--reuse")
            cfg.reuse = true;
        else if ((a == "--dt-max" || a == "--tolerances" || a == "--dts") && k + 1 < argc) {
            std::istringstream list(argv[++k]);
            std::string item;
            std::vector<double>& into = a == "--dt-max" ? cfg.dt_max : a == "--dts" ? cfg.dts : cfg.tolerances;
            into.clear();
            if (a == "--tolerances") cfg.tolerance_caps.clear();
            while (std::getline(list, item, ',')) {
                // --tolerances TOL:CAP gives that tolerance the cap integrator.dt_max = CAP.
                char* end = nullptr;
                const double v = std::strtod(item.c_str(), &end);
                double cap = 0.0;
                bool bad = end == item.c_str() || !(v > 0);
                if (!bad && *end == ':' && a == "--tolerances") {
                    const char* c = end + 1;
                    cap = std::strtod(c, &end);
                    bad = end == c || !(cap > 0);
                }
                if (bad || *end != '\0') {
                    std::cerr << "bench_accuracy: " << a << ": expected positive numbers"
                              << (a == "--tolerances" ? " (TOL or TOL:DT_MAX)" : "") << ", got '" << item << "'\n";
                    return 2;
                }
                into.push_back(v);
                if (a == "--tolerances") cfg.tolerance_caps.push_back(cap);
            }
        } else if (a == "--ensemble" && k + 1 < argc) {
            cfg.ensemble = std::atoi(argv[++k]);
            if (cfg.ensemble < 2 || cfg.ensemble > 1000) {
                std::cerr << "bench_accuracy: --ensemble: expected 2 to 1000 starts, got '" << argv[k] << "'\n";
                return 2;
            }
        } else if (a == "--set" && k + 1 < argc)
            cfg.overrides.push_back(argv[++k]);
        else if (a == "--first-seed" && k + 1 < argc)
            cfg.first_seed = std::max(1, std::atoi(argv[++k]));
        else if (a == "--seeds" && k + 1 < argc) {
            cfg.seeds = std::atoi(argv[++k]);
            if (cfg.seeds < 1 || cfg.seeds > 100) {
                std::cerr << "bench_accuracy: --seeds: expected 1 to 100, got '" << argv[k] << "'\n";
                return 2;
            }
        } else {
            std::cerr << "usage: bench_accuracy [--quick] [--out DIR] [--scene relax|compress|shear] [--filter REGEX] "
                         "[--seeds K] [--first-seed S] [--no-floor] [--reuse] [--dt-max A,B]\n"
                         "       bench_accuracy --ensemble M [--scene compress|shear] [--out DIR] [--first-seed S] "
                         "[--dts A,B] [--tolerances A,B:CAP] [--filter REGEX] [--set key=value]\n";
            return 2;
        }
    }
    try {
        fs::create_directories(cfg.out / "runs");
        if (cfg.ensemble > 0) {
            if (!cfg.only.empty() && cfg.only != "compress" && cfg.only != "shear") {
                std::cerr << "bench_accuracy: --ensemble: --scene must be compress or shear, got '" << cfg.only
                          << "'\n";
                return 2;
            }
            for (const std::string name : {"compress", "shear"})
                if (cfg.only.empty() || cfg.only == name) ensemble_scene(cfg, name);
            return 0;
        }
        // The scenes' stages come from bench/scenes/accuracy-*.toml; --quick compresses at
        // epsilon = 1e-3 and shears to strain 0.2.
        std::vector<std::string> compress_quick, shear_quick;
        if (cfg.quick) {
            compress_quick = {"stage.0.rate=1e-3", "stage.1.rate=1e-3"};
            shear_quick = {"stage.0.strain=0.2"};
        }
        std::vector<SceneDef> scenes;
        for (int k = 0; k < cfg.seeds; ++k) {
            const std::uint64_t seed = static_cast<std::uint64_t>(cfg.first_seed + k);
            const bool relax_on = cfg.only.empty() || cfg.only == "relax";
            const bool compress_on = cfg.only.empty() || cfg.only == "compress";
            // The dense packing starts the shear scene and every trajectory-error run but relax's.
            const fs::path dense = cached(cfg, {"compressed", 4.0, DragModel::thin_rod, N, 0.55, seed, 2e-3, 20.0});
            const std::string dense_sys = "state = \"" + dense.string() + "\"\n";
            if (relax_on) {
                const fs::path overlapping = cached(cfg, {"overlapping", 4.0, DragModel::thin_rod, N, 0.7, seed});
                const FileStages st = stages_from("accuracy-relax.toml", {}, overlapping);
                SceneDef relax{"relax",         seed,        overlapping,
                               st.text,         st.duration, "state = \"" + overlapping.string() + "\"\n",
                               st.horizon(1.0), 1.0};
                relax.from = 0.5 * st.duration;
                scenes.push_back(relax);
            }
            if (compress_on) {
                const fs::path rsa = cached(cfg, {"rsa", 4.0, DragModel::thin_rod, N, 0.2, seed});
                const FileStages st = stages_from("accuracy-compress.toml", compress_quick, rsa);
                SceneDef compress{"compress", seed, rsa, st.text, st.duration, dense_sys, st.horizon(10.0), 10.0};
                compress.column = &Series::phi;
                compress.from = 0.45;
                scenes.push_back(compress);
            }
            const FileStages st = stages_from("accuracy-shear.toml", shear_quick, dense);
            SceneDef shear{"shear", seed, dense, st.text, st.duration, dense_sys, st.horizon(10.0), 10.0};
            shear.column = &Series::strain;
            shear.from = 0.5 * std::abs(load_scene(fs::path(STAPLES_BENCH_SCENES) / "accuracy-shear.toml", shear_quick)
                                            .stages.front()
                                            .strain.value_or(0.0));
            scenes.push_back(shear);
        }
        // Scene by scene, seeds in order within each.
        auto rank = [](const SceneDef& d) { return d.name == "relax" ? 0 : d.name == "compress" ? 1 : 2; };
        std::stable_sort(scenes.begin(), scenes.end(),
                         [&](const SceneDef& x, const SceneDef& y) { return rank(x) < rank(y); });
        const fs::path csv_path = cfg.out / ((cfg.quick ? std::string("accuracy_quick") : std::string("accuracy")) +
                                             (cfg.only.empty() ? "" : "_" + cfg.only) + ".csv");
        std::ofstream csv(csv_path);
        csv << "scene,seed,method,dt,tolerance,dt_max,wall_s,force_evaluations,steps,status,traj_dr,traj_dtheta,p,z,"
               "energy,"
               "err_p,err_z,err_energy,err_p_mean,err_z_mean,err_energy_mean,stage_dt_mean,stage_dt_range\n";
        for (const SceneDef& sc : scenes)
            if (cfg.only.empty() || cfg.only == sc.name) bench_scene(cfg, sc, csv);
        std::cerr << "wrote " << csv_path << "\n";
    } catch (const std::exception& e) {
        std::cerr << "bench_accuracy: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
