#include "contact.hpp"

#include "contact_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace staples {
namespace {

using Vec = Eigen::Vector2d;

using kernel::crossing_distance;
using kernel::parallel_tolerance;

double cross(const Vec& u, const Vec& v) { return u.x() * v.y() - u.y() * v.x(); }

// Intersection of two segments that are not parallel; false when they do not meet.
bool intersect(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1, Vec& at) {
    const Vec u = a1 - a0, v = b1 - b0, w = b0 - a0;
    const double denom = cross(u, v);
    if (denom == 0.0) return false;
    const double s = cross(w, v) / denom;
    const double t = cross(w, u) / denom;
    if (s < 0.0 || s > 1.0 || t < 0.0 || t > 1.0) return false;
    at = a0 + s * u;
    return true;
}

// Nearest point to x on s0 + t v, t in [0, 1], given 1 / |v|^2 (0 for a point).
Vec nearest_on(const Vec& x, const Vec& s0, const Vec& v, double inv_vv) {
    const double t = std::clamp((x - s0).dot(v) * inv_vv, 0.0, 1.0);
    return s0 + t * v;
}

// 1 / |v|^2, or 0 for a zero-length segment (whose nearest point is then its start).
double inverse_squared_length(const Vec& v) {
    const double vv = v.squaredNorm();
    return vv > 0.0 ? 1.0 / vv : 0.0;
}

// The nearest of the four endpoint-to-segment pairs (ties keep the earlier of a0, a1,
// b0, b1), squared distance: docs/physics.md's rule literally, for the cases the branch-free
// kernel leaves to this file.
ClosestPoints endpoint_pair_squared(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1) {
    const Vec u = a1 - a0, v = b1 - b0;
    const double inv_uu = inverse_squared_length(u), inv_vv = inverse_squared_length(v);
    ClosestPoints best;
    best.distance = INFINITY;
    auto consider = [&](const Vec& p, const Vec& q) {
        const double d2 = (p - q).squaredNorm();
        if (d2 < best.distance) {
            best.p = p;
            best.q = q;
            best.distance = d2;
        }
    };
    consider(a0, nearest_on(a0, b0, v, inv_vv));
    consider(a1, nearest_on(a1, b0, v, inv_vv));
    consider(nearest_on(b0, a0, u, inv_uu), b0);
    consider(nearest_on(b1, a0, u, inv_uu), b1);
    best.kind = ClosestKind::endpoint;
    return best;
}

ClosestPoints endpoint_pair(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1) {
    ClosestPoints best = endpoint_pair_squared(a0, a1, b0, b1);
    best.distance = std::sqrt(best.distance);
    return best;
}

// Midpoint of the part of segment s (origin s0, unit direction e, length len) that
// overlaps the projection of x0-x1 onto s's line; false when the projections miss.
bool overlap_midpoint(const Vec& s0, const Vec& e, double len, const Vec& x0, const Vec& x1, Vec& mid) {
    const double t0 = (x0 - s0).dot(e), t1 = (x1 - s0).dot(e);
    const double lo = std::max(0.0, std::min(t0, t1));
    const double hi = std::min(len, std::max(t0, t1));
    if (lo > hi) return false;
    mid = s0 + 0.5 * (lo + hi) * e;
    return true;
}

}  // namespace

