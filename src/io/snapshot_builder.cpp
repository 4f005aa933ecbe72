#include "snapshot_builder.hpp"

namespace staples {

Snapshot make_snapshot(const State& state, const ContactReport* report, double shear_rate, double compression_rate) {
    Snapshot s;
    const int n = state.size();
    s.N = n;
    s.A = state.shape.A;
    s.D = state.shape.D;
    s.L = state.L;
    s.strain = state.strain;
    s.time = state.time;
    s.packing_fraction = state.packing_fraction();
    s.shear_rate = shear_rate;
    s.compression_rate = compression_rate;
    s.position = state.position;
    s.theta = state.theta;
    s.rods.resize(n);
    s.diameter = state.shape.particle_D;
    s.oriented = state.shape.oriented();
    for (int i = 0; i < n; ++i) {
        const Eigen::Matrix2d R = state.shape.scale(i) * rotation(state.theta[i]);  // polydisperse rods: scaled
        s.rods[i].count = state.shape.rods;
        for (int k = 0; k < state.shape.rods; ++k)
            s.rods[i][k] = RodAxis{state.position[i] + R * state.shape.body_from[k],
                                   state.position[i] + R * state.shape.body_to[k]};
    }
    if (report) {
        s.has_contacts = true;
        s.pressure = report->pressure();
        s.mean_contact_number = report->mean_contact_number();
        s.contact_number = report->contact_number;
        s.energy = report->staple_energy;
        s.angular_velocity = angular_velocities(state, *report, shear_rate);
        s.contacts.reserve(report->contacts.size());
        for (const ContactRecord& c : report->contacts)
            s.contacts.push_back(ContactSegment{c.p, c.q, c.force.norm(), c.i, c.j});
    }
    return s;
}

std::vector<double> angular_velocities(const State& state, const ContactReport& report, double shear_rate) {
    std::vector<double> omega(state.size());
    for (int i = 0; i < state.size(); ++i)
        omega[i] =
            report.forces.torque[i] / state.shape.moment - shear_rate * state.shape.rotation_factor(state.theta[i]);
    return omega;
}

Snapshot make_snapshot(const State& state, bool with_contacts) {
    if (!with_contacts) return make_snapshot(state, nullptr);
    ForceField field(state.shape, 0.5);
    const ContactReport rep = field.report(state.position, state.theta, state.box());
    return make_snapshot(state, &rep);
}

}  // namespace staples
