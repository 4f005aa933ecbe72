#pragma once
/// \file staple.hpp
/// Geometry of one staple (docs/physics.md, "Geometry of one staple"): three spherocylinders
/// of axis length A and diameter D, and the drag model that fixes the reference point
/// r_i, the moment I and the anisotropy C of f(theta).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace staples {

/// How the drag is spread over a staple (docs/physics.md's table).
enum class DragModel {
    thin_rod,  ///< uniformly along the backbone (the default)
    area,      ///< uniformly over the area of the rods
};

/// "thin_rod" or "area".
std::string to_string(DragModel model);
/// Parses "thin_rod" or "area"; returns false for anything else.
bool parse_drag_model(const std::string& text, DragModel& out);

/// The particle shapes (docs/physics.md, "Other shapes"): every one is a union of rods.
enum class ShapeKind {
    staple,     ///< a spine and two barbs of axis A
    rod,        ///< one spherocylinder of axis A
    disk,       ///< a rod of zero length
    composite,  ///< 1 to 8 rods of diameter 1 in any body frame
};

/// "staple", "rod", "disk" or "composite".
std::string to_string(ShapeKind kind);
/// Parses a shape name; returns false for anything else.
bool parse_shape_kind(const std::string& text, ShapeKind& out);

/// Most rods one particle may have (a composite of 1 to 8 rods; a staple has 3).
inline constexpr int max_body_rods = 8;

/// Constants of one particle shape under one drag model (the struct is named after the
/// staple, the default; shape.hpp makes the others). Body frame: theta = 0, spine
/// along +x, barbs towards -y, origin at the reference point r_i.
struct StapleShape {
    double A = 4.0;                        ///< rod axis length
    double D = 1.0;                        ///< rod diameter (the unit of length)
    DragModel drag = DragModel::thin_rod;  ///< drag model (defines r_i)
    double offset = 0.0;                   ///< c: r_i lies this far below the spine axis
    double moment = 0.0;                   ///< I = int drag r'^2 / int drag
    double anisotropy = 0.0;               ///< C in f(theta) = (1 - C cos 2 theta) / 2
    double rod_area = 0.0;                 ///< a = A D + pi D^2 / 4
    double area = 0.0;                     ///< staple area = 3 a
    double reach = 0.0;                    ///< largest distance of an axis point from r_i
    double min_box = 0.0;                  ///< smallest allowed box side: longest chord + D
    /// Rod axes in the body frame, [0, rods) (a staple's spine, left barb, right barb);
    /// slots past the last rod repeat it.
    std::array<Eigen::Vector2d, max_body_rods> body_from{};
    /// rod ends in the body frame (body_from[k] -> body_to[k])
    std::array<Eigen::Vector2d, max_body_rods> body_to{};

    // The general body (shape.hpp): a staple has kind staple, 3 rods of length A, D = 1.
    ShapeKind kind = ShapeKind::staple;  ///< staple, rod, disk or composite
    int rods = 3;                        ///< rods per particle, 1..max_body_rods (body_from[0 .. rods))
    double max_len = 4.0;                ///< longest rod axis (A for a staple)
    double max_D = 1.0;                  ///< largest particle diameter (D but for polydisperse disks)
    bool uniform_length = true;          ///< all rods have length max_len
    /// Composite: the rods as given ([x0, y0, x1, y1] in the input frame), the body
    /// centre r_i in that frame and the angle delta from the input frame to the body
    /// frame (the principal axes of the drag's second moment): body = R(-delta)(p - centre).
    std::vector<std::array<double, 4>> input_rods;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< composite: r_i in the input frame
    double delta = 0.0;                                ///< composite: angle from the input frame to the body frame
    /// Disks and size-polydisperse rods: the species' diameters and number fractions.
    std::vector<double> species_D, species_fraction;
    /// Per particle, in the state's order: the diameter (disks, polydisperse rods; empty:
    /// every particle has D).
    std::vector<double> particle_D;

    /// Whether the shape has sizes per particle: disks, and rods given diameters (a rod
    /// of diameter d is the D = 1 rod scaled by d: axis A d, the same aspect ratio A/D).
    bool sized() const { return kind == ShapeKind::disk || (kind == ShapeKind::rod && !species_D.empty()); }
    /// The factor by which particle i's body (its rod axes) is scaled: d_i / D for
    /// polydisperse rods, 1 otherwise (a disk's axis is a point).
    double scale(int i) const {
        return kind == ShapeKind::rod && !particle_D.empty() ? particle_D[static_cast<std::size_t>(i)] / D : 1.0;
    }

    /// Whether the shape has an orientation (order parameters make sense): not a disk.
    bool oriented() const { return kind != ShapeKind::disk; }
    /// Whether the force field takes the general pair path (per-particle diameters,
    /// rods of several lengths or of zero length) rather than the staple's vector kernel.
    bool general_kernel() const { return !particle_D.empty() || !uniform_length || !(max_len > 0.0); }
    /// Diameter of particle i.
    double diameter(int i) const { return particle_D.empty() ? D : particle_D[static_cast<std::size_t>(i)]; }
    /// Total area of N particles (the sum of the particles' areas when they have sizes).
    double total_area(int N) const;

    /// The shape with axis length A > 0 under the given drag model.
    static StapleShape make(double A, DragModel drag);

    /// f(theta) of docs/physics.md: the shear flow's rotation rate factor.
    double rotation_factor(double theta) const;
    /// <|theta-dot|>/gamma-dot of an isolated staple in shear: sqrt(1 - C^2) / 2.
    double isolated_rotation_ratio() const;
    /// Packing fraction of N staples in a box of side L.
    double packing_fraction(int N, double L) const;
    /// Box side that gives packing fraction phi for N staples.
    double box_side(int N, double phi) const;
};

}  // namespace staples
