#pragma once
/// \file observables_angles.hpp
/// Orientations: the distribution P(theta) on [0, 2 pi) and the order parameters
/// S_m = |<e^{i m theta}>|, theta_m = arg<e^{i m theta}> / m (docs/physics.md, "Observables";
/// the paper's Sec. 4.2 and Fig. 8).

#include "staple.hpp"

#include <complex>
#include <vector>

namespace staples {

/// Wraps an (unwrapped) angle into [0, 2 pi).
double wrap_angle(double theta);

/// <e^{i m theta}> over the given angles (0 for an empty set).
std::complex<double> orientation_moment(const std::vector<double>& theta, int m);

/// S_m and theta_m (radians, in (-pi/m, pi/m]) of one complex moment.
struct OrderParameter {
    double S = 0.0;
    double angle = 0.0;
};
OrderParameter order_parameter(std::complex<double> moment, int m);
inline OrderParameter order_parameter(const std::vector<double>& theta, int m) {
    return order_parameter(orientation_moment(theta, m), m);
}

/// Adds one to the bin of each wrapped angle: counts.size() equal bins on [0, 2 pi). The
/// binning of angle_density, and of the viewer's P(theta) accumulated over steps.
void add_angle_counts(const std::vector<double>& theta, std::vector<double>& counts);

/// Normalised histogram of the wrapped angles: `bins` equal bins on [0, 2 pi), values are
/// densities (they integrate to 1 over [0, 2 pi)).
std::vector<double> angle_density(const std::vector<double>& theta, int bins);

/// The isolated staple's P(theta) = omega-bar / (2 pi gamma-dot f(theta)) with
/// omega-bar / gamma-dot = sqrt(1 - C^2) / 2, averaged over each of `bins` equal bins
/// on [0, 2 pi) (so it compares with a histogram bin for bin).
std::vector<double> isolated_angle_density(const StapleShape& shape, int bins);

}  // namespace staples
