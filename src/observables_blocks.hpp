#pragma once
/// \file observables_blocks.hpp
/// Block averaging of a correlated time series: the mean of the samples and its error
/// bar from the scatter of block means (Flyvbjerg & Petersen 1989). With blocks much
/// longer than the integrated autocorrelation time the block means are independent, and
/// error^2 = var(block means) / (blocks - 1) estimates the variance of the mean.

#include <cstddef>
#include <vector>

namespace staples {

/// Mean and error bar of a series.
struct BlockEstimate {
    double mean = 0.0;
    double error = 0.0;   ///< NaN when fewer than 2 blocks
    long samples = 0;     ///< samples used (finite values)
    long blocks = 0;      ///< blocks used
    long block = 0;       ///< samples per block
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

}  // namespace staples
