#include "neighbours.hpp"

#include "contact_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace staples {
namespace {

// Grows v to at least n elements without shrinking (the buffers keep their capacity).
template <class T>
void ensure(std::vector<T>& v, std::size_t n) {
    if (v.size() < n) v.resize(std::max(n, 2 * v.size()));
}

// The exact test (V a vector, or one pair as double): do the axes of rods centred at a
// and b with half axes ha, hb come within the cutoff? In 2D the distance of two segments
// that do not cross is attained at an endpoint, so the kernel's endpoint distance is
// exact for parallel and zero-length axes too; crossing axes are within any cutoff.
template <class V>
auto within_cutoff(const V& ax, const V& ay, const V& hax, const V& hay, const V& bx, const V& by, const V& hbx,
                   const V& hby, double cutoff, double inv_len2) {
    const V two(2.0), inv(inv_len2);
    const kernel::Closest<V> c = kernel::closest(two * hax, two * hay, two * hbx, two * hby, (bx - hbx) - (ax - hax),
                                                 (by - hby) - (ay - hay), inv, inv);
    return c.crossing | (c.d2 < V(cutoff * cutoff));
}

}  // namespace

// Wrapped rod centres and their cells (one image offset then serves a whole rod), then
// the rods in cell order.
void NeighbourList::bin(const Team& team, const RodArrays& rods, const Box& box) {
    const std::size_t nr = rods.size();
    const double L = box.L, inv_L = 1.0 / L, half = 0.5 * L, shift = box.shift();
    const int nc = nc_;
    const bool cells = nc >= 3;
    const double inv_w = 1.0 / cell_width_;
    const IndexRange share = team.share(nr);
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
            cell_of_[r] = rods.is_rod(r) ? static_cast<std::uint32_t>(row * nc + col) : static_cast<std::uint32_t>(nc * nc);
        }
    }
    team.barrier();
    if (!cells || !team.leader()) return;
    // Counting sort by cell, ascending internal index within a cell.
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
        sowner_[at] = static_cast<double>(rods.staple_of(r));
    }
}

