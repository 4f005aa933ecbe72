#pragma once
/// \file forces.hpp
/// Elastic forces and torques on every staple from the harmonic rod contacts, and the
/// detailed contact pass that observables use (energy, stress, contact list).

#include "contact.hpp"
#include "neighbours.hpp"
#include "state.hpp"

#include <Eigen/Core>
#include <vector>

namespace staples {

/// One contact between rod a of staple i and rod b of an image of staple j (i < j).
struct ContactRecord {
    std::uint32_t i = 0, j = 0;   ///< staples
    std::uint8_t rod_i = 0, rod_j = 0;  ///< 0 spine, 1 left barb, 2 right barb
    Eigen::Vector2d p, q;         ///< closest points (q on j's image)
    Eigen::Vector2d point;        ///< contact point c_ab
    Eigen::Vector2d force;        ///< F_ab, on i
    Eigen::Vector2d separation;   ///< r_j' - r_i, with r_j' the image of j that touches
    Eigen::Vector2d arm_i;        ///< c_ab - r_i
    Eigen::Vector2d arm_j;        ///< c_ab - r_j'
    double energy = 0.0;
    double overlap = 0.0;
    bool crossing = false;
};

/// Force and torque on each staple.
struct Forces {
    std::vector<Eigen::Vector2d> force;
    std::vector<double> torque;
};

/// Everything the detailed pass finds.
struct ContactReport {
    std::vector<ContactRecord> contacts;  ///< in neighbour-list order
    Forces forces;
    double energy = 0.0;                  ///< total elastic energy
    Eigen::Matrix2d stress = Eigen::Matrix2d::Zero();  ///< P_ab (keeps the index order)
    double max_overlap = 0.0;
    long crossings = 0;
    std::vector<int> contact_number;      ///< z_i
    std::vector<double> staple_energy;    ///< half of each contact's energy to each staple
    /// p = Tr P / 2.
    double pressure() const { return 0.5 * stress.trace(); }
    /// <z> = 2 contacts / N.
    double mean_contact_number() const;
};

/// Computes contact forces for configurations of one staple shape, keeping a
/// neighbour list between calls.
class ForceField {
public:
    /// Shape of the staples and the neighbour list's skin.
    ForceField(const StapleShape& shape, double skin);

    /// Forces and torques at positions r (real, possibly unwrapped) and angles theta.
    void evaluate(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                  const Box& box, Forces& out);

    /// The detailed pass: every contact, the energy, the stress tensor, z_i.
    ContactReport report(const std::vector<Eigen::Vector2d>& position,
                         const std::vector<double>& theta, const Box& box);

    /// Forgets the neighbour list (after a jump in the configuration).
    void invalidate() { list_.invalidate(); }

    const StapleShape& shape() const { return shape_; }
    long evaluations() const { return evaluations_; }
    long reports() const { return reports_; }
    long rebuilds() const { return list_.rebuilds(); }
    const NeighbourList& neighbours() const { return list_; }

    /// The configuration the neighbour list was last built from (empty when it was not
    /// built): a checkpoint keeps it so that a resumed run rebuilds the identical list
    /// and so rebuilds again at the same steps as the run it continues.
    struct ListOrigin {
        bool built = false;
        std::vector<Eigen::Vector2d> position;
        std::vector<double> theta;
        Box box;
    };
    const ListOrigin& list_origin() const { return origin_; }
    /// Rebuilds the list from `origin` and sets the rebuild and evaluation counters.
    void restore_list(const ListOrigin& origin, long rebuilds, long evaluations);

private:
    void prepare(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                 const Box& box);
    /// What the pair loop needs of the box and the shape, computed once per pass.
    struct PairFrame {
        Box box;
        double inv_L, shift, D, cutoff, cutoff2;
        bool nearest_only;  ///< box wider than twice the cutoff: one image at most
        PairFrame(const Box& b, const StapleShape& shape);
    };
    template <class OnContact>
    void pair_contacts(std::size_t k, const PairFrame& frame, OnContact&& on_contact) const;

    StapleShape shape_;
    NeighbourList list_;
    RodFrame rods_;
    ListOrigin origin_;
    std::vector<Eigen::Vector4d> pair_sum_;  // per pair: F on i (x, y), torque on i, torque on j
    long evaluations_ = 0;
    long reports_ = 0;
};

}  // namespace staples
