#pragma once
/// \file state.hpp
/// A configuration of N staples: reference points r_i, unwrapped angles theta_i, the box
/// side, the accumulated strain and the time (docs/physics.md, "State files").

#include "box.hpp"
#include "staple.hpp"

#include <Eigen/Core>
#include <vector>

namespace staples {

/// Positions and angles of all staples, with their box and clock.
struct State {
    StapleShape shape = StapleShape::make(4.0, DragModel::thin_rod);  ///< the particles' shape
    double L = 0.0;                                                   ///< box side
    double strain = 0.0;                                              ///< accumulated Lees-Edwards strain
    double time = 0.0;                                                ///< simulation time
    std::vector<Eigen::Vector2d> position;                            ///< r_i, wrapped into [-L/2, L/2)^2
    std::vector<double> theta;                                        ///< radians, unwrapped

    /// Number of staples.
    int size() const { return static_cast<int>(position.size()); }
    /// The box at this state's instant.
    Box box() const { return Box{L, strain}; }
    /// N area / L^2.
    double packing_fraction() const { return shape.packing_fraction(size(), L); }
    /// Wraps every position into the box (with the Lees-Edwards shift).
    void wrap_positions();
};

/// Rotation R(theta) of docs/physics.md.
inline Eigen::Matrix2d rotation(double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    Eigen::Matrix2d R;
    R << c, -s, s, c;
    return R;
}

/// z-component of the 2D cross product u x v.
inline double cross2(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

}  // namespace staples
