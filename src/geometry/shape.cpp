#include "shape.hpp"

#include "contact.hpp"
#include "error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

namespace staples {
namespace {

constexpr double pi = std::numbers::pi;
// Slices of the numeric union of overlapping capsules (midpoint rule in x): the area and
// moments of capsules that do not overlap come out within 1e-7 of their closed forms
// (tests/engine/test_shapes.cpp).
constexpr int union_slices = 400000;

using Eigen::Matrix2d;
using Eigen::Vector2d;

struct Segment {
    Vector2d p0, p1;
    double length() const { return (p1 - p0).norm(); }
    Vector2d mid() const { return 0.5 * (p0 + p1); }
    // Unit axis (x for a zero-length rod).
    Vector2d unit() const {
        const double l = length();
        return l > 0.0 ? Vector2d((p1 - p0) / l) : Vector2d(1.0, 0.0);
    }
};

// Zeroth, first and second moments of a weight distribution about the input origin.
struct Moments {
    double w = 0.0;
    Vector2d first = Vector2d::Zero();
    Matrix2d second = Matrix2d::Zero();
};

// Drag spread uniformly along the axes (thin_rod): each axis of length l adds l at its
// midpoint and l^3/12 along itself.
Moments line_moments(const std::vector<Segment>& rods) {
    Moments m;
    for (const Segment& s : rods) {
        const double l = s.length();
        const Vector2d c = s.mid(), u = s.unit();
        m.w += l;
        m.first += l * c;
        m.second += l * c * c.transpose() + (l * l * l / 12) * u * u.transpose();
    }
    return m;
}

// The area of each spherocylinder (radius R) counted on its own: the closed forms of
// docs/physics.md's area model, about the input origin.
Moments rod_area_moments(const std::vector<Segment>& rods, double R) {
    Moments m;
    for (const Segment& s : rods) {
        const double A = s.length();
        const double a = 2 * R * A + pi * R * R;
        const double m_par =
            R * A * A * A / 6 + pi * R * R * A * A / 4 + 4 * A * R * R * R / 3 + pi * R * R * R * R / 4;
        const double m_perp = 2 * A * R * R * R / 3 + pi * R * R * R * R / 4;
        const Vector2d c = s.mid(), u = s.unit();
        const Matrix2d uu = u * u.transpose();
        m.w += a;
        m.first += a * c;
        m.second += m_par * uu + m_perp * (Matrix2d::Identity() - uu) + a * c * c.transpose();
    }
    return m;
}

// The vertical section of one capsule at abscissa x: false when the line misses it.
bool capsule_section(const Segment& s, double R, double x, double& lo, double& hi) {
    lo = std::numeric_limits<double>::infinity();
    hi = -lo;
    for (const Vector2d& e : {s.p0, s.p1}) {
        const double dx = x - e.x();
        if (std::abs(dx) <= R) {
            const double h = std::sqrt(R * R - dx * dx);
            lo = std::min(lo, e.y() - h);
            hi = std::max(hi, e.y() + h);
        }
    }
    if (s.length() > 0.0) {
        const Vector2d n = R * Vector2d(-s.unit().y(), s.unit().x());
        const Vector2d q[4] = {s.p0 + n, s.p1 + n, s.p1 - n, s.p0 - n};
        for (int k = 0; k < 4; ++k) {
            const Vector2d& a = q[k];
            const Vector2d& b = q[(k + 1) % 4];
            if (a.x() == b.x()) continue;
            const double t = (x - a.x()) / (b.x() - a.x());
            if (t < 0.0 || t > 1.0) continue;
            const double y = a.y() + t * (b.y() - a.y());
            lo = std::min(lo, y);
            hi = std::max(hi, y);
        }
    }
    return lo <= hi;
}

// The union of the capsules, integrated in vertical slices (midpoint rule in x, exact in
// y over the merged intervals): for bodies whose rods overlap, where no closed form is
// at hand.
Moments union_area_moments(const std::vector<Segment>& rods, double R, int slices) {
    double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
    for (const Segment& s : rods)
        for (const Vector2d& e : {s.p0, s.p1}) {
            x_min = std::min(x_min, e.x() - R);
            x_max = std::max(x_max, e.x() + R);
        }
    // The sections jump or kink where a cap or a rod edge begins: at those abscissae
    // the slices are cut, so that the midpoint rule sees only smooth pieces (a jump
    // inside a slice would cost O(dx)).
    std::vector<double> cuts = {x_min, x_max};
    for (const Segment& s : rods) {
        const Vector2d n = R * Vector2d(-s.unit().y(), s.unit().x());
        for (const Vector2d& e : {s.p0, s.p1}) {
            for (double x : {e.x() - R, e.x(), e.x() + R, e.x() + n.x(), e.x() - n.x()}) cuts.push_back(x);
        }
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    Moments m;
    std::vector<std::pair<double, double>> spans;
    const double width = x_max - x_min;
    for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
        const double a = cuts[piece], b = cuts[piece + 1];
        if (!(b > a)) continue;
        const int n_slices = std::max(8, static_cast<int>(std::ceil(slices * (b - a) / width)));
        const double dx = (b - a) / n_slices;
        for (int k = 0; k < n_slices; ++k) {
            const double x = a + (k + 0.5) * dx;
            spans.clear();
            for (const Segment& s : rods) {
                double lo, hi;
                if (capsule_section(s, R, x, lo, hi)) spans.emplace_back(lo, hi);
            }
            std::sort(spans.begin(), spans.end());
            double w = 0.0, sy = 0.0, syy = 0.0;
            double run_lo = 0.0, run_hi = 0.0;
            bool open = false;
            auto flush = [&] {
                w += run_hi - run_lo;
                sy += (run_hi * run_hi - run_lo * run_lo) / 2;
                syy += (run_hi * run_hi * run_hi - run_lo * run_lo * run_lo) / 3;
            };
            for (const auto& [lo, hi] : spans) {
                if (open && lo <= run_hi) {
                    run_hi = std::max(run_hi, hi);
                    continue;
                }
                if (open) flush();
                run_lo = lo;
                run_hi = hi;
                open = true;
            }
            if (open) flush();
            m.w += w * dx;
            m.first += Vector2d(x * w, sy) * dx;
            m.second(0, 0) += x * x * w * dx;
            m.second(1, 1) += syy * dx;
            m.second(0, 1) += x * sy * dx;
        }
    }
    m.second(1, 0) = m.second(0, 1);
    return m;
}

// Whether two rods of a body overlap in area (axes closer than D).
bool rods_overlap(const std::vector<Segment>& rods, double D) {
    for (std::size_t a = 0; a < rods.size(); ++a)
        for (std::size_t b = a + 1; b < rods.size(); ++b)
            if (segment_distance(rods[a].p0, rods[a].p1, rods[b].p0, rods[b].p1) < D) return true;
    return false;
}

// The general body: rods of diameter 1 in an input frame.
StapleShape make_body(ShapeKind kind, const std::vector<std::array<double, 4>>& input, DragModel drag) {
    if (input.empty() || static_cast<int>(input.size()) > max_body_rods)
        throw InputError("a body needs 1 to " + std::to_string(max_body_rods) + " rods");
    std::vector<Segment> rods;
    for (const auto& r : input) {
        for (double v : r)
            if (!std::isfinite(v) || std::abs(v) > 1e6) throw InputError("rod coordinates must be finite numbers");
        rods.push_back({Vector2d(r[0], r[1]), Vector2d(r[2], r[3])});
    }
    StapleShape s;
    s.kind = kind;
    s.D = 1.0;
    s.max_D = 1.0;
    s.drag = drag;
    s.rods = static_cast<int>(rods.size());
    s.input_rods = input;
    const double R = s.D / 2;

    // Area (for phi): the sum of the rods' areas unless two of them overlap.
    const bool overlap = rods_overlap(rods, s.D);
    const Moments area = overlap ? union_area_moments(rods, R, union_slices) : rod_area_moments(rods, R);
    s.rod_area = 2 * R * rods.front().length() + pi * R * R;
    s.area = area.w;

    double total_length = 0.0;
    for (const Segment& r : rods) total_length += r.length();
    // thin_rod needs some length; a body of points takes the area model.
    const Moments m = drag == DragModel::thin_rod && total_length > 0.0 ? line_moments(rods) : area;
    s.centre = m.first / m.w;
    const Matrix2d M = m.second - m.w * s.centre * s.centre.transpose();  // about the centre
    const double trace = M.trace();
    s.delta = 0.0;
    if (std::abs(M(0, 1)) > 1e-12 * trace) s.delta = 0.5 * std::atan2(2 * M(0, 1), M(0, 0) - M(1, 1));
    const double c = std::cos(s.delta), sn = std::sin(s.delta);
    Matrix2d back;  // R(-delta)
    back << c, sn, -sn, c;
    const Matrix2d Mb = back * M * back.transpose();
    s.moment = trace / m.w;
    s.anisotropy = s.delta == 0.0 ? (M(0, 0) - M(1, 1)) / trace : (Mb(0, 0) - Mb(1, 1)) / trace;
    s.offset = 0.0;

    s.max_len = 0.0;
    s.uniform_length = true;
    for (int k = 0; k < s.rods; ++k) {
        s.body_from[k] = back * (rods[k].p0 - s.centre);
        s.body_to[k] = back * (rods[k].p1 - s.centre);
        s.max_len = std::max(s.max_len, rods[k].length());
    }
    for (int k = 0; k < s.rods; ++k)
        if (rods[k].length() != s.max_len) s.uniform_length = false;
    // Unused slots repeat the last rod.
    for (int k = s.rods; k < max_body_rods; ++k) {
        s.body_from[k] = s.body_from[s.rods - 1];
        s.body_to[k] = s.body_to[s.rods - 1];
    }
    s.A = s.max_len;
    s.reach = 0.0;
    double chord = 0.0;
    for (int a = 0; a < s.rods; ++a)
        for (const Vector2d& e : {s.body_from[a], s.body_to[a]}) {
            s.reach = std::max(s.reach, e.norm());
            for (int b = 0; b < s.rods; ++b)
                for (const Vector2d& f : {s.body_from[b], s.body_to[b]}) chord = std::max(chord, (e - f).norm());
        }
    s.min_box = chord + s.max_D;
    return s;
}

std::string number(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::vector<double> numbers_of(const std::string& text, char sep, bool& ok) {
    std::vector<double> out;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, sep)) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v)) ok = false;
        out.push_back(v);
    }
    return out;
}

}  // namespace

