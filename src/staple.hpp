#pragma once
/// \file staple.hpp
/// Geometry of one staple (docs/physics.md, "Geometry of one staple"): three spherocylinders
/// of axis length A and diameter D, and the drag model that fixes the reference point
/// r_i, the moment I and the anisotropy C of f(theta).

#include <Eigen/Core>
#include <array>
#include <string>

namespace staples {

/// How the drag is spread over a staple (docs/physics.md's table).
enum class DragModel { thin_rod, area };

/// "thin_rod" or "area".
std::string to_string(DragModel model);
/// Parses "thin_rod" or "area"; returns false for anything else.
bool parse_drag_model(const std::string& text, DragModel& out);

/// Constants of one staple shape under one drag model. Body frame: theta = 0, spine
/// along +x, barbs towards -y, origin at the reference point r_i.
struct StapleShape {
    double A = 4.0;                 ///< rod axis length
    double D = 1.0;                 ///< rod diameter (the unit of length)
    DragModel drag = DragModel::thin_rod;
    double offset = 0.0;            ///< c: r_i lies this far below the spine axis
    double moment = 0.0;            ///< I = int drag r'^2 / int drag
    double anisotropy = 0.0;        ///< C in f(theta) = (1 - C cos 2 theta) / 2
    double rod_area = 0.0;          ///< a = A D + pi D^2 / 4
    double area = 0.0;              ///< staple area = 3 a
    double reach = 0.0;             ///< largest distance of an axis point from r_i
    double min_box = 0.0;           ///< smallest allowed box side: longest chord + D
    std::array<Eigen::Vector2d, 3> body_from{};  ///< rod axes in the body frame (spine, left, right)
    std::array<Eigen::Vector2d, 3> body_to{};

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