// Each rod of the cells of rows [rows) against the later rods of its cell, the rods of
// the next cell to the right and those of the cells of the row above that it can reach
// (across an edge: the image one box over, shifted by the strain across the top): each
// pair of rods in neighbouring cells once, the other half from the other rod.
void NeighbourList::search(IndexRange rows, Part& part) const {
    const int nc = nc_;
    const double L = box_.L, shift = box_.shift();
    const double cc2 = centre_cutoff_ * centre_cutoff_, lc = list_cutoff_;
    std::size_t n = 0;
    // Candidates go through raw pointers into buffers grown once per cell to what the
    // cell can produce at most, so that no store can be taken for one into the vectors.
    std::int64_t *out_a = nullptr, *out_b = nullptr;
    double *out_ox = nullptr, *out_oy = nullptr;
    auto reserve = [&](std::size_t more) {
        if (part.a.size() < n + more + 8) {
            for (auto* v : {&part.a, &part.b}) v->resize(std::max(n + more + 8, 2 * v->size()));
            for (auto* v : {&part.ox, &part.oy}) v->resize(part.a.size());
        }
        out_a = part.a.data();
        out_b = part.b.data();
        out_ox = part.ox.data();
        out_oy = part.oy.data();
    };
    // Rod a (cell position) against cell positions [begin, end), images offset by (ox, oy).
    auto scan = [&](std::uint32_t a, std::uint32_t begin, std::uint32_t end, double ox, double oy) {
        const double xa = sx_[a] - ox, ya = sy_[a] - oy, owner = sowner_[a];
        const double ex = std::abs(shx_[a]) + lc, ey = std::abs(shy_[a]) + lc;
        std::uint32_t j = begin;
#if STAPLES_HAVE_XSIMD
        using simd::vdouble;
        constexpr std::uint32_t w = simd::width;
        alignas(64) double lane_index[w];
        for (std::uint32_t q = 0; q < w; ++q) lane_index[q] = q;
        const vdouble lanes = vdouble::load_aligned(lane_index);
        const vdouble vxa(xa), vya(ya), vex(ex), vey(ey), vown(owner), vcc2(cc2);
        for (; j < end; j += w) {
            // The arrays are padded by a vector, so the lanes past `end` read harmlessly.
            const vdouble dx = vdouble::load_unaligned(&sx_[j]) - vxa, dy = vdouble::load_unaligned(&sy_[j]) - vya;
            const auto keep = (lanes < vdouble(static_cast<double>(end - j))) & (vown != vdouble::load_unaligned(&sowner_[j])) &
                              (simd::fma(dx, dx, dy * dy) < vcc2) &
                              (simd::abs(dx) < vex + simd::abs(vdouble::load_unaligned(&shx_[j]))) &
                              (simd::abs(dy) < vey + simd::abs(vdouble::load_unaligned(&shy_[j])));
#if defined(__AVX512F__)
            // Compress the kept positions; the rest of each record is the same for all.
            const __mmask8 m = keep;
            _mm512_mask_compressstoreu_epi64(out_b + n, m, _mm512_add_epi64(_mm512_set1_epi64(j), _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0)));
            _mm512_storeu_si512(out_a + n, _mm512_set1_epi64(a));
            _mm512_storeu_pd(out_ox + n, _mm512_set1_pd(ox));
            _mm512_storeu_pd(out_oy + n, _mm512_set1_pd(oy));
            n += static_cast<std::size_t>(__builtin_popcount(m));
#else
            if (!simd::any(keep)) continue;
            bool kept[w];
            simd::store_mask(keep, kept);
            for (std::uint32_t q = 0; q < w; ++q) {
                out_a[n] = a;
                out_b[n] = j + q;
                out_ox[n] = ox;
                out_oy[n] = oy;
                n += kept[q] ? 1 : 0;
            }
#endif
        }
#else
        for (; j < end; ++j) {
            const double dx = sx_[j] - xa, dy = sy_[j] - ya;
            const bool keep = owner != sowner_[j] && dx * dx + dy * dy < cc2 && std::abs(dx) < ex + std::abs(shx_[j]) &&
                              std::abs(dy) < ey + std::abs(shy_[j]);
            out_a[n] = a;
            out_b[n] = j;
            out_ox[n] = ox;
            out_oy[n] = oy;
            n += keep ? 1 : 0;
        }
#endif
    };
    struct Range {
        std::uint32_t begin, end;
        double ox, oy;
    };
    // Cells of row rw (an in-range row) from column cx, run more to its right, one range
    // unless they wrap; a column past an edge holds images one box over.
    auto columns = [&](int rw, int lo, int hi, double ox, double oy, Range* out, int& count, std::size_t& reach) {
        int cx = lo;
        while (cx <= hi) {
            int over = 0;  // cx is within two boxes of the row: a loop beats a division
            while (cx - over * nc < 0) --over;
            while (cx - over * nc >= nc) ++over;
            const int wrapped = cx - over * nc;
            const int run = std::min(hi - cx, nc - 1 - wrapped);
            const std::uint32_t first = static_cast<std::uint32_t>(rw * nc + wrapped);
            out[count] = {cell_start_[first], cell_start_[first + static_cast<std::uint32_t>(run) + 1], ox + over * L, oy};
            reach += out[count].end - out[count].begin;
            ++count;
            cx += run + 1;
        }
    };
    for (std::size_t row = rows.begin; row < rows.end; ++row) {
        // The row above: across the top edge, the image one box up, shifted by +shift.
        const int above = static_cast<int>(row) + 1 == nc ? 0 : static_cast<int>(row) + 1;
        const double ux = above == 0 ? shift : 0.0, uy = above == 0 ? L : 0.0;
        // Its columns that the rods of a cell [x0, x1) can reach: those meeting
        // [x0 - w, x1 + w) shifted by the image offset.
        const double shifted = ux / cell_width_;
        for (int col = 0; col < nc; ++col) {
            const std::uint32_t cell = static_cast<std::uint32_t>(static_cast<int>(row) * nc + col);
            const std::uint32_t a0 = cell_start_[cell], a1 = cell_start_[cell + 1];
            if (a0 == a1) continue;
            Range ranges[6];
            int count = 0;
            std::size_t reach = 0;
            columns(static_cast<int>(row), col + 1, col + 1, 0.0, 0.0, ranges, count, reach);
            columns(above, static_cast<int>(std::floor(col - 1 - shifted)), static_cast<int>(std::floor(col + 2 - shifted - 1e-12)),
                    ux, uy, ranges, count, reach);
            reserve((a1 - a0) * (reach + a1 - a0 + 8 * static_cast<std::size_t>(count + 1)));
            for (std::uint32_t a = a0; a < a1; ++a) {
                scan(a, a + 1, a1, 0.0, 0.0);
                for (int q = 0; q < count; ++q) scan(a, ranges[q].begin, ranges[q].end, ranges[q].ox, ranges[q].oy);
            }
        }
    }
    part.a.resize(n);
    part.b.resize(n);
    part.ox.resize(n);
    part.oy.resize(n);
}