namespace {

// Species diameters in (0, 100] with number fractions in (0, 1] summing to 1.
void check_species(const std::vector<double>& diameters, const std::vector<double>& fractions, const char* who) {
    if (diameters.empty()) throw InputError(std::string(who) + " need at least one diameter");
    if (fractions.size() != diameters.size())
        throw InputError("fractions must have as many entries as diameters (" + std::to_string(diameters.size()) + ")");
    double sum = 0.0;
    for (std::size_t k = 0; k < diameters.size(); ++k) {
        if (!(diameters[k] > 0) || !(diameters[k] <= 100)) throw InputError("diameters must be in (0, 100]");
        if (!(fractions[k] > 0) || !(fractions[k] <= 1)) throw InputError("fractions must be in (0, 1]");
        sum += fractions[k];
    }
    if (std::abs(sum - 1.0) > 1e-9) throw InputError("fractions must sum to 1");
}

}  // namespace

StapleShape make_rod_shape(double A, DragModel drag, const std::vector<double>& diameters,
                           const std::vector<double>& fractions) {
    if (!(A > 0) || !std::isfinite(A)) throw InputError("a rod needs A > 0");
    StapleShape s = make_body(ShapeKind::rod, {{-A / 2, 0.0, A / 2, 0.0}}, drag);
    s.input_rods.clear();
    const bool mono = diameters.empty() || (diameters.size() == 1 && diameters[0] == 1.0);
    if (mono) return s;
    check_species(diameters, fractions, "rods");
    // Particle i is the D = 1 rod scaled by d_i (StapleShape::scale): the largest sets the
    // reach, the longest axis and the smallest box; the area is the species' mean.
    s.species_D = diameters;
    s.species_fraction = fractions;
    s.max_D = *std::max_element(diameters.begin(), diameters.end());
    s.max_len = A * s.max_D;
    s.uniform_length = diameters.size() == 1 && diameters[0] == 1.0;
    s.reach *= s.max_D;
    s.min_box = A * s.max_D + s.max_D;
    double mean = 0.0;
    for (std::size_t k = 0; k < diameters.size(); ++k) mean += fractions[k] * diameters[k] * diameters[k];
    s.area = mean * s.rod_area;
    return s;
}

