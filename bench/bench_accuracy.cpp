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
//   observables: |p - p_ref|, |<z> - <z>_ref|, |e - e_ref| at the end of the whole scene.
//
//   ./build/bench/bench_accuracy [--quick] [--out docs/accuracy] [--scene relax|compress|shear] [--filter REGEX]
//   /usr/bin/python3 tools/plot_accuracy.py docs/accuracy
//
// --quick shortens the scenes (compress at eps = 1e-3, shear to strain 0.2) and the dt
// range, and finishes in a few minutes. Packings are cached in the output directory.
#include "error.hpp"
#include "forces.hpp"
#include "integrator.hpp"
#include "io.hpp"
#include "packing.hpp"
#include "placement.hpp"
#include "run.hpp"
#include "scene.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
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
};

// One integrator setting.
struct Setting {
    Method method;
    double dt;         // fixed step, or the first step of heun_adaptive
    double tolerance;  // heun_adaptive only
    std::string label() const {
        std::ostringstream s;
        s << to_string(method) << (method == Method::heun_adaptive ? " tol=" : " dt=")
          << (method == Method::heun_adaptive ? tolerance : dt);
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

struct Outcome {
    std::string status;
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

// Runs one scene text (stages given) with one setting through run_scene.
Outcome run(const Config& cfg, const std::string& system, const std::string& stages, const Setting& set,
            const std::string& tag) {
    std::ostringstream text;
    const fs::path dir = cfg.out / "runs" / tag;
    text << "[system]\n" << system << "\n[integrator]\nmethod = \"" << to_string(set.method) << "\"\ndt = " << num(set.dt)
         << "\n";
    if (set.method == Method::heun_adaptive) text << "tolerance = " << num(set.tolerance) << "\n";
    text << stages << "\n[output]\ndir = \"" << fs::absolute(dir).string()
         << "\"\ncolumns = [\"t\", \"phi\"]\ncheckpoint_every = 0\n";
    Scene scene = parse_scene(text.str(), tag, fs::current_path());
    RunOptions options;
    const RunSummary sum = run_scene(scene, options);
    Outcome o;
    o.status = sum.status;
    o.wall = sum.wall_seconds;
    o.evaluations = sum.force_evaluations;
    o.steps = sum.steps;
    o.final_state = sum.final_state;
    std::ifstream in(dir / "summary.json");
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_object() && j.contains("stages")) o.stages = j["stages"];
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

// Random positions and angles with no rejection: a heavily overlapping start.
State overlapping_packing(double phi, std::uint64_t seed) {
    State s;
    s.shape = StapleShape::make(4.0, DragModel::thin_rod);
    s.L = s.shape.box_side(N, phi);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < N; ++i) {
        s.position.emplace_back((u(rng) - 0.5) * s.L, (u(rng) - 0.5) * s.L);
        s.theta.push_back(2.0 * 3.14159265358979323846 * u(rng));
    }
    s.wrap_positions();
    return s;
}

// RSA at 0.2, compressed at eps = 2e-3 to phi and relaxed for t = 20 (Heun, dt = 0.02).
State compressed_packing(double phi, std::uint64_t seed) {
    State s = staples::compressed_packing(StapleShape::make(4.0, DragModel::thin_rod), N, phi, seed, 2e-3, 20.0);
    s.time = 0.0;
    return s;
}

fs::path cached(const Config& cfg, const std::string& name, State (*make)(double, std::uint64_t), double phi) {
    const fs::path path = cfg.out / (name + ".xyz");
    if (!fs::exists(path)) write_state(path, make(phi, 11));
    return fs::absolute(path);
}

struct SceneDef {
    std::string name;
    std::string system;          // [system] body of the full scene
    std::string stages;          // [[stage]] tables of the full scene
    std::string horizon_system;  // start of the trajectory-error run
    std::string horizon_stages;
    double horizon = 0.0;
};

std::vector<Setting> settings(const Config& cfg) {
    std::vector<Setting> out;
    const std::vector<double> dts = cfg.quick ? std::vector<double>{0.005, 0.01, 0.02, 0.04, 0.06, 0.08, 0.1, 0.14, 0.2}
                                              : std::vector<double>{0.005, 0.01, 0.02, 0.03, 0.04, 0.06, 0.08, 0.1,
                                                                    0.14, 0.2};
    for (Method m : {Method::euler, Method::heun, Method::rk4})
        for (double dt : dts) out.push_back({m, dt, 0.0});
    for (double tol : {1e-3, 1e-2, 3e-2, 1e-1, 3e-1}) out.push_back({Method::heun_adaptive, 0.02, tol});
    if (!cfg.filter.empty()) {
        const std::regex re(cfg.filter);
        std::erase_if(out, [&](const Setting& s) { return !std::regex_search(s.label(), re); });
    }
    return out;
}

void bench_scene(const Config& cfg, const SceneDef& sc, std::ofstream& csv) {
    std::cerr << "== " << sc.name << "\n";
    const double ref_dt_traj = 0.0025;
    const double ref_dt_full = cfg.quick ? 0.005 : (sc.name == "relax" ? 0.005 : 0.01);
    const Setting ref_traj{Method::rk4, ref_dt_traj, 0.0}, ref_full{Method::rk4, ref_dt_full, 0.0};
    const Outcome rt = run(cfg, sc.horizon_system, sc.horizon_stages, ref_traj, sc.name + "_ref_horizon");
    const Outcome rf = run(cfg, sc.system, sc.stages, ref_full, sc.name + "_ref");
    if (rt.status != "ok" || rf.status != "ok") {
        std::cerr << "reference failed: " << rt.status << " / " << rf.status << "\n";
        return;
    }
    const Observables ref = observe(rf.final_state);
    std::cerr << "reference (rk4 dt=" << ref_dt_full << "): p=" << ref.p << " z=" << ref.z << " e=" << ref.energy
              << " wall=" << rf.wall << " s\n";
    csv << sc.name << ",reference_rk4," << ref_dt_full << ",0," << rf.wall << "," << rf.evaluations << "," << rf.steps
        << ",ok,0,0," << num(ref.p) << "," << num(ref.z) << "," << num(ref.energy) << ",0,0,0,,\n";
    csv.flush();
    Method unstable_from = Method::heun_adaptive;
    bool skip = false;
    for (const Setting& set : settings(cfg)) {
        if (set.method != unstable_from) skip = false;
        if (skip) continue;
        // An rk4 run at or below the reference's step is the reference.
        if (set.method == Method::rk4 && set.dt <= ref_dt_full) continue;
        std::ostringstream tag;
        tag << sc.name << "_" << to_string(set.method) << "_" << (set.method == Method::heun_adaptive ? set.tolerance : set.dt);
        const Outcome h = run(cfg, sc.horizon_system, sc.horizon_stages, set, tag.str() + "_horizon");
        const Outcome f = run(cfg, sc.system, sc.stages, set, tag.str());
        const bool ok = h.status == "ok" && f.status == "ok";
        const auto [dr, dth] = h.status == "ok" ? difference(h.final_state, rt.final_state) : std::pair<double, double>{NAN, NAN};
        const Observables o = f.status == "ok" ? observe(f.final_state) : Observables{};
        // Step sizes per stage (heun_adaptive): dt_mean of each stage, ';'-separated.
        std::string dt_means, dt_ranges;
        for (const auto& st : f.stages) {
            dt_means += (dt_means.empty() ? "" : ";") + num(st.value("dt_mean", 0.0));
            dt_ranges += (dt_ranges.empty() ? "" : ";") + num(st.value("dt_min", 0.0)) + "-" + num(st.value("dt_max", 0.0));
        }
        std::string status = ok ? "ok" : (f.status != "ok" ? f.status : h.status);
        std::replace(status.begin(), status.end(), ',', ';');
        std::replace(status.begin(), status.end(), '"', '\'');
        csv << sc.name << "," << to_string(set.method) << "," << set.dt << "," << set.tolerance << "," << f.wall << ","
            << f.evaluations << "," << f.steps << ",\"" << status << "\"," << num(dr) << "," << num(dth) << "," << num(o.p)
            << "," << num(o.z) << "," << num(o.energy) << "," << num(std::abs(o.p - ref.p)) << ","
            << num(std::abs(o.z - ref.z)) << "," << num(std::abs(o.energy - ref.energy)) << "," << dt_means << ","
            << dt_ranges << "\n";
        csv.flush();
        std::fprintf(stderr, "%-24s wall %8.2f s  evals %9ld  traj dr %-10.3g dth %-10.3g |dp| %-10.3g |dz| %-8.3g %s\n",
                     set.label().c_str(), f.wall, f.evaluations, dr, dth, std::abs(o.p - ref.p), std::abs(o.z - ref.z),
                     ok ? "" : status.c_str());
        // Past the stability limit every larger dt of this method fails too.
        if (!ok && set.method != Method::heun_adaptive) {
            skip = true;
            unstable_from = set.method;
        }
    }
}

}  // namespace

int main(int argc, char** argv) {
    Config cfg;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        if (a == "--quick") cfg.quick = true;
        else if (a == "--out" && k + 1 < argc) cfg.out = argv[++k];
        else if (a == "--scene" && k + 1 < argc) cfg.only = argv[++k];
        else if (a == "--filter" && k + 1 < argc) cfg.filter = argv[++k];
        else {
            std::cerr << "usage: bench_accuracy [--quick] [--out DIR] [--scene relax|compress|shear] [--filter REGEX]\n";
            return 2;
        }
    }
    try {
        fs::create_directories(cfg.out / "runs");
        const fs::path overlapping = cached(cfg, "packing_overlapping_0.70", overlapping_packing, 0.7);
        const fs::path dense = cached(cfg, "packing_0.55", compressed_packing, 0.55);
        const double eps = cfg.quick ? 1e-3 : 1e-4;
        const double strain = cfg.quick ? 0.2 : 2.0;
        const std::string dense_sys = "state = \"" + dense.string() + "\"\n";
        std::vector<SceneDef> scenes;
        scenes.push_back({"relax", "state = \"" + overlapping.string() + "\"\n",
                          "[[stage]]\nprotocol = \"relax\"\nduration = 50\n", "state = \"" + overlapping.string() + "\"\n",
                          "[[stage]]\nprotocol = \"relax\"\nduration = 1\n", 1.0});
        scenes.push_back({"compress", "N = 256\nphi0 = 0.2\nseed = 3\n",
                          "[[stage]]\nprotocol = \"compress\"\nrate = " + num(eps) +
                              "\nuntil_phi = 0.45\n[[stage]]\nprotocol = \"compress\"\nrate = " + num(eps) + "\nuntil_phi = 0.6\n",
                          dense_sys, "[[stage]]\nprotocol = \"compress\"\nrate = " + num(eps) + "\nduration = 10\n", 10.0});
        scenes.push_back({"shear", dense_sys, "[[stage]]\nprotocol = \"shear\"\nrate = 1e-3\nstrain = " + num(strain) + "\n",
                          dense_sys, "[[stage]]\nprotocol = \"shear\"\nrate = 1e-3\nduration = 10\n", 10.0});
        const fs::path csv_path =
            cfg.out / ((cfg.quick ? std::string("accuracy_quick") : std::string("accuracy")) +
                       (cfg.only.empty() ? "" : "_" + cfg.only) + ".csv");
        std::ofstream csv(csv_path);
        csv << "scene,method,dt,tolerance,wall_s,force_evaluations,steps,status,traj_dr,traj_dtheta,p,z,energy,"
               "err_p,err_z,err_energy,stage_dt_mean,stage_dt_range\n";
        for (const SceneDef& sc : scenes)
            if (cfg.only.empty() || cfg.only == sc.name) bench_scene(cfg, sc, csv);
        std::cerr << "wrote " << csv_path << "\n";
    } catch (const std::exception& e) {
        std::cerr << "bench_accuracy: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
