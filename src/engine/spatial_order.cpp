#include "spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace staples {

std::uint64_t hilbert_index(unsigned bits, std::uint32_t x, std::uint32_t y) {
    // From the coarsest level down: the quadrant's place along the curve (0 lower left,
    // 1 upper left, 2 upper right, 3 lower right), then the quadrant turned into the
    // curve's standard orientation for the next level.
    std::uint64_t d = 0;
    for (std::uint32_t s = bits ? 1u << (bits - 1) : 0u; s > 0; s >>= 1) {
        const std::uint32_t rx = (x & s) ? 1u : 0u, ry = (y & s) ? 1u : 0u;
        d += static_cast<std::uint64_t>(s) * s * ((3u * rx) ^ ry);
        x &= s - 1;
        y &= s - 1;
        if (ry == 0) {
            if (rx == 1) {
                x = s - 1 - x;
                y = s - 1 - y;
            }
            std::swap(x, y);
        }
    }
    return d;
}

void SpatialOrder::sort(const std::vector<Eigen::Vector2d>& position, const Box& box, double cell,
                        std::vector<std::uint32_t>& order) {
    const std::size_t n = position.size();
    const double L = box.L;
    const int nc = std::max(1, static_cast<int>(std::floor(L / cell)));
    const std::size_t ncells = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nc);
    if (nc != nc_) {
        unsigned bits = 0;
        while ((1u << bits) < static_cast<unsigned>(nc)) ++bits;
        std::vector<std::uint64_t> key(ncells);
        for (int y = 0; y < nc; ++y)
            for (int x = 0; x < nc; ++x)
                key[static_cast<std::size_t>(y * nc + x)] =
                    hilbert_index(bits, static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y));
        std::vector<std::uint32_t> cells(ncells);
        std::iota(cells.begin(), cells.end(), 0u);
        std::sort(cells.begin(), cells.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
        rank_.resize(ncells);
        for (std::size_t r = 0; r < ncells; ++r) rank_[cells[r]] = static_cast<std::uint32_t>(r);
        nc_ = nc;
    }
    const double w = L / nc, half = 0.5 * L;
    cell_.resize(n);
    count_.assign(ncells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d r = box.wrap(position[i]);
        const int cx = std::clamp(static_cast<int>(std::floor((r.x() + half) / w)), 0, nc - 1);
        const int cy = std::clamp(static_cast<int>(std::floor((r.y() + half) / w)), 0, nc - 1);
        cell_[i] = rank_[static_cast<std::size_t>(cy * nc + cx)];
        ++count_[cell_[i] + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c) count_[c + 1] += count_[c];
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[count_[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace staples