StapleShape make_disk_shape(const std::vector<double>& diameters, const std::vector<double>& fractions,
                            DragModel drag) {
    check_species(diameters, fractions, "disks");
    StapleShape s;
    s.kind = ShapeKind::disk;
    s.drag = drag;
    s.D = 1.0;
    s.rods = 1;
    s.body_from.fill(Vector2d::Zero());
    s.body_to.fill(Vector2d::Zero());
    s.species_D = diameters;
    s.species_fraction = fractions;
    s.A = 0.0;
    s.max_len = 0.0;
    s.uniform_length = true;
    s.max_D = *std::max_element(diameters.begin(), diameters.end());
    // The mean area and the area-weighted moment D^2/8 of a uniform disk (torques vanish,
    // so I only scales a zero); C = 0: a disk in shear turns with the vorticity.
    double area = 0.0, second = 0.0;
    for (std::size_t k = 0; k < diameters.size(); ++k) {
        const double a = pi * diameters[k] * diameters[k] / 4;
        area += fractions[k] * a;
        second += fractions[k] * a * diameters[k] * diameters[k] / 8;
    }
    s.area = area;
    s.rod_area = area;
    s.moment = second / area;
    s.anisotropy = 0.0;
    s.offset = 0.0;
    s.reach = 0.0;
    s.min_box = s.max_D;
    return s;
}

