#pragma once
/// \file observables_correlations.hpp
/// Pair correlations of per-staple quantities at Lees-Edwards nearest-image separations
/// (Box::nearest_image), binned with width 2D by default (the paper's Figs. 7, 10, 12):
///   G~_m(r) = <cos m(theta_i - theta_j)>_{|r_ij| in bin} - S_m^2,
///   C_y(x)  = <v_y,i v_y,j> over pairs with |dx| in bin and |dy| < strip (along the flow),
///   C~_w(r) = (<w_i w_j>_{|r_ij| in bin} - <w>^2) / gamma-dot^2.
/// Bin k holds separations in [k w, (k+1) w), reported at its centre (k + 1/2) w; the
/// i = j terms are kept apart as the value at separation 0 (for C~_w, the variance).

#include "box.hpp"

#include <Eigen/Core>
#include <vector>

namespace staples {

/// Which separations a pair correlation bins.
enum class PairGeometry {
    radial,      ///< r = |r_ij|, all directions (angular average)
    along_flow,  ///< x = |dx_ij| for pairs with |dy_ij| < strip
};

/// Sums of pair products in bins, for one configuration.
struct PairBins {
    double width = 2.0;
    std::vector<double> sum;    ///< per bin: sum over pairs i < j of sum_k f_k,i f_k,j
    std::vector<long> count;    ///< pairs per bin
    double self_sum = 0.0;      ///< sum over i of sum_k f_k,i^2
    long self_count = 0;        ///< N
    /// Per-bin mean product (NaN where a bin has no pairs).
    std::vector<double> means() const;
    /// Mean of the i = j products.
    double self_mean() const;
    /// Centre of bin k.
    double centre(int k) const { return (k + 0.5) * width; }
};

/// Bins every pair i < j of the configuration by its nearest-image separation, summing
/// the product sum_k features[k][i] * features[k][j]; bins of `width` up to r_max
/// (pairs farther away are left out). `strip` is the half-width in y for along_flow.
PairBins pair_products(const std::vector<Eigen::Vector2d>& position, const Box& box,
                       const std::vector<std::vector<double>>& features, PairGeometry geometry,
                       double width, double r_max, double strip = 1.0);

/// Where a binned curve has its minimum (over the bins at separations > 0), refined by a
/// parabola through the lowest bin and its neighbours; NaN when no bin is finite.
double minimum_position(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace staples
