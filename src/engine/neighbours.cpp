#include "neighbours.hpp"

#include "contact_kernel.hpp"
#include "error.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

namespace staples {
namespace {

// Sets v's size to n, growing its capacity geometrically, so that a list that grows by
// a few pairs now and then does not allocate at every rebuild.
template <class Vec>
void set_size(Vec& v, std::size_t n) {
    if (v.capacity() < n) v.reserve(std::max(n, 2 * v.capacity()));
    v.resize(n);
}

// GCC 12 reports the _mm512_undefined_pd inside xsimd's inlined AVX-512 min and max as
// used uninitialised (GCC bug 105593), here where the exact test is inlined into the scan.
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

// The exact test (V a vector, or one pair as double): do the axes of rods centred at a
// and b with half axes ha, hb come within the cutoff? In 2D the distance of two segments
// that do not cross is attained at an endpoint, so the kernel's endpoint distance is
// exact for parallel and zero-length axes too; crossing axes are within any cutoff.
template <class V>
[[gnu::always_inline]] inline auto within_cutoff(const V& ax, const V& ay, const V& hax, const V& hay, const V& bx,
                                                 const V& by, const V& hbx, const V& hby, double cutoff,
                                                 double inv_len2) {
    const V two(2.0), inv(inv_len2);
    const kernel::Closest<V> c = kernel::closest(two * hax, two * hay, two * hbx, two * hby, (bx - hbx) - (ax - hax),
                                                 (by - hby) - (ay - hay), inv, inv);
    return c.crossing | (c.d2 < V(cutoff * cutoff));
}

// Member `rank`'s counts, row `rank` of `hist` (`buckets` wide), become its first slot in
// each bucket: buckets in order, and within a bucket the members in rank order, so that a
// counting sort filled by shares comes out as the serial one would. `start` gets each
// bucket's first slot and, last, the total.
void member_offsets(std::vector<std::uint32_t>& hist, std::size_t members, std::size_t buckets,
                    std::vector<std::uint32_t>& start) {
    start.resize(buckets + 1);
    std::uint32_t run = 0;
    for (std::size_t k = 0; k < buckets; ++k) {
        start[k] = run;
        for (std::size_t t = 0; t < members; ++t) {
            const std::uint32_t c = hist[t * buckets + k];
            hist[t * buckets + k] = run;
            run += c;
        }
    }
    start[buckets] = run;
}

// The cell-order arrays a search reads, and its cutoffs.
struct CellRods {
    const double *x, *y, *hx, *hy, *owner;
    const std::int64_t* id;  // internal rod of each cell-order position
    double cc2, lc;          // centre cutoff squared, list cutoff
    double inv_len2;         // 1/|u|^2 of the rods (one length), for the exact test
    bool exact;              // the exact test applies (rods of one length; with several,
                             // one inv_len2 does not fit, and pairs out of contact give zeros)
};

// Where the pairs go (room made beforehand: internal rods a and b), and how many there are.
struct Found {
    std::int64_t *a = nullptr, *b = nullptr;
    std::size_t n = 0;
};

// Cell positions [begin, end), their images offset by (ox, oy).
struct CellRange {
    std::uint32_t begin, end;
    double ox, oy;
};

// Rod a (cell position) against cell positions [begin, end), images offset by (ox, oy):
// the rods of another staple whose centres are within the centre cutoff, whose bounding
// boxes, grown by the list cutoff, meet, and (c.exact) whose axes come within the list
// cutoff. The cell-order arrays are read in order, so the exact test needs no gathers
// (on AMD Zen 5 they cost more than testing every lane).
[[gnu::always_inline]] inline void scan(const CellRods& c, std::uint32_t a, std::uint32_t begin, std::uint32_t end,
                                        double ox, double oy, Found& out) {
    const double xa = c.x[a] - ox, ya = c.y[a] - oy, owner = c.owner[a];
    const double ex = std::abs(c.hx[a]) + c.lc, ey = std::abs(c.hy[a]) + c.lc;
    const std::int64_t ida = c.id[a];
    std::size_t n = out.n;
    std::int64_t *const out_a = out.a, *const out_b = out.b;
    std::uint32_t j = begin;
#if STAPLES_HAVE_XSIMD
    using simd::vdouble;
    constexpr std::uint32_t w = simd::width;
    alignas(64) double lane_index[w];
    for (std::uint32_t q = 0; q < w; ++q) lane_index[q] = q;
    const vdouble lanes = vdouble::load_aligned(lane_index);
    const vdouble vxa(xa), vya(ya), vex(ex), vey(ey), vown(owner), vcc2(c.cc2);
    const vdouble ax(c.x[a]), ay(c.y[a]), hax(c.hx[a]), hay(c.hy[a]), vox(ox), voy(oy);
    for (; j < end; j += w) {
        // The arrays are padded by a vector, so the lanes past `end` read harmlessly.
        const vdouble bx = vdouble::load_unaligned(c.x + j), by = vdouble::load_unaligned(c.y + j);
        const vdouble hbx = vdouble::load_unaligned(c.hx + j), hby = vdouble::load_unaligned(c.hy + j);
        const vdouble dx = bx - vxa, dy = by - vya;
        auto keep = (lanes < vdouble(static_cast<double>(end - j))) & (vown != vdouble::load_unaligned(c.owner + j)) &
                    (simd::fma(dx, dx, dy * dy) < vcc2) & (simd::abs(dx) < vex + simd::abs(hbx)) &
                    (simd::abs(dy) < vey + simd::abs(hby));
        if (!simd::any(keep)) continue;
        if (c.exact) keep = keep & within_cutoff(ax, ay, hax, hay, bx + vox, by + voy, hbx, hby, c.lc, c.inv_len2);
#if defined(__AVX512F__)
        // Compressed in a register and stored whole (the buffers have a vector of room; a
        // compressing store to memory is microcoded on AMD Zen 4 and 5); rod a is the same for all.
        const __mmask8 m = keep;
        _mm512_storeu_si512(out_b + n, _mm512_maskz_compress_epi64(m, _mm512_loadu_si512(c.id + j)));
        _mm512_storeu_si512(out_a + n, _mm512_set1_epi64(ida));
        n += static_cast<std::size_t>(__builtin_popcount(m));
#else
        bool kept[w];
        simd::store_mask(keep, kept);
        for (std::uint32_t q = 0; q < w; ++q) {
            out_a[n] = ida;
            out_b[n] = c.id[j + q];
            n += kept[q] ? 1 : 0;
        }
#endif
    }
#else
    for (; j < end; ++j) {
        const double dx = c.x[j] - xa, dy = c.y[j] - ya;
        const bool near = owner != c.owner[j] && dx * dx + dy * dy < c.cc2 && std::abs(dx) < ex + std::abs(c.hx[j]) &&
                          std::abs(dy) < ey + std::abs(c.hy[j]);
        const bool keep = near && (!c.exact || within_cutoff(c.x[a], c.y[a], c.hx[a], c.hy[a], c.x[j] + ox, c.y[j] + oy,
                                                             c.hx[j], c.hy[j], c.lc, c.inv_len2));
        out_a[n] = ida;
        out_b[n] = c.id[j];
        n += keep ? 1 : 0;
    }
#endif
    out.n = n;
}

#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ < 13
#pragma GCC diagnostic pop
#endif

// The number of keys[begin, end) below `key`, counted without a branch, a vector of
// 32-bit keys at a time (lanes past `end` masked; the keys are padded by a vector).
[[gnu::always_inline]] inline std::uint32_t rank_among(const std::int32_t* keys, std::uint32_t begin, std::uint32_t end,
                                                       std::int32_t key) {
#if STAPLES_HAVE_XSIMD
    using vint = xsimd::batch<std::int32_t>;
    constexpr std::uint32_t w = static_cast<std::uint32_t>(vint::size);
    alignas(64) std::int32_t lane_index[w];
    for (std::uint32_t q = 0; q < w; ++q) lane_index[q] = static_cast<std::int32_t>(q);
    const vint lanes = vint::load_aligned(lane_index), below(key), one(1), zero(0);
    vint smaller(0);
    for (std::uint32_t f = begin; f < end; f += w) {
        const auto in = (lanes < vint(static_cast<std::int32_t>(end - f))) & (vint::load_unaligned(keys + f) < below);
        smaller += xsimd::select(in, one, zero);
    }
    return static_cast<std::uint32_t>(xsimd::hadd(smaller));
#else
    std::uint32_t rank = 0;
    for (std::uint32_t f = begin; f < end; ++f) rank += keys[f] < key ? 1u : 0u;
    return rank;
#endif
}

}  // namespace

// Wrapped rod centres and their cells (one image offset then serves a whole rod), then
// the rods in cell order: a counting sort, each member counting and placing the rods of
// its share of the staples (the rods of a cell are near in space, so mostly one member's).
void NeighbourList::bin(const Team& team, const RodArrays& rods, const Box& box) {
    const double L = box.L, inv_L = 1.0 / L, half = 0.5 * L, shift = box.shift();
    const int nc = nc_;
    const double inv_w = 1.0 / cell_width_;
    const IndexRange share = team.share(rods.staples, simd::width);
    const double top = static_cast<double>(std::max(nc - 1, 0));
    // Rod r's centre wrapped into the box, its half axis and its cell (row, column).
    auto wrap = [&](const auto& x0, const auto& y0, const auto& ux, const auto& uy, auto& hx, auto& hy, auto& x,
                    auto& y, auto& row, auto& col) {
        using std::floor, std::min, std::max;
        using V = std::decay_t<decltype(x0)>;
        hx = V(0.5) * ux;
        hy = V(0.5) * uy;
        x = x0 + hx;
        y = y0 + hy;
        const V ny = floor((y + V(half)) * V(inv_L));
        y = y - ny * V(L);
        x = x - ny * V(shift);
        x = x - floor((x + V(half)) * V(inv_L)) * V(L);
        col = max(min(floor((x + V(half)) * V(inv_w)), V(top)), V(0.0));
        row = max(min(floor((y + V(half)) * V(inv_w)), V(top)), V(0.0));
    };
    auto cell = [nc](double row, double col) {
        return static_cast<std::uint32_t>(row) * static_cast<std::uint32_t>(nc) + static_cast<std::uint32_t>(col);
    };
    for (std::size_t m = 0; m < rods.per_body; ++m) {
        const std::size_t end = rods.index(share.end, m);
        std::size_t r = rods.index(share.begin, m);
#if STAPLES_HAVE_XSIMD
        using simd::vdouble;
        constexpr std::size_t w = simd::width;
        alignas(64) std::int32_t iota[w];  // 4 r fits 32 bits: build() checks
        for (; r + w <= end; r += w) {
            for (std::size_t q = 0; q < w; ++q) iota[q] = static_cast<std::int32_t>(r + q);
            vdouble x0, y0, ux, uy, hx, hy, x, y, row, col;
            simd::gather_records(rods.axes.data(), iota, x0, y0, ux, uy);
            wrap(x0, y0, ux, uy, hx, hy, x, y, row, col);
            hx.store_unaligned(&hx_[r]);
            hy.store_unaligned(&hy_[r]);
            x.store_unaligned(&wx_[r]);
            y.store_unaligned(&wy_[r]);
            alignas(64) double rows[w], cols[w];
            row.store_aligned(rows);
            col.store_aligned(cols);
            for (std::size_t q = 0; q < w; ++q) cell_of_[r + q] = cell(rows[q], cols[q]);
        }
#endif
        for (; r < end; ++r) {
            double hx, hy, x, y, row, col;
            wrap(rods.x0(r), rods.y0(r), rods.ux(r), rods.uy(r), hx, hy, x, y, row, col);
            hx_[r] = hx;
            hy_[r] = hy;
            wx_[r] = x;
            wy_[r] = y;
            cell_of_[r] = cell(row, col);
        }
    }
    if (nc < 3) return;
    const std::size_t buckets = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nc);
    std::uint32_t* count = hist_cell_.data() + static_cast<std::size_t>(team.rank()) * buckets;
    std::fill(count, count + buckets, 0u);
    for (std::size_t k = share.begin; k < share.end; ++k)
        for (std::size_t m = 0; m < rods.per_body; ++m) ++count[cell_of_[rods.index(k, m)]];
    team.barrier();
    if (team.leader()) member_offsets(hist_cell_, static_cast<std::size_t>(team.size()), buckets, cell_start_);
    team.barrier();
    // Within a cell by staple (internal order), then body rod: the same for any team size.
    for (std::size_t k = share.begin; k < share.end; ++k)
        for (std::size_t m = 0; m < rods.per_body; ++m) {
            const std::size_t r = rods.index(k, m);
            const std::uint32_t at = count[cell_of_[r]]++;
            sx_[at] = wx_[r];
            sy_[at] = wy_[r];
            shx_[at] = hx_[r];
            shy_[at] = hy_[r];
            sid_[at] = static_cast<std::int64_t>(r);
            pos_of_[r] = at;
            sowner_[at] = static_cast<double>(k);
        }
}

