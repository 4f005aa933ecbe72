#pragma once
/// \file neighbours.hpp
/// Verlet list of rod pairs of different staples whose axes come within D + skin of each
/// other through some periodic image, built in O(N) with cells over wrapped rod centres
/// (a half stencil, so each pair is met once), and the per-rod index that gathers the
/// pair forces in a fixed order. ForceField decides when to rebuild it.

#include "box.hpp"
#include "rods.hpp"
#include "team.hpp"

#include <cstdint>
#include <vector>

namespace staples {

/// Rod pairs and, for each staple, the slots of its pairs in the pair kernel's output.
class NeighbourList {
public:
    /// Lists the pairs of `rods` (internal order) closer than `list_cutoff` through some
    /// image in `box`; `centre_cutoff` bounds the centre distance of such rods (longest
    /// axis + list_cutoff). Pair k runs from rod a to rod b with a of the staple lower in
    /// `user_rod` (the user's rod numbering): MODEL.md's i < j. Each staple's entries are
    /// sorted by the user number of the other rod (then its own rod), so that the
    /// gathered sums do not depend on the internal order, on the traversal or on extra
    /// pairs out of contact.
    /// The whole team calls it; the list is the same for any team size.
    void build(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod, const Box& box,
               double list_cutoff, double centre_cutoff);

    /// Pairs are grouped by their first staple in internal order (the lower of the two):
    /// staple k's group is [first_pair()[k], first_pair()[k+1]).
    const std::vector<std::uint32_t>& first_pair() const { return first_pair_; }
    /// Per pair, the arm coefficients (RodArrays::alpha, beta) of rods a and b.
    const std::vector<double>& arm_alpha_a() const { return alpha_a_; }
    const std::vector<double>& arm_beta_a() const { return beta_a_; }
    const std::vector<double>& arm_alpha_b() const { return alpha_b_; }
    const std::vector<double>& arm_beta_b() const { return beta_b_; }
    /// Number of pairs P.
    std::size_t size() const { return rod_a_.size(); }
    /// Pair k: rods a and b (internal numbering; 64-bit for vector gathers).
    const std::vector<std::int64_t>& rod_a() const { return rod_a_; }
    const std::vector<std::int64_t>& rod_b() const { return rod_b_; }
    /// Staple i's entries: entries()[entry_start()[i] .. entry_start()[i+1]), each
    /// k << 1 | s for pair k, with s = 1 where the staple holds the pair's rod b, sorted
    /// by the user number of the other rod (then the staple's own rod).
    const std::vector<std::uint32_t>& entry_start() const { return entry_start_; }
    const std::vector<std::uint32_t>& entries() const { return entries_; }

private:
    // Candidates that passed the centre and bounding-box tests, before the exact one.
    struct Candidates {
        std::vector<std::int64_t> a, b;  // positions in cell order
        std::vector<double> ox, oy;      // image offset of b
        std::vector<std::int64_t> pair_a, pair_b;  // pairs that passed, internal rods
        void clear();
    };
    void search_rows(int row_begin, int row_end, Candidates& out) const;
    void exact_test(Candidates& c) const;
    void all_pairs(const RodArrays& rods, const Box& box);
    void index_entries(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod);

    std::vector<std::int64_t> rod_a_, rod_b_;
    std::vector<std::uint32_t> entry_start_, entries_, first_pair_;
    std::vector<std::int64_t> unsorted_a_, unsorted_b_;
    std::vector<double> alpha_a_, beta_a_, alpha_b_, beta_b_;

    // Build scratch, kept so that rebuilds do not allocate.
    double list_cutoff_ = 0.0, centre_cutoff_ = 0.0;
    Box box_;
    int nc_ = 0;
    double cell_width_ = 0.0;
    std::vector<std::uint32_t> cell_of_, cell_start_, fill_;
    std::vector<double> wx_, wy_, hx_, hy_;    // wrapped centres, half axes: internal order
    std::vector<double> sx_, sy_, shx_, shy_;  // wrapped centres and half axes, cell order
    std::vector<std::int64_t> sid_, sowner_;   // internal rod and its staple, cell order
    double inv_len2_ = 0.0;
    std::vector<Candidates> per_thread_;
    std::vector<std::size_t> thread_offset_;
    std::vector<std::uint64_t> sort_key_;      // scratch for the entry sort
};

}  // namespace staples
