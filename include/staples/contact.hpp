#pragma once
/// \file contact.hpp
/// Closest points of two rod axes and the harmonic contact between two rods
/// (docs/physics.md, "Contacts"), exact for parallel, collinear, crossing and zero-length axes.

#include <Eigen/Core>

namespace staples {

/// How the closest pair of two segments was found.
enum class ClosestKind {
    endpoint,  ///< generic case: an endpoint and its nearest point on the other segment
    parallel,  ///< parallel axes: midpoints of the mutually overlapping parts
    crossing,  ///< the axes intersect or d < 1e-12 D (collinear overlap included)
};

/// Closest points p on segment a and q on segment b, d = |p - q|.
struct ClosestPoints {
    Eigen::Vector2d p;                         ///< closest point on segment a
    Eigen::Vector2d q;                         ///< closest point on segment b
    double distance = 0.0;                     ///< d = |p - q|
    ClosestKind kind = ClosestKind::endpoint;  ///< how p and q were found
    Eigen::Vector2d crossing_point;            ///< contact point when kind == crossing
};

/// Closest points of segments a0-a1 and b0-b1 following docs/physics.md's rule.
ClosestPoints closest_points(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                             const Eigen::Vector2d& b1);

/// Distance between two segments (no contact rule needed; used for lists and placement).
double segment_distance(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                        const Eigen::Vector2d& b1);

/// One rod-rod contact, with a on the lower-index staple.
struct RodContact {
    Eigen::Vector2d force_on_a;  ///< F_ab; the force on b is -F_ab
    Eigen::Vector2d point;       ///< contact point c_ab
    Eigen::Vector2d p, q;        ///< closest points on a and b
    double energy = 0.0;         ///< U_ab = (1 - d/D)^2 / 2
    double overlap = 0.0;        ///< 1 - d/D
    bool crossing = false;       ///< the crossing rule was used
};

/// Contact of rods a and b with diameter D; returns false when d >= D (no contact).
bool rod_contact(const Eigen::Vector2d& a0, const Eigen::Vector2d& a1, const Eigen::Vector2d& b0,
                 const Eigen::Vector2d& b1, double D, RodContact& out);

}  // namespace staples
