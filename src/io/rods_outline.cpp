// The outlines of rods and of their union, for the GSD type shapes (trajectory_export.hpp).
// Kept apart from the writers: Boost.Geometry is slow to compile.
#include "trajectory_export.hpp"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include <cmath>
#include <numbers>

namespace staples {

// A half circle round b from -n to +n, then one round a from +n to -n (n the axis' left
// normal).
std::vector<Eigen::Vector2d> rod_outline(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r,
                                         int arc_segments) {
    const Eigen::Vector2d d = b - a;
    const double len = d.norm();
    const double phi = len > 0 ? std::atan2(d.y(), d.x()) : 0.0;
    const double pi = std::numbers::pi;
    std::vector<Eigen::Vector2d> v;
    auto arc = [&](const Eigen::Vector2d& c, double from) {
        for (int k = 0; k <= arc_segments; ++k) {
            const double t = from + pi * k / arc_segments;
            v.emplace_back(c.x() + r * std::cos(t), c.y() + r * std::sin(t));
        }
    };
    arc(b, phi - 0.5 * pi);
    arc(a, phi + 0.5 * pi);
    return v;
}

std::vector<std::vector<Eigen::Vector2d>> rods_outline(const StapleShape& shape, int arc_segments) {
    namespace bg = boost::geometry;
    using Point = bg::model::d2::point_xy<double>;
    using Polygon = bg::model::polygon<Point, false, true>;  // counter-clockwise, closed
    using Multi = bg::model::multi_polygon<Polygon>;
    Multi all;
    for (int k = 0; k < shape.rods; ++k) {
        Polygon p;
        for (const Eigen::Vector2d& q : rod_outline(shape.body_from[k], shape.body_to[k], 0.5 * shape.D, arc_segments))
            bg::append(p.outer(), Point(q.x(), q.y()));
        bg::correct(p);
        Multi next;
        bg::union_(all, p, next);
        all = std::move(next);
    }
    std::vector<std::vector<Eigen::Vector2d>> rings;
    auto add = [&rings](const auto& ring) {
        std::vector<Eigen::Vector2d> v;
        for (const Point& q : ring) v.emplace_back(q.x(), q.y());
        if (v.size() > 1 && v.front() == v.back()) v.pop_back();  // the closing repeat
        rings.push_back(std::move(v));
    };
    for (const Polygon& p : all) {
        add(p.outer());
        for (const auto& hole : p.inners()) add(hole);
    }
    return rings;
}

}  // namespace staples