// Each rod of staples [staples) (internal order) against the later rods of its cell, the
// rods of the next cell to the right and those of the cells of the row above that it can
// reach (across an edge: the image one box over, shifted by the strain across the top):
// each pair of rods in neighbouring cells once, the other half from the other rod. The
// pairs come in the internal order of the rod that found them, so a member's part holds
// pairs of its own staples.
void NeighbourList::search(const RodArrays& rods, IndexRange staples, Part& part) const {
    const int nc = nc_;
    const double L = box_.L, shift = box_.shift();
    const CellRods cells{sx_.data(),
                         sy_.data(),
                         shx_.data(),
                         shy_.data(),
                         sowner_.data(),
                         sid_.data(),
                         centre_cutoff_ * centre_cutoff_,
                         list_cutoff_,
                         inv_len2_,
                         exact_};
    Found out;
    // Pairs go through raw pointers into buffers grown once per rod to what it can
    // produce at most, so that no store can be taken for one into the vectors.
    auto reserve = [&](std::size_t more) {
        const std::size_t need = out.n + more + 8;
        if (part.pair_a.size() < need) {
            const std::size_t size = std::max(need, 2 * part.pair_a.size());
            for (auto* v : {&part.pair_a, &part.pair_b}) v->resize(size);
        }
        out.a = part.pair_a.data();
        out.b = part.pair_b.data();
    };
    // Cells of row rw (an in-range row) from column cx, run more to its right, one range
    // unless they wrap; a column past an edge holds images one box over.
    auto columns = [&](int rw, int lo, int hi, double ox, double oy, CellRange* ranges, int& count,
                       std::size_t& reach) {
        int cx = lo;
        while (cx <= hi) {
            int over = 0;  // cx is within two boxes of the row: a loop beats a division
            while (cx - over * nc < 0) --over;
            while (cx - over * nc >= nc) ++over;
            const int wrapped = cx - over * nc;
            const int run = std::min(hi - cx, nc - 1 - wrapped);
            const std::uint32_t first = static_cast<std::uint32_t>(rw * nc + wrapped);
            ranges[count] = {cell_start_[first], cell_start_[first + static_cast<std::uint32_t>(run) + 1],
                             ox + over * L, oy};
            reach += ranges[count].end - ranges[count].begin;
            ++count;
            cx += run + 1;
        }
    };
    for (std::size_t k = staples.begin; k < staples.end; ++k)
        for (std::size_t m = 0; m < rods.per_body; ++m) {
            const std::size_t r = rods.index(k, m);
            const std::uint32_t cell = cell_of_[r], a = pos_of_[r];
            const int row = static_cast<int>(cell) / nc, col = static_cast<int>(cell) % nc;
            // The row above: across the top edge, the image one box up, shifted by +shift;
            // its columns that the rods of a cell [x0, x1) can reach: those meeting
            // [x0 - w, x1 + w) shifted by the image offset.
            const int above = row + 1 == nc ? 0 : row + 1;
            const double ux = above == 0 ? shift : 0.0, uy = above == 0 ? L : 0.0;
            const double shifted = ux / cell_width_;
            CellRange ranges[6];
            int count = 0;
            std::size_t reach = 0;
            // The later rods of its cell and those of the cell to its right: one range
            // unless the right one is across the edge.
            const bool inner = col + 1 < nc;
            const std::uint32_t same_end = cell_start_[cell + (inner ? 2 : 1)];
            if (!inner) columns(row, col + 1, col + 1, 0.0, 0.0, ranges, count, reach);
            columns(above, static_cast<int>(std::floor(col - 1 - shifted)),
                    static_cast<int>(std::floor(col + 2 - shifted - 1e-12)), ux, uy, ranges, count, reach);
            reserve(reach + same_end - a + 8 * static_cast<std::size_t>(count + 1));
            scan(cells, a, a + 1, same_end, 0.0, 0.0, out);
            for (int q = 0; q < count; ++q)
                scan(cells, a, ranges[q].begin, ranges[q].end, ranges[q].ox, ranges[q].oy, out);
        }
    part.pair_a.resize(out.n);
    part.pair_b.resize(out.n);
}

