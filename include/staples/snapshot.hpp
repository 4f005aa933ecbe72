#pragma once
/// \file snapshot.hpp
/// A read-only copy of what a drawing or analysis needs from the engine at one instant.
/// The engine fills it; render/ and ui/ consume it and never see the engine's internals.

#include "staple.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace staples {

/// One rod axis in real coordinates (from -> to, as in docs/physics.md's body-frame table).
struct RodAxis {
    Eigen::Vector2d from;  ///< start of the axis
    Eigen::Vector2d to;    ///< end of the axis
};

/// The rod axes of one particle: size() of them, 1 to max_body_rods (a staple's spine,
/// left barb, right barb), iterated as a range of RodAxis.
struct BodyRods {
    std::array<RodAxis, max_body_rods> axis{};  ///< the rods; [count, max_body_rods) unused
    int count = 0;                              ///< number of rods

    /// No rods.
    BodyRods() = default;
    /// A staple's three rods.
    BodyRods(const std::array<RodAxis, 3>& three) : count(3) { std::copy(three.begin(), three.end(), axis.begin()); }
    /// Number of rods.
    std::size_t size() const { return static_cast<std::size_t>(count); }
    /// Rod k.
    RodAxis& operator[](std::size_t k) { return axis[k]; }
    /// Rod k.
    const RodAxis& operator[](std::size_t k) const { return axis[k]; }
    /// First rod.
    RodAxis* begin() { return axis.data(); }
    /// Past the last rod.
    RodAxis* end() { return axis.data() + count; }
    /// First rod.
    const RodAxis* begin() const { return axis.data(); }
    /// Past the last rod.
    const RodAxis* end() const { return axis.data() + count; }
};

/// One contact of the contact network: the two closest points on the axes (p on the
/// lower-index staple's rod, q on the image of the other's), in real coordinates; q is
/// given unwrapped, next to p, so the segment p-q is short.
struct ContactSegment {
    Eigen::Vector2d p;    ///< closest point on the lower-index staple's rod
    Eigen::Vector2d q;    ///< closest point on the other's rod image, unwrapped next to p
    double force = 0.0;   ///< |F_ab|
    std::uint32_t i = 0;  ///< lower-index staple
    std::uint32_t j = 0;  ///< the other staple
};

/// Engine state at one instant, in the words of docs/physics.md.
struct Snapshot {
    int N = 0;                         ///< number of particles
    double A = 4.0;                    ///< rod axis length
    double D = 1.0;                    ///< rod diameter
    double L = 0.0;                    ///< box side; the box is [-L/2, L/2)^2
    double strain = 0.0;               ///< accumulated Lees-Edwards strain gamma (unreduced)
    double time = 0.0;                 ///< simulation time
    double packing_fraction = 0.0;     ///< phi
    double pressure = 0.0;             ///< p = Tr P / 2 (0 when not computed)
    double mean_contact_number = 0.0;  ///< <z> (0 when not computed)
    double shear_rate = 0.0;           ///< current gamma-dot
    double compression_rate = 0.0;     ///< current epsilon
    bool has_contacts = false;         ///< contact_number, energy and contacts below are filled

    std::vector<Eigen::Vector2d> position;  ///< r_i, wrapped into the box
    std::vector<double> theta;              ///< unwrapped orientation
    std::vector<BodyRods> rods;             ///< each particle's rods (a staple's spine, left barb,
                                            ///< right barb) around r_i, not wrapped
    std::vector<double> diameter;           ///< per particle (disks); empty: all have D
    bool oriented = true;                   ///< the shape has an orientation (not disks)
    std::vector<double> angular_velocity;   ///< theta-dot_i (empty when not known)
    std::vector<int> contact_number;        ///< z_i
    std::vector<double> energy;             ///< elastic energy of staple i (half of each of its contacts)
    std::vector<ContactSegment> contacts;   ///< the contact network
};

}  // namespace staples
