#pragma once
/// \file contact_kernel.hpp
/// The generic case of docs/physics.md's contact rule, branch-free, written once for one rod
/// pair (V = double) and for a vector of pairs (V = simd::vdouble): the scalar and the
/// vector pair loops both run this code, so they agree bit for bit. It applies to
/// "generic" pairs: axes of non-zero length, not parallel (|a-hat x b-hat| >= 1e-10),
/// not crossing, d >= 1e-12 D. Every other pair is flagged, and its caller applies the
/// full rule (`closest_points`).
///
/// Everything is relative to a's first end a0: a runs over s u (s in [0, 1]), b from
/// w = b0 - a0 over w + t v, so that the differences of large coordinates are taken
/// once, and the four endpoint-to-segment candidates share three dot products.

#include "simd.hpp"

#include <cmath>

namespace staples::kernel {

/// |a-hat x b-hat| below this: parallel axes (docs/physics.md).
inline constexpr double parallel_tolerance = 1e-10;
/// d below this (in D): the crossing rule (docs/physics.md).
inline constexpr double crossing_distance = 1e-12;

/// The closest pair of two segments in the generic case, relative to a0.
template <class V>
struct Closest {
    using M = decltype(V() < V());
    V pqx, pqy;  ///< p - q, p on a, q on b
    V cx, cy;    ///< the contact point (p + q)/2, minus a0
    V d2;        ///< |p - q|^2
    M generic;   ///< false: parallel, zero-length or crossing axes; p - q and d2 are then
                 ///< only the smallest endpoint-to-segment pair (still the true distance
                 ///< when the axes do not cross), not docs/physics.md's closest pair.
    M crossing;  ///< non-parallel axes of non-zero length that intersect
};

/// Segments a = a0 + s u and b = a0 + w + t v: in 2D the closest pair of two
/// non-parallel, non-crossing segments includes an endpoint, so it is the nearest of the
/// four endpoint-to-segment pairs (ties keep the earlier of a0, a1, b0, b1). inv_uu and
/// inv_vv are 1/|u|^2 and 1/|v|^2 (0 for a zero-length axis, which is then a point).
template <class V>
[[gnu::always_inline]] inline Closest<V> closest(const V& ux, const V& uy, const V& vx, const V& vy, const V& wx,
                                                 const V& wy, const V& inv_uu, const V& inv_vv) {
    const V zero(0.0), one(1.0), half(0.5);
    const V uu = simd::fma(ux, ux, uy * uy), vv = simd::fma(vx, vx, vy * vy);
    const V denom = simd::fma(ux, vy, zero - uy * vx);  // u x v
    Closest<V> c;
    // Parallel when denom^2 < tol^2 |u|^2 |v|^2, i.e. |a-hat x b-hat| < tol.
    const auto skew =
        (zero < uu) & (zero < vv) & (V(parallel_tolerance * parallel_tolerance) * uu * vv <= denom * denom);
    // Do the axes cross? The lines meet at s u = w + t v with s = (w x v) / (u x v) and
    // t = (w x u) / (u x v): they cross when both lie in [0, 1], tested without a
    // division on the numerators signed like the denominator.
    const auto flip = denom < zero;
    const V sn = simd::fma(wx, vy, zero - wy * vx), tn = simd::fma(wx, uy, zero - wy * ux);
    const V s_num = simd::select(flip, zero - sn, sn), t_num = simd::select(flip, zero - tn, tn);
    const V span = simd::abs(denom);
    const auto meet = (zero <= s_num) & (s_num <= span) & (zero <= t_num) & (t_num <= span);
    c.generic = skew & (!meet);
    c.crossing = skew & meet;

    const V wv = simd::fma(wx, vx, wy * vy), wu = simd::fma(wx, ux, wy * uy), uv = simd::fma(ux, vx, uy * vy);
    auto clamp = [&](const V& t) { return simd::max(zero, simd::min(one, t)); };
    // Candidate 0, a0 against b: p = 0, q = w + t0 v.
    const V t0 = clamp((zero - wv) * inv_vv);
    V pqx = zero - simd::fma(t0, vx, wx), pqy = zero - simd::fma(t0, vy, wy);
    V d2 = simd::fma(pqx, pqx, pqy * pqy);
    c.pqx = pqx;
    c.pqy = pqy;
    c.d2 = d2;
    auto b_side = zero < zero, far_end = zero < zero;  // the winner's candidate: 2,3 and 1,3
    // Candidate 1, a1 against b: p = u, q = w + t1 v.
    const V t1 = clamp((uv - wv) * inv_vv);
    const V uwx = ux - wx, uwy = uy - wy;
    pqx = simd::fma(zero - t1, vx, uwx);
    pqy = simd::fma(zero - t1, vy, uwy);
    d2 = simd::fma(pqx, pqx, pqy * pqy);
    auto better = d2 < c.d2;
    c.pqx = simd::select(better, pqx, c.pqx);
    c.pqy = simd::select(better, pqy, c.pqy);
    c.d2 = simd::select(better, d2, c.d2);
    far_end = better;
    // Candidate 2, b0 against a: p = t2 u, q = w.
    const V t2 = clamp(wu * inv_uu);
    pqx = simd::fma(t2, ux, zero - wx);
    pqy = simd::fma(t2, uy, zero - wy);
    d2 = simd::fma(pqx, pqx, pqy * pqy);
    better = d2 < c.d2;
    c.pqx = simd::select(better, pqx, c.pqx);
    c.pqy = simd::select(better, pqy, c.pqy);
    c.d2 = simd::select(better, d2, c.d2);
    b_side = better;
    far_end = far_end & !better;
    // Candidate 3, b1 against a: p = t3 u, q = w + v.
    const V t3 = clamp((wu + uv) * inv_uu);
    const V wvx = wx + vx, wvy = wy + vy;
    pqx = simd::fma(t3, ux, zero - wvx);
    pqy = simd::fma(t3, uy, zero - wvy);
    d2 = simd::fma(pqx, pqx, pqy * pqy);
    better = d2 < c.d2;
    c.pqx = simd::select(better, pqx, c.pqx);
    c.pqy = simd::select(better, pqy, c.pqy);
    c.d2 = simd::select(better, d2, c.d2);
    b_side = b_side | better;
    far_end = far_end | better;
    // The contact point: from the endpoint of the winner, half of p - q on the other way.
    const V base_x = simd::select(b_side, simd::select(far_end, wvx, wx), simd::select(far_end, ux, zero));
    const V base_y = simd::select(b_side, simd::select(far_end, wvy, wy), simd::select(far_end, uy, zero));
    const V sign = simd::select(b_side, half, zero - half);
    c.cx = simd::fma(sign, c.pqx, base_x);
    c.cy = simd::fma(sign, c.pqy, base_y);
    return c;
}

/// The harmonic contact of a generic pair: force on a F = (1/D)(1 - d/D)(p - q)/d, and
/// whether the rods touch (d < D). A pair that touches with d < 1e-12 D is not generic
/// after all (the crossing rule applies): `generic` is cleared.
template <class V>
struct Harmonic {
    using M = decltype(V() < V());
    V fx, fy;   ///< F_ab, on a
    V overlap;  ///< 1 - d/D
    M touch;    ///< d < D
};

/// inv_D = 1 / D, given so that a loop divides once.
template <class V>
[[gnu::always_inline]] inline Harmonic<V> harmonic(Closest<V>& c, double D, double inv_D_) {
    Harmonic<V> h;
    const V Dv(D), inv_D(inv_D_), one(1.0);
    h.touch = c.d2 < Dv * Dv;
    const V d = simd::sqrt(c.d2);
    c.generic = c.generic & (V(crossing_distance) <= d);
    h.overlap = simd::fma(V(0.0) - d, inv_D, one);
    // (1/D)(1 - d/D) / d, with one division.
    const V scale = h.overlap * inv_D * (one / d);
    h.fx = scale * c.pqx;
    h.fy = scale * c.pqy;
    return h;
}

/// The generic closest pair of two segments given by their ends (for callers that have
/// ends, not axes): the same kernel, with 1/|u|^2 and 1/|v|^2 computed (one division).
template <class V>
[[gnu::always_inline]] inline Closest<V> closest_of_ends(const V& a0x, const V& a0y, const V& a1x, const V& a1y,
                                                         const V& b0x, const V& b0y, const V& b1x, const V& b1y) {
    const V zero(0.0), one(1.0);
    const V ux = a1x - a0x, uy = a1y - a0y, vx = b1x - b0x, vy = b1y - b0y;
    const V uu = simd::fma(ux, ux, uy * uy), vv = simd::fma(vx, vx, vy * vy);
    const auto has_u = zero < uu, has_v = zero < vv;
    const V uu1 = simd::select(has_u, uu, one), vv1 = simd::select(has_v, vv, one);
    const V inv = one / (uu1 * vv1);
    return closest(ux, uy, vx, vy, b0x - a0x, b0y - a0y, simd::select(has_u, vv1 * inv, zero),
                   simd::select(has_v, uu1 * inv, zero));
}

}  // namespace staples::kernel
