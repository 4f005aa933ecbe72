#pragma once
/// \file neighbours.hpp
/// Verlet list of rod pairs of different staples whose axes come within D + skin of each
/// other through some periodic image, built in O(N) with cells over wrapped rod centres,
/// and the per-staple index that gathers the pair forces in a fixed order. ForceField
/// decides when to rebuild it.

#include "box.hpp"
#include "rods.hpp"
#include "team.hpp"

#include <cstdint>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace staples {

/// Rod pairs, in the internal order of the rods that found them, and each staple's
/// entries into them.
class NeighbourList {
public:
    /// Lists the pairs of `rods` (internal order) closer than `list_cutoff` through some
    /// image in `box`; `centre_cutoff` bounds the centre distance of such rods (longest
    /// axis + list_cutoff). Pair k runs from rod a to rod b with a of the staple lower in
    /// `user_rod` (the user's rod numbering): docs/physics.md's i < j. Pairs come in the internal
    /// order of the rod that found them (staples, then body rods), which follows space.
    /// Each staple's entries are sorted by the user number of the other rod, so that the gathered sums do not depend on
    /// the internal order, on the traversal or on extra pairs out of contact. The whole team calls it; the list is the
    /// same for any team size.
    void build(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod, const Box& box,
               double list_cutoff, double centre_cutoff);

    /// Number of pairs P.
    std::size_t size() const { return rod_a_.size(); }
    /// Pair k: rods a and b (internal numbering; 32-bit, as the vector gathers read them).
    const std::vector<std::int32_t>& rod_a() const { return rod_a_; }
    /// Pair k's rod b.
    const std::vector<std::int32_t>& rod_b() const { return rod_b_; }
    /// Staple i's entries: [entry_start()[i], entry_start()[i+1]), one per pair it takes
    /// part in, sorted by the user number of the other rod (then the staple's own rod).
    const std::vector<std::uint32_t>& entry_start() const { return entry_start_; }
    /// Entry e's pair and side, pair << 1 | side (side 1 where the staple holds the pair's rod b).
    const std::vector<std::uint32_t>& entries() const { return entries_; }
    /// Staple i's lowest and highest pair, [2 i] and [2 i + 1] (no entries: ~0 and 0), so
    /// that a pass can sum a staple as soon as the records of its pairs are written.
    const std::vector<std::uint32_t>& pair_span() const { return pair_span_; }
    /// Member t's pairs when the team has as many members as built the list: the pairs
    /// found from its staples (most of them touch its own rods), whole vectors but the
    /// last; otherwise an equal share.
    IndexRange pair_share(const Team& team, std::size_t grain) const {
        const std::size_t t = static_cast<std::size_t>(team.rank());
        if (part_first_.size() != static_cast<std::size_t>(team.size()) + 1) return team.share(size(), grain);
        auto cut = [&](std::size_t k) {
            return k == 0 || k == part_first_.size() - 1 ? part_first_[k] : part_first_[k] - part_first_[k] % grain;
        };
        return {cut(t), cut(t + 1)};
    }

private:
    /// An allocator whose resize leaves new elements uninitialised: build scratch that is
    /// written before it is read needs no fill at each rebuild.
    template <class T>
    struct Uninitialised : std::allocator<T> {
        /// The same allocator for another element type.
        template <class U>
        struct rebind {
            using other = Uninitialised<U>;  ///< the rebound allocator
        };
        Uninitialised() = default;  ///< stateless
        /// From another element type's (stateless).
        template <class U>
        Uninitialised(const Uninitialised<U>&) {}
        /// Default-initialises: leaves a trivial element's bytes as they were.
        template <class U>
        void construct(U* p) {
            ::new (static_cast<void*>(p)) U;
        }
        /// Constructs from the arguments.
        template <class U, class... Args>
        void construct(U* p, Args&&... args) {
            ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
        }
    };
    /// A vector of build scratch whose growth does not fill.
    template <class T>
    using Scratch = std::vector<T, Uninitialised<T>>;
    /// One member's part of a build: the pairs its rods found (internal rods).
    struct Part {
        Scratch<std::int64_t> pair_a, pair_b;  ///< the pairs found (internal rods)
        std::size_t first = 0;                 ///< the place of its first pair in the list
    };
    /// Wrapped rod centres and their cells, then the rods in cell order (a counting sort).
    void bin(const Team& team, const RodArrays& rods, const Box& box);
    /// The pairs of these staples' rods with the rods of their own and the neighbouring
    /// cells whose axes come within list_cutoff_.
    void search(const RodArrays& rods, IndexRange staples, Part& part) const;
    /// A box only a few cells wide: every pair of rods of different staples, every image.
    void all_pairs(const RodArrays& rods, const Box& box, Part& part) const;
    /// The members' parts into the list, oriented (a on the lower staple).
    void concatenate(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod, Part& part);
    /// Each staple's entries, sorted by the user number of the other rod.
    void index_entries(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod,
                       const Part& part);

    std::vector<std::int32_t> rod_a_, rod_b_;           ///< rod_a(), rod_b()
    std::vector<std::uint32_t> entry_start_, entries_;  ///< entry_start(), entries()
    std::vector<std::uint32_t> pair_span_;              ///< pair_span()
    std::vector<std::size_t> part_first_;               ///< each member's first pair, then the size

    // Build scratch, kept so that rebuilds do not allocate.
    double list_cutoff_ = 0.0, centre_cutoff_ = 0.0, inv_len2_ = 0.0;  ///< the build's cutoffs; 1/|u|^2
    bool exact_ = true;        ///< the exact segment test applies (rods of one length)
    Box box_;                  ///< the box of the build
    int nc_ = 0;               ///< cells per side
    double cell_width_ = 0.0;  ///< side of a cell
    /// Each rod's cell, each cell's first cell-order position, each rod's cell-order position.
    std::vector<std::uint32_t> cell_of_, cell_start_, pos_of_;
    std::vector<std::uint32_t> hist_cell_, hist_entry_;  ///< per-member counts, then offsets
    std::vector<double> wx_, wy_, hx_, hy_;              ///< wrapped centres, half axes: internal order
    std::vector<double> sx_, sy_, shx_, shy_;            ///< the same in cell order (padded by a vector)
    std::vector<double> sowner_;                         ///< staple of each, cell order (exact as double)
    std::vector<std::int64_t> sid_;                      ///< internal rod of each cell-order position
    std::vector<Part> parts_;                            ///< one per member
    Scratch<std::int32_t> sort_key_;                     ///< the entry sort: each entry's key (padded by a vector)
    Scratch<std::uint32_t> sort_entry_;                  ///< and the entry, pair << 1 | side
};

}  // namespace staples
