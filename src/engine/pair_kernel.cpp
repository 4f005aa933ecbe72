#include "pair_kernel.hpp"

#include "contact_kernel.hpp"
#include "simd.hpp"

#include <algorithm>
#include <cmath>

namespace staples {

const char* simd::instruction_set() {
#if STAPLES_HAVE_XSIMD
    return xsimd::default_arch::name();
#else
    return "scalar";
#endif
}

PairKernel default_pair_kernel() {
#if STAPLES_HAVE_XSIMD
    return PairKernel::vector;
#else
    return PairKernel::scalar;
#endif
}

std::string describe(PairKernel kernel) {
    if (kernel == PairKernel::scalar) return "scalar";
    return std::string("vector (") + simd::instruction_set() + ", " + std::to_string(simd::width) + " doubles)";
}

PairFrame::PairFrame(const Box& b, const StapleShape& shape)
    : box(b), L(b.L), inv_L(1.0 / b.L), shift(b.shift()), D(shape.D), inv_D(1.0 / shape.D) {
    cutoff = shape.max_len + shape.max_D;
    nearest_only = b.L > 2.0 * cutoff;
    general = shape.general_kernel();
    torque_free = shape.kind == ShapeKind::disk;
}

void PairForces::resize(std::size_t pairs) {
    // Geometric growth: a list a few pairs longer than the last does not allocate.
    if (slots.capacity() < 8 * pairs) slots.reserve(std::max(8 * pairs, 2 * slots.capacity()));
    slots.resize(8 * pairs);
}

namespace {

// One pair's (or one vector of pairs') force on a and torques about both staples'
// reference points.
template <class V>
struct Slot {
    using M = decltype(V() < V());
    V fx, fy, ta, tb;
    M ok;        // a generic contact: the values above are the contact's
    M fallback;  // near, touching or crossing, and not generic: the full rule decides
};

// A rod from (x0, y0) along (ux, uy).
template <class V>
struct Axis {
    V x0, y0, ux, uy;
};

// The arm from a staple's reference point to its rod's first end, alpha u + beta perp(u).
template <class V>
[[gnu::always_inline]] inline void arm(const Axis<V>& r, const V& alpha, const V& beta, V& x, V& y) {
    x = simd::fma(alpha, r.ux, V(0.0) - beta * r.uy);
    y = simd::fma(alpha, r.uy, beta * r.ux);
}

// b's first end from a's (wx, wy) and b's centre from a's (dx, dy), before the image.
template <class V>
[[gnu::always_inline]] inline void separation(const Axis<V>& a, const Axis<V>& b, V& wx, V& wy, V& dx, V& dy) {
    const V half(0.5);
    wx = b.x0 - a.x0;
    wy = b.y0 - a.y0;
    dx = simd::fma(half, b.ux - a.ux, wx);
    dy = simd::fma(half, b.uy - a.uy, wy);
}

// Nearest-image offset for the centre displacement d (componentwise rounding in the
// sheared frame, as Box::nearest_image): minus the lattice vector ny (shift, L) + nx (L, 0).
template <class V>
[[gnu::always_inline]] inline void nearest_offset(const V& dx, const V& dy, const PairFrame& f, V& ox, V& oy) {
    const V L(f.L), inv_L(f.inv_L), shift(f.shift), zero(0.0);
    const V ny = simd::round_nearest(dy * inv_L);
    const V nx = simd::round_nearest(simd::fma(zero - ny, shift, dx) * inv_L);
    ox = zero - simd::fma(ny, shift, nx * L);
    oy = zero - ny * L;
}

// Rods whose centres are A + D apart cannot touch.
template <class V>
[[gnu::always_inline]] inline auto near(const V& dx, const V& dy, const PairFrame& f) {
    return simd::fma(dx, dx, dy * dy) < V(f.cutoff * f.cutoff);
}

// The geometry of a pair through one image: the closest pair, and the contact point from
// staple i's reference point (ci) and from that of j's image (cj).
template <class V>
struct Geometry {
    using M = decltype(V() < V());
    kernel::Closest<V> c;
    V cix, ciy, cjx, cjy;
    M close;
};

// a and the image of b whose first end is w from a's and whose centre is d from a's;
// (aax, aay) and (abx, aby) the rods' arms.
template <class V>
[[gnu::always_inline]] inline Geometry<V> geometry(const Axis<V>& a, const Axis<V>& b, const V& wx, const V& wy,
                                                   const V& dx, const V& dy, const V& aax, const V& aay, const V& abx,
                                                   const V& aby, double inv_len2, const PairFrame& f) {
    Geometry<V> g;
    const V inv(inv_len2);
    g.close = near(dx, dy, f);
    g.c = kernel::closest(a.ux, a.uy, b.ux, b.uy, wx, wy, inv, inv);
    g.cix = g.c.cx + aax;
    g.ciy = g.c.cy + aay;
    g.cjx = (g.c.cx - wx) + abx;
    g.cjy = (g.c.cy - wy) + aby;
    return g;
}

// Forces and torques from the geometry: F on i, and the torques on i and on j (which
// feels -F).
template <class V>
[[gnu::always_inline]] inline Slot<V> contact(Geometry<V>& g, const PairFrame& f) {
    const V zero(0.0);
    const kernel::Harmonic<V> h = kernel::harmonic(g.c, f.D, f.inv_D);
    Slot<V> s;
    s.ok = g.close & h.touch & g.c.generic;
    s.fallback = g.close & (!g.c.generic) & (h.touch | g.c.crossing);
    s.fx = simd::select(s.ok, h.fx, zero);
    s.fy = simd::select(s.ok, h.fy, zero);
    s.ta = simd::select(s.ok, simd::fma(g.cix, s.fy, zero - g.ciy * s.fx), zero);
    s.tb = simd::select(s.ok, simd::fma(g.cjy, s.fx, zero - g.cjx * s.fy), zero);
    return s;
}

// The full contact rule (parallel, crossing, zero-length axes) for one pair and image.
bool full_rule(const Axis<double>& a, const Axis<double>& b, double ox, double oy, double D, RodContact& c) {
    const Eigen::Vector2d a0(a.x0, a.y0), b0(b.x0 + ox, b.y0 + oy);
    return rod_contact(a0, a0 + Eigen::Vector2d(a.ux, a.uy), b0, b0 + Eigen::Vector2d(b.ux, b.uy), D, c);
}

Axis<double> axis(const RodArrays& rods, std::size_t r) { return {rods.x0(r), rods.y0(r), rods.ux(r), rods.uy(r)}; }

// Calls visit(ox, oy, wx, wy, dx, dy) for each image of rod b that may touch rod a: the
// nearest, or every one within reach in a small box.
template <class Visit>
void for_images(const Axis<double>& a, const Axis<double>& b, const PairFrame& f, Visit&& visit) {
    double wx, wy, dx, dy;
    separation(a, b, wx, wy, dx, dy);
    if (f.nearest_only) {
        double ox, oy;
        nearest_offset(dx, dy, f, ox, oy);
        visit(ox, oy, wx + ox, wy + oy, dx + ox, dy + oy);
    } else {
        f.box.for_each_image(Eigen::Vector2d(dx, dy), f.cutoff, [&](const Eigen::Vector2d& o) {
            visit(o.x(), o.y(), wx + o.x(), wy + o.y(), dx + o.x(), dy + o.y());
        });
    }
}

// Pair k, one pair at a time; the sum over images in a small box.
Slot<double> scalar_pair(const RodArrays& rods, const NeighbourList& list, std::size_t k, const PairFrame& f) {
    const Axis<double> a = axis(rods, static_cast<std::size_t>(list.rod_a()[k]));
    const Axis<double> b = axis(rods, static_cast<std::size_t>(list.rod_b()[k]));
    double aax, aay, abx, aby;
    arm(a, list.arm_alpha_a()[k], list.arm_beta_a()[k], aax, aay);
    arm(b, list.arm_alpha_b()[k], list.arm_beta_b()[k], abx, aby);
    Slot<double> sum{0.0, 0.0, 0.0, 0.0, false, false};
    bool first = true;
    for_images(a, b, f, [&](double ox, double oy, double wx, double wy, double dx, double dy) {
        Slot<double> s{0.0, 0.0, 0.0, 0.0, false, false};
        if (near(dx, dy, f)) {
            Geometry<double> g = geometry(a, b, wx, wy, dx, dy, aax, aay, abx, aby, rods.inv_len2, f);
            s = contact(g, f);
            RodContact rc;
            if (s.fallback) {
                s = Slot<double>{0.0, 0.0, 0.0, 0.0, false, false};
                if (full_rule(a, b, ox, oy, f.D, rc)) {
                    const double cx = rc.point.x() - a.x0, cy = rc.point.y() - a.y0;
                    s.fx = rc.force_on_a.x();
                    s.fy = rc.force_on_a.y();
                    s.ta = simd::fma(cx + aax, s.fy, 0.0 - (cy + aay) * s.fx);
                    s.tb = simd::fma((cy - wy) + aby, s.fx, 0.0 - ((cx - wx) + abx) * s.fy);
                }
            }
        }
        if (first) {
            sum = s;  // the nearest image alone: exactly the vector kernel's bits
            first = false;
            return;
        }
        sum.fx += s.fx;
        sum.fy += s.fy;
        sum.ta += s.ta;
        sum.tb += s.tb;
    });
    return sum;
}

// The general path: pair k through the full rule with the pair's contact distance, summed
// over images (the same decisions as general_contacts()).
double pair_diameter(const RodArrays& rods, std::size_t a, std::size_t b, const PairFrame& f) {
    return rods.diameter.empty() ? f.D : 0.5 * (rods.diameter[a] + rods.diameter[b]);
}

Slot<double> general_pair(const RodArrays& rods, const NeighbourList& list, std::size_t k, const PairFrame& f) {
    const std::size_t ra = static_cast<std::size_t>(list.rod_a()[k]), rb = static_cast<std::size_t>(list.rod_b()[k]);
    const Axis<double> a = axis(rods, ra), b = axis(rods, rb);
    const double D = pair_diameter(rods, ra, rb, f);
    double aax, aay, abx, aby;
    arm(a, list.arm_alpha_a()[k], list.arm_beta_a()[k], aax, aay);
    arm(b, list.arm_alpha_b()[k], list.arm_beta_b()[k], abx, aby);
    Slot<double> sum{0.0, 0.0, 0.0, 0.0, false, false};
    for_images(a, b, f, [&](double ox, double oy, double wx, double wy, double dx, double dy) {
        RodContact rc;
        if (!near(dx, dy, f) || !full_rule(a, b, ox, oy, D, rc)) return;
        const double cx = rc.point.x() - a.x0, cy = rc.point.y() - a.y0;
        const double fx = rc.force_on_a.x(), fy = rc.force_on_a.y();
        sum.fx += fx;
        sum.fy += fy;
        if (f.torque_free) return;
        sum.ta += simd::fma(cx + aax, fy, 0.0 - (cy + aay) * fx);
        sum.tb += simd::fma((cy - wy) + aby, fx, 0.0 - ((cx - wx) + abx) * fy);
    });
    return sum;
}

void store_slot(const Slot<double>& s, const NeighbourList& list, std::size_t k, PairForces& out) {
    double* a = out.slots.data() + 4 * list.slot_a()[k];
    double* b = out.slots.data() + 4 * list.slot_b()[k];
    a[0] = s.fx;
    a[1] = s.fy;
    a[2] = s.ta;
    a[3] = 0.0;
    b[0] = -s.fx;
    b[1] = -s.fy;
    b[2] = s.tb;
    b[3] = 0.0;
}

void scalar_range(const RodArrays& rods, const NeighbourList& list, const PairFrame& f, std::size_t begin,
                  std::size_t end, PairForces& out) {
    if (f.general) {
        for (std::size_t k = begin; k < end; ++k) store_slot(general_pair(rods, list, k, f), list, k, out);
        return;
    }
    for (std::size_t k = begin; k < end; ++k) store_slot(scalar_pair(rods, list, k, f), list, k, out);
}

#if STAPLES_HAVE_XSIMD
using simd::vdouble;
constexpr std::size_t w = simd::width;

[[gnu::always_inline]] inline Axis<vdouble> gather_axes(const RodArrays& rods, const std::int64_t* index) {
    Axis<vdouble> a;
    simd::gather_records(rods.axes.data(), index, a.x0, a.y0, a.ux, a.uy);
    return a;
}

// Lanes where the generic rule does not apply, through the scalar full rule.
[[gnu::noinline]] void fallback_lanes(const Slot<vdouble>& s, const RodArrays& rods, const NeighbourList& list,
                                      std::size_t at, const PairFrame& f, PairForces& out) {
    bool lane[w];
    simd::store_mask(s.fallback, lane);
    for (std::size_t j = 0; j < w; ++j)
        if (lane[j]) store_slot(scalar_pair(rods, list, at + j, f), list, at + j, out);
}

// The geometry of pairs [at, at + width), nearest images.
[[gnu::always_inline]] inline Geometry<vdouble> vector_geometry(const RodArrays& rods, const NeighbourList& list,
                                                                std::size_t at, const PairFrame& f) {
    const Axis<vdouble> a = gather_axes(rods, list.rod_a().data() + at);
    const Axis<vdouble> b = gather_axes(rods, list.rod_b().data() + at);
    vdouble wx, wy, dx, dy, ox, oy, aax, aay, abx, aby;
    separation(a, b, wx, wy, dx, dy);
    nearest_offset(dx, dy, f, ox, oy);
    arm(a, vdouble::load_unaligned(list.arm_alpha_a().data() + at),
        vdouble::load_unaligned(list.arm_beta_a().data() + at), aax, aay);
    arm(b, vdouble::load_unaligned(list.arm_alpha_b().data() + at),
        vdouble::load_unaligned(list.arm_beta_b().data() + at), abx, aby);
    return geometry(a, b, wx + ox, wy + oy, dx + ox, dy + oy, aax, aay, abx, aby, rods.inv_len2, f);
}

[[gnu::always_inline]] inline void vector_forces(Geometry<vdouble>& g, std::size_t at, const RodArrays& rods,
                                                 const NeighbourList& list, const PairFrame& f, PairForces& out) {
    const Slot<vdouble> s = contact(g, f);
    const vdouble zero(0.0);
    simd::scatter_records(out.slots.data(), list.slot_a().data() + at, s.fx, s.fy, s.ta, zero);
    simd::scatter_records(out.slots.data(), list.slot_b().data() + at, zero - s.fx, zero - s.fy, s.tb, zero);
    if (simd::any(s.fallback)) fallback_lanes(s, rods, list, at, f, out);
}

// Whole vectors of pairs from `begin` (nearest images only); returns where the scalar
// loop takes over. Software-pipelined: the geometry of the next vector is computed while
// the square root and the division of this one are under way.
std::size_t vector_range(const RodArrays& rods, const NeighbourList& list, const PairFrame& f, std::size_t begin,
                         std::size_t end, PairForces& out) {
    if (begin + w > end) return begin;
    std::size_t k = begin;
    Geometry<vdouble> now = vector_geometry(rods, list, k, f);
    for (; k + 2 * w <= end; k += w) {
        Geometry<vdouble> next = vector_geometry(rods, list, k + w, f);
        vector_forces(now, k, rods, list, f, out);
        now = next;
    }
    vector_forces(now, k, rods, list, f, out);
    return k + w;
}
#endif

}  // namespace

void pair_forces(PairKernel kernel, const RodArrays& rods, const NeighbourList& list, const PairFrame& frame,
                 IndexRange range, PairForces& out) {
    std::size_t k = range.begin;
#if STAPLES_HAVE_XSIMD
    // Small boxes (several images of a rod within reach) take the scalar loop.
    if (kernel == PairKernel::vector && frame.nearest_only && !frame.general)
        k = vector_range(rods, list, frame, k, range.end, out);
#else
    (void)kernel;
#endif
    scalar_range(rods, list, frame, k, range.end, out);
}

int pair_contacts(const RodArrays& rods, const NeighbourList& list, const PairFrame& f, std::size_t k,
                  ImageContact* out) {
    const Axis<double> a = axis(rods, static_cast<std::size_t>(list.rod_a()[k]));
    const Axis<double> b = axis(rods, static_cast<std::size_t>(list.rod_b()[k]));
    int count = 0;
    if (f.general) {
        const double D = pair_diameter(rods, static_cast<std::size_t>(list.rod_a()[k]),
                                       static_cast<std::size_t>(list.rod_b()[k]), f);
        for_images(a, b, f, [&](double ox, double oy, double, double, double dx, double dy) {
            if (!near(dx, dy, f) || count == 9) return;
            if (!full_rule(a, b, ox, oy, D, out[count].contact)) return;
            out[count].offset = Eigen::Vector2d(ox, oy);
            ++count;
        });
        return count;
    }
    for_images(a, b, f, [&](double ox, double oy, double wx, double wy, double dx, double dy) {
        // The kernel's cull and decisions first, so that both find the same contacts.
        if (!near(dx, dy, f) || count == 9) return;
        kernel::Closest<double> c = kernel::closest(a.ux, a.uy, b.ux, b.uy, wx, wy, rods.inv_len2, rods.inv_len2);
        const kernel::Harmonic<double> h = kernel::harmonic(c, f.D, f.inv_D);
        ImageContact& ic = out[count];
        RodContact& rc = ic.contact;
        if (h.touch && c.generic) {
            const Eigen::Vector2d a0(a.x0, a.y0), point = a0 + Eigen::Vector2d(c.cx, c.cy);
            const Eigen::Vector2d half_pq(0.5 * c.pqx, 0.5 * c.pqy);
            rc.force_on_a = Eigen::Vector2d(h.fx, h.fy);
            rc.point = point;
            rc.p = point + half_pq;
            rc.q = point - half_pq;
            rc.overlap = h.overlap;
            rc.energy = 0.5 * h.overlap * h.overlap;
            rc.crossing = false;
        } else if (!((h.touch || c.crossing) && !c.generic) || !full_rule(a, b, ox, oy, f.D, rc)) {
            return;
        }
        ic.offset = Eigen::Vector2d(ox, oy);
        ++count;
    });
    return count;
}

}  // namespace staples