void NeighbourList::exact_test(Part& part) const {
    const std::size_t n = part.a.size();
    part.pair_a.resize(n);
    part.pair_b.resize(n);
    std::size_t kept = 0;
    // The rod of the lower staple first (the pair's group).
    auto keep = [&](std::size_t c, bool in) {
        const std::size_t a = static_cast<std::size_t>(part.a[c]), b = static_cast<std::size_t>(part.b[c]);
        const bool lower = sowner_[a] < sowner_[b];
        part.pair_a[kept] = sid_[lower ? a : b];
        part.pair_b[kept] = sid_[lower ? b : a];
        kept += in ? 1 : 0;
    };
    std::size_t c = 0;
#if STAPLES_HAVE_XSIMD
    using simd::vdouble;
    constexpr std::size_t w = simd::width;
    for (; c + w <= n; c += w) {
        const std::int64_t* ia = part.a.data() + c;
        const std::int64_t* ib = part.b.data() + c;
        const auto in = within_cutoff(simd::gather(sx_.data(), ia), simd::gather(sy_.data(), ia), simd::gather(shx_.data(), ia),
                                      simd::gather(shy_.data(), ia),
                                      simd::gather(sx_.data(), ib) + vdouble::load_unaligned(part.ox.data() + c),
                                      simd::gather(sy_.data(), ib) + vdouble::load_unaligned(part.oy.data() + c),
                                      simd::gather(shx_.data(), ib), simd::gather(shy_.data(), ib), list_cutoff_, inv_len2_);
        bool lane[w];
        simd::store_mask(in, lane);
        for (std::size_t q = 0; q < w; ++q) keep(c + q, lane[q]);
    }
#endif
    for (; c < n; ++c) {
        const std::size_t a = static_cast<std::size_t>(part.a[c]), b = static_cast<std::size_t>(part.b[c]);
        keep(c, within_cutoff(sx_[a], sy_[a], shx_[a], shy_[a], sx_[b] + part.ox[c], sy_[b] + part.oy[c], shx_[b], shy_[b],
                              list_cutoff_, inv_len2_));
    }
    part.pair_a.resize(kept);
    part.pair_b.resize(kept);
}

// A box only a few cells wide: every pair of rods of different staples, every image, in
// the order of the lower staple.
void NeighbourList::all_pairs(const RodArrays& rods, const Box& box) {
    const std::size_t n = rods.staples;
    const double cc = centre_cutoff_;
    first_pair_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t mi = 0; mi < rods_per_staple; ++mi) {
            const std::size_t a = rods.index(i, mi);
            for (std::size_t j = i + 1; j < n; ++j)
                for (std::size_t mj = 0; mj < rods_per_staple; ++mj) {
                    const std::size_t b = rods.index(j, mj);
                    const Eigen::Vector2d d(wx_[b] - wx_[a], wy_[b] - wy_[a]);
                    bool close = false;
                    box.for_each_image(d, cc, [&](const Eigen::Vector2d& offset) {
                        if (close || (d + offset).squaredNorm() >= cc * cc) return;
                        close = within_cutoff(wx_[a], wy_[a], hx_[a], hy_[a], wx_[b] + offset.x(), wy_[b] + offset.y(),
                                              hx_[b], hy_[b], list_cutoff_, inv_len2_);
                    });
                    if (close) {
                        rod_a_.push_back(static_cast<std::int64_t>(a));
                        rod_b_.push_back(static_cast<std::int64_t>(b));
                    }
                }
        }
        first_pair_[i + 1] = static_cast<std::uint32_t>(rod_a_.size());
    }
}

void NeighbourList::build(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod,
                          const Box& box, double list_cutoff, double centre_cutoff) {
    const std::size_t nr = rods.size(), n = rods.staples;
    if (team.leader()) {
        list_cutoff_ = list_cutoff;
        centre_cutoff_ = centre_cutoff;
        inv_len2_ = rods.inv_len2;
        box_ = box;
        nc_ = static_cast<int>(std::floor(box.L / centre_cutoff));
        cell_width_ = box.L / std::max(nc_, 1);
        rod_a_.clear();
        rod_b_.clear();
        for (auto* v : {&wx_, &wy_, &hx_, &hy_}) v->resize(nr);
        // The cell-order arrays one vector longer than needed: vector loads past a range.
        for (auto* v : {&sx_, &sy_, &shx_, &shy_, &sowner_}) {
            v->resize(nr + 8);
            std::fill(v->begin() + static_cast<std::ptrdiff_t>(nr), v->end(), 0.0);
        }
        sid_.resize(nr);
        cell_of_.resize(nr);
        parts_.resize(static_cast<std::size_t>(team.size()));
    }
    team.barrier();
    bin(team, rods, box);
    team.barrier();
    if (nc_ < 3) {
        if (team.leader()) all_pairs(rods, box);
    } else {
        // Each member searches an equal share of the cell rows.
        Part& part = parts_[static_cast<std::size_t>(team.rank())];
        search(team.share(static_cast<std::size_t>(nc_)), part);
        exact_test(part);
        team.barrier();
        if (team.leader()) {
            // Grouped by the lower staple (a stable counting sort over all the parts).
            first_pair_.assign(n + 1, 0);
            std::size_t total = 0;
            for (const Part& p : parts_) {
                total += p.pair_a.size();
                for (std::int64_t a : p.pair_a) ++first_pair_[rods.staple_of(static_cast<std::size_t>(a)) + 1];
            }
            for (std::size_t k = 0; k < n; ++k) first_pair_[k + 1] += first_pair_[k];
            rod_a_.resize(total);
            rod_b_.resize(total);
            fill_.assign(first_pair_.begin(), first_pair_.end() - 1);
            for (const Part& p : parts_)
                for (std::size_t q = 0; q < p.pair_a.size(); ++q) {
                    const std::uint32_t at = fill_[rods.staple_of(static_cast<std::size_t>(p.pair_a[q]))]++;
                    rod_a_[at] = p.pair_a[q];
                    rod_b_[at] = p.pair_b[q];
                }
        }
    }
    team.barrier();
    orient(team, rods, user_rod);
    index_entries(team, rods, user_rod);
}

