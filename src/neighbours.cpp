#include "neighbours.hpp"

#include "contact.hpp"

#include <algorithm>
#include <cmath>

namespace staples {

bool NeighbourList::needs_rebuild(const StapleShape& shape,
                                  const std::vector<Eigen::Vector2d>& position,
                                  const std::vector<double>& theta, const Box& box) const {
    if (!built_ || position.size() != theta_at_build_.size()) return true;
    const int n = static_cast<int>(position.size());
    const double L = box.L;
    const double g = box.reduced_strain();
    const double dgamma = box.strain - strain_at_build_;
    double largest = 0.0;
#pragma omp parallel for reduction(max : largest) schedule(static) if (n >= parallel_min_staples)
    for (int i = 0; i < n; ++i) {
        // Displacement relative to the build position carried along by the affine shear,
        // in scaled coordinates, through the nearest Lees-Edwards image. The images move
        // with the affine flow, so a staple that crossed the edge needs no extra term.
        const Eigen::Vector2d& sb = scaled_at_build_[i];
        Eigen::Vector2d ds = position[i] / L - Eigen::Vector2d(sb.x() + dgamma * sb.y(), sb.y());
        const double ny = round_nearest(ds.y());
        ds.y() -= ny;
        ds.x() -= ny * g;
        ds.x() -= round_nearest(ds.x());
        // A rotation by dtheta moves a rod end by 2 |sin(dtheta/2)| reach <= |dtheta| reach
        // (the bound spares a sine per staple per evaluation; it is tight for the small
        // angles between rebuilds).
        const double moved = L * ds.norm() + std::abs(theta[i] - theta_at_build_[i]) * shape.reach;
        largest = std::max(largest, moved);
    }
    // A pair's distance changes by at most both ends' non-affine motion plus the affine
    // shear and the affine shrink or growth of the separation of two staples that can
    // touch (at most reach_pair apart).
    const double ratio = L / L_at_build_;
    const double reach_pair = (2.0 * shape.reach + shape.D + skin_) * std::max(1.0, 1.0 / ratio);
    const double affine_term = (std::abs(dgamma) + std::abs(1.0 - ratio)) * reach_pair;
    return 2.0 * largest + affine_term >= skin_;
}

void NeighbourList::add_if_close(std::uint32_t a, std::uint32_t b, const Box& box,
                                 double centre_cutoff, double list_cutoff) {
    // Wrapped centres and half axes, so that one image offset applies to the whole rod.
    const Eigen::Vector2d d = centre_[b] - centre_[a];
    bool close = false;
    box.for_each_image(d, centre_cutoff, [&](const Eigen::Vector2d& offset) {
        if (close || (d + offset).squaredNorm() >= centre_cutoff * centre_cutoff) return;
        const Eigen::Vector2d cb = centre_[b] + offset;
        if (segments_within(centre_[a] - half_[a], centre_[a] + half_[a], cb - half_[b], cb + half_[b], list_cutoff))
            close = true;
    });
    if (close) {
        rod_a_.push_back(a);
        rod_b_.push_back(b);
    }
}

void NeighbourList::build(const StapleShape& shape, const std::vector<Eigen::Vector2d>& position,
                          const std::vector<double>& theta, const RodFrame& rods, const Box& box) {
    const int n = static_cast<int>(position.size());
    const std::uint32_t nrods = static_cast<std::uint32_t>(3 * n);
    const double L = box.L;
    const double list_cutoff = shape.D + skin_;
    // Two rods within list_cutoff have centres closer than A + list_cutoff.
    const double centre_cutoff = shape.A + list_cutoff;
    rod_a_.clear();
    rod_b_.clear();
    centre_.resize(nrods);
    half_.resize(nrods);
    for (std::uint32_t r = 0; r < nrods; ++r) {
        centre_[r] = box.wrap(0.5 * (rods.from[r] + rods.to[r]));
        half_[r] = 0.5 * (rods.to[r] - rods.from[r]);
    }

    const int nc = static_cast<int>(std::floor(L / centre_cutoff));
    if (nc < 4) {
        // A box only a few staples wide: every pair, every image.
        for (std::uint32_t a = 0; a < nrods; ++a)
            for (std::uint32_t b = a + 1; b < nrods; ++b)
                if (a / 3 != b / 3) add_if_close(a, b, box, centre_cutoff, list_cutoff);
    } else {
        const double w = L / nc;
        auto cell_of = [&](double x) { return std::clamp(static_cast<int>(std::floor((x + 0.5 * L) / w)), 0, nc - 1); };
        cell_start_.assign(nc * nc + 1, 0);
        cell_rods_.resize(nrods);
        std::vector<std::uint32_t> cell(nrods);
        for (std::uint32_t r = 0; r < nrods; ++r) {
            cell[r] = cell_of(centre_[r].y()) * nc + cell_of(centre_[r].x());
            ++cell_start_[cell[r] + 1];
        }
        for (int c = 0; c < nc * nc; ++c) cell_start_[c + 1] += cell_start_[c];
        std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
        for (std::uint32_t r = 0; r < nrods; ++r) cell_rods_[fill[cell[r]]++] = r;

        const double shift = box.shift();
        const std::vector<Eigen::Vector2d>& half = half_;
        const double cutoff2 = centre_cutoff * centre_cutoff;
        for (std::uint32_t a = 0; a < nrods; ++a) {
            const int cy = static_cast<int>(cell[a]) / nc;
            const Eigen::Vector2d ca = centre_[a];
            const Eigen::Vector2d ea = half[a].cwiseAbs();
            const Eigen::Vector2d a0 = ca - half[a], a1 = ca + half[a];
            for (int dy = -1; dy <= 1; ++dy) {
                int row = cy + dy;
                // The image offset of the neighbours in this row: across the top edge they
                // are images one box up, shifted by +shift along x; across the bottom, down.
                Eigen::Vector2d offset(0.0, 0.0);
                if (row >= nc) { row -= nc; offset = Eigen::Vector2d(shift, L); }
                if (row < 0) { row += nc; offset = Eigen::Vector2d(-shift, -L); }
                const double x = ca.x() - offset.x();
                const int lo = static_cast<int>(std::floor((x - centre_cutoff + 0.5 * L) / w));
                const int hi = static_cast<int>(std::floor((x + centre_cutoff + 0.5 * L) / w));
                for (int cx = lo; cx <= hi; ++cx) {
                    const int wrapped = ((cx % nc) + nc) % nc;
                    // Cells walked past the left or right edge hold images one box over.
                    const Eigen::Vector2d off(offset.x() + (cx - wrapped) / nc * L, offset.y());
                    const int c = row * nc + wrapped;
                    for (std::uint32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e) {
                        const std::uint32_t b = cell_rods_[e];
                        if (b <= a || a / 3 == b / 3) continue;
                        const Eigen::Vector2d cb = centre_[b] + off;
                        const Eigen::Vector2d d = cb - ca;
                        if (d.squaredNorm() >= cutoff2) continue;
                        // Bounding boxes further apart than the list cutoff: not neighbours.
                        const Eigen::Vector2d eb = half[b].cwiseAbs();
                        if (std::abs(d.x()) >= ea.x() + eb.x() + list_cutoff ||
                            std::abs(d.y()) >= ea.y() + eb.y() + list_cutoff)
                            continue;
                        if (segments_within(a0, a1, cb - half[b], cb + half[b], list_cutoff)) {
                            rod_a_.push_back(a);
                            rod_b_.push_back(b);
                        }
                    }
                }
            }
        }
        // The cell walk visits pairs in cell order; sort so the list does not depend on it.
        std::vector<std::uint64_t> keys(rod_a_.size());
        for (std::size_t k = 0; k < keys.size(); ++k) keys[k] = (std::uint64_t(rod_a_[k]) << 32) | rod_b_[k];
        std::sort(keys.begin(), keys.end());
        for (std::size_t k = 0; k < keys.size(); ++k) {
            rod_a_[k] = static_cast<std::uint32_t>(keys[k] >> 32);
            rod_b_[k] = static_cast<std::uint32_t>(keys[k] & 0xffffffffu);
        }
    }

    // Per-staple index of pairs, ascending, for a gather whose order is fixed.
    entry_start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < rod_a_.size(); ++k) {
        ++entry_start_[rod_a_[k] / 3 + 1];
        ++entry_start_[rod_b_[k] / 3 + 1];
    }
    for (int i = 0; i < n; ++i) entry_start_[i + 1] += entry_start_[i];
    pair_index_.resize(entry_start_[n]);
    std::vector<std::uint32_t> fill(entry_start_.begin(), entry_start_.end() - 1);
    for (std::size_t k = 0; k < rod_a_.size(); ++k) {
        pair_index_[fill[rod_a_[k] / 3]++] = static_cast<std::uint32_t>(k);
        pair_index_[fill[rod_b_[k] / 3]++] = static_cast<std::uint32_t>(k);
    }

    scaled_at_build_.resize(n);
    for (int i = 0; i < n; ++i) scaled_at_build_[i] = position[i] / L;
    theta_at_build_ = theta;
    L_at_build_ = L;
    strain_at_build_ = box.strain;
    built_ = true;
    ++rebuilds_;
}

}  // namespace staples
