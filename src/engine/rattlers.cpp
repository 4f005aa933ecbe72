#include "rattlers.hpp"

#include "forces.hpp"
#include "staple.hpp"

#include <stdexcept>

namespace staples {

// A disk has no orientation that a contact can block (its torque is zero): x and y only.
int degrees_of_freedom(const StapleShape& shape) { return shape.kind == ShapeKind::disk ? 2 : 3; }

double RattlerAnalysis::mean_contact_number() const {
    const int n = remaining();
    return n > 0 ? 2.0 * static_cast<double>(contacts) / n : 0.0;
}

RattlerAnalysis remove_rattlers(int N, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& contacts, int dof) {
    if (N < 0 || dof < 0) throw std::invalid_argument("remove_rattlers: N and dof must be >= 0");
    // Adjacency as contact lists (a pair touching twice is listed twice).
    std::vector<int> degree(N, 0), start(N + 1, 0);
    for (const auto& [i, j] : contacts) {
        if (i >= static_cast<std::uint32_t>(N) || j >= static_cast<std::uint32_t>(N) || i == j)
            throw std::invalid_argument("remove_rattlers: contact outside 0..N-1 or of a particle with itself");
        ++degree[i];
        ++degree[j];
    }
    for (int i = 0; i < N; ++i) start[i + 1] = start[i] + degree[i];
    std::vector<std::uint32_t> other(start[N]);
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (const auto& [i, j] : contacts) {
        other[fill[i]++] = j;
        other[fill[j]++] = i;
    }
    RattlerAnalysis out;
    out.rattler.assign(N, false);
    // Every particle below dof + 1 contacts goes; each removal lowers its neighbours'
    // counts, which may push them below too.
    std::vector<std::uint32_t> queue;
    for (int i = 0; i < N; ++i)
        if (degree[i] < dof + 1) {
            out.rattler[i] = true;
            queue.push_back(static_cast<std::uint32_t>(i));
        }
    for (std::size_t q = 0; q < queue.size(); ++q) {
        const std::uint32_t i = queue[q];
        for (int e = start[i]; e < start[i + 1]; ++e) {
            const std::uint32_t j = other[e];
            if (out.rattler[j]) continue;  // removed already: its count no longer matters
            if (--degree[j] < dof + 1) {
                out.rattler[j] = true;
                queue.push_back(j);
            }
        }
    }
    long kept = 0;
    for (const auto& [i, j] : contacts) kept += (!out.rattler[i] && !out.rattler[j]) ? 1 : 0;
    out.contacts = kept;
    out.rattlers = static_cast<int>(queue.size());
    return out;
}

RattlerAnalysis remove_rattlers(const ContactReport& report, int dof) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    pairs.reserve(report.contacts.size());
    for (const ContactRecord& c : report.contacts) pairs.emplace_back(c.i, c.j);
    return remove_rattlers(static_cast<int>(report.forces.force.size()), pairs, dof);
}

}  // namespace staples
