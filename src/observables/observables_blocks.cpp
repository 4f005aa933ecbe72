#include "observables_blocks.hpp"

#include "checkpoint.hpp"
#include "error.hpp"

#include <algorithm>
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
    if (v.empty()) {
        e.mean = e.error = nan;
        return e;
    }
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
        if (std::isfinite(num[i]) && std::isfinite(den[i])) {
            a.push_back(num[i]);
            b.push_back(den[i]);
        }
    BlockEstimate e;
    e.samples = static_cast<long>(a.size());
    if (a.empty()) {
        e.mean = e.error = nan;
        return e;
    }
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        sa += a[i];
        sb += b[i];
    }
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

BlockSeries::BlockSeries(long block, long max_blocks)
    : max_blocks_(max_blocks < 2 ? 2 : max_blocks + max_blocks % 2),
      size_(block > 0 ? block : 1),
      sum_(static_cast<std::size_t>(max_blocks_ + 1)),
      count_(static_cast<std::size_t>(max_blocks_ + 1)) {}

void BlockSeries::grow(std::size_t n) {
    if (n <= total_sum_.size()) return;
    total_sum_.resize(n, 0.0);
    total_count_.resize(n, 0);
    for (auto& b : sum_) b.resize(n, 0.0);
    for (auto& b : count_) b.resize(n, 0);
}

void BlockSeries::add(const std::vector<double>& x) {
    grow(x.size());
    std::vector<double>& open = sum_[static_cast<std::size_t>(blocks_)];
    std::vector<long>& open_count = count_[static_cast<std::size_t>(blocks_)];
    for (std::size_t k = 0; k < x.size(); ++k) {
        if (!std::isfinite(x[k])) continue;
        total_sum_[k] += x[k];
        ++total_count_[k];
        open[k] += x[k];
        ++open_count[k];
    }
    ++samples_;
    if (++in_current_ < size_) return;
    in_current_ = 0;
    ++blocks_;
    if (blocks_ < max_blocks_) return;
    // Full: merge neighbours, the block length doubles.
    const std::size_t n = total_sum_.size();
    for (long b = 0; b < max_blocks_ / 2; ++b) {
        const auto i = static_cast<std::size_t>(b);
        for (std::size_t k = 0; k < n; ++k) {
            sum_[i][k] = sum_[2 * i][k] + sum_[2 * i + 1][k];
            count_[i][k] = count_[2 * i][k] + count_[2 * i + 1][k];
        }
    }
    for (long b = max_blocks_ / 2; b <= max_blocks_; ++b) {
        std::fill(sum_[static_cast<std::size_t>(b)].begin(), sum_[static_cast<std::size_t>(b)].end(), 0.0);
        std::fill(count_[static_cast<std::size_t>(b)].begin(), count_[static_cast<std::size_t>(b)].end(), 0);
    }
    blocks_ = max_blocks_ / 2;
    size_ *= 2;
}

std::vector<double> BlockSeries::block_means(std::size_t k) const {
    std::vector<double> m;
    for (long b = 0; b < blocks_; ++b) {
        const auto i = static_cast<std::size_t>(b);
        const long c = k < total_sum_.size() ? count_[i][k] : 0;
        m.push_back(c > 0 ? sum_[i][k] / static_cast<double>(c) : nan);
    }
    return m;
}

BlockEstimate BlockSeries::estimate(std::size_t k) const {
    BlockEstimate e;
    e.samples = k < total_sum_.size() ? total_count_[k] : 0;
    e.block = size_;
    if (e.samples == 0) {
        e.mean = e.error = nan;
        return e;
    }
    e.mean = total_sum_[k] / static_cast<double>(e.samples);
    const std::vector<double> m = finite_only(block_means(k));
    e.blocks = static_cast<long>(m.size());
    e.error = standard_error(m);
    return e;
}

BlockEstimate BlockSeries::ratio(std::size_t num, std::size_t den) const {
    BlockEstimate e;
    e.block = size_;
    const std::size_t n = total_sum_.size();
    e.samples = num < n && den < n ? std::min(total_count_[num], total_count_[den]) : 0;
    if (e.samples == 0) {
        e.mean = e.error = nan;
        return e;
    }
    e.mean = total_sum_[num] / total_sum_[den];
    std::vector<double> r;
    for (long b = 0; b < blocks_; ++b) {
        const auto i = static_cast<std::size_t>(b);
        const double v = sum_[i][num] / sum_[i][den];
        if (count_[i][num] > 0 && count_[i][den] > 0 && std::isfinite(v)) r.push_back(v);
    }
    e.blocks = static_cast<long>(r.size());
    e.error = standard_error(r);
    return e;
}

void BlockSeries::save(std::ostream& out) const {
    using ckpt::put;
    put(out, max_blocks_);
    put(out, size_);
    put(out, samples_);
    put(out, in_current_);
    put(out, blocks_);
    put(out, static_cast<long long>(total_sum_.size()));
    put(out, total_sum_);
    put(out, total_count_);
    put(out, sum_);
    for (const auto& c : count_) put(out, c);
}

void BlockSeries::load(std::istream& in) {
    using namespace ckpt;
    const long long m = integer(in, 2, 1LL << 20);
    if (m != max_blocks_) throw InputError("checkpoint: observables: block layout differs");
    size_ = static_cast<long>(integer(in, 1, 1LL << 62));
    samples_ = static_cast<long>(integer(in, 0, 1LL << 62));
    in_current_ = static_cast<long>(integer(in, 0, size_ - 1));
    blocks_ = static_cast<long>(integer(in, 0, max_blocks_ - 1));
    const auto n = static_cast<std::size_t>(integer(in, 0, 1LL << 24));
    get(in, total_sum_);
    get(in, total_count_);
    get(in, sum_);
    count_.assign(sum_.size(), {});
    for (auto& c : count_) get(in, c);
    bool ok =
        total_sum_.size() == n && total_count_.size() == n && sum_.size() == static_cast<std::size_t>(max_blocks_ + 1);
    for (std::size_t b = 0; ok && b < sum_.size(); ++b) ok = sum_[b].size() == n && count_[b].size() == n;
    if (!ok) throw InputError("checkpoint: observables: malformed block series");
}

}  // namespace staples
