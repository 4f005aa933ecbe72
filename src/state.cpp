#include "state.hpp"

namespace staples {

void State::wrap_positions() {
    const Box b = box();
    for (auto& r : position) r = b.wrap(r);
}

void RodFrame::place(const StapleShape& shape, const std::vector<Eigen::Vector2d>& position,
                     const std::vector<double>& theta) {
    const int n = static_cast<int>(position.size());
    from.resize(3 * n);
    to.resize(3 * n);
#pragma omp parallel for schedule(static) if (n >= parallel_min_staples)
    for (int i = 0; i < n; ++i) {
        const Eigen::Matrix2d R = rotation(theta[i]);
        for (int k = 0; k < 3; ++k) {
            from[3 * i + k] = position[i] + R * shape.body_from[k];
            to[3 * i + k] = position[i] + R * shape.body_to[k];
        }
    }
}

}  // namespace staples
