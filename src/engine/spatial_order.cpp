#include "spatial_order.hpp"

#include <algorithm>
#include <cmath>

namespace staples {

void SpatialOrder::sort(const std::vector<Eigen::Vector2d>& position, const Box& box, double cell,
                        std::vector<std::uint32_t>& order) {
    const std::size_t n = position.size();
    const double L = box.L;
    const int nc = std::max(1, static_cast<int>(std::floor(L / cell)));
    const std::size_t ncells = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nc);
    cell_.resize(n);
    count_.assign(ncells + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        cell_[i] = cell_of(position[i], box, cell);
        ++count_[cell_[i] + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c) count_[c + 1] += count_[c];
    order.resize(n);
    for (std::size_t i = 0; i < n; ++i) order[count_[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace staples
