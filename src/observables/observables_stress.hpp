#pragma once
/// \file observables_stress.hpp
/// Stress series (docs/physics.md, "Observables"; the paper's Figs. 3-5): p(gamma) averaged in
/// strain windows of width Delta-gamma (paper: 5), with sigma = -P_xy and mu = sigma / p.

#include <vector>

namespace staples {

/// One strain window [lo, hi): the mean of each series over the samples in it, and the
/// standard error of those samples (treated as independent: within one window of the
/// paper's width, samples a strain apart are nearly so; see block averaging for the
/// steady state).
struct StrainWindow {
    double lo = 0.0, hi = 0.0;
    long count = 0;
    std::vector<double> mean;
    std::vector<double> error;
};

/// Groups samples by floor(strain / width) and averages each of `series` (all as long
/// as `strain`) in every non-empty window, in increasing strain.
std::vector<StrainWindow> strain_windows(const std::vector<double>& strain,
                                         const std::vector<std::vector<double>>& series, double width);

}  // namespace staples
