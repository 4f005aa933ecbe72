#pragma once
/// \file simd.hpp
/// The engine's thin SIMD layer (private to the engine's .cpp files: its types depend on
/// the build's instruction set, cmake/simd.cmake). Kernels are templates over a value
/// type V that is either `double` (one pair at a time: the portable scalar path) or
/// `vdouble` (simd_width pairs at once); the few operations below are spelled the same
/// for both, with the same IEEE semantics, so one kernel source gives both paths and the
/// two agree bit for bit.

#include <cmath>
#include <cstddef>
#include <cstdint>

#if STAPLES_HAVE_XSIMD
#include <xsimd/xsimd.hpp>
#endif

namespace staples::simd {

/// a if m else b (scalar).
inline double select(bool m, double a, double b) { return m ? a : b; }
/// True when the (scalar) mask is set.
inline bool any(bool m) { return m; }
inline double sqrt(double x) { return std::sqrt(x); }
inline double abs(double x) { return std::abs(x); }

/// a b + c, rounded once where the build has FMA instructions (and twice where it has
/// none), the same for both value types.
inline double fma(double a, double b, double c) {
#if defined(__FMA__)
    return std::fma(a, b, c);
#else
    return a * b + c;
#endif
}
/// min(a, b) as a < b ? a : b and max(a, b) as b < a ? a : b: the semantics of the x86
/// minimum and maximum instructions (the second operand for NaN or equal zeros).
inline double min(double a, double b) { return a < b ? a : b; }
inline double max(double a, double b) { return b < a ? a : b; }

/// Nearest integer to x for |x| < 2^51, ties to even, in two additions (exact in IEEE
/// double for either value type; a library call would be needed for std::nearbyint).
template <class V>
inline V round_nearest(const V& x) {
    const V magic(6755399441055744.0);  // 1.5 * 2^52: leaves no fraction bits
    return (x + magic) - magic;
}

/// *p as V = double, or (in the vector build) the vector of doubles from p; store_at
/// writes one back, so that a loop body written once serves the vector and the tail.
template <class V>
inline V load_at(const double* p) {
    return *p;
}
inline void store_at(double* p, double v) { *p = v; }

#if STAPLES_HAVE_XSIMD
/// A vector of doubles of the build's widest supported width.
using vdouble = xsimd::batch<double>;
/// Its lane mask.
using vmask = vdouble::batch_bool_type;
/// 64-bit lane indices for gathers.
using vindex = xsimd::batch<std::int64_t>;
/// Doubles per vector.
inline constexpr int width = static_cast<int>(vdouble::size);

inline vdouble select(const vmask& m, const vdouble& a, const vdouble& b) { return xsimd::select(m, a, b); }
inline vdouble fma(const vdouble& a, const vdouble& b, const vdouble& c) {
#if defined(__AVX512F__)
    return _mm512_fmadd_pd(a, b, c);
#elif defined(__FMA__) && defined(__AVX2__)
    return _mm256_fmadd_pd(a, b, c);
#else
    return a * b + c;  // xsimd 8 has no fused form for every target
#endif
}
inline vdouble min(const vdouble& a, const vdouble& b) { return xsimd::min(a, b); }
inline vdouble max(const vdouble& a, const vdouble& b) { return xsimd::max(a, b); }
inline bool any(const vmask& m) { return xsimd::any(m); }
inline vdouble sqrt(const vdouble& x) { return xsimd::sqrt(x); }
inline vdouble abs(const vdouble& x) { return xsimd::abs(x); }
/// The lanes of a mask as bools.
inline void store_mask(const vmask& m, bool* out) { m.store_unaligned(out); }

template <>
inline vdouble load_at<vdouble>(const double* p) {
    return vdouble::load_unaligned(p);
}
inline void store_at(double* p, const vdouble& v) { v.store_unaligned(p); }

/// The lanes where index[j] >= bound (32-bit rod numbers, as the neighbour list keeps them).
inline vmask at_least(const std::int32_t* index, std::int32_t bound) {
#if defined(__AVX512F__)
    const __m256i at = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(index));
    return vmask(_mm256_cmpge_epi32_mask(at, _mm256_set1_epi32(bound)));
#elif defined(__AVX2__)
    const __m128i at = _mm_loadu_si128(reinterpret_cast<const __m128i*>(index));
    return vmask(_mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpgt_epi32(at, _mm_set1_epi32(bound - 1)))));
#elif defined(__SSE2__) && !defined(__AVX__)
    const __m128i at = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(index));
    const __m128i past = _mm_cmpgt_epi32(at, _mm_set1_epi32(bound - 1));
    return vmask(_mm_castsi128_pd(_mm_unpacklo_epi32(past, past)));
