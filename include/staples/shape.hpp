#pragma once
/// \file shape.hpp
/// Particle shapes other than the staple, all as unions of rods (docs/physics.md, "Other
/// shapes"): one spherocylinder, disks (rods of zero length, several diameters) and any
/// composite of up to max_body_rods rods. Each gets its body centre, moment I and
/// anisotropy C under both drag models, computed from its rods.

#include "staple.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace staples {

/// What a scene says about the shape ([system] shape, A, drag, diameters, fractions, rods).
struct ShapeSpec {
    ShapeKind kind = ShapeKind::staple;       ///< staple, rod, disk or composite
    double A = 4.0;                           ///< staple and rod
    DragModel drag = DragModel::thin_rod;     ///< drag model
    std::vector<double> diameters{1.0};       ///< disk species
    std::vector<double> fractions{1.0};       ///< their number fractions
    std::vector<std::array<double, 4>> rods;  ///< composite: [x0, y0, x1, y1] in the input frame
};

/// One spherocylinder of axis length A > 0 along the body x axis. Given diameters (and
/// their number fractions, as for disks), the rods are size-polydisperse with one aspect
/// ratio A/D: a particle of diameter d has axis A d (Marschall & Teitel's bidisperse
/// spherocylinders); the drag constants I and C stay those of the D = 1 rod. An empty
/// list or diameters = [1] give the monodisperse rod.
StapleShape make_rod_shape(double A, DragModel drag, const std::vector<double>& diameters = {},
                           const std::vector<double>& fractions = {});
/// Disks of the given diameters (> 0) and number fractions (> 0, summing to 1 within
/// 1e-9); the particles get their sizes from assign_particle_sizes().
StapleShape make_disk_shape(const std::vector<double>& diameters, const std::vector<double>& fractions, DragModel drag);
/// A body of 1..max_body_rods rods of diameter 1, given in any frame: centred on its
/// drag centre and turned onto the principal axes of the drag's second moment.
StapleShape make_composite_shape(const std::vector<std::array<double, 4>>& rods, DragModel drag);
/// The shape a spec describes (throws InputError on a bad spec).
StapleShape make_shape(const ShapeSpec& spec);
/// The same shape under another drag model (any kind).
StapleShape with_drag(const StapleShape& shape, DragModel drag);

/// Sets shape.particle_D for N disks (or polydisperse rods): round(f_s N) of species s (the last takes the rest),
/// shuffled by a generator seeded from `seed` (the same sizes on every platform). Shapes
/// without species keep particle_D empty.
void assign_particle_sizes(StapleShape& shape, int N, std::uint64_t seed);

/// The shape in one word, for checkpoints: "disk:1,1.4:0.5,0.5", "rod:1,1.4:0.5,0.5" or "composite:x0,y0,x1,y1;..."
/// (17 significant digits), and its inverse (false on a malformed word).
std::string shape_word(const StapleShape& shape);
/// The inverse of shape_word; false on a malformed word.
bool parse_shape_word(const std::string& word, DragModel drag, double A, StapleShape& out);

/// Area, first and second moments (about the input origin) of rods of diameter 1: the
/// sum of the closed forms of each spherocylinder, or (numeric) the union of the rods
/// integrated in 400000 vertical slices, as a body with overlapping rods gets them.
struct AreaMoments {
    double area = 0.0;                                 ///< total area
    Eigen::Vector2d first = Eigen::Vector2d::Zero();   ///< first moment (area times centroid)
    Eigen::Matrix2d second = Eigen::Matrix2d::Zero();  ///< second moment tensor
};
/// The moments of `rods` (numeric: of their union).
AreaMoments area_moments(const std::vector<std::array<double, 4>>& rods, bool numeric);

}  // namespace staples
