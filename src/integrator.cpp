#include "integrator.hpp"

#include "error.hpp"

#include <cmath>
#include <sstream>

namespace staples {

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
    if (text == "euler") { out = Method::euler; return true; }
    if (text == "heun") { out = Method::heun; return true; }
    if (text == "rk4") { out = Method::rk4; return true; }
    if (text == "heun_adaptive") { out = Method::heun_adaptive; return true; }
    return false;
}

int evaluations_per_step(Method method) {
    return method == Method::euler ? 1 : method == Method::rk4 ? 4 : 2;
}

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
    const IndexRange own = forces_.share(team);
    const auto& order = forces_.order();
    for (std::size_t k = own.begin; k < own.end; ++k) {
        const std::uint32_t u = order[k];
        s0_.sx[k] = state.position[u].x() / state.L;
        s0_.sy[k] = state.position[u].y() / state.L;
        s0_.theta[k] = state.theta[u];
    }
}

void Integrator::rates(const Team& team, const Config& c, const Flow& flow, double t, Rates& out, bool checked) {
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
    for (std::size_t k = own.begin; k < own.end; ++k) {
        // r-dot = F - epsilon r + gamma-dot y x-hat; with s = r/L the compression is exact.
        out.dsx[k] = work_forces_.fx[k] * inv_L + gdot * c.sy[k];
        out.dsy[k] = work_forces_.fy[k] * inv_L;
        // theta-dot = tau / I - gamma-dot f(theta), f = (1 - C cos 2 theta) / 2.
        out.dtheta[k] = work_forces_.torque[k] * inv_I;
        if (gdot != 0.0) out.dtheta[k] -= gdot * (0.5 * (1.0 - C * (cs[k] * cs[k] - sn[k] * sn[k])));
    }
}

void Integrator::advance(const Team& team, const Rates& k, double h) {
    const IndexRange own = forces_.share(team);
    for (std::size_t i = own.begin; i < own.end; ++i) {
        y1_.sx[i] = s0_.sx[i] + h * k.dsx[i];
        y1_.sy[i] = s0_.sy[i] + h * k.dsy[i];
        y1_.theta[i] = s0_.theta[i] + h * k.dtheta[i];
    }
}

