#include "integrator.hpp"

#include "error.hpp"
#include "simd.hpp"
#include "wrap_lanes.hpp"

#include <cmath>
#include <sstream>
#include <type_traits>

namespace staples {
namespace {

using simd::load_at, simd::store_at;

// y = s + c k for staple i (V = double) or the vector of staples from i (V = vdouble):
// the same operations lane by lane, so both give the same bits.
template <class V, class Config, class Rates>
void euler_lanes(Config& y, const Config& s, const Rates& k, double c, std::size_t i) {
    store_at(y.sx.data() + i, load_at<V>(s.sx.data() + i) + V(c) * load_at<V>(k.dsx.data() + i));
    store_at(y.sy.data() + i, load_at<V>(s.sy.data() + i) + V(c) * load_at<V>(k.dsy.data() + i));
    store_at(y.theta.data() + i, load_at<V>(s.theta.data() + i) + V(c) * load_at<V>(k.dtheta.data() + i));
}

// y = s + w sum(part) for each of the three parts, sum(part) the stages' rates combined.
template <class V, class Config, class Rates, class Sum>
void combine_lanes(Config& y, const Config& s, double w, std::size_t i, Sum&& sum) {
    store_at(y.sx.data() + i, load_at<V>(s.sx.data() + i) + V(w) * sum(&Rates::dsx));
    store_at(y.sy.data() + i, load_at<V>(s.sy.data() + i) + V(w) * sum(&Rates::dsy));
    store_at(y.theta.data() + i, load_at<V>(s.theta.data() + i) + V(w) * sum(&Rates::dtheta));
}

}  // namespace

Box Flow::box_at(double t) const {
    return Box{L0 * std::exp(-compression_rate * (t - t0)), strain0 + shear_rate * (t - t0)};
}

std::string to_string(Method method) {
    switch (method) {
        case Method::euler: return "euler";
        case Method::heun: return "heun";
        case Method::rk4: return "rk4";
        case Method::heun_adaptive: return "heun_adaptive";
    }
    return "?";
}

bool parse_method(const std::string& text, Method& out) {
    if (text == "euler") {
        out = Method::euler;
        return true;
    }
    if (text == "heun") {
        out = Method::heun;
        return true;
    }
    if (text == "rk4") {
        out = Method::rk4;
        return true;
    }
    if (text == "heun_adaptive") {
        out = Method::heun_adaptive;
        return true;
    }
    return false;
}

int evaluations_per_step(Method method) { return method == Method::euler ? 1 : method == Method::rk4 ? 4 : 2; }

Integrator::Integrator(Method method, ForceField& forces, StepGuard guard)
    : method_(method), forces_(forces), guard_(guard) {}

void Integrator::resize(int n) {
    const std::size_t m = static_cast<std::size_t>(n);
    for (Config* c : {&s0_, &y1_, &new_})
        for (auto* v : {&c->sx, &c->sy, &c->theta}) v->resize(m);
    for (auto* v : {&real_x_, &real_y_, &err2_}) v->resize(m);
    for (Rates* k : {&k1_, &k2_, &k3_, &k4_})
        for (auto* v : {&k->dsx, &k->dsy, &k->dtheta}) v->resize(m);
    const int threads = team_size(n);
    if (moves_.size() < threads) moves_.resize(threads);
    if (speeds_.size() < threads) speeds_.resize(threads);
}

void Integrator::begin(const Team& team, const State& state) {
    // update() has just gathered the state into the force field's internal order.
    const IndexRange own = forces_.share(team);
    const double* x = forces_.gathered_x();
    const double* y = forces_.gathered_y();
    const double* th = forces_.gathered_theta();
    simd::over_lanes(own.begin, own.end, [&](std::size_t k, auto lanes) {
        using V = decltype(lanes);
        store_at(s0_.sx.data() + k, load_at<V>(x + k) / V(state.L));
        store_at(s0_.sy.data() + k, load_at<V>(y + k) / V(state.L));
        store_at(s0_.theta.data() + k, load_at<V>(th + k));
    });
}

template <class Finish>
void Integrator::rates(const Team& team, const Config& c, const Flow& flow, double t, Rates& out, bool checked,
                       Finish&& finish) {
    const Box box = flow.box_at(t);
    const IndexRange own = forces_.share(team);
    for (std::size_t k = own.begin; k < own.end; ++k) {
        real_x_[k] = box.L * c.sx[k];
        real_y_[k] = box.L * c.sy[k];
    }
    // The force field reads this member's share only until its first barrier.
    forces_.evaluate_internal(team, real_x_.data(), real_y_.data(), c.theta.data(), box, work_forces_, checked);
    const StapleShape& shape = forces_.shape();
    const double inv_L = 1.0 / box.L, inv_I = 1.0 / shape.moment, gdot = flow.shear_rate;
    const double C = shape.anisotropy;
    const double* cs = forces_.cosines().data();
    const double* sn = forces_.sines().data();
    const double *fx = work_forces_.fx.data(), *fy = work_forces_.fy.data(), *torque = work_forces_.torque.data();
    // Staple k (V = double) or the vector of staples from k (V = vdouble): the same
    // operations lane by lane, so the two give the same bits.
    simd::over_lanes(own.begin, own.end, [&](std::size_t k, auto lanes) {
        using V = decltype(lanes);
        // r-dot = F - epsilon r + gamma-dot y x-hat; with s = r/L the compression is exact.
        store_at(out.dsx.data() + k, load_at<V>(fx + k) * V(inv_L) + V(gdot) * load_at<V>(c.sy.data() + k));
        store_at(out.dsy.data() + k, load_at<V>(fy + k) * V(inv_L));
        // theta-dot = tau / I - gamma-dot f(theta), f = (1 - C cos 2 theta) / 2.
        V dtheta = load_at<V>(torque + k) * V(inv_I);
        if (gdot != 0.0) {
            const V c2 = load_at<V>(cs + k), s2 = load_at<V>(sn + k);
            dtheta = dtheta - V(gdot) * (V(0.5) * (V(1.0) - V(C) * (c2 * c2 - s2 * s2)));
        }
        store_at(out.dtheta.data() + k, dtheta);
        finish(k, lanes);
    });
}

void Integrator::step(State& state, const Flow& flow, double h, double t_new) {
    const int n = state.size();
    const double t = state.time;
    resize(n);
    Move move;
    run_team(team_size(n), [&](const Team& team) {
        forces_.update(team, state.position, state.theta, state.box());
        begin(team, state);
        // Each stage's combination is made for a staple (or a vector of them: V) as soon
        // as its rate is known.
        auto advance = [&](const Rates& k, double c) {
            return [&, c](std::size_t i, auto lanes) { euler_lanes<decltype(lanes)>(y1_, s0_, k, c, i); };
        };
        // s0 + w (the stages' rates combined by sum) into new_.
        auto combine = [&](std::size_t i, auto lanes, double w, auto&& sum) {
            combine_lanes<decltype(lanes), Config, Rates>(new_, s0_, w, i, sum);
        };
        switch (method_) {
            case Method::euler:
                rates(team, s0_, flow, t, k1_, true, [&](std::size_t i, auto lanes) {
                    using V = decltype(lanes);
                    combine(i, lanes, h, [&](auto part) { return load_at<V>((k1_.*part).data() + i); });
                });
                break;
            case Method::heun:
            case Method::heun_adaptive:
                rates(team, s0_, flow, t, k1_, true, advance(k1_, h));
                rates(team, y1_, flow, t + h, k2_, false, [&](std::size_t i, auto lanes) {
                    using V = decltype(lanes);
                    combine(i, lanes, 0.5 * h, [&](auto part) {
                        return load_at<V>((k1_.*part).data() + i) + load_at<V>((k2_.*part).data() + i);
                    });
                });
                break;
            case Method::rk4:
                rates(team, s0_, flow, t, k1_, true, advance(k1_, 0.5 * h));
                rates(team, y1_, flow, t + 0.5 * h, k2_, false, advance(k2_, 0.5 * h));
                rates(team, y1_, flow, t + 0.5 * h, k3_, false, advance(k3_, h));
                rates(team, y1_, flow, t + h, k4_, false, [&](std::size_t i, auto lanes) {
                    using V = decltype(lanes);
                    combine(i, lanes, h / 6, [&](auto part) {
                        return load_at<V>((k1_.*part).data() + i) + V(2) * load_at<V>((k2_.*part).data() + i) +
                               V(2) * load_at<V>((k3_.*part).data() + i) + load_at<V>((k4_.*part).data() + i);
                    });
                });
                break;
        }
        const Move m = largest_move(team, state, flow, h);
        if (team.leader()) move = m;
        if (std::isfinite(m.worst) && m.worst <= guard_.max_displacement) commit(team, state, flow, t_new);
    });
    k1_valid_ = false;
    check(move, state);
    commit_clock(state, flow, t_new);
}

Integrator::Move Integrator::largest_move(const Team& team, const State& state, const Flow& flow, double h) {
    const IndexRange own = forces_.share(team);
    const double L = flow.box_at(state.time + h).L;
    const double reach = state.shape.reach;
    // A bound first: a rod end moves at most the non-affine shift plus |dtheta| reach
    // (2 |sin(x/2)| <= |x|); the affine background flow is exact. A vector pass; only when
    // the bound or a value fails does the exact move, and the staple, matter.
    auto shift = [&](auto sx, auto sy, auto s0x, auto s0y) {
        const auto dx = sx - (s0x + decltype(sx)(h * flow.shear_rate) * s0y), dy = sy - s0y;
        return decltype(sx)(L) * simd::sqrt(dx * dx + dy * dy);
    };
    double bound = 0.0;
    bool finite = true;
    std::size_t i = own.begin;
#if STAPLES_HAVE_XSIMD
    using simd::vdouble;
    vdouble most(0.0), sane(1.0);
    for (; i + simd::width <= own.end; i += simd::width) {
        auto load = [&](const std::vector<double>& v) { return vdouble::load_unaligned(v.data() + i); };
        const vdouble b = shift(load(new_.sx), load(new_.sy), load(s0_.sx), load(s0_.sy)) +
                          simd::abs(load(new_.theta) - load(s0_.theta)) * vdouble(reach);
        most = simd::select(most < b, b, most);
        sane = simd::select(b < vdouble(INFINITY), sane, vdouble(0.0));  // NaN and infinity fail
    }
    alignas(64) double lanes[simd::width], ok[simd::width];
    most.store_aligned(lanes);
    sane.store_aligned(ok);
    for (int j = 0; j < simd::width; ++j) {
        bound = std::max(bound, lanes[j]);
        finite = finite && ok[j] != 0.0;
    }
#endif
    for (; i < own.end; ++i) {
        const double b =
            shift(new_.sx[i], new_.sy[i], s0_.sx[i], s0_.sy[i]) + std::abs(new_.theta[i] - s0_.theta[i]) * reach;
        bound = std::max(bound, b);
        finite = finite && b < INFINITY;
    }
    moves_[team.rank()] = Move{finite ? bound : INFINITY, -1};
    team.barrier();
    double largest = 0.0;
    for (int r = 0; r < team.size(); ++r) largest = std::max(largest, moves_[r].worst);
    if (largest <= guard_.max_displacement) return Move{largest, -1};
    team.barrier();  // all have read the slots

    // The exact move and the first staple (in the user's order) that makes it.
    const auto& order = forces_.order();
    auto worse = [](const Move& a, const Move& b) {
        return a.worst > b.worst || (a.worst == b.worst && a.which >= 0 && (b.which < 0 || a.which < b.which));
    };
    Move m;
    for (std::size_t k = own.begin; k < own.end; ++k) {
        const long u = static_cast<long>(order[k]);
        Move here{INFINITY, u};
        if (std::isfinite(new_.sx[k]) && std::isfinite(new_.sy[k]) && std::isfinite(new_.theta[k]))
            here.worst = shift(new_.sx[k], new_.sy[k], s0_.sx[k], s0_.sy[k]) +
                         2.0 * std::abs(std::sin(0.5 * std::abs(new_.theta[k] - s0_.theta[k]))) * reach;
        if (worse(here, m)) m = here;
    }
    moves_[team.rank()] = m;
    team.barrier();
    Move best;
    for (int r = 0; r < team.size(); ++r)
        if (worse(moves_[r], best)) best = moves_[r];
    return best;
}

void Integrator::check(const Move& move, const State& state) const {
    if (!std::isfinite(move.worst)) {
        std::ostringstream msg;
        msg << "non-finite position or angle of staple " << move.which << " in the step from t = " << state.time;
        throw SimulationError(msg.str());
    }
    if (move.worst > guard_.max_displacement) {
        std::ostringstream msg;
        msg << "unstable step: a rod end of staple " << move.which << " moved " << move.worst
            << " D in one step from t = " << state.time << " (limit " << guard_.max_displacement << "; reduce dt)";
        throw SimulationError(msg.str());
    }
}

void Integrator::commit(const Team& team, State& state, const Flow& flow, double t_new) {
    // By blocks of the user's order (each member writes its own cache lines of the state),
    // after the barrier of the move check (new_ is complete).
    const Box box = flow.box_at(t_new);
    const IndexRange own = team.share(static_cast<std::size_t>(state.size()));
    const auto& rank = forces_.rank();
    std::size_t u = own.begin;
#if STAPLES_HAVE_XSIMD
    // Blocks of staples: their slots' values copied in order by scalar loads (on AMD Zen 5
    // a gather instruction is slower than its loads one by one), then Box::wrap's
    // operations on vectors of them.
    static_assert(sizeof(Eigen::Vector2d) == 2 * sizeof(double));
    using simd::vdouble;
    constexpr std::size_t block = 8 * simd::width;
    const double shift = box.shift();
    double* points = state.position.data()->data();
    alignas(64) double bx[block], by[block];
    for (; u + block <= own.end; u += block) {
        for (std::size_t j = 0; j < block; ++j) {
            const std::uint32_t i = rank[u + j];
            bx[j] = new_.sx[i];
            by[j] = new_.sy[i];
            state.theta[u + j] = new_.theta[i];
        }
        for (std::size_t j = 0; j < block; j += simd::width) {
            vdouble x = vdouble(box.L) * vdouble::load_aligned(bx + j);
            vdouble y = vdouble(box.L) * vdouble::load_aligned(by + j);
            wrap_lanes(x, y, box.L, shift);
            simd::store_pairs(points + 2 * (u + j), x, y);
        }
    }
#endif
    for (; u < own.end; ++u) {
        const std::uint32_t i = rank[u];
        state.position[u] = box.wrap(Eigen::Vector2d(box.L * new_.sx[i], box.L * new_.sy[i]));
        state.theta[u] = new_.theta[i];
    }
}

void Integrator::commit_clock(State& state, const Flow& flow, double t_new) const {
    const Box box = flow.box_at(t_new);
    state.L = box.L;
    state.strain = box.strain;
    state.time = t_new;
}

AdaptiveAttempt Integrator::attempt(State& state, const Flow& flow, double h, double t_new,
                                    const AdaptiveControl& control) {
    const int n = state.size();
    const double t = state.time;
    resize(n);
    AdaptiveAttempt out;
    run_team(team_size(n), [&](const Team& team) {
        forces_.update(team, state.position, state.theta, state.box());
        // k1 is kept in internal order: a renewed order makes it useless.
        const bool have_k1 = k1_valid_ && k1_time_ == t && k1_order_ == forces_.order_version();
        begin(team, state);
        const IndexRange own = forces_.share(team);
        const auto& order = forces_.order();
        if (!have_k1) rates(team, s0_, flow, t, k1_, true, [](std::size_t, auto) {});
        // Skin cap: the fastest rod end (non-affine translation plus rotation) moves skin/2.
        const double L = state.L;
        const double reach = state.shape.reach;
        // The largest rod-end speed: each lane's maximum as std::max takes it (a NaN never
        // replaces a number), then theirs.
        double speed = 0.0;
#if STAPLES_HAVE_XSIMD
        simd::vdouble most(0.0);
#endif
        simd::over_lanes(own.begin, own.end, [&](std::size_t i, auto lanes) {
            using V = decltype(lanes);
            const V vx = load_at<V>(k1_.dsx.data() + i) - V(flow.shear_rate) * load_at<V>(s0_.sy.data() + i);
            const V vy = load_at<V>(k1_.dsy.data() + i);
            const V v = V(L) * simd::sqrt(vx * vx + vy * vy) + V(reach) * simd::abs(load_at<V>(k1_.dtheta.data() + i));
            if constexpr (std::is_same_v<V, double>) {
                speed = std::max(speed, v);
            } else {
#if STAPLES_HAVE_XSIMD
                most = simd::select(most < v, v, most);
#endif
            }
        });
#if STAPLES_HAVE_XSIMD
        alignas(64) double lanes[simd::width];
        most.store_aligned(lanes);
        for (const double v : lanes) speed = std::max(speed, v);
#endif
        speeds_[team.rank()] = speed;
        team.barrier();
        double fastest = 0.0;
        for (int r = 0; r < team.size(); ++r) fastest = std::max(fastest, speeds_[r]);
        const double h_skin = fastest > 0.0 ? 0.5 * control.skin / fastest : INFINITY;
        if (team.leader()) out.h_skin = h_skin;
        if (h > h_skin) return;  // the same decision on every thread

        simd::over_lanes(own.begin, own.end,
                         [&](std::size_t i, auto lanes) { euler_lanes<decltype(lanes)>(y1_, s0_, k1_, h, i); });
        rates(team, y1_, flow, t + h, k2_, false, [](std::size_t, auto) {});
        // The Heun result and its local error h/2 (k2 - k1) as a rod-end displacement,
        // squared into err2_ by user index: the sum below must not depend on the order.
        simd::over_lanes(own.begin, own.end, [&](std::size_t i, auto lanes) {
            using V = decltype(lanes);
            auto at = [&](const Rates& k, std::vector<double> Rates::*part) {
                return load_at<V>((k.*part).data() + i);
            };
            combine_lanes<V, Config, Rates>(new_, s0_, 0.5 * h, i,
                                            [&](auto part) { return at(k1_, part) + at(k2_, part); });
            const V ex = at(k2_, &Rates::dsx) - at(k1_, &Rates::dsx), ey = at(k2_, &Rates::dsy) - at(k1_, &Rates::dsy);
            const V e = V(0.5 * h) * (V(L) * simd::sqrt(ex * ex + ey * ey) +
                                      V(reach) * simd::abs(at(k2_, &Rates::dtheta) - at(k1_, &Rates::dtheta)));
            if constexpr (std::is_same_v<V, double>) {
                err2_[order[i]] = e * e;
            } else {
                alignas(64) double e2[simd::width];
                (e * e).store_aligned(e2);
                for (std::size_t j = 0; j < static_cast<std::size_t>(simd::width); ++j) err2_[order[i + j]] = e2[j];
            }
        });
        const Move m = largest_move(team, state, flow, h);  // its barrier completes err2_
        // Root mean square over staples (as in Hairer's codes): a few contacts passing
        // through the kink at parallel axes (docs/physics.md) have an error linear in h that no
        // step size removes, and a max norm would let them pin the step of the whole
        // packing. The skin cap and the step guard still bound every single staple. Every
        // thread sums in the user's order: the same bits for any team and internal order.
        double err = 0.0;
        for (int i = 0; i < n; ++i) err += err2_[static_cast<std::size_t>(i)];
        err = std::sqrt(err / std::max(n, 1));
        if (!std::isfinite(err)) err = INFINITY;
        const double error = err / control.tolerance;
        const bool accept = !(error > 1.0) && m.worst <= guard_.max_displacement;
        if (team.leader()) {
            out.error = error;
            out.accepted = accept;
        }
        if (accept) commit(team, state, flow, t_new);
    });
    if (h > out.h_skin) out.error = INFINITY;
    if (out.accepted) {
        k1_valid_ = false;
        commit_clock(state, flow, t_new);
    } else {
        k1_valid_ = true;
        k1_time_ = t;
        k1_order_ = forces_.order_version();
    }
    return out;
}

}  // namespace staples
