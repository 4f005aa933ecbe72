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

void Integrator::rates(const std::vector<Eigen::Vector2d>& scaled, const std::vector<double>& theta,
                       const Flow& flow, double t, Rates& out) {
    const Box box = flow.box_at(t);
    const int n = static_cast<int>(scaled.size());
    real_.resize(n);
    for (int i = 0; i < n; ++i) real_[i] = box.L * scaled[i];
    forces_.evaluate(real_, theta, box, work_forces_);
    out.ds.resize(n);
    out.dtheta.resize(n);
    const StapleShape& shape = forces_.shape();
    const double inv_L = 1.0 / box.L;
    const double inv_I = 1.0 / shape.moment;
    const double gdot = flow.shear_rate;
#pragma omp parallel for schedule(static) if (n >= parallel_min_staples)
    for (int i = 0; i < n; ++i) {
        // r-dot = F - epsilon r + gamma-dot y x-hat; with s = r/L the compression is exact.
        out.ds[i] = work_forces_.force[i] * inv_L;
        out.ds[i].x() += gdot * scaled[i].y();
        out.dtheta[i] = work_forces_.torque[i] * inv_I;
        if (gdot != 0.0) out.dtheta[i] -= gdot * shape.rotation_factor(theta[i]);
    }
}

void Integrator::step(State& state, const Flow& flow, double h, double t_new) {
    const int n = state.size();
    const double t = state.time;
    s0_.resize(n);
    for (int i = 0; i < n; ++i) s0_[i] = state.position[i] / state.L;
    const std::vector<double>& th0 = state.theta;
    s1_.resize(n);
    th1_.resize(n);

    // y1 = y0 + c * k, into s1_/th1_.
    auto advance = [&](const Rates& k, double c) {
        for (int i = 0; i < n; ++i) {
            s1_[i] = s0_[i] + c * k.ds[i];
            th1_[i] = th0[i] + c * k.dtheta[i];
        }
    };

    s_new_.resize(n);
    th_new_.resize(n);
    std::vector<Eigen::Vector2d>& s_new = s_new_;
    std::vector<double>& th_new = th_new_;
    rates(s0_, th0, flow, t, k1_);
    switch (method_) {
        case Method::euler:
            for (int i = 0; i < n; ++i) {
                s_new[i] = s0_[i] + h * k1_.ds[i];
                th_new[i] = th0[i] + h * k1_.dtheta[i];
            }
            break;
        case Method::heun:
        case Method::heun_adaptive:
            advance(k1_, h);
            rates(s1_, th1_, flow, t + h, k2_);
            for (int i = 0; i < n; ++i) {
                s_new[i] = s0_[i] + 0.5 * h * (k1_.ds[i] + k2_.ds[i]);
                th_new[i] = th0[i] + 0.5 * h * (k1_.dtheta[i] + k2_.dtheta[i]);
            }
            break;
        case Method::rk4:
            advance(k1_, 0.5 * h);
            rates(s1_, th1_, flow, t + 0.5 * h, k2_);
            advance(k2_, 0.5 * h);
            rates(s1_, th1_, flow, t + 0.5 * h, k3_);
            advance(k3_, h);
            rates(s1_, th1_, flow, t + h, k4_);
            for (int i = 0; i < n; ++i) {
                s_new[i] = s0_[i] + (h / 6) * (k1_.ds[i] + 2 * k2_.ds[i] + 2 * k3_.ds[i] + k4_.ds[i]);
                th_new[i] = th0[i] + (h / 6) * (k1_.dtheta[i] + 2 * k2_.dtheta[i] + 2 * k3_.dtheta[i] + k4_.dtheta[i]);
            }
            break;
    }

    k1_valid_ = false;
    commit(state, flow, h, t_new, s_new, th_new);
}

double Integrator::largest_move(const State& state, const Flow& flow, double h,
                                const std::vector<Eigen::Vector2d>& s_new,
                                const std::vector<double>& th_new, int& which) const {
    const int n = state.size();
    const double L = flow.box_at(state.time + h).L;
    double worst = 0.0;
    which = -1;
    for (int i = 0; i < n; ++i) {
        if (!std::isfinite(s_new[i].x()) || !std::isfinite(s_new[i].y()) || !std::isfinite(th_new[i])) {
            which = i;
            return INFINITY;
        }
        // The affine background flow is exact; only the motion relative to it is bounded.
        Eigen::Vector2d affine = s0_[i];
        affine.x() += h * flow.shear_rate * s0_[i].y();
        const double shift = L * (s_new[i] - affine).norm();
        const double turn = std::abs(th_new[i] - state.theta[i]);
        // 2 |sin(x/2)| <= |x|: the sine only for a staple that may be the new worst.
        if (shift + turn * state.shape.reach <= worst) continue;
        const double moved = shift + 2.0 * std::abs(std::sin(0.5 * turn)) * state.shape.reach;
        if (moved > worst) { worst = moved; which = i; }
    }
    return worst;
}