// A box only a few cells wide: every pair of rods of different staples, every image.
void NeighbourList::all_pairs(const RodArrays& rods, const Box& box, Part& part) const {
    const std::size_t n = rods.staples;
    const double cc = centre_cutoff_;
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t mi = 0; mi < rods.per_body; ++mi) {
            const std::size_t a = rods.index(i, mi);
            for (std::size_t j = i + 1; j < n; ++j)
                for (std::size_t mj = 0; mj < rods.per_body; ++mj) {
                    const std::size_t b = rods.index(j, mj);
                    const Eigen::Vector2d d(wx_[b] - wx_[a], wy_[b] - wy_[a]);
                    bool close = false;
                    box.for_each_image(d, cc, [&](const Eigen::Vector2d& offset) {
                        if (close || (d + offset).squaredNorm() >= cc * cc) return;
                        close = !exact_ || within_cutoff(wx_[a], wy_[a], hx_[a], hy_[a], wx_[b] + offset.x(),
                                                         wy_[b] + offset.y(), hx_[b], hy_[b], list_cutoff_, inv_len2_);
                    });
                    if (close) {
                        part.pair_a.push_back(static_cast<std::int64_t>(a));
                        part.pair_b.push_back(static_cast<std::int64_t>(b));
                    }
                }
        }
    }
}

