#pragma once
/// \file spatial_order.hpp
/// Staples in the order of the cells of the box, row by row (the neighbour list's cells,
/// when the cell sides agree), so that staples near each other in space are near each
/// other in memory: a staple's neighbours lie within about one row of cells of it, so a
/// pass over the staples in this order reads each row's data while it is in the cache.

#include "box.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace staples {

/// Sorts staples by their cell, rows from the bottom, cells of a row from the left (ties
/// in the user's order).
class SpatialOrder {
public:
    /// order[k] = the user index of the k-th staple through the cells of side about
    /// `cell` (positions wrapped into the box first). O(N + cells).
    void sort(const std::vector<Eigen::Vector2d>& position, const Box& box, double cell,
              std::vector<std::uint32_t>& order);
    /// The cell of a position: row times cells per side plus column.
    static std::uint32_t cell_of(const Eigen::Vector2d& position, const Box& box, double cell) {
        const double L = box.L;
        const int nc = std::max(1, static_cast<int>(std::floor(L / cell)));
        const double w = L / nc, half = 0.5 * L;
        const Eigen::Vector2d r = box.wrap(position);
        const int cx = std::clamp(static_cast<int>(std::floor((r.x() + half) / w)), 0, nc - 1);
        const int cy = std::clamp(static_cast<int>(std::floor((r.y() + half) / w)), 0, nc - 1);
        return static_cast<std::uint32_t>(cy * nc + cx);
    }

private:
    std::vector<std::uint32_t> count_;  ///< per cell, for the counting sort
    std::vector<std::uint32_t> cell_;   ///< each staple's cell
};

}  // namespace staples
