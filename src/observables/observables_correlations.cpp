#include "observables_correlations.hpp"

#include <cmath>
#include <limits>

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
                       const std::vector<std::vector<double>>& features, PairGeometry geometry,
                       double width, double r_max, double strip) {
    PairBins out;
    out.width = width;
    const int bins = std::max(1, static_cast<int>(std::floor(r_max / width + 1e-9)));
    out.sum.assign(bins, 0.0);
    out.count.assign(bins, 0);
    const std::size_t n = position.size();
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
            if (geometry == PairGeometry::radial) r = d.norm();
            else {
                if (std::abs(d.y()) >= strip) continue;
                r = std::abs(d.x());
            }
            if (r >= r_max) continue;
            const int k = static_cast<int>(r / width);
            if (k >= bins) continue;
            out.sum[k] += product(i, j);
            ++out.count[k];
        }
    }
    return out;
}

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

}  // namespace staples