void NeighbourList::build(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod,
                          const Box& box, double list_cutoff, double centre_cutoff) {
    const std::size_t nr = rods.size(), n = rods.staples;
    const std::size_t members = static_cast<std::size_t>(team.size());
    // The keys (user rod times rods per body, plus a body rod) are 32-bit, and so are the
    // rods' record offsets (4 r) in the pair kernel's gathers.
    if (n * rods.per_body * rods.per_body >= (std::size_t{1} << 31) || 4 * nr >= (std::size_t{1} << 31))
        throw InputError("too many particles for the neighbour list: " + std::to_string(n));
    if (team.leader()) {
        list_cutoff_ = list_cutoff;
        centre_cutoff_ = centre_cutoff;
        inv_len2_ = rods.inv_len2;
        exact_ = rods.uniform_length;
        box_ = box;
        nc_ = static_cast<int>(std::floor(box.L / centre_cutoff));
        cell_width_ = box.L / std::max(nc_, 1);
        for (auto* v : {&wx_, &wy_, &hx_, &hy_}) v->resize(nr);
        // The cell-order arrays one vector longer than needed: vector loads past a range.
        for (auto* v : {&sx_, &sy_, &shx_, &shy_, &sowner_}) {
            v->resize(nr + 8);
            std::fill(v->begin() + static_cast<std::ptrdiff_t>(nr), v->end(), 0.0);
        }
        sid_.resize(nr + 8);  // padded by a vector, as the cell-order arrays
        std::fill(sid_.begin() + static_cast<std::ptrdiff_t>(nr), sid_.end(), 0);
        cell_of_.resize(nr);
        pos_of_.resize(nr);
        // Never fewer parts: a team that shrinks and grows again (team.hpp) keeps their buffers.
        if (parts_.size() < members) parts_.resize(members);
        const std::size_t ncells =
            static_cast<std::size_t>(std::max(nc_, 0)) * static_cast<std::size_t>(std::max(nc_, 0));
        hist_cell_.resize(members * ncells);
        hist_entry_.resize(members * n);
        pair_span_.resize(2 * n);
    }
    team.barrier();
    bin(team, rods, box);
    team.barrier();
    Part& part = parts_[static_cast<std::size_t>(team.rank())];
    if (nc_ < 3) {
        part.pair_a.clear();
        part.pair_b.clear();
        if (team.leader()) all_pairs(rods, box, part);
    } else {
        // Each member searches from the rods of an equal share of the staples.
        search(rods, team.share(n, simd::width), part);
    }
    concatenate(team, rods, user_rod, part);
    index_entries(team, rods, user_rod, part);
}