#else
    alignas(64) double lanes[width];
    for (int j = 0; j < width; ++j) lanes[j] = static_cast<double>(index[j]);
    return vdouble::load_aligned(lanes) >= vdouble(static_cast<double>(bound));
#endif
}

/// select(m, c, v) where every lane of m holds v == c_prev (masks nested: each a subset of
/// the one before) and flip = c_prev ^ c (bitwise): on SSE2 an and and a xor instead of
/// the three instructions of a select.
inline vdouble select_nested(const vmask& m, const vdouble& c, const vdouble& flip, const vdouble& v) {
#if defined(__SSE2__) && !defined(__AVX__)
    (void)c;
    return vdouble(_mm_xor_pd(v, _mm_and_pd(m, flip)));
#else
    (void)flip;
    return xsimd::select(m, c, v);
#endif
}

/// The records of four doubles at base + 4 index[j], as four vectors (a, b, c, d), from
/// 32-bit indices (below 2^29).
inline void gather_records(const double* base, const std::int32_t* index, vdouble& a, vdouble& b, vdouble& c,
                           vdouble& d) {
#if defined(__AVX512F__)
    // Eight 32-byte loads and a transpose: on AMD Zen 4 and 5 a 512-bit gather costs about
    // as much as its eight loads done one by one, and four of them read each record four times.
    auto record = [&](int j) {
        return _mm256_loadu_pd(base + 4 * static_cast<std::ptrdiff_t>(static_cast<std::uint32_t>(index[j])));
    };
    auto pair = [&](int lo, int hi) { return _mm512_insertf64x4(_mm512_castpd256_pd512(record(lo)), record(hi), 1); };
    const __m512d t0 = pair(0, 2), t1 = pair(1, 3), t2 = pair(4, 6), t3 = pair(5, 7);
    // 128-bit lanes: u0 = (a0 a1)(c0 c1)(a2 a3)(c2 c3), u1 the same of b and d; u2, u3 of 4..7.
    const __m512d u0 = _mm512_unpacklo_pd(t0, t1), u1 = _mm512_unpackhi_pd(t0, t1);
    const __m512d u2 = _mm512_unpacklo_pd(t2, t3), u3 = _mm512_unpackhi_pd(t2, t3);
    a = _mm512_shuffle_f64x2(u0, u2, _MM_SHUFFLE(2, 0, 2, 0));
    c = _mm512_shuffle_f64x2(u0, u2, _MM_SHUFFLE(3, 1, 3, 1));
    b = _mm512_shuffle_f64x2(u1, u3, _MM_SHUFFLE(2, 0, 2, 0));
    d = _mm512_shuffle_f64x2(u1, u3, _MM_SHUFFLE(3, 1, 3, 1));
#elif defined(__AVX2__)
    const __m128i at = _mm_slli_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(index)), 2);
    a = _mm256_i32gather_pd(base, at, 8);
    b = _mm256_i32gather_pd(base + 1, at, 8);
    c = _mm256_i32gather_pd(base + 2, at, 8);
    d = _mm256_i32gather_pd(base + 3, at, 8);
#else
    alignas(64) double la[width], lb[width], lc[width], ld[width];
    for (int j = 0; j < width; ++j) {
        const double* r = base + 4 * static_cast<std::size_t>(index[j]);
        la[j] = r[0];
        lb[j] = r[1];
        lc[j] = r[2];
        ld[j] = r[3];
    }
    a = vdouble::load_aligned(la);
    b = vdouble::load_aligned(lb);
    c = vdouble::load_aligned(lc);
    d = vdouble::load_aligned(ld);
#endif
}

/// Writes lane j of x and y to out[2 j] and out[2 j + 1] (an array of points).
inline void store_pairs(double* out, const vdouble& x, const vdouble& y) {
#if defined(__AVX512F__)
    // lo = (x0 y0)(x2 y2)(x4 y4)(x6 y6), hi = (x1 y1)(x3 y3)(x5 y5)(x7 y7), 128-bit lanes.
    const __m512d lo = _mm512_unpacklo_pd(x, y), hi = _mm512_unpackhi_pd(x, y);
    _mm512_storeu_pd(out, _mm512_permutex2var_pd(lo, _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), hi));
    _mm512_storeu_pd(out + 8, _mm512_permutex2var_pd(lo, _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15), hi));
#elif defined(__AVX2__)
    const __m256d lo = _mm256_unpacklo_pd(x, y), hi = _mm256_unpackhi_pd(x, y);
    _mm256_storeu_pd(out, _mm256_permute2f128_pd(lo, hi, 0x20));
    _mm256_storeu_pd(out + 4, _mm256_permute2f128_pd(lo, hi, 0x31));