// MODEL.md's orientation (a on the staple with the lower user index) and the rods' arm
// coefficients.
void NeighbourList::orient(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod) {
    const std::size_t np = rod_a_.size();
    if (team.leader())
        for (auto* v : {&alpha_a_, &beta_a_, &alpha_b_, &beta_b_}) v->resize(np);
    team.barrier();
    const IndexRange share = team.share(np);
    for (std::size_t k = share.begin; k < share.end; ++k) {
        if (user_rod[static_cast<std::size_t>(rod_a_[k])] > user_rod[static_cast<std::size_t>(rod_b_[k])])
            std::swap(rod_a_[k], rod_b_[k]);
        const std::size_t ma = rods.body_rod_of(static_cast<std::size_t>(rod_a_[k]));
        const std::size_t mb = rods.body_rod_of(static_cast<std::size_t>(rod_b_[k]));
        alpha_a_[k] = rods.alpha[ma];
        beta_a_[k] = rods.beta[ma];
        alpha_b_[k] = rods.alpha[mb];
        beta_b_[k] = rods.beta[mb];
    }
    team.barrier();
}

void NeighbourList::index_entries(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod) {
    const std::size_t np = rod_a_.size();
    const std::size_t ns = rods.staples;
    if (team.leader()) {
        entry_start_.assign(ns + 1, 0);
        for (std::size_t k = 0; k < np; ++k) {
            ++entry_start_[rods.staple_of(static_cast<std::size_t>(rod_a_[k])) + 1];
            ++entry_start_[rods.staple_of(static_cast<std::size_t>(rod_b_[k])) + 1];
        }
        for (std::size_t i = 0; i < ns; ++i) entry_start_[i + 1] += entry_start_[i];
        sort_key_.resize(2 * np);
        fill_.assign(entry_start_.begin(), entry_start_.end() - 1);
        // Each entry with its key in one word: the key (the other rod's user number, then
        // the staple's own rod: unique within a staple) above, the entry (pair << 1 |
        // side, 1 where the staple holds rod b) below.
        auto add = [&](std::size_t own, std::size_t other, std::size_t pair, std::uint64_t side) {
            const std::uint64_t key = static_cast<std::uint64_t>(user_rod[other]) * rods_per_staple + rods.body_rod_of(own);
            sort_key_[fill_[rods.staple_of(own)]++] = (key << 32) | (static_cast<std::uint64_t>(pair) << 1) | side;
        };
        for (std::size_t k = 0; k < np; ++k) {
            const std::size_t a = static_cast<std::size_t>(rod_a_[k]), b = static_cast<std::size_t>(rod_b_[k]);
            add(a, b, k, 0);
            add(b, a, k, 1);
        }
        slot_a_.resize(np);
        slot_b_.resize(np);
    }
    team.barrier();
    // Each staple's few entries by key: an entry's place is the number of smaller keys
    // among them (keys are unique), counted without a branch; the place becomes the
    // pair's slot for this side.
    const IndexRange share = team.share(ns);
    const std::uint64_t* words = sort_key_.data();
    for (std::size_t i = share.begin; i < share.end; ++i) {
        const std::uint32_t begin = entry_start_[i], end = entry_start_[i + 1];
        for (std::uint32_t e = begin; e < end; ++e) {
            const std::uint64_t word = words[e];
            std::uint32_t rank = 0;
            for (std::uint32_t f = begin; f < end; ++f) rank += words[f] < word ? 1u : 0u;
            const std::uint32_t entry = static_cast<std::uint32_t>(word);
            (entry & 1u ? slot_b_ : slot_a_)[entry >> 1] = begin + rank;
        }
    }
    team.barrier();
}

}  // namespace staples
