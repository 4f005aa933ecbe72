#pragma once
/// \file state_checks.hpp
/// The per-configuration numbers behind the shear cross-checks (docs/physics.md,
/// "Cross-checks of the shear observables"), for `staples eval` and so for
/// tools/shear_analysis.py on any state or trajectory file: the overlap distribution,
/// R-hat and its split into the shape part and the rest, and the collision part of the
/// rotation from the torques and from the antisymmetric stress.

#include "forces.hpp"
#include "state.hpp"

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace staples {

/// Anisotropy of a traceless fabric amplitude: Delta-lambda and lambda1's angle (rad).
struct FabricPart {
    double dlambda = 0.0, angle = 0.0;  ///< Delta-lambda, and lambda1's angle (rad)
};

/// What `staples eval` checks of one configuration (docs/outputs.md).
struct StateChecks {
    std::array<double, 3> overlap_fraction{};   ///< contacts with overlap > 0.1, 0.3, 0.5 D (fractions)
    double mean_angle = 0.0;                    ///< (1/N) sum theta_i, unwrapped
    double moment = 0.0;                        ///< I
    double elastic_rate = 0.0;                  ///< -<tau_i>/I from the torques
    double elastic_rate_from_stress = 0.0;      ///< L^2 (P_xy - P_yx) / (N I)
    double antisymmetric_stress = 0.0;          ///< (P_xy - P_yx) / 2
    double order2_S = 0.0, order2_angle = 0.0;  ///< S_2 and theta_2 (rad) of this configuration
    FabricPart fabric, shape, rest;             ///< R-hat's traceless part, its shape part and the rest
    FabricPart body;                            ///< <b>, in the body frame
};

/// The checks of one configuration and its contact report.
StateChecks state_checks(const State& state, const ContactReport& report);

/// The checks under the names `staples eval` and `staples.evaluate` give them
/// (docs/outputs.md): top-level keys (with the state's time, angles in degrees) and the
/// keys of their "fabric" object.
struct NamedChecks {
    std::vector<std::pair<std::string, double>> top, fabric;  ///< top-level keys, then the "fabric" object's
};
/// The checks of one configuration under those names.
NamedChecks named_checks(const State& state, const StateChecks& checks);

}  // namespace staples
