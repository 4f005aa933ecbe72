#include "neighbours.hpp"

#include "contact_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace staples {

void NeighbourList::Candidates::clear() {
    for (auto* v : {&a, &b, &pair_a, &pair_b}) v->clear();
    ox.clear();
    oy.clear();
}

namespace {

// Grows v to at least n elements without shrinking (the buffers keep their capacity).
template <class T>
void ensure(std::vector<T>& v, std::size_t n) {
    if (v.size() < n) v.resize(std::max(n, 2 * v.size()));
}

}  // namespace

// Cells (row, col) of rows [row_begin, row_end): every rod against the later rods of its
// own cell, the cell to its right and the cells of the row above that its centre
// cutoff reaches (across the top edge: the image one box up, shifted by the strain).
// Pairs towards the left and below are met from the other rod.
void NeighbourList::search_rows(int row_begin, int row_end, Candidates& out) const {
    const int nc = nc_;
    const double L = box_.L, half = 0.5 * L, shift = box_.shift();
    const double cc2 = centre_cutoff_ * centre_cutoff_, lc = list_cutoff_;
    const double inv_w = 1.0 / cell_width_;
    std::size_t n = 0;
    for (int row = row_begin; row < row_end; ++row) {
        for (int col = 0; col < nc; ++col) {
            const std::uint32_t cell = static_cast<std::uint32_t>(row * nc + col);
            for (std::uint32_t ia = cell_start_[cell]; ia < cell_start_[cell + 1]; ++ia) {
                const double xa = sx_[ia], ya = sy_[ia];
                const double ex = std::abs(shx_[ia]) + lc, ey = std::abs(shy_[ia]) + lc;
                const std::int64_t owner = sowner_[ia];
                auto scan = [&](std::uint32_t begin, std::uint32_t end, double offx, double offy) {
                    ensure(out.a, n + (end - begin));
                    ensure(out.b, n + (end - begin));
                    ensure(out.ox, n + (end - begin));
                    ensure(out.oy, n + (end - begin));
                    for (std::uint32_t ib = begin; ib < end; ++ib) {
                        const double dx = sx_[ib] + offx - xa, dy = sy_[ib] + offy - ya;
                        const bool keep = sowner_[ib] != owner &&
                                          dx * dx + dy * dy < cc2 && std::abs(dx) < ex + std::abs(shx_[ib]) &&
                                          std::abs(dy) < ey + std::abs(shy_[ib]);
                        // Written always, kept only when it passed: no branch to mispredict.
                        out.a[n] = ia;
                        out.b[n] = ib;
                        out.ox[n] = offx;
                        out.oy[n] = offy;
                        n += keep ? 1 : 0;
                    }
                };
                scan(ia + 1, cell_start_[cell + 1], 0.0, 0.0);
                const int right = col + 1 == nc ? 0 : col + 1;
                const std::uint32_t rc = static_cast<std::uint32_t>(row * nc + right);
                scan(cell_start_[rc], cell_start_[rc + 1], col + 1 == nc ? L : 0.0, 0.0);
                int up = row + 1;
                double ux = 0.0, uy = 0.0;
                if (up == nc) {
                    up = 0;
                    ux = shift;
                    uy = L;
                }
                const double x = xa - ux;
                const int lo = static_cast<int>(std::floor((x - centre_cutoff_ + half) * inv_w));
                const int hi = static_cast<int>(std::floor((x + centre_cutoff_ + half) * inv_w));
                for (int cx = lo; cx <= hi; ++cx) {
                    const int wrapped = ((cx % nc) + nc) % nc;
                    const std::uint32_t uc = static_cast<std::uint32_t>(up * nc + wrapped);
                    scan(cell_start_[uc], cell_start_[uc + 1], ux + ((cx - wrapped) / nc) * L, uy);
                }
            }
        }
    }
    out.a.resize(n);
    out.b.resize(n);
    out.ox.resize(n);
    out.oy.resize(n);
}

