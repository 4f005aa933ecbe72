#pragma once
/// \file observables_blocks.hpp
/// Block averaging of a correlated time series: the mean of the samples and its error
/// bar from the scatter of block means (Flyvbjerg & Petersen 1989). With blocks much
/// longer than the integrated autocorrelation time the block means are independent, and
/// error^2 = var(block means) / (blocks - 1) estimates the variance of the mean.

#include <cstddef>
#include <istream>
#include <ostream>
#include <vector>

namespace staples {

/// Mean and error bar of a series.
struct BlockEstimate {
    double mean = 0.0;
    double error = 0.0;  ///< NaN when fewer than 2 blocks
    long samples = 0;    ///< samples used (finite values)
    long blocks = 0;     ///< blocks used
    long block = 0;      ///< samples per block
};

/// Samples per block when the caller asks for "auto" (block = 0): the series cut into
/// 20 blocks, at least one sample each.
long auto_block(long samples);

/// Block average of `x`. Non-finite values are dropped before blocking (an empty bin in
/// one sample). `block` samples per block; 0 picks auto_block. Samples after the last
/// whole block are left out of the error but kept in the mean.
BlockEstimate block_average(const std::vector<double>& x, long block);

/// Ratio of two averages, <num>/<den>, with the error from the scatter of the per-block
/// ratios (the ratio of means, not the mean of ratios). Samples where either is
/// non-finite are dropped.
BlockEstimate block_ratio(const std::vector<double>& num, const std::vector<double>& den, long block);

/// Per-block means of a series (whole blocks only), for derived quantities.
std::vector<double> block_means(const std::vector<double>& x, long block);

/// Mean and standard error of independent values (NaN error when fewer than 2).
BlockEstimate plain_average(const std::vector<double>& x);

/// Streaming block averages of a sample series whose samples are vectors (one component
/// per quantity or histogram bin; a later sample may have more components). Memory and
/// saved size do not grow with the number of samples: blocks start at `block` samples
/// (0: one sample) and, whenever `max_blocks` whole blocks are held, neighbours merge
/// pairwise and the block length doubles. So a run ends with between max_blocks / 2 and
/// max_blocks whole blocks (fewer when it has fewer samples), each at least `block`
/// samples long. Means are over every finite value of a component (bit for bit as
/// block_average's); errors from the whole blocks' means, as block_average's.
class BlockSeries {
public:
    explicit BlockSeries(long block = 0, long max_blocks = 40);
    /// Adds one sample; non-finite components (an empty bin) are left out of that component.
    void add(const std::vector<double>& x);
    long samples() const { return samples_; }
    std::size_t components() const { return total_sum_.size(); }
    /// Samples per whole block now.
    long block() const { return size_; }
    /// Mean of component k and its error from the whole blocks.
    BlockEstimate estimate(std::size_t k) const;
    /// Per whole block: the mean of component k's finite values in it (NaN when none).
    std::vector<double> block_means(std::size_t k) const;
    /// sum(num) / sum(den), with the error from the per-block ratios.
    BlockEstimate ratio(std::size_t num, std::size_t den) const;
    /// Every block slot is written (unused ones as zeros), so the size of what is saved
    /// depends on the number of components only.
    void save(std::ostream& out) const;
    void load(std::istream& in);

private:
    void grow(std::size_t n);
    long max_blocks_;
    long size_;
    long samples_ = 0, in_current_ = 0, blocks_ = 0;
    std::vector<double> total_sum_;
    std::vector<long> total_count_;
    std::vector<std::vector<double>> sum_;  // [block slot][component]; slot blocks_ is the open block
    std::vector<std::vector<long>> count_;
};

}  // namespace staples