StapleShape make_composite_shape(const std::vector<std::array<double, 4>>& rods, DragModel drag) {
    return make_body(ShapeKind::composite, rods, drag);
}

StapleShape make_shape(const ShapeSpec& spec) {
    switch (spec.kind) {
        case ShapeKind::staple:
            if (!(spec.A > 0) || !std::isfinite(spec.A)) throw InputError("a staple needs A > 0");
            return StapleShape::make(spec.A, spec.drag);
        case ShapeKind::rod: return make_rod_shape(spec.A, spec.drag, spec.diameters, spec.fractions);
        case ShapeKind::disk: return make_disk_shape(spec.diameters, spec.fractions, spec.drag);
        case ShapeKind::composite: return make_composite_shape(spec.rods, spec.drag);
    }
    return StapleShape::make(spec.A, spec.drag);
}

StapleShape with_drag(const StapleShape& shape, DragModel drag) {
    StapleShape s;
    switch (shape.kind) {
        case ShapeKind::staple: s = StapleShape::make(shape.A, drag); break;
        case ShapeKind::rod: s = make_rod_shape(shape.A, drag, shape.species_D, shape.species_fraction); break;
        case ShapeKind::disk: s = make_disk_shape(shape.species_D, shape.species_fraction, drag); break;
        case ShapeKind::composite: s = make_composite_shape(shape.input_rods, drag); break;
    }
    s.particle_D = shape.particle_D;
    return s;
}