namespace {

// The exact test of candidates [k, k + width) (V a vector) or of one (V = double): do
// the axes come within the list cutoff? In 2D the distance of two segments that do not
// cross is attained at an endpoint, so the kernel's endpoint distance is exact for
// parallel and zero-length axes too; crossing axes are within any cutoff.
template <class V>
auto within_cutoff(const V& ax, const V& ay, const V& hax, const V& hay, const V& bx, const V& by, const V& hbx,
                   const V& hby, double cutoff, double inv_len2) {
    const V two(2.0), inv(inv_len2);
    const kernel::Closest<V> c = kernel::closest(two * hax, two * hay, two * hbx, two * hby, (bx - hbx) - (ax - hax),
                                                 (by - hby) - (ay - hay), inv, inv);
    return c.crossing | (c.d2 < V(cutoff * cutoff));
}

}  // namespace

void NeighbourList::exact_test(Candidates& c) const {
    const std::size_t n = c.a.size();
    c.pair_a.resize(n);
    c.pair_b.resize(n);
    std::size_t kept = 0;
    std::size_t k = 0;
#if STAPLES_HAVE_XSIMD
    using simd::vdouble;
    constexpr std::size_t w = simd::width;
    for (; k + w <= n; k += w) {
        const std::int64_t* ia = c.a.data() + k;
        const std::int64_t* ib = c.b.data() + k;
        const auto in = within_cutoff(simd::gather(sx_.data(), ia), simd::gather(sy_.data(), ia),
                                      simd::gather(shx_.data(), ia), simd::gather(shy_.data(), ia),
                                      simd::gather(sx_.data(), ib) + vdouble::load_unaligned(c.ox.data() + k),
                                      simd::gather(sy_.data(), ib) + vdouble::load_unaligned(c.oy.data() + k),
                                      simd::gather(shx_.data(), ib), simd::gather(shy_.data(), ib), list_cutoff_, inv_len2_);
        if (!simd::any(in)) continue;
        bool lane[w];
        simd::store_mask(in, lane);
        for (std::size_t j = 0; j < w; ++j) {
            c.pair_a[kept] = sid_[c.a[k + j]];
            c.pair_b[kept] = sid_[c.b[k + j]];
            kept += lane[j] ? 1 : 0;
        }
    }
#endif
    for (; k < n; ++k) {
        const std::int64_t ia = c.a[k], ib = c.b[k];
        const bool in = within_cutoff(sx_[ia], sy_[ia], shx_[ia], shy_[ia], sx_[ib] + c.ox[k], sy_[ib] + c.oy[k], shx_[ib],
                                      shy_[ib], list_cutoff_, inv_len2_);
        c.pair_a[kept] = sid_[ia];
        c.pair_b[kept] = sid_[ib];
        kept += in ? 1 : 0;
    }
    c.pair_a.resize(kept);
    c.pair_b.resize(kept);
}

// A box only a few cells wide: every pair of rods of different staples, every image.
void NeighbourList::all_pairs(const RodArrays& rods, const Box& box) {
    const std::size_t nr = wx_.size();
    const double cc = centre_cutoff_;
    for (std::size_t a = 0; a < nr; ++a) {
        if (!rods.is_rod(a)) continue;
        for (std::size_t b = a + 1; b < nr; ++b) {
            if (!rods.is_rod(b) || rods.staple_of(a) == rods.staple_of(b)) continue;
            const Eigen::Vector2d d(wx_[b] - wx_[a], wy_[b] - wy_[a]);
            bool close = false;
            box.for_each_image(d, cc, [&](const Eigen::Vector2d& offset) {
                if (close || (d + offset).squaredNorm() >= cc * cc) return;
                close = within_cutoff(wx_[a], wy_[a], hx_[a], hy_[a], wx_[b] + offset.x(), wy_[b] + offset.y(), hx_[b],
                                      hy_[b], list_cutoff_, inv_len2_);
            });
            if (close) {
                rod_a_.push_back(static_cast<std::int64_t>(a));
                rod_b_.push_back(static_cast<std::int64_t>(b));
            }
        }
    }
}

