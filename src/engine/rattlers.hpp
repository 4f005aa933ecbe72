#pragma once
/// \file rattlers.hpp
/// Rattlers (docs/physics.md, "Rattlers"): particles with fewer contacts than their
/// degrees of freedom + 1 cannot be held in place by repulsive contacts alone. They are
/// removed one at a time, each removal taking its contacts from its neighbours' counts,
/// until every remaining particle has at least dof + 1 contacts. What remains is the
/// (dof + 1)-core of the contact multigraph, which does not depend on the order of the
/// removals.
///
/// Contacts are counted as docs/physics.md counts them for z_i: one per touching rod
/// pair (and periodic image), so two staples touching at two rods share two contacts.

#include <cstdint>
#include <utility>
#include <vector>

namespace staples {

struct ContactReport;
struct StapleShape;

/// Degrees of freedom of one particle of a shape in 2D: 3 (two translations and a
/// rotation) for a staple and for any shape with an orientation; 2 for a disk, whose
/// rotation does not change its contacts.
int degrees_of_freedom(const StapleShape& shape);

/// The contact graph after rattler removal.
struct RattlerAnalysis {
    std::vector<bool> rattler;  ///< per particle
    int rattlers = 0;           ///< particles removed
    long contacts = 0;          ///< contacts among the particles that remain
    /// <z> of the particles that remain: 2 contacts / (N - rattlers) (0 when none remain).
    double mean_contact_number() const;
    int remaining() const { return static_cast<int>(rattler.size()) - rattlers; }
};

/// Removes rattlers from N particles joined by `contacts` (pairs (i, j), one per
/// contact; a pair may repeat). A particle with fewer than dof + 1 contacts is a rattler.
RattlerAnalysis remove_rattlers(int N, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& contacts, int dof);

/// The same for the contacts of a contact report.
RattlerAnalysis remove_rattlers(const ContactReport& report, int dof);

}  // namespace staples
