#include "state_checks.hpp"

#include "observables_fabric.hpp"
#include "observables_overlaps.hpp"
#include "observables_rotation.hpp"

#include <cmath>
#include <numbers>

namespace staples {

StateChecks state_checks(const State& state, const ContactReport& report) {
    StateChecks c;
    for (std::size_t k = 0; k < overlap_thresholds.size(); ++k)
        c.overlap_fraction[k] = overlap_fraction(report, overlap_thresholds[k]);
    const int n = state.size();
    c.mean_angle = mean_angle(state);
    c.moment = state.shape.moment;
    double torque = 0;
    for (double t : report.forces.torque) torque += t;
    c.elastic_rate = n > 0 ? -torque / (n * state.shape.moment) : 0.0;
    c.elastic_rate_from_stress = elastic_rate_from_stress(state, report.stress);
    c.antisymmetric_stress = 0.5 * (report.stress(0, 1) - report.stress(1, 0));
    const FabricSplit s = fabric_split(report, state.theta);
    c.order2_S = std::abs(s.order2);
    c.order2_angle = 0.5 * std::arg(s.order2);
    auto part = [](std::complex<double> d) {
        const FabricAnisotropy a = amplitude_anisotropy(d);
        return FabricPart{a.delta, a.angle};
    };
    c.fabric = part(s.total);
    c.shape = part(s.shape);
    c.rest = part(s.rest);
    c.body = part(s.body);
    return c;
}

NamedChecks named_checks(const State& state, const StateChecks& c) {
    const double deg = 180 / std::numbers::pi;
    NamedChecks n;
    n.top = {{"time", state.time},
             {"overlap_gt_0.1", c.overlap_fraction[0]},
             {"overlap_gt_0.3", c.overlap_fraction[1]},
             {"overlap_gt_0.5", c.overlap_fraction[2]},
             {"mean_theta", c.mean_angle},
             {"moment", c.moment},
             {"elastic_rate", c.elastic_rate},
             {"elastic_rate_from_stress", c.elastic_rate_from_stress},
             {"antisymmetric_stress", c.antisymmetric_stress},
             {"S2", c.order2_S},
             {"theta2_deg", c.order2_angle * deg}};
    const std::pair<const char*, const FabricPart*> parts[] = {
        {"", &c.fabric}, {"shape_", &c.shape}, {"rest_", &c.rest}, {"body_", &c.body}};
    for (const auto& [prefix, part] : parts) {
        n.fabric.emplace_back(std::string(prefix) + "dlambda", part->dlambda);
        n.fabric.emplace_back(std::string(prefix) + "angle_deg", part->angle * deg);
    }
    return n;
}

}  // namespace staples
