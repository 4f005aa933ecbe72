#pragma once
/// \file forces.hpp
/// Elastic forces and torques on every staple from the harmonic rod contacts, and the
/// detailed contact pass that observables use (energy, stress, contact list).

#include "contact.hpp"
#include "neighbours.hpp"
#include "pair_kernel.hpp"
#include "spatial_order.hpp"
#include "state.hpp"
#include "team.hpp"

#include <Eigen/Core>
#include <vector>

namespace staples {

/// One contact between rod a of staple i and rod b of an image of staple j (i < j).
struct ContactRecord {
    std::uint32_t i = 0, j = 0;         ///< staples
    std::uint8_t rod_i = 0, rod_j = 0;  ///< 0 spine, 1 left barb, 2 right barb
    Eigen::Vector2d p, q;               ///< closest points (q on j's image)
    Eigen::Vector2d point;              ///< contact point c_ab
    Eigen::Vector2d force;              ///< F_ab, on i
    Eigen::Vector2d separation;         ///< r_j' - r_i, with r_j' the image of j that touches
    Eigen::Vector2d arm_i;              ///< c_ab - r_i
    Eigen::Vector2d arm_j;              ///< c_ab - r_j'
    double energy = 0.0;                ///< the contact's elastic energy
    double overlap = 0.0;               ///< D - d, the overlap of the two rods
    bool crossing = false;              ///< the axes cross (ClosestKind::crossing)
};

/// Force and torque on each staple.
struct Forces {
    std::vector<Eigen::Vector2d> force;  ///< F_i
    std::vector<double> torque;          ///< tau_i about r_i
};

/// Everything the detailed pass finds.
struct ContactReport {
    std::vector<ContactRecord> contacts;               ///< ascending (rod a, rod b) in the user numbering
    Forces forces;                                     ///< F_i and tau_i
    double energy = 0.0;                               ///< total elastic energy
    Eigen::Matrix2d stress = Eigen::Matrix2d::Zero();  ///< P_ab (keeps the index order)
    double max_overlap = 0.0;                          ///< largest overlap of any contact
    long crossings = 0;                                ///< contacts whose axes cross
    std::vector<int> contact_number;                   ///< z_i
    std::vector<double> staple_energy;                 ///< half of each contact's energy to each staple
    /// p = Tr P / 2.
    double pressure() const { return 0.5 * stress.trace(); }
    /// <z> = 2 contacts / N.
    double mean_contact_number() const;
};

/// Per-staple forces and torques in the force field's internal order.
struct InternalForces {
    std::vector<double> fx, fy, torque;  ///< F_i's components and tau_i
};

/// Computes contact forces for configurations of one staple shape, keeping a
/// neighbour list between calls.
///
/// Inside, staples are kept in an internal order through the cells of the box, row by
/// row (spatial_order.hpp), renewed when the list is rebuilt from a configuration in the
/// user's order (update(), evaluate(), report()), so that the rods a pair reads, and the
/// staples a thread owns, lie near each other in space and in memory (HOOMD's SFC sorter
/// sorts by a curve through space for the same reason). The integrator works in that order too (evaluate_internal()),
/// so that each thread keeps to its own staples. The results do not depend on the order, on the list's contents beyond
/// the pairs in contact, on the pair kernel or on the number of threads: each staple's sum runs over its contacts in
/// the order of the other rods' user numbers.
class ForceField {
public:
    /// Shape of the staples and the neighbour list's skin.
    ForceField(const StapleShape& shape, double skin);

    /// Forces and torques at positions r (real, possibly unwrapped) and angles theta,
    /// on team_size(N) threads.
    void evaluate(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta, const Box& box,
                  Forces& out);
    /// The same as one member of a team: every member calls it with the same arguments
    /// (out is complete for all of them on return).
    void evaluate(const Team& team, const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                  const Box& box, Forces& out);

    /// The detailed pass: every contact, the energy, the stress tensor, z_i. Contacts
    /// come in the user's order of (rod a, rod b).
    ContactReport report(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                         const Box& box);