void Integrator::step(State& state, const Flow& flow, double h, double t_new) {
    const int n = state.size();
    const double t = state.time;
    resize(n);
    Move move;
    run_team(team_size(n), [&](const Team& team) {
        forces_.update(team, state.position, state.theta, state.box());
        begin(team, state);
        const IndexRange own = forces_.share(team);
        rates(team, s0_, flow, t, k1_, true);
        switch (method_) {
            case Method::euler:
                for (std::size_t i = own.begin; i < own.end; ++i) {
                    new_.sx[i] = s0_.sx[i] + h * k1_.dsx[i];
                    new_.sy[i] = s0_.sy[i] + h * k1_.dsy[i];
                    new_.theta[i] = s0_.theta[i] + h * k1_.dtheta[i];
                }
                break;
            case Method::heun:
            case Method::heun_adaptive:
                advance(team, k1_, h);
                rates(team, y1_, flow, t + h, k2_);
                for (std::size_t i = own.begin; i < own.end; ++i) {
                    new_.sx[i] = s0_.sx[i] + 0.5 * h * (k1_.dsx[i] + k2_.dsx[i]);
                    new_.sy[i] = s0_.sy[i] + 0.5 * h * (k1_.dsy[i] + k2_.dsy[i]);
                    new_.theta[i] = s0_.theta[i] + 0.5 * h * (k1_.dtheta[i] + k2_.dtheta[i]);
                }
                break;
            case Method::rk4:
                advance(team, k1_, 0.5 * h);
                rates(team, y1_, flow, t + 0.5 * h, k2_);
                advance(team, k2_, 0.5 * h);
                rates(team, y1_, flow, t + 0.5 * h, k3_);
                advance(team, k3_, h);
                rates(team, y1_, flow, t + h, k4_);
                for (std::size_t i = own.begin; i < own.end; ++i) {
                    const double w = h / 6;
                    new_.sx[i] = s0_.sx[i] + w * (k1_.dsx[i] + 2 * k2_.dsx[i] + 2 * k3_.dsx[i] + k4_.dsx[i]);
                    new_.sy[i] = s0_.sy[i] + w * (k1_.dsy[i] + 2 * k2_.dsy[i] + 2 * k3_.dsy[i] + k4_.dsy[i]);
                    new_.theta[i] = s0_.theta[i] + w * (k1_.dtheta[i] + 2 * k2_.dtheta[i] + 2 * k3_.dtheta[i] + k4_.dtheta[i]);
                }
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
    const auto& order = forces_.order();
    const double L = flow.box_at(state.time + h).L;
    const double reach = state.shape.reach;
    // Ties go to the lower user index, so that the staple named does not depend on the
    // split of the work.
    auto worse = [](const Move& a, const Move& b) {
        return a.worst > b.worst || (a.worst == b.worst && a.which >= 0 && (b.which < 0 || a.which < b.which));
    };
    Move m;
    for (std::size_t i = own.begin; i < own.end; ++i) {
        const long u = static_cast<long>(order[i]);
        if (!std::isfinite(new_.sx[i]) || !std::isfinite(new_.sy[i]) || !std::isfinite(new_.theta[i])) {
            const Move bad{INFINITY, u};
            if (worse(bad, m)) m = bad;
            continue;
        }
        // The affine background flow is exact; only the motion relative to it is bounded.
        const double ax = s0_.sx[i] + h * flow.shear_rate * s0_.sy[i];
        const double dx = new_.sx[i] - ax, dy = new_.sy[i] - s0_.sy[i];
        const double shift = L * std::sqrt(dx * dx + dy * dy);
        const double turn = std::abs(new_.theta[i] - s0_.theta[i]);
        // 2 |sin(x/2)| <= |x|: the sine only for a staple that may be the new worst.
        if (shift + turn * reach < m.worst) continue;
        const Move here{shift + 2.0 * std::abs(std::sin(0.5 * turn)) * reach, u};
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
    for (std::size_t u = own.begin; u < own.end; ++u) {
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
        if (!have_k1) rates(team, s0_, flow, t, k1_, true);
        // Skin cap: the fastest rod end (non-affine translation plus rotation) moves skin/2.
        const double L = state.L;
        const double reach = state.shape.reach;
        double speed = 0.0;
        for (std::size_t i = own.begin; i < own.end; ++i) {
            const double vx = k1_.dsx[i] - flow.shear_rate * s0_.sy[i], vy = k1_.dsy[i];
            speed = std::max(speed, L * std::sqrt(vx * vx + vy * vy) + reach * std::abs(k1_.dtheta[i]));
        }
        speeds_[team.rank()] = speed;
        team.barrier();
        double fastest = 0.0;
        for (int r = 0; r < team.size(); ++r) fastest = std::max(fastest, speeds_[r]);
        const double h_skin = fastest > 0.0 ? 0.5 * control.skin / fastest : INFINITY;
        if (team.leader()) out.h_skin = h_skin;
        if (h > h_skin) return;  // the same decision on every thread

        advance(team, k1_, h);
        rates(team, y1_, flow, t + h, k2_);
        for (std::size_t i = own.begin; i < own.end; ++i) {
            new_.sx[i] = s0_.sx[i] + 0.5 * h * (k1_.dsx[i] + k2_.dsx[i]);
            new_.sy[i] = s0_.sy[i] + 0.5 * h * (k1_.dsy[i] + k2_.dsy[i]);
            new_.theta[i] = s0_.theta[i] + 0.5 * h * (k1_.dtheta[i] + k2_.dtheta[i]);
            // Heun minus Euler: h/2 (k2 - k1), as a rod-end displacement.
            const double ex = k2_.dsx[i] - k1_.dsx[i], ey = k2_.dsy[i] - k1_.dsy[i];
            const double e = 0.5 * h * (L * std::sqrt(ex * ex + ey * ey) + reach * std::abs(k2_.dtheta[i] - k1_.dtheta[i]));
            err2_[order[i]] = e * e;  // by user index: the sum below must not depend on the order
        }
        const Move m = largest_move(team, state, flow, h);  // its barrier completes err2_
        // Root mean square over staples (as in Hairer's codes): a few contacts passing
        // through the kink at parallel axes (MODEL.md) have an error linear in h that no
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