void Integrator::commit(State& state, const Flow& flow, double h, double t_new,
                        const std::vector<Eigen::Vector2d>& s_new, const std::vector<double>& th_new) {
    const int n = state.size();
    int worst_i = -1;
    const double worst = largest_move(state, flow, h, s_new, th_new, worst_i);
    if (!std::isfinite(worst)) {
        std::ostringstream msg;
        msg << "non-finite position or angle of staple " << worst_i << " in the step from t = " << state.time;
        throw SimulationError(msg.str());
    }
    if (worst > guard_.max_displacement) {
        std::ostringstream msg;
        msg << "unstable step: a rod end of staple " << worst_i << " moved " << worst
            << " D in one step from t = " << state.time << " (limit " << guard_.max_displacement
            << "; reduce dt)";
        throw SimulationError(msg.str());
    }
    const Box box = flow.box_at(t_new);
    for (int i = 0; i < n; ++i) {
        state.position[i] = box.wrap(box.L * s_new[i]);
        state.theta[i] = th_new[i];
    }
    state.L = box.L;
    state.strain = box.strain;
    state.time = t_new;
}

AdaptiveAttempt Integrator::attempt(State& state, const Flow& flow, double h, double t_new,
                                    const AdaptiveControl& control) {
    const int n = state.size();
    const double t = state.time;
    s0_.resize(n);
    for (int i = 0; i < n; ++i) s0_[i] = state.position[i] / state.L;
    const std::vector<double>& th0 = state.theta;
    if (!k1_valid_ || k1_time_ != t) rates(s0_, th0, flow, t, k1_);
    k1_valid_ = true;
    k1_time_ = t;

    AdaptiveAttempt out;
    // Skin cap: the fastest rod end (non-affine translation plus rotation) moves skin/2.
    const double L = state.L;
    const double reach = state.shape.reach;
    double speed = 0.0;
    for (int i = 0; i < n; ++i) {
        Eigen::Vector2d v = k1_.ds[i];
        v.x() -= flow.shear_rate * s0_[i].y();
        speed = std::max(speed, L * v.norm() + reach * std::abs(k1_.dtheta[i]));
    }
    out.h_skin = speed > 0.0 ? 0.5 * control.skin / speed : INFINITY;
    if (h > out.h_skin) {
        out.error = INFINITY;
        return out;
    }

    s1_.resize(n);
    th1_.resize(n);
    for (int i = 0; i < n; ++i) {
        s1_[i] = s0_[i] + h * k1_.ds[i];
        th1_[i] = th0[i] + h * k1_.dtheta[i];
    }
    rates(s1_, th1_, flow, t + h, k2_);
    s_new_.resize(n);
    th_new_.resize(n);
    double err = 0.0;
    for (int i = 0; i < n; ++i) {
        s_new_[i] = s0_[i] + 0.5 * h * (k1_.ds[i] + k2_.ds[i]);
        th_new_[i] = th0[i] + 0.5 * h * (k1_.dtheta[i] + k2_.dtheta[i]);
        // Heun minus Euler: h/2 (k2 - k1), as a rod-end displacement.
        const double e = 0.5 * h * (L * (k2_.ds[i] - k1_.ds[i]).norm() + reach * std::abs(k2_.dtheta[i] - k1_.dtheta[i]));
        err += e * e;
    }
    // Root mean square over staples (as in Hairer's codes): a few contacts passing through
    // the kink at parallel axes (MODEL.md) have an error linear in h that no step size
    // removes, and a max norm would let them pin the step of the whole packing. The skin
    // cap and the step guard still bound every single staple.
    err = std::sqrt(err / std::max(n, 1));
    if (!std::isfinite(err)) err = INFINITY;
    out.error = err / control.tolerance;
    int which = -1;
    const double moved = largest_move(state, flow, h, s_new_, th_new_, which);
    if (out.error > 1.0 || !(moved <= guard_.max_displacement)) return out;
    out.accepted = true;
    k1_valid_ = false;
    commit(state, flow, h, t_new, s_new_, th_new_);
    return out;
}

}  // namespace staples
