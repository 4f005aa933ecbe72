#pragma once
/// \file neighbours.hpp
/// Verlet list of rod pairs (of different staples) within D + skin of each other through
/// some periodic image, built with cells over rod centres in O(N), and rebuilt only when
/// the motion since the last build could have brought an unlisted pair into contact.

#include "box.hpp"
#include "state.hpp"

#include <cstdint>
#include <vector>

namespace staples {

/// Rod-pair list with a per-staple index of the pairs each staple takes part in.
class NeighbourList {
public:
    /// Skin: extra distance beyond contact (D) kept in the list.
    explicit NeighbourList(double skin = 0.5) : skin_(skin) {}

    /// True when the motion since the last build (rod ends' non-affine displacement,
    /// rotation, strain change, box shrink) may exceed the skin.
    bool needs_rebuild(const StapleShape& shape, const std::vector<Eigen::Vector2d>& position,
                       const std::vector<double>& theta, const Box& box) const;

    /// Builds the list for the rods placed in `rods`.
    void build(const StapleShape& shape, const std::vector<Eigen::Vector2d>& position,
               const std::vector<double>& theta, const RodFrame& rods, const Box& box);

    /// Drops the list so that the next use rebuilds it.
    void invalidate() { built_ = false; }

    double skin() const { return skin_; }
    long rebuilds() const { return rebuilds_; }
    /// Sets the rebuild counter (a resumed run continues its count).
    void set_rebuilds(long count) { rebuilds_ = count; }
    std::size_t size() const { return rod_a_.size(); }

    /// Pair k: rod a (lower staple index), rod b.
    const std::vector<std::uint32_t>& rod_a() const { return rod_a_; }
    const std::vector<std::uint32_t>& rod_b() const { return rod_b_; }
    /// Pairs of staple i: pair_index()[entry_start()[i] .. entry_start()[i+1]), ascending.
    const std::vector<std::uint32_t>& entry_start() const { return entry_start_; }
    const std::vector<std::uint32_t>& pair_index() const { return pair_index_; }

private:
    void add_if_close(std::uint32_t a, std::uint32_t b, const Box& box, double centre_cutoff,
                      double list_cutoff);

    double skin_;
    bool built_ = false;
    long rebuilds_ = 0;
    std::vector<std::uint32_t> rod_a_, rod_b_;
    std::vector<std::uint32_t> entry_start_, pair_index_;
    // Configuration at the last build.
    std::vector<Eigen::Vector2d> scaled_at_build_;
    std::vector<double> theta_at_build_;
    double L_at_build_ = 0.0;
    double strain_at_build_ = 0.0;
    // Scratch for the cell sort.
    std::vector<Eigen::Vector2d> centre_, half_;  // wrapped rod centres, half axes
    std::vector<std::uint32_t> cell_start_, cell_rods_;
};

}  // namespace staples
