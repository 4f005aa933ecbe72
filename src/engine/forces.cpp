#include "forces.hpp"

#include "simd.hpp"
#include "sum_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#if defined(__AVX__)
#include <immintrin.h>
#endif

namespace staples {

double ContactReport::mean_contact_number() const {
    const std::size_t n = forces.force.size();
    return n ? 2.0 * static_cast<double>(contacts.size()) / static_cast<double>(n) : 0.0;
}

ForceField::ForceField(const StapleShape& shape, double skin)
    : shape_(shape), skin_(skin), kernel_(default_pair_kernel()) {}

namespace {

// The largest rod-end move of staples [k, k + width) (or one, V = double) since the
// build: the displacement from the build position carried along by the affine shear, in
// scaled coordinates, through the nearest Lees-Edwards image (the images move with the
// affine flow, so a staple that crossed the edge needs no extra term), plus the turn
// times the reach (a turn by dtheta moves a rod end by 2 |sin(dtheta/2)| reach <=
// |dtheta| reach).
template <class V>
[[gnu::always_inline]] inline V moved(const V& x, const V& y, const V& th, const V& sxb, const V& syb, const V& thb,
                                      double L, double inv_L, double g, double dgamma, double reach) {
    V dx = x * V(inv_L) - (sxb + V(dgamma) * syb);
    V dy = y * V(inv_L) - syb;
    const V ny = simd::round_nearest(dy);
    dy = dy - ny;
    dx = dx - ny * V(g);
    dx = dx - simd::round_nearest(dx);
    return V(L) * simd::sqrt(dx * dx + dy * dy) + simd::abs(th - thb) * V(reach);
}

}  // namespace

IndexRange ForceField::share(const Team& team) const {
    const std::size_t t = static_cast<std::size_t>(team.rank());
    if (bounds_.size() == static_cast<std::size_t>(team.size()) + 1 && bounds_.back() == order_.size())
        return {bounds_[t], bounds_[t + 1]};
    return team.share(order_.size(), simd::width);
}

void ForceField::balance(const Team& team) {
    // Staples [bounds_[t], bounds_[t+1]) for member t, cut where the staples' entries
    // (the records their gather sums) split evenly, at whole vectors of staples.
    if (!team.leader()) return;
    const std::size_t n = order_.size(), members = static_cast<std::size_t>(team.size());
    const auto& start = list_.entry_start();
    const std::size_t entries = start[n];
    bounds_.assign(members + 1, n);
    bounds_[0] = 0;
    std::size_t k = 0;
    for (std::size_t t = 1; t < members; ++t) {
        while (k < n && start[k] < t * entries / members) ++k;
        bounds_[t] = std::max(bounds_[t - 1], std::min(n, k - k % simd::width));
    }
}

void ForceField::gather(const Team& team, const std::vector<Eigen::Vector2d>& position,
                        const std::vector<double>& theta) {
    const IndexRange own = share(team);
    for (std::size_t k = own.begin; k < own.end; ++k) {
        const std::uint32_t u = order_[k];
        x_[k] = position[u].x();
        y_[k] = position[u].y();
        theta_[k] = theta[u];
    }
}

bool ForceField::beyond_skin(const Team& team, const double* x, const double* y, const double* theta, const Box& box) {
    const IndexRange own = share(team);
    const double L = box.L, inv_L = 1.0 / L, g = box.reduced_strain();
    const double dgamma = box.strain - box_build_.strain, reach = shape_.reach;
    double largest = 0.0;
    std::size_t k = own.begin;
#if STAPLES_HAVE_XSIMD
    using simd::vdouble;
    vdouble most(0.0);
    for (; k + simd::width <= own.end; k += simd::width) {
        const vdouble m =
            moved(vdouble::load_unaligned(x + k), vdouble::load_unaligned(y + k), vdouble::load_unaligned(theta + k),
                  vdouble::load_unaligned(&sx_build_[k]), vdouble::load_unaligned(&sy_build_[k]),
                  vdouble::load_unaligned(&theta_build_[k]), L, inv_L, g, dgamma, reach);
        most = simd::select(most < m, m, most);
    }
    alignas(64) double lanes[simd::width];
    most.store_aligned(lanes);
    for (double m : lanes) largest = std::max(largest, m);
#endif
    for (; k < own.end; ++k)
        largest = std::max(largest, moved(x[k], y[k], theta[k], sx_build_[k], sy_build_[k], theta_build_[k], L, inv_L,
                                          g, dgamma, reach));
    drift_[team.rank()] = largest;
    team.barrier();
    largest = 0.0;
    for (int t = 0; t < team.size(); ++t) largest = std::max(largest, drift_[t]);
    // A pair's distance changes by at most both ends' non-affine motion plus the affine
    // shear and the affine shrink or growth of the separation of two staples that can
    // touch (at most reach_pair apart).
    const double ratio = box.L / box_build_.L;
    const double reach_pair = (2.0 * shape_.reach + shape_.max_D + skin_) * std::max(1.0, 1.0 / ratio);
    const double affine = (std::abs(box.strain - box_build_.strain) + std::abs(1.0 - ratio)) * reach_pair;
    return 2.0 * largest + affine >= skin_;
}

bool ForceField::update(const Team& team, const std::vector<Eigen::Vector2d>& position,
                        const std::vector<double>& theta, const Box& box) {
    // A new N or a larger team: every member has looked before the leader changes it.
    if (order_.size() != position.size() || drift_.size() < team.size()) {
        team.barrier();
        if (team.leader()) {
            if (order_.size() != position.size()) built_ = false;
            if (drift_.size() < team.size()) drift_.resize(team.size());
            if (rings_.size() < team.size()) rings_.resize(team.size());
        }
        team.barrier();
    }
    if (built_) {
        gather(team, position, theta);
        if (!beyond_skin(team, x_.data(), y_.data(), theta_.data(), box)) return false;
    }
    resort(team, position, theta, box);
    return true;
}

void ForceField::resort(const Team& team, const std::vector<Eigen::Vector2d>& position,
                        const std::vector<double>& theta, const Box& box) {
    const std::size_t n = position.size();
    if (team.leader()) {
        for (auto* v : {&x_, &y_, &theta_, &cos_, &sin_, &sx_build_, &sy_build_, &theta_build_}) v->resize(n);
        rods_.resize(n, shape_);
        waiting_.resize(n);
        user_rod_.assign(rods_.size(), 0);
        if (spatial_order_) {
            sorter_.sort(position, box, shape_.max_len + shape_.max_D + skin_, order_);
        } else {
            order_.resize(n);
            std::iota(order_.begin(), order_.end(), 0u);
        }
        rank_.resize(n);
        const std::size_t per = rods_.per_body;
        for (std::size_t k = 0; k < n; ++k) {
            rank_[order_[k]] = static_cast<std::uint32_t>(k);
            for (std::size_t m = 0; m < per; ++m)
                user_rod_[rods_.index(k, m)] = static_cast<std::uint32_t>(per * order_[k] + m);
        }
        if (!shape_.particle_D.empty()) {
            // (a state of another size than the shape's sizes: every rod gets the largest D)
            // Each rod slot carries its particle's diameter (padding slots 0).
            rods_.diameter.assign(rods_.size(), 0.0);
            for (std::size_t k = 0; k < n; ++k)
                for (std::size_t m = 0; m < per; ++m)
                    rods_.diameter[rods_.index(k, m)] =
                        shape_.particle_D.size() == n ? shape_.particle_D[order_[k]] : shape_.max_D;
        }
        origin_.position.resize(n);
        origin_.theta.resize(n);
        ++order_version_;
    }
    team.barrier();
    gather(team, position, theta);
    team.barrier();
    build(team, x_.data(), y_.data(), theta_.data(), box);
    balance(team);
    team.barrier();
}

void ForceField::build(const Team& team, const double* x, const double* y, const double* theta, const Box& box) {
    const IndexRange own = share(team);
    const double inv_L = 1.0 / box.L;
    for (std::size_t k = own.begin; k < own.end; ++k) {
        sx_build_[k] = x[k] * inv_L;
        sy_build_[k] = y[k] * inv_L;
        theta_build_[k] = theta[k];
        const std::uint32_t u = order_[k];
        origin_.position[u] = Eigen::Vector2d(x[k], y[k]);
        origin_.theta[u] = theta[k];
    }
    place(team, x, y, theta);
    if (team.leader()) {
        box_build_ = box;
        origin_.built = true;
        origin_.box = box;
    }
    const double list_cutoff = shape_.max_D + skin_;
    list_.build(team, rods_, user_rod_, box, list_cutoff, shape_.max_len + list_cutoff);
    if (team.leader()) {
        // The records of every pair for a small list; a large one has its members' rings.
        ring_mode_ = list_.size() > ring_from_;
        ring_pairs_ = ring_asked_;
        if (ring_mode_) {
            pair_forces_ = PairForces{};
        } else {
            pair_forces_.resize(list_.size());
        }
        ++list_generation_;
        built_ = true;
        ++rebuilds_;
    }
    team.barrier();
}

void ForceField::place(const Team& team, const double* x, const double* y, const double* theta) {
    place_rods(shape_, x, y, theta, share(team), rods_, sin_.data(), cos_.data());
    team.barrier();
}

void ForceField::prepare(const Team& team, const std::vector<Eigen::Vector2d>& position,
                         const std::vector<double>& theta, const Box& box) {
    if (!update(team, position, theta, box)) place(team, x_.data(), y_.data(), theta_.data());
}

void ForceField::restore_list(const ListOrigin& origin, long rebuilds, long evaluations) {
    evaluations_ = evaluations;
    built_ = false;
    origin_ = ListOrigin{};
    if (origin.built) {
        const int n = static_cast<int>(origin.position.size());
        run_team(team_size(n), [&](const Team& team) { update(team, origin.position, origin.theta, origin.box); });
    }
    rebuilds_ = rebuilds;
}

void ForceField::rebuild_list(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                              const Box& box) {
    built_ = false;
    run_team(team_size(static_cast<int>(position.size())),
             [&](const Team& team) { update(team, position, theta, box); });
}

void ForceField::evaluate_internal(const Team& team, const double* x, const double* y, const double* theta,
                                   const Box& box, InternalForces& out, bool checked) {
    const std::size_t n = order_.size();
    if (out.fx.size() != n) {
        team.barrier();  // nobody reads out's old arrays any more
        if (team.leader()) {
            out.fx.resize(n);
            out.fy.resize(n);
            out.torque.resize(n);
        }
        team.barrier();
    }
    if (!checked && beyond_skin(team, x, y, theta, box)) {
        build(team, x, y, theta, box);
    } else {
        place(team, x, y, theta);
    }
    pair_pass(team, box, out);
    if (team.leader()) ++evaluations_;
}

namespace {

// Staples [begin, end)'s sums of their entries' records, each in the list's fixed order,
// with F (-F on the pair's rod b) and the torque about the staple's own reference point.
// Staple k's entries are entries[start[k] - e0 .. start[k + 1] - e0), each a record's
// number and side, record << 1 | side; record r is (fx, fy, ta, tb) at records + 4 r.
void sum_staples(const std::uint32_t* start, const std::uint32_t* entries, std::uint32_t e0, const double* records,
                 std::size_t begin, std::size_t end, InternalForces& out) {
    static constexpr double sign[2] = {1.0, -1.0};  // side a, side b: exact, as -x
    auto add = [&](std::uint32_t e, double& Fx, double& Fy, double& T) {
        const std::uint32_t entry = entries[e], side = entry & 1u;
        const double* r = records + 4 * std::size_t{entry >> 1};
        Fx += sign[side] * r[0];
        Fy += sign[side] * r[1];
        T += r[2 + side];
    };
    std::size_t k = begin;
#if defined(__AVX__)
    // A record (fx, fy, ta, tb) as one vector: side a's (fx, fy, ta, -), side b's
    // (-fx, -fy, tb, -) by a lane swap and a product with +-1 (exact), so that each lane
    // adds the same terms in the same order as the scalar sums. Four staples at a time
    // (two without AVX) for independent chains of additions.
    const __m256i swap[2] = {_mm256_setr_epi64x(0, 2, 0, 2), _mm256_setr_epi64x(0, 2, 2, 0)};
    const __m256d scale[2] = {_mm256_setr_pd(1.0, 1.0, 1.0, 0.0), _mm256_setr_pd(-1.0, -1.0, 1.0, 0.0)};
    auto term = [&](std::uint32_t e) {
        const std::uint32_t entry = entries[e], side = entry & 1u;
        const __m256d r = _mm256_loadu_pd(records + 4 * std::size_t{entry >> 1});
        return _mm256_mul_pd(_mm256_permutevar_pd(r, swap[side]), scale[side]);
    };
    for (; k + 3 < end; k += 4) {
        __m256d acc[4];
        std::uint32_t first[4], count[4];
        for (int q = 0; q < 4; ++q) {
            acc[q] = _mm256_setzero_pd();
            first[q] = start[k + q] - e0;
            count[q] = start[k + q + 1] - start[k + q];
        }
        const std::uint32_t all = std::min(std::min(count[0], count[1]), std::min(count[2], count[3]));
        for (std::uint32_t e = 0; e < all; ++e)
            for (int q = 0; q < 4; ++q) acc[q] = _mm256_add_pd(acc[q], term(first[q] + e));
        for (int q = 0; q < 4; ++q) {
            for (std::uint32_t e = all; e < count[q]; ++e) acc[q] = _mm256_add_pd(acc[q], term(first[q] + e));
            const __m128d low = _mm256_castpd256_pd128(acc[q]);
            out.fx[k + q] = _mm_cvtsd_f64(low);
            out.fy[k + q] = _mm_cvtsd_f64(_mm_unpackhi_pd(low, low));
            out.torque[k + q] = _mm_cvtsd_f64(_mm256_extractf128_pd(acc[q], 1));
        }
    }
#endif
    for (; k + 1 < end; k += 2) {
        double Fx0 = 0.0, Fy0 = 0.0, T0 = 0.0, Fx1 = 0.0, Fy1 = 0.0, T1 = 0.0;
        const std::uint32_t b0 = start[k] - e0, n0 = start[k + 1] - start[k];
        const std::uint32_t b1 = start[k + 1] - e0, n1 = start[k + 2] - start[k + 1];
        const std::uint32_t both = std::min(n0, n1);
        for (std::uint32_t e = 0; e < both; ++e) {
            add(b0 + e, Fx0, Fy0, T0);
            add(b1 + e, Fx1, Fy1, T1);
        }
        for (std::uint32_t e = both; e < n0; ++e) add(b0 + e, Fx0, Fy0, T0);
        for (std::uint32_t e = both; e < n1; ++e) add(b1 + e, Fx1, Fy1, T1);
        out.fx[k] = Fx0;
        out.fy[k] = Fy0;
        out.torque[k] = T0;
        out.fx[k + 1] = Fx1;
        out.fy[k + 1] = Fy1;
        out.torque[k + 1] = T1;
    }
    if (k < end) {
        double Fx = 0.0, Fy = 0.0, T = 0.0;
        for (std::uint32_t e = start[k] - e0; e < start[k + 1] - e0; ++e) add(e, Fx, Fy, T);
        out.fx[k] = Fx;
        out.fy[k] = Fy;
        out.torque[k] = T;
    }
}

}  // namespace

void ForceField::set_record_ring(std::size_t pairs, std::size_t ring) {
    ring_from_ = pairs;
    ring_asked_ = pass_block;
    while (ring_asked_ < ring) ring_asked_ *= 2;
    built_ = false;
}

void ForceField::pair_pass(const Team& team, const Box& box, InternalForces& out) {
    const IndexRange own = share(team), pairs = list_.pair_share(team, simd::width);
    const std::uint32_t* start = list_.entry_start().data();
    const std::uint32_t* span = list_.pair_span().data();
    const PairFrame frame(box, shape_);
    // The member's pairs (found from its staples, which it placed itself) in blocks, and
    // its staples' sums as they become ready (sum_schedule.hpp).
    constexpr std::size_t block = pass_block;
    std::uint32_t* waiting = waiting_.data() + own.begin;
    if (!ring_mode_) {
        // Every record kept (the list's entries number the pairs): the staples that wait
        // read them after the barrier, their pairs computed by any member.
        const std::uint32_t* entries = list_.entries().data();
        const double* records = pair_forces_.records.data();
        const std::size_t waits = sum_in_blocks(
            span, own, pairs, block, std::numeric_limits<std::size_t>::max(), waiting,
            [&](IndexRange r) { pair_forces(kernel_, rods_, list_, frame, r, pair_forces_); },
            [&](std::size_t b, std::size_t e) { sum_staples(start, entries, 0, records, b, e, out); });
        team.barrier();
        for (std::size_t q = 0; q < waits; ++q)
            sum_staples(start, entries, 0, records, waiting[q], waiting[q] + 1, out);
        // No barrier: each member reads only its own staples' sums, and the next pass that
        // writes the records waits for all members first (in beyond_skin() or place()).
        return;
    }
    // A large list: each member keeps the records of its last ring_pairs_ pairs only, in
    // a ring that stays in the cache, and computes the pairs of its waiting staples again,
    // into the records after the ring (ring_plan(); the same bits).
    Ring& ring = rings_[team.rank()];
    if (ring.generation != list_generation_ || ring.team_size != team.size()) ring_plan(team, ring);
    const std::uint32_t* entries = ring.entries.data();
    const std::uint32_t e0 = start[own.begin];
    const double* records = ring.records.records.data();
    sum_in_blocks(
        span, own, pairs, block, ring_pairs_, waiting,
        [&](IndexRange r) {
            ring.records.origin = r.begin - ((r.begin - pairs.begin) & (ring_pairs_ - 1));
            pair_forces(kernel_, rods_, list_, frame, r, ring.records);
        },
        [&](std::size_t b, std::size_t e) { sum_staples(start, entries, e0, records, b, e, out); });
    if (!ring.redo_a.empty()) {
        ring.records.origin = std::size_t{0} - ring_pairs_;  // redone pair k at ring_pairs_ + k (mod 2^64)
        pair_forces(kernel_, rods_, PairView{ring.redo_a.data(), ring.redo_b.data()}, frame,
                    IndexRange{0, ring.redo_a.size()}, ring.records);
        for (const std::uint32_t q : ring.waiting) sum_staples(start, entries, e0, records, q, q + 1, out);
    }
    // Nobody places rods again before every member has read them.
    team.barrier();
}

void ForceField::ring_plan(const Team& team, Ring& ring) {
    // A dry run of the schedule: which staples wait. The records of the others' entries
    // are ring slots; the waiting staples' entries' pairs, in the order of their entries,
    // are computed again into the records after the ring.
    const IndexRange own = share(team), pairs = list_.pair_share(team, simd::width);
    const std::uint32_t* span = list_.pair_span().data();
    ring.waiting.resize(own.end - own.begin);
    const std::size_t waits = sum_in_blocks(
        span, own, pairs, pass_block, ring_pairs_, ring.waiting.data(), [](IndexRange) {},
        [](std::size_t, std::size_t) {});
    ring.waiting.resize(waits);
    const std::vector<std::uint32_t>& start = list_.entry_start();
    const std::vector<std::uint32_t>& entries = list_.entries();
    const std::uint32_t e0 = start[own.begin];
    ring.entries.resize(start[own.end] - e0);
    for (std::uint32_t e = e0; e < start[own.end]; ++e) {
        const std::size_t k = entries[e] >> 1;
        const std::size_t slot = (k - pairs.begin) & (ring_pairs_ - 1);  // (read by ready staples only)
        ring.entries[e - e0] = static_cast<std::uint32_t>(slot << 1) | (entries[e] & 1u);
    }
    ring.redo_a.clear();
    ring.redo_b.clear();
    for (const std::uint32_t q : ring.waiting)
        for (std::uint32_t e = start[q]; e < start[q + 1]; ++e) {
            const std::size_t k = entries[e] >> 1;
            const std::size_t slot = ring_pairs_ + ring.redo_a.size();
            ring.entries[e - e0] = static_cast<std::uint32_t>(slot << 1) | (entries[e] & 1u);
            ring.redo_a.push_back(list_.rod_a()[k]);
            ring.redo_b.push_back(list_.rod_b()[k]);
        }
    ring.records.resize(ring_pairs_ + ring.redo_a.size());
    ring.generation = list_generation_;
    ring.team_size = team.size();
}

void ForceField::evaluate(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                          const Box& box, Forces& out) {
    run_team(team_size(static_cast<int>(position.size())),
             [&](const Team& team) { evaluate(team, position, theta, box, out); });
}

void ForceField::evaluate(const Team& team, const std::vector<Eigen::Vector2d>& position,
                          const std::vector<double>& theta, const Box& box, Forces& out) {
    const std::size_t n = position.size();
    if (team.leader()) {
        out.force.resize(n);
        out.torque.resize(n);
    }
    update(team, position, theta, box);
    evaluate_internal(team, x_.data(), y_.data(), theta_.data(), box, internal_, true);
    team.barrier();
    // Into the user's order by blocks of user indices: each member writes lines of its own
    // (written by internal shares, the lines of the user's arrays would be shared).
    const IndexRange mine = team.share(n, 8);
    for (std::size_t u = mine.begin; u < mine.end; ++u) {
        const std::uint32_t k = rank_[u];
        out.force[u] = Eigen::Vector2d(internal_.fx[k], internal_.fy[k]);
        out.torque[u] = internal_.torque[k];
    }
    team.barrier();
}

ContactReport ForceField::report(const std::vector<Eigen::Vector2d>& position, const std::vector<double>& theta,
                                 const Box& box) {
    const int n = static_cast<int>(position.size());
    run_team(team_size(n), [&](const Team& team) { prepare(team, position, theta, box); });
    ++reports_;
    ContactReport rep;
    rep.forces.force.assign(n, Eigen::Vector2d::Zero());
    rep.forces.torque.assign(n, 0.0);
    rep.contact_number.assign(n, 0);
    rep.staple_energy.assign(n, 0.0);
    const PairFrame frame(box, shape_);
    std::vector<std::uint64_t> key;
    ImageContact found[9];
    for (std::size_t k = 0; k < list_.size(); ++k) {
        const int count = pair_contacts(rods_, list_, frame, k, found);
        const std::size_t a = static_cast<std::size_t>(list_.rod_a()[k]),
                          b = static_cast<std::size_t>(list_.rod_b()[k]);
        for (int c = 0; c < count; ++c) {
            const RodContact& rc = found[c].contact;
            ContactRecord r;
            r.i = order_[rods_.staple_of(a)];
            r.j = order_[rods_.staple_of(b)];
            r.rod_i = static_cast<std::uint8_t>(rods_.body_rod_of(a));
            r.rod_j = static_cast<std::uint8_t>(rods_.body_rod_of(b));
            r.p = rc.p;
            r.q = rc.q;
            r.point = rc.point;
            r.force = rc.force_on_a;
            const Eigen::Vector2d rj = position[r.j] + found[c].offset;
            r.separation = rj - position[r.i];
            r.arm_i = rc.point - position[r.i];
            r.arm_j = rc.point - rj;
            r.energy = rc.energy;
            r.overlap = rc.overlap;
            r.crossing = rc.crossing;
            rep.contacts.push_back(r);
            key.push_back((std::uint64_t(user_rod_[a]) << 32) | user_rod_[b]);
        }
    }
    // The user's order of (rod a, rod b), images of one pair as found: sums that do not
    // depend on the internal order or the list.
    std::vector<std::size_t> by_key(rep.contacts.size());
    std::iota(by_key.begin(), by_key.end(), std::size_t{0});
    std::stable_sort(by_key.begin(), by_key.end(), [&](std::size_t x, std::size_t y) { return key[x] < key[y]; });
    std::vector<ContactRecord> sorted;
    sorted.reserve(by_key.size());
    for (std::size_t x : by_key) sorted.push_back(rep.contacts[x]);
    rep.contacts = std::move(sorted);

    const double area = box.L * box.L;
    for (const ContactRecord& r : rep.contacts) {
        rep.forces.force[r.i] += r.force;
        rep.forces.force[r.j] -= r.force;
        if (shape_.kind != ShapeKind::disk) {  // a disk's torque is zero (docs/physics.md, "Other shapes")
            rep.forces.torque[r.i] += cross2(r.arm_i, r.force);
            rep.forces.torque[r.j] -= cross2(r.arm_j, r.force);
        }
        rep.energy += r.energy;
        rep.stress -= r.separation * r.force.transpose() / area;
        rep.max_overlap = std::max(rep.max_overlap, r.overlap);
        rep.crossings += r.crossing ? 1 : 0;
        ++rep.contact_number[r.i];
        ++rep.contact_number[r.j];
        rep.staple_energy[r.i] += 0.5 * r.energy;
        rep.staple_energy[r.j] += 0.5 * r.energy;
    }
    return rep;
}

}  // namespace staples
