#pragma once
/// \file spatial_order.hpp
/// Staples in the order of a Hilbert curve through the cells of the box, so that
/// staples near each other in space are near each other in memory.

#include "box.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace staples {

/// Index of cell (x, y) along the Hilbert curve through a 2^bits x 2^bits grid:
/// consecutive indices are cells that share a side.
std::uint64_t hilbert_index(unsigned bits, std::uint32_t x, std::uint32_t y);

/// Sorts staples by the Hilbert index of their cell (ties in the user's order), with the
/// curve's table kept for the grid last used.
class SpatialOrder {
public:
    /// order[k] = the user index of the k-th staple along the curve through the cells of
    /// side about `cell` (positions wrapped into the box first). O(N + cells).
    void sort(const std::vector<Eigen::Vector2d>& position, const Box& box, double cell,
              std::vector<std::uint32_t>& order);

private:
    int nc_ = 0;                        ///< cells per side
    std::vector<std::uint32_t> rank_;   ///< cell -> its place along the curve
    std::vector<std::uint32_t> count_;  ///< per cell, for the counting sort
    std::vector<std::uint32_t> cell_;   ///< each staple's cell
};

}  // namespace staples