void NeighbourList::build(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod,
                          const Box& box, double list_cutoff, double centre_cutoff) {
    const std::size_t nr = rods.size();
    const double L = box.L;
    if (team.leader()) {
        list_cutoff_ = list_cutoff;
        centre_cutoff_ = centre_cutoff;
        box_ = box;
        nc_ = static_cast<int>(std::floor(L / centre_cutoff));
        cell_width_ = L / std::max(nc_, 1);
        rod_a_.clear();
        rod_b_.clear();
        for (auto* v : {&wx_, &wy_, &hx_, &hy_, &sx_, &sy_, &shx_, &shy_}) v->resize(nr);
        sid_.resize(nr);
        sowner_.resize(nr);
        inv_len2_ = rods.inv_len2;
        cell_of_.resize(nr);
        per_thread_.resize(static_cast<std::size_t>(team.size()));
        thread_offset_.resize(static_cast<std::size_t>(team.size()) + 1);
    }
    team.barrier();

    // Wrapped rod centres and their cells; one image offset then serves a whole rod.
    const int nc = nc_;
    const bool cells = nc >= 3;
    {
        const IndexRange share = team.share(nr);
        const double inv_L = 1.0 / L, half = 0.5 * L, shift = box.shift(), inv_w = 1.0 / cell_width_;
        for (std::size_t r = share.begin; r < share.end; ++r) {
            hx_[r] = 0.5 * rods.ux(r);
            hy_[r] = 0.5 * rods.uy(r);
            double x = rods.x0(r) + hx_[r], y = rods.y0(r) + hy_[r];
            const double ny = std::floor((y + half) * inv_L);
            y -= ny * L;
            x -= ny * shift;
            x -= std::floor((x + half) * inv_L) * L;
            wx_[r] = x;
            wy_[r] = y;
            if (cells) {
                const int col = std::clamp(static_cast<int>(std::floor((x + half) * inv_w)), 0, nc - 1);
                const int row = std::clamp(static_cast<int>(std::floor((y + half) * inv_w)), 0, nc - 1);
                // Padding slots go to a bucket after the last cell, which no search reads.
                cell_of_[r] = rods.is_rod(r) ? static_cast<std::uint32_t>(row * nc + col)
                                             : static_cast<std::uint32_t>(nc * nc);
            }
        }
    }
    team.barrier();

    if (!cells) {
        if (team.leader()) all_pairs(rods, box);
    } else {
        if (team.leader()) {
            // Counting sort of the rods by cell (ascending internal index within a cell).
            const std::size_t ncells = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nc);
            cell_start_.assign(ncells + 2, 0);
            for (std::size_t r = 0; r < nr; ++r) ++cell_start_[cell_of_[r] + 1];
            for (std::size_t c = 0; c <= ncells; ++c) cell_start_[c + 1] += cell_start_[c];
            fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
            for (std::size_t r = 0; r < nr; ++r) {
                const std::uint32_t at = fill_[cell_of_[r]]++;
                sx_[at] = wx_[r];
                sy_[at] = wy_[r];
                shx_[at] = hx_[r];
                shy_[at] = hy_[r];
                sid_[at] = static_cast<std::int64_t>(r);
                sowner_[at] = static_cast<std::int64_t>(rods.staple_of(r));
            }
        }
        team.barrier();
        // Rows in equal blocks per thread; the blocks concatenated in order give the same
        // list for any number of threads.
        const IndexRange rows = team.share(static_cast<std::size_t>(nc));
        Candidates& mine = per_thread_[static_cast<std::size_t>(team.rank())];
        mine.clear();
        search_rows(static_cast<int>(rows.begin), static_cast<int>(rows.end), mine);
        exact_test(mine);
        team.barrier();
        if (team.leader()) {
            std::size_t total = 0;
            for (std::size_t t = 0; t < per_thread_.size(); ++t) {
                thread_offset_[t] = total;
                total += per_thread_[t].pair_a.size();
            }
            rod_a_.resize(total);
            rod_b_.resize(total);
        }
        team.barrier();
        const std::size_t at = thread_offset_[static_cast<std::size_t>(team.rank())];
        std::copy(mine.pair_a.begin(), mine.pair_a.end(), rod_a_.begin() + static_cast<std::ptrdiff_t>(at));
        std::copy(mine.pair_b.begin(), mine.pair_b.end(), rod_b_.begin() + static_cast<std::ptrdiff_t>(at));
    }
    team.barrier();
    index_entries(team, rods, user_rod);
}