void assign_particle_sizes(StapleShape& shape, int N, std::uint64_t seed) {
    shape.particle_D.clear();
    if (!shape.sized()) return;
    const std::size_t species = shape.species_D.size();
    std::vector<double> sizes;
    sizes.reserve(static_cast<std::size_t>(N));
    for (std::size_t k = 0; k < species; ++k) {
        const long long want =
            k + 1 == species ? N - static_cast<long long>(sizes.size()) : std::llround(shape.species_fraction[k] * N);
        for (long long q = 0; q < want && static_cast<int>(sizes.size()) < N; ++q) sizes.push_back(shape.species_D[k]);
    }
    // Fisher-Yates with 64-bit draws (std::shuffle's order differs between libraries).
    std::mt19937_64 rng(seed ^ 0x5bd1e9955bd1e995ULL);
    for (std::size_t i = sizes.size(); i > 1; --i) std::swap(sizes[i - 1], sizes[rng() % i]);
    shape.particle_D = std::move(sizes);
}

std::string shape_word(const StapleShape& shape) {
    std::string w = to_string(shape.kind);
    if (shape.sized()) {
        w += ':';
        for (std::size_t k = 0; k < shape.species_D.size(); ++k) w += (k ? "," : "") + number(shape.species_D[k]);
        w += ':';
        for (std::size_t k = 0; k < shape.species_fraction.size(); ++k)
            w += (k ? "," : "") + number(shape.species_fraction[k]);
    } else if (shape.kind == ShapeKind::composite) {
        w += ':';
        for (std::size_t k = 0; k < shape.input_rods.size(); ++k) {
            if (k) w += ';';
            for (int q = 0; q < 4; ++q) w += (q ? "," : "") + number(shape.input_rods[k][q]);
        }
    }
    return w;
}

bool parse_shape_word(const std::string& word, DragModel drag, double A, StapleShape& out) {
    const auto colon = word.find(':');
    ShapeKind kind;
    if (!parse_shape_kind(word.substr(0, colon), kind)) return false;
    try {
        if (kind == ShapeKind::staple || (kind == ShapeKind::rod && colon == std::string::npos)) {
            if (colon != std::string::npos) return false;
            out = kind == ShapeKind::staple ? StapleShape::make(A, drag) : make_rod_shape(A, drag);
            return true;
        }
        if (colon == std::string::npos) return false;
        const std::string rest = word.substr(colon + 1);
        bool ok = true;
        if (kind == ShapeKind::disk || kind == ShapeKind::rod) {
            const auto second = rest.find(':');
            if (second == std::string::npos) return false;
            const auto d = numbers_of(rest.substr(0, second), ',', ok);
            const auto f = numbers_of(rest.substr(second + 1), ',', ok);
            if (!ok) return false;
            out = kind == ShapeKind::disk ? make_disk_shape(d, f, drag) : make_rod_shape(A, drag, d, f);
            if (kind == ShapeKind::rod && out.species_D.empty()) return false;  // a sized word names sizes
            return true;
        }
        std::vector<std::array<double, 4>> rods;
        std::stringstream in(rest);
        std::string item;
        while (std::getline(in, item, ';')) {
            const auto v = numbers_of(item, ',', ok);
            if (!ok || v.size() != 4) return false;
            rods.push_back({v[0], v[1], v[2], v[3]});
        }
        out = make_composite_shape(rods, drag);
        return true;
    } catch (const InputError&) {
        return false;
    }
}

AreaMoments area_moments(const std::vector<std::array<double, 4>>& input, bool numeric) {
    std::vector<Segment> rods;
    for (const auto& r : input) rods.push_back({Vector2d(r[0], r[1]), Vector2d(r[2], r[3])});
    const Moments m = numeric ? union_area_moments(rods, 0.5, union_slices) : rod_area_moments(rods, 0.5);
    return {m.w, m.first, m.second};
}

}  // namespace staples
