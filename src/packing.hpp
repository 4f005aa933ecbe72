#pragma once
/// \file packing.hpp
/// Packings made by compression (not by random overlaps), as benchmarks and stress
/// tests need them: random sequential addition at phi = 0.2, Heun compression at a
/// given rate to the target phi, then a relaxation.

#include "state.hpp"

#include <cstdint>

namespace staples {

/// RSA of N staples at phi = 0.2 (seed), compressed with Heun at dt = 0.02 and rate
/// epsilon to phi (the last step lands on it), then relaxed for `relax_time`.
State compressed_packing(const StapleShape& shape, int N, double phi, std::uint64_t seed,
                         double rate, double relax_time);

}  // namespace staples