ClosestPoints closest_points(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1) {
    const Vec u = a1 - a0, v = b1 - b0;
    const double la = u.norm(), lb = v.norm();
    ClosestPoints out;
    if (la > 0.0 && lb > 0.0) {
        const Vec ea = u / la, eb = v / lb;
        if (std::abs(cross(ea, eb)) < parallel_tolerance) {
            Vec p = Vec::Zero(), q = Vec::Zero();
            const bool pa = overlap_midpoint(a0, ea, la, b0, b1, p);
            const bool pb = overlap_midpoint(b0, eb, lb, a0, a1, q);
            if (pa && pb) {
                out.p = p;
                out.q = q;
                out.distance = (p - q).norm();
                out.kind = ClosestKind::parallel;
                if (out.distance < crossing_distance) {
                    out.kind = ClosestKind::crossing;  // collinear overlap
                    out.crossing_point = 0.5 * (p + q);
                }
                return out;
            }
            out = endpoint_pair(a0, a1, b0, b1);  // projections miss: nearest endpoints
        } else {
            Vec at;
            if (intersect(a0, a1, b0, b1, at)) {
                out.p = out.q = at;
                out.distance = 0.0;
                out.kind = ClosestKind::crossing;
                out.crossing_point = at;
                return out;
            }
            out = endpoint_pair(a0, a1, b0, b1);
        }
    } else {
        out = endpoint_pair(a0, a1, b0, b1);  // a zero-length axis is a point
    }
    if (out.distance < crossing_distance) {
        out.kind = ClosestKind::crossing;
        out.crossing_point = 0.5 * (out.p + out.q);
    }
    return out;
}

double segment_distance(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1) {
    const Vec u = a1 - a0, v = b1 - b0;
    Vec at;
    if (cross(u, v) != 0.0 && intersect(a0, a1, b0, b1, at)) return 0.0;
    return endpoint_pair(a0, a1, b0, b1).distance;
}

namespace {

// Fills a contact from closest points that are not crossing (d > 0).
void harmonic_contact(const ClosestPoints& cp, double D, RodContact& out) {
    const double d = cp.distance;
    out.p = cp.p;
    out.q = cp.q;
    out.overlap = 1.0 - d / D;
    out.energy = 0.5 * out.overlap * out.overlap;
    out.force_on_a = (out.overlap / D) * (cp.p - cp.q) / d;
    out.point = 0.5 * (cp.p + cp.q);
    out.crossing = false;
}

}  // namespace

bool rod_contact(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1, double D, RodContact& out) {
    // The common case (axes not parallel, not crossing) through the branch-free kernel
    // that the vector pair loop runs too (contact_kernel.hpp), so both give the same
    // bits; every other case through closest_points.
    kernel::Closest<double> g = kernel::closest_of_ends(a0.x(), a0.y(), a1.x(), a1.y(), b0.x(), b0.y(), b1.x(), b1.y());
    if (g.generic) {
        if (!(g.d2 < D * D)) return false;
        const kernel::Harmonic<double> h = kernel::harmonic(g, D, 1.0 / D);
        if (g.generic) {
            const Vec half_pq(0.5 * g.pqx, 0.5 * g.pqy);
            out.point = a0 + Vec(g.cx, g.cy);
            out.p = out.point + half_pq;
            out.q = out.point - half_pq;
            out.overlap = h.overlap;
            out.energy = 0.5 * h.overlap * h.overlap;
            out.force_on_a = Vec(h.fx, h.fy);
            out.crossing = false;
            return true;
        }
    }
    const ClosestPoints cp = closest_points(a0, a1, b0, b1);
    if (cp.distance >= D) return false;
    if (cp.kind == ClosestKind::crossing) {
        // docs/physics.md's crossing rule: |F| = 1/D, pushing a away from b across a's axis.
        const Vec u = a1 - a0;
        const double la = u.norm();
        const Vec ea = la > 0.0 ? Vec(u / la) : Vec(1.0, 0.0);
        const Vec between = 0.5 * (a0 + a1) - 0.5 * (b0 + b1);
        Vec dir = between - between.dot(ea) * ea;
        const double n = dir.norm();
        dir = n > 0.0 ? Vec(dir / n) : Vec(-ea.y(), ea.x());
        out.p = cp.p;
        out.q = cp.q;
        out.force_on_a = dir / D;
        out.point = cp.crossing_point;
        out.overlap = 1.0;
        out.energy = 0.5;
        out.crossing = true;
        return true;
    }
    harmonic_contact(cp, D, out);
    return true;
}

}  // namespace staples
