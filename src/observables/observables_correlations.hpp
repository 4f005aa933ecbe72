#pragma once
/// \file observables_correlations.hpp
/// Pair correlations of per-staple quantities at Lees-Edwards nearest-image separations
/// (Box::nearest_image), binned with width 2D by default (the paper's Figs. 7, 10, 12):
///   G~_m(r) = <cos m(theta_i - theta_j)>_{|r_ij| in bin} - S_m^2,
///   C_y(x)  = <v_y,i v_y,j> over pairs with |dx| in bin and |dy| < strip (along the flow),
///   C~_w(r) = (<w_i w_j>_{|r_ij| in bin} - <w>^2) / gamma-dot^2.
/// Bin k holds separations in [k w, (k+1) w), reported at its centre (k + 1/2) w; the
/// i = j terms are kept apart as the value at separation 0 (for C~_w, the variance).
///
/// Besides the products each bin keeps what bounds them: the sum over its pairs of
/// (f_i^2 + f_j^2)/2 (so |sum| <= square, Cauchy-Schwarz / AM-GM pair by pair) and of
/// (f_i + f_j)/2 per feature (to centre on a mean afterwards). A bin whose pairs are few
/// or far rarer than for uniformly placed centres (pair_density) is `sparse`
/// (docs/physics.md, "Pair counts and bounds").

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
    std::vector<double> sum;                  ///< per bin: sum over pairs i < j of sum_k f_k,i f_k,j
    std::vector<long> count;                  ///< pairs per bin
    std::vector<double> square;               ///< per bin: sum over pairs of sum_k (f_k,i^2 + f_k,j^2) / 2
    std::vector<std::vector<double>> linear;  ///< [feature][bin]: sum over pairs of (f_k,i + f_k,j) / 2
    double self_sum = 0.0;                    ///< sum over i of sum_k f_k,i^2
    long self_count = 0;                      ///< N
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
/// Pairs whose centres are closer than `min_distance` (|r_ij|, in either geometry) are
/// left out of every bin (0: none are).
PairBins pair_products(const std::vector<Eigen::Vector2d>& position, const Box& box,
                       const std::vector<std::vector<double>>& features, PairGeometry geometry, double width,
                       double r_max, double strip = 1.0, double min_distance = 0.0);

/// Area of the separations bin k collects (radial: the annulus [k w, (k+1) w); along_flow:
/// |dx| in [k w, (k+1) w) and |dy| < strip, both signs of dx), less the disk |r| <
/// min_distance. N(N-1)/2 * area / L^2 pairs fall in it for uniformly placed centres.
double bin_area(PairGeometry geometry, int k, double width, double strip, double min_distance);

/// When a bin's estimate is not trusted: fewer than `min_pairs` pairs over all samples,
/// or pair_density (pairs / the uniform expectation) below `min_density`. NaN density
/// (not known) does not make a bin sparse.
bool sparse_bin(long pairs, double pair_density, long min_pairs, double min_density);

/// A normalised correlation outside [-1, 1] (by more than a rounding margin).
bool out_of_unit_range(double normalised);

/// Where a binned curve has its minimum (over the bins at separations > 0), refined by a
/// parabola through the lowest bin and its neighbours; NaN when no bin is finite.
double minimum_position(const std::vector<double>& x, const std::vector<double>& y);

/// minimum_position over the bins not flagged (a flagged bin is neither the minimum nor a
/// neighbour of the parabola); `flagged` shorter than y counts the rest as not flagged.
double minimum_position(const std::vector<double>& x, const std::vector<double>& y, const std::vector<bool>& flagged);

}  // namespace staples
