#pragma once
/// \file observables_fabric.hpp
/// The fabric tensor (docs/physics.md, "Observables"; the paper's Fig. 12). The paper writes
/// R = (1/N) sum_i sum_ab r_iab (x) r_iab and says Tr R = <z>, which holds only for unit
/// arms, so both are computed:
///   R-hat with n-hat = (c_ab - r_i) / |c_ab - r_i| (Tr R-hat = <z>; a zero-length arm
///         is skipped), the default for the anisotropy;
///   R     with the arms themselves (the paper's literal formula).
/// Every contact adds one term for each of its two staples (arm_i and arm_j).
/// Both tensors are sums of outer products v v^T and so symmetric; the eigen analysis
/// uses the symmetric part (R + R^T)/2 anyway (Eigen::SelfAdjointEigenSolver), so a
/// tensor averaged or assembled with rounding asymmetry is still handled.

#include "forces.hpp"

#include <Eigen/Core>

namespace staples {

/// R-hat and the literal R of one configuration of N staples.
struct FabricTensors {
    Eigen::Matrix2d unit = Eigen::Matrix2d::Zero();     ///< R-hat
    Eigen::Matrix2d literal = Eigen::Matrix2d::Zero();  ///< R
};
FabricTensors fabric_tensors(const ContactReport& report, int N);

/// Eigenvalues lambda1 >= lambda2 of the symmetric part and the angle of lambda1's
/// eigenvector from +x, in (-pi/2, pi/2].
struct FabricAnisotropy {
    double lambda1 = 0.0, lambda2 = 0.0;
    double delta = 0.0;  ///< lambda1 - lambda2
    double angle = 0.0;
};
FabricAnisotropy fabric_anisotropy(const Eigen::Matrix2d& R);

}  // namespace staples
