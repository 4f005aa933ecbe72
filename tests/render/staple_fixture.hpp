#pragma once
/// \file staple_fixture.hpp
/// Hand-made snapshots for the renderer's tests and benchmark, built with docs/physics.md's
/// geometry (thin-rod drag, A = 4, D = 1) without the engine.

#include "snapshot.hpp"

#include <cmath>
#include <random>

namespace staples::render::testing {

/// Offset of the spine axis above r_i for the thin-rod drag model: c = l^2/(w + 2l).
inline double spine_offset(double A, double D) {
    const double w = A + 2 * D;
    return A * A / (w + 2 * A);
}

/// The three rod axes of a staple with reference point (x, y) and orientation theta.
inline std::array<RodAxis, 3> staple_rods(double x, double y, double theta, double A = 4.0, double D = 1.0) {
    const double c = spine_offset(A, D), h = 0.5 * (A + 2 * D);
    const Eigen::Vector2d body[3][2] = {{{-A / 2, c}, {A / 2, c}}, {{-h, c}, {-h, c - A}}, {{h, c}, {h, c - A}}};
    Eigen::Matrix2d rotation;
    rotation << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
    std::array<RodAxis, 3> rods;
    for (int k = 0; k < 3; ++k)
        rods[k] = RodAxis{Eigen::Vector2d(x, y) + rotation * body[k][0],
                          Eigen::Vector2d(x, y) + rotation * body[k][1]};
    return rods;
}

/// Appends a staple to `snapshot` (N, position, theta, rods, and zero dynamics).
inline void add_staple(Snapshot& snapshot, double x, double y, double theta, double omega = 0.0,
                       int contact_number = 0, double energy = 0.0) {
    snapshot.position.emplace_back(x, y);
    snapshot.theta.push_back(theta);
    snapshot.rods.push_back(staple_rods(x, y, theta, snapshot.A, snapshot.D));
    snapshot.angular_velocity.push_back(omega);
    snapshot.contact_number.push_back(contact_number);
    snapshot.energy.push_back(energy);
    snapshot.N = int(snapshot.position.size());
}

/// Nine staples in a box of side 24, every value distinct, one across the right edge and
/// one across the top, and three contacts: the golden scene.
inline Snapshot golden_scene() {
    Snapshot s;
    s.L = 24.0;
    s.time = 12.5;
    s.strain = 0.0;
    s.packing_fraction = 9 * 14.3562 / (24.0 * 24.0);
    s.pressure = 1.25e-3;
    s.mean_contact_number = 2.0 * 3 / 9;
    s.has_contacts = true;
    add_staple(s, -6.0, 6.0, 0.0, 0.8, 0, 0.0);
    add_staple(s, 1.0, 7.0, 0.7, -0.5, 1, 0.002);
    add_staple(s, 7.0, 3.0, 2.2, 0.3, 2, 0.004);
    add_staple(s, -7.0, -2.0, 3.6, -1.0, 3, 0.006);
    add_staple(s, 0.0, -1.0, 4.4, 0.0, 4, 0.008);
    add_staple(s, 6.0, -7.0, 5.5, 1.0, 5, 0.010);
    add_staple(s, -3.0, -8.5, 1.57, -0.2, 6, 0.001);
    add_staple(s, 10.8, 7.0, -0.9, 0.5, 7, 0.003);   // across the right edge
    add_staple(s, -1.0, 11.0, 3.14, -0.7, 8, 0.009); // across the top edge
    s.contacts.push_back({{-3.5, 6.5}, {-2.8, 6.6}, 0.4, 0, 1});
    s.contacts.push_back({{3.0, 0.5}, {2.2, 0.0}, 0.15, 2, 4});
    s.contacts.push_back({{-4.0, -5.0}, {-3.6, -5.6}, 0.05, 3, 6});
    return s;
}

/// `count` staples at random positions and angles in a box at packing fraction `phi`
/// (overlaps allowed: for drawing speed only).
inline Snapshot random_scene(int count, double phi, unsigned seed = 7) {
    Snapshot s;
    s.L = std::sqrt(count * 14.3562 / phi);
    s.packing_fraction = phi;
    s.has_contacts = true;
    std::mt19937 generator(seed);
    std::uniform_real_distribution<double> coordinate(-s.L / 2, s.L / 2), angle(0.0, 6.283185307179586);
    for (int i = 0; i < count; ++i) {
        const double x = coordinate(generator), y = coordinate(generator), theta = angle(generator);
        add_staple(s, x, y, theta, std::sin(theta), i % 9, 0.01 * (i % 5));
    }
    return s;
}

}  // namespace staples::render::testing