    /// Rebuilds the list, and renews the internal order, when the motion since the last
    /// build may exceed the skin (always the first time and after invalidate()); true
    /// when it did. Every team member calls it; an integrator does at the start of each
    /// step. The configuration is in x_, y_, theta_ afterwards.
    bool update(const Team& team, const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                const Box& box);
    /// Internal staple k is the user's staple order()[k], and user staple u is internal
    /// staple rank()[u] (valid after update()).
    const std::vector<std::uint32_t>& order() const { return order_; }
    /// User staple u's internal index.
    const std::vector<std::uint32_t>& rank() const { return rank_; }
    /// Counts the renewals of the order: values kept in internal order are stale once it
    /// has changed.
    long order_version() const { return order_version_; }
    /// This member's share of the internal staples: the staples whose rods it places and
    /// whose forces it gathers, and the range an integrator should give it too.
    IndexRange share(const Team& team) const;
    /// Forces and torques, in internal order, at the configuration (x, y, theta) given in
    /// internal order (after update(); a rebuild it needs keeps the order). Every team
    /// member calls it; each may read `out` for its share() on return (the others' shares
    /// only after a barrier). `checked`: the configuration is the one update() has just
    /// checked against the skin (up to rounding), so the check is not repeated.
    void evaluate_internal(const Team& team, const double* x, const double* y, const double* theta, const Box& box,
                           InternalForces& out, bool checked = false);
    /// The configuration the last update() gathered from the user's order (internal
    /// order; each member's share is complete for it on return from update()).
    const double* gathered_x() const { return x_.data(); }
    /// Its y.
    const double* gathered_y() const { return y_.data(); }
    /// Its theta.
    const double* gathered_theta() const { return theta_.data(); }
    /// cos theta and sin theta of the configuration last evaluated, internal order.
    const std::vector<double>& cosines() const { return cos_; }
    /// sin theta of the same.
    const std::vector<double>& sines() const { return sin_; }

    /// Forgets the neighbour list (after a jump in the configuration).
    void invalidate() { built_ = false; }
    /// Rebuilds the list (and the internal order) for this configuration now.
    void rebuild_list(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta, const Box& box);

    /// The pair loop (default: the vector one where the build has SIMD).
    void set_pair_kernel(PairKernel kernel) { kernel_ = kernel; }
    /// Lists of more than `pairs` pairs keep each member's last `ring` records (a power of
    /// two, whole blocks of the pair pass) rather than every record: the same bits either
    /// way. Defaults: 32,768 pairs (1 MB of records) and 8,192 (256 KB). Takes effect at
    /// the next build.
    void set_record_ring(std::size_t pairs, std::size_t ring = 4 * pass_block);
    /// The pair loop in use.
    PairKernel pair_kernel() const { return kernel_; }
    /// Whether rebuilds renew the internal spatial order (on by default; off keeps the
    /// user's order, for benchmarks of its effect).
    void set_spatial_order(bool on) {
        spatial_order_ = on;
        built_ = false;
    }

    /// The staples' shape.
    const StapleShape& shape() const { return shape_; }
    /// Force evaluations so far.
    long evaluations() const { return evaluations_; }
    /// Detailed passes (report()) so far.
    long reports() const { return reports_; }
    /// Neighbour-list builds so far.
    long rebuilds() const { return rebuilds_; }
    /// The neighbour list's skin.
    double skin() const { return skin_; }
    /// The neighbour list.
    const NeighbourList& neighbours() const { return list_; }

