#include "observables_correlations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace staples {

std::vector<double> PairBins::means() const {
    std::vector<double> m(sum.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < sum.size(); ++k)
        if (count[k] > 0) m[k] = sum[k] / static_cast<double>(count[k]);
    return m;
}

double PairBins::self_mean() const {
    return self_count > 0 ? self_sum / static_cast<double>(self_count) : std::numeric_limits<double>::quiet_NaN();
}

PairBins pair_products(const std::vector<Eigen::Vector2d>& position, const Box& box,
                       const std::vector<std::vector<double>>& features, PairGeometry geometry, double width,
                       double r_max, double strip, double min_distance) {
    PairBins out;
    out.width = width;
    const int bins = std::max(1, static_cast<int>(std::floor(r_max / width + 1e-9)));
    out.sum.assign(bins, 0.0);
    out.count.assign(bins, 0);
    out.square.assign(bins, 0.0);
    out.linear.assign(features.size(), std::vector<double>(bins, 0.0));
    const std::size_t n = position.size();
    const double min_d2 = min_distance * min_distance;
    auto product = [&](std::size_t i, std::size_t j) {
        double s = 0;
        for (const auto& f : features) s += f[i] * f[j];
        return s;
    };
    for (std::size_t i = 0; i < n; ++i) {
        out.self_sum += product(i, i);
        ++out.self_count;
        for (std::size_t j = i + 1; j < n; ++j) {
            const Eigen::Vector2d d = box.nearest_image(position[j] - position[i]);
            double r;
            if (geometry == PairGeometry::radial)
                r = d.norm();
            else {
                if (std::abs(d.y()) >= strip) continue;
                r = std::abs(d.x());
            }
            if (r >= r_max) continue;
            if (min_distance > 0 && d.squaredNorm() < min_d2) continue;
            const int k = static_cast<int>(r / width);
            if (k >= bins) continue;
            out.sum[k] += product(i, j);
            ++out.count[k];
            double sq = 0;
            for (std::size_t f = 0; f < features.size(); ++f) {
                const double a = features[f][i], b = features[f][j];
                sq += 0.5 * (a * a + b * b);
                out.linear[f][k] += 0.5 * (a + b);
            }
            out.square[k] += sq;
        }
    }
    return out;
}

double bin_area(PairGeometry geometry, int k, double width, double strip, double min_distance) {
    const double lo = k * width, hi = (k + 1) * width, d = std::max(0.0, min_distance);
    if (geometry == PairGeometry::radial) {
        const double from = std::clamp(d, lo, hi);
        return std::numbers::pi * (hi * hi - from * from);
    }
    // |dx| in [lo, hi), |dy| < strip, outside the disk |r| < d: twice (both signs of dx)
    // the integral over x of the strip's height outside the disk (midpoint rule).
    if (d <= lo) return 4 * width * strip;
    const int steps = 4096;
    const double h = width / steps;
    double area = 0;
    for (int s = 0; s < steps; ++s) {
        const double x = lo + (s + 0.5) * h;
        const double inside = x < d ? std::min(strip, std::sqrt(d * d - x * x)) : 0.0;
        area += 2 * (strip - inside) * h;
    }
    return 2 * area;
}

bool sparse_bin(long pairs, double pair_density, long min_pairs, double min_density) {
    if (pairs < min_pairs) return true;
    return std::isfinite(pair_density) && pair_density < min_density;
}

bool out_of_unit_range(double normalised) { return std::isfinite(normalised) && std::abs(normalised) > 1 + 1e-12; }

double minimum_position(const std::vector<double>& x, const std::vector<double>& y) {
    int best = -1;
    for (std::size_t k = 0; k < y.size() && k < x.size(); ++k) {
        if (!(x[k] > 0) || !std::isfinite(y[k])) continue;
        if (best < 0 || y[k] < y[best]) best = static_cast<int>(k);
    }
    if (best < 0) return std::numeric_limits<double>::quiet_NaN();
    const std::size_t b = static_cast<std::size_t>(best);
    if (b == 0 || b + 1 >= y.size() || !(x[b - 1] > 0) || !std::isfinite(y[b - 1]) || !std::isfinite(y[b + 1]))
        return x[b];
    // Parabola through three equally spaced points.
    const double h = x[b + 1] - x[b];
    const double denom = y[b - 1] - 2 * y[b] + y[b + 1];
    if (!(denom > 0)) return x[b];
    return x[b] + 0.5 * h * (y[b - 1] - y[b + 1]) / denom;
}

double minimum_position(const std::vector<double>& x, const std::vector<double>& y, const std::vector<bool>& flagged) {
    std::vector<double> kept = y;
    for (std::size_t k = 0; k < kept.size() && k < flagged.size(); ++k)
        if (flagged[k]) kept[k] = std::numeric_limits<double>::quiet_NaN();
    return minimum_position(x, kept);
}

}  // namespace staples
