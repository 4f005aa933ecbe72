#pragma once
/// \file packing.hpp
/// Packings made by compression (not by random overlaps), as benchmarks and stress
/// tests need them: random sequential addition at phi = 0.2, Heun compression at a
/// given rate to the target phi, then a relaxation.

#include "state.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace staples {

/// RSA of N staples at phi = 0.2 (seed), compressed with Heun at dt = 0.02 and rate
/// epsilon to phi (the last step lands on it), then relaxed for `relax_time`.
State compressed_packing(const StapleShape& shape, int N, double phi, std::uint64_t seed, double rate,
                         double relax_time);

/// Bumped whenever compressed_packing's algorithm changes, so that caches of its
/// packings are not reused across the change.
inline constexpr int compressed_packing_version = 1;

/// Everything a packing of compressed_packing depends on.
struct PackingRecipe {
    double A = 4.0;                        ///< rod axis length of the staple
    DragModel drag = DragModel::thin_rod;  ///< drag model of the shape
    int N = 256;                           ///< number of staples
    double phi = 0.5;                      ///< target packing fraction
    std::uint64_t seed = 7;                ///< seed of the RSA placement
    double rate = 2e-3;                    ///< compression rate epsilon
    double relax_time = 4.0;               ///< relaxation time after the compression
};

/// The file name a cache of the recipe's packing has: every parameter and the builder's
/// version are in it ("packing_v1_A4_thin_rod_N256_phi0.5_seed7_rate0.002_relax4.xyz").
std::string packing_cache_name(const PackingRecipe& recipe, int version = compressed_packing_version);

/// The recipe's packing: read from dir/packing_cache_name(recipe) when that exists,
/// else made by compressed_packing and written there.
State cached_packing(const std::filesystem::path& dir, const PackingRecipe& recipe);

}  // namespace staples