    /// The configuration the neighbour list was last built from (empty when it was not
    /// built): a checkpoint keeps it so that a resumed run rebuilds the identical list
    /// and so rebuilds again at the same steps as the run it continues.
    struct ListOrigin {
        bool built = false;                     ///< the list was built
        std::vector<Eigen::Vector2d> position;  ///< r_i then, user order
        std::vector<double> theta;              ///< theta_i then
        Box box;                                ///< the box then
    };
    /// Where the list was last built from.
    const ListOrigin& list_origin() const { return origin_; }
    /// Rebuilds the list from `origin` and sets the rebuild and evaluation counters.
    void restore_list(const ListOrigin& origin, long rebuilds, long evaluations);

private:
    /// The configuration in the user's order into x_, y_, theta_ (this member's share).
    void gather(const Team& team, const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta);
    /// Whether the largest rod-end move of (x, y, theta) since the build, with the affine
    /// terms, may exceed the skin (the same answer on every member).
    bool beyond_skin(const Team& team, const double* x, const double* y, const double* theta, const Box& box);
    /// A new internal order from the user's configuration, then build().
    void resort(const Team& team, const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                const Box& box);
    /// The list at (x, y, theta), internal order, which stays; places the rods.
    void build(const Team& team, const double* x, const double* y, const double* theta, const Box& box);
    /// Places this member's staples' rods at (x, y, theta), internal order.
    void place(const Team& team, const double* x, const double* y, const double* theta);
    /// Cuts the staples into the members' shares at even shares of the pairs.
    void balance(const Team& team);
    /// The pair loop over this member's pairs, then its staples' sums.
    void pair_pass(const Team& team, const Box& box, InternalForces& out);
    /// Brings the list and the rods to a configuration in the user's order.
    void prepare(const Team& team, const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                 const Box& box);

    StapleShape shape_;          ///< the staples' shape
    double skin_;                ///< the list's skin
    PairKernel kernel_;          ///< the pair loop
    bool spatial_order_ = true;  ///< rebuilds renew the internal order
    bool built_ = false;         ///< the list is valid
    /// evaluations(), reports(), rebuilds(), order_version().
    long evaluations_ = 0, reports_ = 0, rebuilds_ = 0, order_version_ = 0;

    /// Internal order: staple k is the user's order_[k]; rod r the user's rod user_rod_[r].
    std::vector<std::uint32_t> order_, rank_, user_rod_;
    std::vector<std::size_t> bounds_;    ///< the members' shares of the staples (balance())
    std::vector<double> x_, y_, theta_;  ///< a configuration gathered from the user's order
    std::vector<double> cos_, sin_;      ///< of the configuration last placed
    RodArrays rods_;                     ///< the rods, internal order
    NeighbourList list_;                 ///< the pairs
    PairForces pair_forces_;             ///< the pair loop's results (a small list)
    /// A member's records for a large list: the last ring_pairs_ of its pairs, and the
    /// pairs of its staples that wait, computed again.
    struct Ring {
        /// The member's pair k at (k - its first pair) mod ring_pairs_, then the pairs
        /// computed again.
        PairForces records;
        std::vector<std::uint32_t> entries;        ///< its staples' entries into `records`
        std::vector<std::uint32_t> waiting;        ///< the staples that wait, in order
        std::vector<std::int32_t> redo_a, redo_b;  ///< their entries' pairs, in order
        long generation = -1;                      ///< the list it was planned for
        int team_size = 0;                         ///< and the team
    };
    /// The pair pass's blocks of pairs: 64 KB of records.
    static constexpr std::size_t pass_block = 2048;
    /// Plans a member's ring for the list and the team: its waiting staples' pairs.
    void ring_plan(const Team& team, Ring& ring);
    PerThread<Ring> rings_;                    ///< each member's ring
    std::size_t ring_from_ = 16 * pass_block;  ///< lists of more pairs use rings
    std::size_t ring_asked_ = 4 * pass_block;  ///< set_record_ring()'s ring
    bool ring_mode_ = false;                   ///< the list (at its build) uses rings
    std::size_t ring_pairs_ = 4 * pass_block;  ///< of ring_asked_ at the build
    long list_generation_ = 0;                 ///< counts the builds (the rings' plans)
    std::vector<std::uint32_t> waiting_;  ///< pair_pass: staples summed after the barrier (each member in its share)
    InternalForces internal_;             ///< evaluate()'s forces before the scatter
    PerThread<double> drift_;             ///< each member's largest move since the build
    /// At the last build: scaled positions and angles (internal order), box.
    std::vector<double> sx_build_, sy_build_, theta_build_;
    Box box_build_;        ///< the box at the last build
    ListOrigin origin_;    ///< list_origin()
    SpatialOrder sorter_;  ///< makes the internal order
};

}  // namespace staples