// The members' parts one after the other, in rank order, which is the internal order of
// the rods that found them, so the list does not depend on the team size. On the way each pair gets docs/physics.md's
// orientation (a on the staple with the lower user index), and each member counts the
// per-staple entries of its pairs.
void NeighbourList::concatenate(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod,
                                Part& part) {
    const std::size_t n = rods.staples, rank = static_cast<std::size_t>(team.rank());
    team.barrier();
    std::size_t first = 0;
    for (std::size_t t = 0; t < rank; ++t) first += parts_[t].pair_a.size();
    if (team.leader()) {
        std::size_t np = 0;
        const std::size_t members = static_cast<std::size_t>(team.size());
        for (std::size_t t = 0; t < members; ++t) np += parts_[t].pair_a.size();
        for (auto* v : {&rod_a_, &rod_b_}) set_size(*v, np);
        set_size(entries_, 2 * np);
        set_size(sort_key_, 2 * np + 16);  // padded by a vector of 32-bit keys
        set_size(sort_entry_, 2 * np);
        part_first_.resize(members + 1);
        part_first_[members] = np;
    }
    std::uint32_t* entries = hist_entry_.data() + rank * n;
    std::fill(entries, entries + n, 0u);
    team.barrier();
    part.first = first;
    part_first_[rank] = first;
    for (std::size_t q = 0; q < part.pair_a.size(); ++q) {
        std::size_t a = static_cast<std::size_t>(part.pair_a[q]), b = static_cast<std::size_t>(part.pair_b[q]);
        ++entries[rods.staple_of(a)];
        ++entries[rods.staple_of(b)];
        if (user_rod[a] > user_rod[b]) std::swap(a, b);
        const std::size_t at = first + q;
        rod_a_[at] = static_cast<std::int32_t>(a);
        rod_b_[at] = static_cast<std::int32_t>(b);
    }
    team.barrier();
}

