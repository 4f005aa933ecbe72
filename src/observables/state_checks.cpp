#include "state_checks.hpp"

#include "observables_fabric.hpp"
#include "observables_overlaps.hpp"
#include "observables_rotation.hpp"

#include <cmath>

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

}  // namespace staples
