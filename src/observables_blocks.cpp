#include "observables_blocks.hpp"

#include <cmath>
#include <limits>

namespace staples {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> finite_only(const std::vector<double>& x) {
    std::vector<double> out;
    out.reserve(x.size());
    for (double v : x)
        if (std::isfinite(v)) out.push_back(v);
    return out;
}

double standard_error(const std::vector<double>& m) {
    const std::size_t n = m.size();
    if (n < 2) return nan;
    double mean = 0;
    for (double v : m) mean += v;
    mean /= static_cast<double>(n);
    double ss = 0;
    for (double v : m) ss += (v - mean) * (v - mean);
    return std::sqrt(ss / static_cast<double>(n - 1) / static_cast<double>(n));
}

}  // namespace

long auto_block(long samples) { return samples >= 20 ? samples / 20 : 1; }

std::vector<double> block_means(const std::vector<double>& x, long block) {
    const std::vector<double> v = finite_only(x);
    const long n = static_cast<long>(v.size());
    const long b = block > 0 ? block : auto_block(n);
    std::vector<double> means;
    for (long k = 0; (k + 1) * b <= n; ++k) {
        double s = 0;
        for (long i = k * b; i < (k + 1) * b; ++i) s += v[i];
        means.push_back(s / static_cast<double>(b));
    }
    return means;
}

BlockEstimate block_average(const std::vector<double>& x, long block) {
    const std::vector<double> v = finite_only(x);
    BlockEstimate e;
    e.samples = static_cast<long>(v.size());
    if (v.empty()) { e.mean = e.error = nan; return e; }
    double s = 0;
    for (double y : v) s += y;
    e.mean = s / static_cast<double>(v.size());
    e.block = block > 0 ? block : auto_block(e.samples);
    const std::vector<double> m = block_means(v, e.block);
    e.blocks = static_cast<long>(m.size());
    e.error = standard_error(m);
    return e;
}

BlockEstimate block_ratio(const std::vector<double>& num, const std::vector<double>& den, long block) {
    std::vector<double> a, b;
    for (std::size_t i = 0; i < num.size() && i < den.size(); ++i)
        if (std::isfinite(num[i]) && std::isfinite(den[i])) { a.push_back(num[i]); b.push_back(den[i]); }
    BlockEstimate e;
    e.samples = static_cast<long>(a.size());
    if (a.empty()) { e.mean = e.error = nan; return e; }
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) { sa += a[i]; sb += b[i]; }
    e.mean = sa / sb;
    e.block = block > 0 ? block : auto_block(e.samples);
    const std::vector<double> ma = block_means(a, e.block), mb = block_means(b, e.block);
    std::vector<double> r;
    for (std::size_t k = 0; k < ma.size(); ++k) r.push_back(ma[k] / mb[k]);
    e.blocks = static_cast<long>(r.size());
    e.error = standard_error(r);
    return e;
}

BlockEstimate plain_average(const std::vector<double>& x) { return block_average(x, 1); }

}  // namespace staples