#elif defined(__SSE2__) && !defined(__AVX__)
    static_assert(width == 2);
    _mm_storeu_pd(out, _mm_unpacklo_pd(x, y));
    _mm_storeu_pd(out + 2, _mm_unpackhi_pd(x, y));
#else
    alignas(64) double lx[width], ly[width];
    x.store_aligned(lx);
    y.store_aligned(ly);
    for (int j = 0; j < width; ++j) {
        out[2 * j] = lx[j];
        out[2 * j + 1] = ly[j];
    }
#endif
}

/// Writes lane j of (a, b, c, d) to out[4 j .. 4 j + 3]: width records of four doubles
/// from four vectors (a transpose).
inline void store_records(double* out, const vdouble& a, const vdouble& b, const vdouble& c, const vdouble& d) {
#if defined(__AVX512F__)
    // 128-bit lanes after the unpacks: ab_lo = (a0 b0)(a2 b2)(a4 b4)(a6 b6), cd_lo =
    // (c0 d0)..., ab_hi = (a1 b1)(a3 b3)..., cd_hi = (c1 d1)...; record j is two of them.
    const __m512d ab_lo = _mm512_unpacklo_pd(a, b), ab_hi = _mm512_unpackhi_pd(a, b);
    const __m512d cd_lo = _mm512_unpacklo_pd(c, d), cd_hi = _mm512_unpackhi_pd(c, d);
    const __m512d p01 = _mm512_shuffle_f64x2(ab_lo, cd_lo, 0x44), p23 = _mm512_shuffle_f64x2(ab_lo, cd_lo, 0xee);
    const __m512d q01 = _mm512_shuffle_f64x2(ab_hi, cd_hi, 0x44), q23 = _mm512_shuffle_f64x2(ab_hi, cd_hi, 0xee);
    _mm512_storeu_pd(out, _mm512_shuffle_f64x2(p01, q01, 0x88));
    _mm512_storeu_pd(out + 8, _mm512_shuffle_f64x2(p01, q01, 0xdd));
    _mm512_storeu_pd(out + 16, _mm512_shuffle_f64x2(p23, q23, 0x88));
    _mm512_storeu_pd(out + 24, _mm512_shuffle_f64x2(p23, q23, 0xdd));
#elif defined(__AVX2__)
    const __m256d ab_lo = _mm256_unpacklo_pd(a, b), ab_hi = _mm256_unpackhi_pd(a, b);
    const __m256d cd_lo = _mm256_unpacklo_pd(c, d), cd_hi = _mm256_unpackhi_pd(c, d);
    _mm256_storeu_pd(out, _mm256_permute2f128_pd(ab_lo, cd_lo, 0x20));
    _mm256_storeu_pd(out + 4, _mm256_permute2f128_pd(ab_hi, cd_hi, 0x20));
    _mm256_storeu_pd(out + 8, _mm256_permute2f128_pd(ab_lo, cd_lo, 0x31));
    _mm256_storeu_pd(out + 12, _mm256_permute2f128_pd(ab_hi, cd_hi, 0x31));
#elif defined(__SSE2__) && !defined(__AVX__)
    static_assert(width == 2);
    _mm_storeu_pd(out, _mm_unpacklo_pd(a, b));
    _mm_storeu_pd(out + 2, _mm_unpacklo_pd(c, d));
    _mm_storeu_pd(out + 4, _mm_unpackhi_pd(a, b));
    _mm_storeu_pd(out + 6, _mm_unpackhi_pd(c, d));
#else
    alignas(64) double la[width], lb[width], lc[width], ld[width];
    a.store_aligned(la);
    b.store_aligned(lb);
    c.store_aligned(lc);
    d.store_aligned(ld);
    for (int j = 0; j < width; ++j) {
        out[4 * j] = la[j];
        out[4 * j + 1] = lb[j];
        out[4 * j + 2] = lc[j];
        out[4 * j + 3] = ld[j];
    }
#endif
}
#else
inline constexpr int width = 1;
#endif

/// f(i, lanes) over [begin, end): lanes a vdouble{} for each whole vector of indices from
/// begin (the vector build), then a double for each index left; f written once over the
/// value type V = decltype(lanes) serves both (load_at, store_at).
template <class F>
inline void over_lanes(std::size_t begin, std::size_t end, F&& f) {
    std::size_t i = begin;
#if STAPLES_HAVE_XSIMD
    for (constexpr std::size_t w = static_cast<std::size_t>(width); i + w <= end; i += w) f(i, vdouble{});
#endif
    for (; i < end; ++i) f(i, 0.0);
}

/// The instruction set the vector kernel was built for ("scalar" without one).
const char* instruction_set();

}  // namespace staples::simd
