#pragma once
// Shared pieces of the stress suite: packings, a scene runner, energies.

#include "error.hpp"
#include "forces.hpp"
#include "helpers.hpp"
#include "integrator.hpp"
#include "packing.hpp"
#include "placement.hpp"
#include "run.hpp"
#include "scene.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <random>
#include <string>

namespace staples::stress {

inline StapleShape shape4() { return StapleShape::make(4.0, DragModel::thin_rod); }

// RSA at 0.2, compressed with Heun (dt = 0.02) at `rate` to phi, relaxed for t = relax.
inline State compressed(int N, double phi, std::uint64_t seed, double rate = 5e-3, double relax = 10.0) {
    return compressed_packing(shape4(), N, phi, seed, rate, relax);
}

// Staples on a square lattice of spacing a with random angles: overlapping neighbours.
inline State lattice(int side, double a, std::uint64_t seed) {
    State s;
    s.shape = shape4();
    s.L = side * a;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
            s.position.emplace_back(-0.5 * s.L + (x + 0.5 + 0.2 * (u(rng) - 0.5)) * a,
                                    -0.5 * s.L + (y + 0.5 + 0.2 * (u(rng) - 0.5)) * a);
            s.theta.push_back(2 * test::pi * u(rng));
        }
    s.wrap_positions();
    return s;
}

inline double energy(const State& s) {
    ForceField field(s.shape, 0.5);
    return field.report(s.position, s.theta, s.box()).energy;
}

inline bool finite(const State& s) {
    for (int i = 0; i < s.size(); ++i)
        if (!std::isfinite(s.position[i].x()) || !std::isfinite(s.position[i].y()) || !std::isfinite(s.theta[i]))
            return false;
    return std::isfinite(s.L) && std::isfinite(s.strain) && std::isfinite(s.time);
}

// Runs scene text with its [output] pointed at dir; returns the summary and parsed summary.json.
struct SceneRun {
    RunSummary summary;
    nlohmann::json json;
};
inline SceneRun run_text(const std::string& body, const std::filesystem::path& dir, const std::string& output = "") {
    const std::string text = body + "\n[output]\ndir = \"" + dir.string() + "\"\ncheckpoint_every = 0\n" + output;
    Scene scene = parse_scene(text, "stress.toml", dir);
    RunOptions options;
    SceneRun r;
    r.summary = run_scene(scene, options);
    r.json = nlohmann::json::parse(test::slurp(dir / "summary.json"));
    return r;
}

}  // namespace staples::stress
