#include "rods.hpp"

#include "simd.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace staples {

void RodArrays::resize(std::size_t n, const StapleShape& shape) {
    staples = n;
    stride = (n + 7) / 8 * 8 + 8;
    per_body = static_cast<std::size_t>(shape.rods);
    uniform_length = shape.uniform_length;
    if (shape.kind == ShapeKind::staple)
        inv_len2 = shape.A > 0.0 ? 1.0 / (shape.A * shape.A) : 0.0;
    else
        inv_len2 = shape.uniform_length && shape.max_len > 0.0 ? 1.0 / (shape.max_len * shape.max_len) : 0.0;
    diameter.clear();
    scaled = shape.kind == ShapeKind::rod && !shape.species_D.empty();
    for (std::size_t m = 0; m < per_body; ++m) {
        const Eigen::Vector2d f = shape.body_from[m], b = shape.body_to[m] - shape.body_from[m];
        const double bb = b.squaredNorm();
        alpha[m] = bb > 0.0 ? f.dot(b) / bb : 0.0;
        beta[m] = bb > 0.0 ? (b.x() * f.y() - b.y() * f.x()) / bb : 0.0;  // f . perp(b) / |b|^2
    }
    axes.assign(4 * per_body * stride, 0.0);
}

namespace {

// Body frame of rod m: end 0 (f) and the axis (b), the constants of the placement.
struct Body {
    double fx[max_body_rods], fy[max_body_rods], bx[max_body_rods], by[max_body_rods];
    explicit Body(const StapleShape& shape) {
        for (std::size_t m = 0; m < static_cast<std::size_t>(max_body_rods); ++m) {
            fx[m] = shape.body_from[m].x();
            fy[m] = shape.body_from[m].y();
            bx[m] = shape.body_to[m].x() - shape.body_from[m].x();
            by[m] = shape.body_to[m].y() - shape.body_from[m].y();
        }
    }
};

// Rod m of staple k at (x, y) with sine s and cosine c (one staple), for the `count`
// rods of the body.
inline void place_one(const Body& body, double x, double y, double s, double c, std::size_t k, RodArrays& rods,
                      std::size_t count) {
    for (std::size_t m = 0; m < count; ++m) {
        double* out = rods.axes.data() + 4 * rods.index(k, m);
        out[0] = x + (c * body.fx[m] - s * body.fy[m]);
        out[1] = y + (s * body.fx[m] + c * body.fy[m]);
        out[2] = c * body.bx[m] - s * body.by[m];
        out[3] = s * body.bx[m] + c * body.by[m];
    }
}

// A staple's three rods (Count = 3, unrolled as before) or any body's (Count = 0: the
// array's per_body).
template <std::size_t Count>
void place_body(const Body& body, const double* x, const double* y, const double* theta, IndexRange range,
                RodArrays& rods, double* sines, double* cosines) {
    const std::size_t count = Count ? Count : rods.per_body;
    std::size_t k = range.begin;
#if STAPLES_HAVE_XSIMD
    using simd::vdouble;
    constexpr std::size_t w = simd::width;
    for (; k + w <= range.end; k += w) {
        const vdouble vx = vdouble::load_unaligned(x + k), vy = vdouble::load_unaligned(y + k);
        const auto [s, c] = xsimd::sincos(vdouble::load_unaligned(theta + k));
        s.store_unaligned(sines + k);
        c.store_unaligned(cosines + k);
        for (std::size_t m = 0; m < count; ++m) {
            const vdouble fx(body.fx[m]), fy(body.fy[m]), bx(body.bx[m]), by(body.by[m]);
            simd::store_records(rods.axes.data() + 4 * rods.index(k, m), vx + (c * fx - s * fy), vy + (s * fx + c * fy),
                                c * bx - s * by, s * bx + c * by);
        }
    }
    if (k < range.end) {
        // The last few through the vector sincos too, so that an angle gets the same bits
        // wherever a range boundary falls.
        alignas(64) double t[w] = {}, ss[w], cc[w];
        std::copy(theta + k, theta + range.end, t);
        const auto [s, c] = xsimd::sincos(vdouble::load_aligned(t));
        s.store_aligned(ss);
        c.store_aligned(cc);
        for (std::size_t j = 0; k + j < range.end; ++j) {
            sines[k + j] = ss[j];
            cosines[k + j] = cc[j];
            place_one(body, x[k + j], y[k + j], ss[j], cc[j], k + j, rods, count);
        }
    }
#else
    for (; k < range.end; ++k) {
        sines[k] = std::sin(theta[k]);
        cosines[k] = std::cos(theta[k]);
        place_one(body, x[k], y[k], sines[k], cosines[k], k, rods, count);
    }
#endif
}

}  // namespace

void place_rods(const StapleShape& shape, const double* x, const double* y, const double* theta, IndexRange range,
                RodArrays& rods, double* sines, double* cosines) {
    const Body body(shape);
    if (rods.per_body == rods_per_staple)
        place_body<rods_per_staple>(body, x, y, theta, range, rods, sines, cosines);
    else
        place_body<0>(body, x, y, theta, range, rods, sines, cosines);
    if (rods.scaled && !rods.diameter.empty()) {
        // Polydisperse rods: end 0 and the axis of particle k scaled about its r by d_k / D.
        const double inv_D = 1.0 / shape.D;
        for (std::size_t k = range.begin; k < range.end; ++k)
            for (std::size_t m = 0; m < rods.per_body; ++m) {
                const std::size_t r = rods.index(k, m);
                const double f = rods.diameter[r] * inv_D;
                double* out = rods.axes.data() + 4 * r;
                out[0] = x[k] + f * (out[0] - x[k]);
                out[1] = y[k] + f * (out[1] - y[k]);
                out[2] *= f;
                out[3] *= f;
            }
    }
}

}  // namespace staples
