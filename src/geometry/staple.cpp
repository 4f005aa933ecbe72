#include "staple.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace staples {

std::string to_string(DragModel model) { return model == DragModel::thin_rod ? "thin_rod" : "area"; }

bool parse_drag_model(const std::string& text, DragModel& out) {
    if (text == "thin_rod") {
        out = DragModel::thin_rod;
        return true;
    }
    if (text == "area") {
        out = DragModel::area;
        return true;
    }
    return false;
}

std::string to_string(ShapeKind kind) {
    switch (kind) {
        case ShapeKind::staple: return "staple";
        case ShapeKind::rod: return "rod";
        case ShapeKind::disk: return "disk";
        case ShapeKind::composite: return "composite";
    }
    return "staple";
}

bool parse_shape_kind(const std::string& text, ShapeKind& out) {
    for (ShapeKind k : {ShapeKind::staple, ShapeKind::rod, ShapeKind::disk, ShapeKind::composite})
        if (text == to_string(k)) {
            out = k;
            return true;
        }
    return false;
}

double StapleShape::total_area(int N) const {
    if (!particle_D.empty() && particle_D.size() == static_cast<std::size_t>(N)) {
        double sum = 0.0;
        // A disk of diameter d has area pi d^2 / 4; a polydisperse rod of diameter d is the
        // D = 1 rod (area rod_area) scaled by d.
        const double unit = kind == ShapeKind::disk ? std::numbers::pi / 4 : rod_area;
        for (double d : particle_D) sum += unit * d * d;
        return sum;
    }
    return N * area;
}

StapleShape StapleShape::make(double A, DragModel drag) {
    constexpr double pi = std::numbers::pi;
    StapleShape s;
    s.A = A;
    s.D = 1.0;
    s.drag = drag;
    const double D = s.D;
    const double h = (A + 2 * D) / 2;  // barb axis x position
    s.rod_area = A * D + pi * D * D / 4;
    s.area = 3 * s.rod_area;

    if (drag == DragModel::thin_rod) {
        // The paper's Appendix: a backbone of a spine of length w between the barb axes
        // and two barbs of length l, drag spread uniformly along it.
        const double w = A + 2 * D, l = A;
        s.offset = l * l / (w + 2 * l);
        s.moment = (w * w * w / 12 + w * w * l / 2 + 2 * l * l * l / 3 - s.offset * l * l) / (w + 2 * l);
        const double b = l / w;
        const double b2 = b * b, b3 = b2 * b, b4 = b3 * b;
        s.anisotropy = (1 + 8 * b + 12 * b2 - 8 * b3 - 4 * b4) / (1 + 8 * b + 12 * b2 + 8 * b3 + 4 * b4);
    } else {
        // Uniform drag over the three spherocylinders: second moments about the centroid.
        const double R = D / 2;
        const double m_par =
            R * A * A * A / 6 + pi * R * R * A * A / 4 + 4 * A * R * R * R / 3 + pi * R * R * R * R / 4;
        const double m_perp = 2 * A * R * R * R / 3 + pi * R * R * R * R / 4;
        const double a = s.rod_area;
        s.offset = A / 3;
        const double c = s.offset;
        const double yb = c - A / 2;  // barb centres relative to r_i
        const double mxx = m_par + (m_perp + a * h * h) * 2;
        const double myy = (m_perp + a * c * c) + 2 * (m_par + a * yb * yb);
        s.moment = (mxx + myy) / s.area;
        s.anisotropy = (mxx - myy) / (mxx + myy);
    }

    const double c = s.offset;
    s.body_from = {Eigen::Vector2d(-A / 2, c), Eigen::Vector2d(-h, c), Eigen::Vector2d(h, c)};
    s.body_to = {Eigen::Vector2d(A / 2, c), Eigen::Vector2d(-h, c - A), Eigen::Vector2d(h, c - A)};
    for (int k = 3; k < max_body_rods; ++k) {  // the unused slots repeat the last rod
        s.body_from[k] = s.body_from[2];
        s.body_to[k] = s.body_to[2];
    }
    s.reach = 0;
    for (int k = 0; k < 3; ++k) s.reach = std::max({s.reach, s.body_from[k].norm(), s.body_to[k].norm()});
    s.min_box = std::sqrt((A + 2 * D) * (A + 2 * D) + A * A) + D;
    s.kind = ShapeKind::staple;
    s.rods = 3;
    s.max_len = A;
    s.max_D = D;
    s.uniform_length = true;
    return s;
}

double StapleShape::rotation_factor(double theta) const { return 0.5 * (1 - anisotropy * std::cos(2 * theta)); }

double StapleShape::isolated_rotation_ratio() const { return 0.5 * std::sqrt(1 - anisotropy * anisotropy); }

double StapleShape::packing_fraction(int N, double L) const { return total_area(N) / (L * L); }

double StapleShape::box_side(int N, double phi) const { return std::sqrt(total_area(N) / phi); }

}  // namespace staples