// Each staple's entries sorted by key (the other rod's user number, then the staple's
// own rod): the entries placed by a counting sort over the staples, each member placing
// those of its part, then each staple's few entries ranked; an entry's rank is its place
// among the staple's entries.
void NeighbourList::index_entries(const Team& team, const RodArrays& rods, const std::vector<std::uint32_t>& user_rod,
                                  const Part& part) {
    const std::size_t ns = rods.staples, members = static_cast<std::size_t>(team.size());
    std::uint32_t* fill = hist_entry_.data() + static_cast<std::size_t>(team.rank()) * ns;
    if (team.leader()) member_offsets(hist_entry_, members, ns, entry_start_);
    team.barrier();
    // Each entry's key (unique within a staple, below 2^31: build() checks) and the entry
    // (pair << 1 | side, 1 where the staple holds rod b).
    std::int32_t* keys = sort_key_.data();
    std::uint32_t* entry_of = sort_entry_.data();
    auto add = [&](std::size_t own, std::size_t other, std::size_t pair, std::uint32_t side) {
        const std::size_t key = user_rod[other] * rods.per_body + rods.body_rod_of(own);
        const std::uint32_t at = fill[rods.staple_of(own)]++;
        keys[at] = static_cast<std::int32_t>(key);
        entry_of[at] = (static_cast<std::uint32_t>(pair) << 1) | side;
    };
    for (std::size_t k = part.first; k < part.first + part.pair_a.size(); ++k) {
        const std::size_t a = static_cast<std::size_t>(rod_a_[k]), b = static_cast<std::size_t>(rod_b_[k]);
        add(a, b, k, 0);
        add(b, a, k, 1);
    }
    team.barrier();
    const IndexRange share = team.share(ns);
    for (std::size_t i = share.begin; i < share.end; ++i) {
        const std::uint32_t begin = entry_start_[i], end = entry_start_[i + 1];
        std::uint32_t lo = ~0u, hi = 0;
        for (std::uint32_t e = begin; e < end; ++e) {
            lo = std::min(lo, entry_of[e] >> 1);
            hi = std::max(hi, entry_of[e] >> 1);
        }
        pair_span_[2 * i] = lo;
        pair_span_[2 * i + 1] = hi;
#if defined(__AVX512F__)
        if (end - begin <= 16) {
            // A staple's keys in one vector: each rank is a compare and a population count.
            const __mmask16 live = static_cast<__mmask16>((1u << (end - begin)) - 1u);
            const __m512i own = _mm512_maskz_loadu_epi32(live, keys + begin);
            for (std::uint32_t e = begin; e < end; ++e) {
                const __mmask16 below = _mm512_mask_cmplt_epi32_mask(live, own, _mm512_set1_epi32(keys[e]));
                entries_[begin + static_cast<std::uint32_t>(__builtin_popcount(below))] = entry_of[e];
            }
            continue;
        }
#endif
        for (std::uint32_t e = begin; e < end; ++e) {
            const std::uint32_t entry = entry_of[e];
            entries_[begin + rank_among(keys, begin, end, keys[e])] = entry;
        }
    }
    team.barrier();
}

}  // namespace staples
