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
    if (records.capacity() < 4 * pairs) records.reserve(std::max(4 * pairs, 2 * records.capacity()));
    records.resize(4 * pairs);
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

// Rod r's arm, from its body rod's coefficients.
void rod_arm(const RodArrays& rods, const Axis<double>& a, std::size_t r, double& x, double& y) {
    const std::size_t m = rods.body_rod_of(r);
    arm(a, rods.alpha[m], rods.beta[m], x, y);
}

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
Slot<double> scalar_pair(const RodArrays& rods, const PairView& list, std::size_t k, const PairFrame& f) {
    const std::size_t ra = static_cast<std::size_t>(list.a[k]), rb = static_cast<std::size_t>(list.b[k]);
    const Axis<double> a = axis(rods, ra), b = axis(rods, rb);
    double aax, aay, abx, aby;
    rod_arm(rods, a, ra, aax, aay);
    rod_arm(rods, b, rb, abx, aby);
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

Slot<double> general_pair(const RodArrays& rods, const PairView& list, std::size_t k, const PairFrame& f) {
    const std::size_t ra = static_cast<std::size_t>(list.a[k]), rb = static_cast<std::size_t>(list.b[k]);
    const Axis<double> a = axis(rods, ra), b = axis(rods, rb);
    const double D = pair_diameter(rods, ra, rb, f);
    double aax, aay, abx, aby;
    rod_arm(rods, a, ra, aax, aay);
    rod_arm(rods, b, rb, abx, aby);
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

void store_pair(const Slot<double>& s, std::size_t k, PairForces& out) {
    double* r = out.record(k);
    r[0] = s.fx;
    r[1] = s.fy;
    r[2] = s.ta;
    r[3] = s.tb;
}

void scalar_range(const RodArrays& rods, const PairView& list, const PairFrame& f, std::size_t begin, std::size_t end,
                  PairForces& out) {
    if (f.general) {
        for (std::size_t k = begin; k < end; ++k) store_pair(general_pair(rods, list, k, f), k, out);
        return;
    }
    for (std::size_t k = begin; k < end; ++k) store_pair(scalar_pair(rods, list, k, f), k, out);
}

#if STAPLES_HAVE_XSIMD
using simd::vdouble;
constexpr std::size_t w = simd::width;

[[gnu::always_inline]] inline Axis<vdouble> gather_axes(const RodArrays& rods, const std::int32_t* index) {
    Axis<vdouble> a;
    simd::gather_records(rods.axes.data(), index, a.x0, a.y0, a.ux, a.uy);
    return a;
}

// The arm coefficients of the body rods as vectors. Rod r is of block m when r lies at or
// past m strides: for a staple two nested masks, (r >= stride) and (r >= 2 stride), and
// two selects per coefficient; for more rods a mask and a select per further block.
struct Arms {
    vdouble alpha[max_body_rods], beta[max_body_rods];            // body rod m's coefficients
    vdouble alpha_flip[max_body_rods], beta_flip[max_body_rods];  // m - 1's ^ m's (bitwise)
    std::int32_t first[max_body_rods] = {};                       // block m's first rod, m stride
    std::size_t blocks = 0;                                       // per_body
    explicit Arms(const RodArrays& rods) : blocks(rods.per_body) {
        for (std::size_t m = 0; m < static_cast<std::size_t>(max_body_rods); ++m) {
            alpha[m] = vdouble(rods.alpha[m]);
            beta[m] = vdouble(rods.beta[m]);
            alpha_flip[m] = m == 0 ? alpha[m] : alpha[m - 1] ^ alpha[m];
            beta_flip[m] = m == 0 ? beta[m] : beta[m - 1] ^ beta[m];
            first[m] = static_cast<std::int32_t>(m * rods.stride);
        }
    }
};

// The arms of the rods at index[0 .. width): Many for bodies of more than three rods.
template <bool Many>
[[gnu::always_inline]] inline void vector_arm(const Axis<vdouble>& r, const Arms& c, const std::int32_t* index,
                                              vdouble& x, vdouble& y) {
    vdouble alpha = c.alpha[0], beta = c.beta[0];
    const std::size_t blocks = Many ? c.blocks : rods_per_staple;
    for (std::size_t m = 1; m < blocks; ++m) {
        const simd::vmask past = simd::at_least(index, c.first[m]);
        alpha = simd::select_nested(past, c.alpha[m], c.alpha_flip[m], alpha);
        beta = simd::select_nested(past, c.beta[m], c.beta_flip[m], beta);
    }
    arm(r, alpha, beta, x, y);
}

// Lanes where the generic rule does not apply, through the scalar full rule.
[[gnu::noinline]] void fallback_lanes(const Slot<vdouble>& s, const RodArrays& rods, const PairView& list,
                                      std::size_t at, const PairFrame& f, PairForces& out) {
    bool lane[w];
    simd::store_mask(s.fallback, lane);
    for (std::size_t j = 0; j < w; ++j)
        if (lane[j]) store_pair(scalar_pair(rods, list, at + j, f), at + j, out);
}

// The geometry of pairs [at, at + width), nearest images.
template <bool Many>
[[gnu::always_inline]] inline Geometry<vdouble> vector_geometry(const RodArrays& rods, const Arms& arms,
                                                                const PairView& list, std::size_t at,
                                                                const PairFrame& f) {
    const std::int32_t* ia = list.a + at;
    const std::int32_t* ib = list.b + at;
    const Axis<vdouble> a = gather_axes(rods, ia), b = gather_axes(rods, ib);
    vdouble wx, wy, dx, dy, ox, oy, aax, aay, abx, aby;
    separation(a, b, wx, wy, dx, dy);
    nearest_offset(dx, dy, f, ox, oy);
    vector_arm<Many>(a, arms, ia, aax, aay);
    vector_arm<Many>(b, arms, ib, abx, aby);
    return geometry(a, b, wx + ox, wy + oy, dx + ox, dy + oy, aax, aay, abx, aby, rods.inv_len2, f);
}

[[gnu::always_inline]] inline void vector_forces(Geometry<vdouble>& g, std::size_t at, const RodArrays& rods,
                                                 const PairView& list, const PairFrame& f, PairForces& out) {
    const Slot<vdouble> s = contact(g, f);
    simd::store_records(out.record(at), s.fx, s.fy, s.ta, s.tb);
    if (simd::any(s.fallback)) fallback_lanes(s, rods, list, at, f, out);
}

// Whole vectors of pairs from `begin` (nearest images only); returns where the scalar
// loop takes over. Software-pipelined: the geometry of the next vector is computed while
// the square root and the division of this one are under way.
template <bool Many>
std::size_t vector_range(const RodArrays& rods, const PairView& list, const PairFrame& f, std::size_t begin,
                         std::size_t end, PairForces& out) {
    if (begin + w > end) return begin;
    std::size_t k = begin;
    const Arms arms(rods);
    Geometry<vdouble> now = vector_geometry<Many>(rods, arms, list, k, f);
    for (; k + 2 * w <= end; k += w) {
        Geometry<vdouble> next = vector_geometry<Many>(rods, arms, list, k + w, f);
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
    pair_forces(kernel, rods, PairView{list.rod_a().data(), list.rod_b().data()}, frame, range, out);
}

void pair_forces(PairKernel kernel, const RodArrays& rods, const PairView& list, const PairFrame& frame,
                 IndexRange range, PairForces& out) {
    std::size_t k = range.begin;
#if STAPLES_HAVE_XSIMD
    // Small boxes (several images of a rod within reach) take the scalar loop.
    if (kernel == PairKernel::vector && frame.nearest_only && !frame.general)
        k = rods.per_body <= rods_per_staple ? vector_range<false>(rods, list, frame, k, range.end, out)
                                             : vector_range<true>(rods, list, frame, k, range.end, out);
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
