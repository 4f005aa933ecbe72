#pragma once
// The keys of a scene's [observables] table (observables.cpp lists them), read and
// checked once; every paper observable reads its own settings from here.

#include "scene.hpp"

#include <array>
#include <limits>
#include <set>
#include <string>

namespace staples::paper {

/// The observables a scene may select, in the order they are listed.
inline constexpr std::array<const char*, 8> observable_names = {"p_theta", "order",   "g_m",    "c_y",
                                                                "omega",   "c_omega", "fabric", "stress"};

struct Settings {
    std::set<std::string> select;
    double every = std::numeric_limits<double>::quiet_NaN();
    double every_strain = std::numeric_limits<double>::quiet_NaN();
    double start_time = -std::numeric_limits<double>::infinity();
    double end_time = std::numeric_limits<double>::infinity();
    double start_strain = 0.0;
    double end_strain = std::numeric_limits<double>::infinity();
    std::string during = "any";
    bool step_rates = false;  ///< theta_dot = "step": theta-dot_i from the step that reached the sample
    long block = 0;
    int theta_bins = 72;
    double bin_width = 2.0;
    double r_max = 0.0;
    double strip = 1.0;
    double strain_window = 5.0;
    long min_pairs = 100;
    double min_pair_density = 0.1;
    double min_pair_distance = 0.0;

    bool on(const char* name) const { return select.count(name) > 0; }
};

/// Reads and validates the table; every error (InputError) names file, line and key.
Settings read_settings(const toml::table& table, const Scene& scene);

}  // namespace staples::paper