void NeighbourList::index_entries(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod) {
    const std::size_t np = rod_a_.size();
    const std::size_t ns = rods.staples;
    if (team.leader()) {
        // Grouped by the lower staple in internal order (a stable counting sort), so that
        // the member that owns a staple computes most of its pairs.
        first_pair_.assign(ns + 1, 0);
        auto group = [&](std::int64_t a, std::int64_t b) {
            return std::min(rods.staple_of(static_cast<std::size_t>(a)), rods.staple_of(static_cast<std::size_t>(b)));
        };
        for (std::size_t k = 0; k < np; ++k) ++first_pair_[group(rod_a_[k], rod_b_[k]) + 1];
        for (std::size_t i = 0; i < ns; ++i) first_pair_[i + 1] += first_pair_[i];
        unsorted_a_.swap(rod_a_);
        unsorted_b_.swap(rod_b_);
        rod_a_.resize(np);
        rod_b_.resize(np);
        fill_.assign(first_pair_.begin(), first_pair_.end() - 1);
        for (std::size_t k = 0; k < np; ++k) {
            const std::uint32_t at = fill_[group(unsorted_a_[k], unsorted_b_[k])]++;
            rod_a_[at] = unsorted_a_[k];
            rod_b_[at] = unsorted_b_[k];
        }
        // MODEL.md's orientation: a on the staple with the lower user index.
        for (auto* v : {&alpha_a_, &beta_a_, &alpha_b_, &beta_b_}) v->resize(np);
        for (std::size_t k = 0; k < np; ++k) {
            if (user_rod[static_cast<std::size_t>(rod_a_[k])] > user_rod[static_cast<std::size_t>(rod_b_[k])])
                std::swap(rod_a_[k], rod_b_[k]);
            const std::size_t ma = rods.body_rod_of(static_cast<std::size_t>(rod_a_[k]));
            const std::size_t mb = rods.body_rod_of(static_cast<std::size_t>(rod_b_[k]));
            alpha_a_[k] = rods.alpha[ma];
            beta_a_[k] = rods.beta[ma];
            alpha_b_[k] = rods.alpha[mb];
            beta_b_[k] = rods.beta[mb];
        }
        entry_start_.assign(ns + 1, 0);
        for (std::size_t k = 0; k < np; ++k) {
            ++entry_start_[rods.staple_of(static_cast<std::size_t>(rod_a_[k])) + 1];
            ++entry_start_[rods.staple_of(static_cast<std::size_t>(rod_b_[k])) + 1];
        }
        for (std::size_t i = 0; i < ns; ++i) entry_start_[i + 1] += entry_start_[i];
        entries_.resize(2 * np);
        sort_key_.resize(2 * np);
        fill_.assign(entry_start_.begin(), entry_start_.end() - 1);
        // Entry: pair << 1 | side (1: the staple holds rod b); key: the other rod's user
        // number, then the staple's own rod (unique within a staple).
        auto add = [&](std::size_t own, std::size_t other, std::size_t pair, std::uint32_t side) {
            const std::uint32_t e = fill_[rods.staple_of(own)]++;
            entries_[e] = static_cast<std::uint32_t>(pair << 1) | side;
            sort_key_[e] = (static_cast<std::uint64_t>(user_rod[other]) << 2) | rods.body_rod_of(own);
        };
        for (std::size_t k = 0; k < np; ++k) {
            const std::size_t a = static_cast<std::size_t>(rod_a_[k]), b = static_cast<std::size_t>(rod_b_[k]);
            add(a, b, k, 0);
            add(b, a, k, 1);
        }
    }
    team.barrier();
    // Each staple's few entries by key (insertion sort).
    const IndexRange share = team.share(ns);
    for (std::size_t i = share.begin; i < share.end; ++i) {
        for (std::uint32_t e = entry_start_[i] + 1; e < entry_start_[i + 1]; ++e) {
            const std::uint64_t key = sort_key_[e];
            const std::uint32_t entry = entries_[e];
            std::uint32_t j = e;
            while (j > entry_start_[i] && sort_key_[j - 1] > key) {
                sort_key_[j] = sort_key_[j - 1];
                entries_[j] = entries_[j - 1];
                --j;
            }
            sort_key_[j] = key;
            entries_[j] = entry;
        }
    }
    team.barrier();
}

}  // namespace staples
