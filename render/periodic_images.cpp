#include "periodic_images.hpp"

#include <cmath>

namespace staples::render {

double lees_edwards_shift(double box_side, double strain) { return (strain - std::floor(strain)) * box_side; }

std::vector<Eigen::Vector2d> periodic_image_offsets(const PlaneRect& bounds, const PlaneRect& visible, double box_side,
                                                    double strain) {
    std::vector<Eigen::Vector2d> offsets;
    const double shift = lees_edwards_shift(box_side, strain);
    const auto first_row = static_cast<long>(std::ceil((visible.y_min - bounds.y_max) / box_side));
    const auto last_row = static_cast<long>(std::floor((visible.y_max - bounds.y_min) / box_side));
    for (long row = first_row; row <= last_row; ++row) {
        const double row_shift = row * shift;
        const auto first_column = static_cast<long>(std::ceil((visible.x_min - bounds.x_max - row_shift) / box_side));
        const auto last_column = static_cast<long>(std::floor((visible.x_max - bounds.x_min - row_shift) / box_side));
        for (long column = first_column; column <= last_column; ++column)
            offsets.emplace_back(column * box_side + row_shift, row * box_side);
    }
    return offsets;
}

}  // namespace staples::render
