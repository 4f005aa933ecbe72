#pragma once
/// \file pair_kernel.hpp
/// The force loop over listed rod pairs: contact force and the torques about both rods'
/// centres, for a range of pairs at a time. Two kernels compute the same bits: the
/// portable scalar one, one pair at a time, and the vector one, simd::width pairs at a
/// time (gathers from the rod arrays, the generic contact rule branch-free, and the rare
/// parallel, crossing or zero-length pair through the scalar rule in its lane).

#include "box.hpp"
#include "contact.hpp"
#include "neighbours.hpp"
#include "rods.hpp"
#include "staple.hpp"
#include "team.hpp"

#include <Eigen/Core>
#include <vector>

namespace staples {

/// Which pair loop runs.
enum class PairKernel {
    scalar,  ///< one pair at a time (any build)
    vector,  ///< simd::width pairs at a time (the default where the build has SIMD)
};

/// The kernel a build runs by default: vector where the build has a SIMD level.
PairKernel default_pair_kernel();
/// "scalar", or "vector (avx512bw, 8 doubles)" and the like.
std::string describe(PairKernel kernel);

/// What a pass over the pairs needs of the box and the shape, once per pass.
struct PairFrame {
    Box box;  ///< the box of the pass
    /// box side, its inverse, Lees-Edwards shift, rod diameter and its inverse
    double L = 0.0, inv_L = 0.0, shift = 0.0, D = 1.0, inv_D = 1.0;
    double cutoff = 0.0;        ///< centres of touching rods are closer than A + D (longest rod + largest D)
    bool nearest_only = false;  ///< L > 2 cutoff: only the nearest image of a rod can touch
    /// Shapes other than the staple's kind of rods (per-particle diameters, rods of
    /// several or zero length): every pair through the full contact rule, one at a time,
    /// with contact distance (D_i + D_j)/2.
    bool general = false;
    bool torque_free = false;  ///< disks: the torques are zero by symmetry, and set so
    /// The frame of box `b` for a pass over particles of `shape`.
    PairFrame(const Box& b, const StapleShape& shape);
};

/// Pair results, one record of four doubles per pair k of the list: the force on rod a
/// (F_ab; rod b feels -F_ab) and the torques about the reference points of a's staple and
/// of b's. Staple i sums the records of its entries (NeighbourList::entries()) in their
/// order. Pairs out of contact leave zeros.
struct PairForces {
    AlignedDoubles records;  ///< pair k's (fx, fy, torque on a, torque on b) at 4 (k - origin)
    std::size_t origin = 0;  ///< the pair whose record comes first
    /// Room for `pairs` pairs' records.
    void resize(std::size_t pairs);
    /// Pair k's four doubles.
    const double* record(std::size_t k) const { return records.data() + 4 * (k - origin); }
    double* record(std::size_t k) { return records.data() + 4 * (k - origin); }
};

/// Fills the records of pairs [range.begin, range.end) of `list`.
void pair_forces(PairKernel kernel, const RodArrays& rods, const NeighbourList& list, const PairFrame& frame,
                 IndexRange range, PairForces& out);

/// Rod pairs given by their rods (internal numbering): pair k from rod a[k] to rod b[k].
struct PairView {
    const std::int32_t* a = nullptr;  ///< each pair's rod a
    const std::int32_t* b = nullptr;  ///< each pair's rod b
};

/// The same for pairs [range.begin, range.end) of `pairs` (a list's pairs or a selection
/// of them): each record has the same bits as the list's own pass gives that pair.
void pair_forces(PairKernel kernel, const RodArrays& rods, const PairView& pairs, const PairFrame& frame,
                 IndexRange range, PairForces& out);

/// One contact of a listed pair through one image of rod b.
struct ImageContact {
    Eigen::Vector2d offset;  ///< image offset of b's staple
    RodContact contact;      ///< the contact through that image
};

/// Every contact of pair k (more than one only in a box a few staples wide), for the
/// detailed pass; returns how many were written to `out` (at most 9).
int pair_contacts(const RodArrays& rods, const NeighbourList& list, const PairFrame& frame, std::size_t k,
                  ImageContact* out);

}  // namespace staples
