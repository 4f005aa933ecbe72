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

#include <complex>
#include <vector>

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

/// R-hat split into the part that the staples' shape and orientational order alone give
/// and the rest (docs/physics.md, "Cross-checks of the shear observables"). Each unit arm
/// n-hat at angle phi adds n-hat n-hat^T = I/2 + (1/2)[[cos 2phi, sin 2phi], [sin 2phi,
/// -cos 2phi]], so the traceless part of R-hat is the complex amplitude
///   D = (1/N) sum_arms e^{2 i phi} = (R-hat_xx - R-hat_yy) + 2 i R-hat_xy,
/// with Delta-lambda = |D| and lambda1's angle arg(D)/2. With phi = theta_i + phi_body
/// (the arm's angle in its staple's body frame), D = (1/N) sum_i e^{2 i theta_i} b_i,
/// b_i = sum over i's arms of e^{2 i phi_body}; writing b_i = <b> + (b_i - <b>),
///   D = <b> <e^{2 i theta}> + (1/N) sum_i e^{2 i theta_i} (b_i - <b>) = shape + rest.
/// The shape part lies along theta_2 + arg(<b>)/2 with size <b> S_2: the arms end on the
/// staple, so ordered staples make an anisotropic R-hat even when where they touch is
/// independent of their orientation. The rest is the contacts' own anisotropy.
struct FabricSplit {
    std::complex<double> total;   ///< D
    std::complex<double> body;    ///< <b>: (1/N) sum over arms of e^{2 i phi_body}
    std::complex<double> order2;  ///< <e^{2 i theta}> = S_2 e^{2 i theta_2}
    std::complex<double> shape;   ///< <b> <e^{2 i theta}>
    std::complex<double> rest;    ///< D - shape
};
/// The split of R-hat for contacts `report` of staples at angles `theta` (zero-length
/// arms skipped, as in R-hat).
FabricSplit fabric_split(const ContactReport& report, const std::vector<double>& theta);

/// Delta-lambda (= |D|) and lambda1's angle (arg(D)/2 in (-pi/2, pi/2]) of a traceless
/// amplitude D; lambda1, lambda2 are left at 0.
FabricAnisotropy amplitude_anisotropy(std::complex<double> D);

}  // namespace staples
