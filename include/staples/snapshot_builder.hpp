#pragma once
/// \file snapshot_builder.hpp
/// Fills a Snapshot from a State (and, when known, its contact report).

#include "forces.hpp"
#include "snapshot.hpp"
#include "state.hpp"

namespace staples {

/// Snapshot of a state; with a report, also z_i, energies, contacts, p, <z> and
/// theta-dot_i = tau_i / I - gamma-dot f(theta_i).
Snapshot make_snapshot(const State& state, const ContactReport* report = nullptr, double shear_rate = 0.0,
                       double compression_rate = 0.0);

/// theta-dot_i = tau_i / I - gamma-dot f(theta_i) of every staple (the omega colour, and
/// the omega column of trajectories).
std::vector<double> angular_velocities(const State& state, const ContactReport& report, double shear_rate);

/// Snapshot of a state, computing its contacts when asked (a fresh force field).
Snapshot make_snapshot(const State& state, bool with_contacts);

}  // namespace staples
