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
    }
    return "?";
}

bool parse_method(const std::string& text, Method& out) {
    if (text == "euler") { out = Method::euler; return true; }
    if (text == "heun") { out = Method::heun; return true; }
    if (text == "rk4") { out = Method::rk4; return true; }
    return false;
}

int evaluations_per_step(Method method) {
    return method == Method::euler ? 1 : method == Method::heun ? 2 : 4;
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
        out.dtheta[i] = work_forces_.torque[i] * inv_I - gdot * shape.rotation_factor(theta[i]);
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

    std::vector<Eigen::Vector2d> s_new(n);
    std::vector<double> th_new(n);
    rates(s0_, th0, flow, t, k1_);
    switch (method_) {
        case Method::euler:
            for (int i = 0; i < n; ++i) {
                s_new[i] = s0_[i] + h * k1_.ds[i];
                th_new[i] = th0[i] + h * k1_.dtheta[i];
            }
            break;
        case Method::heun:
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

    const Box box = flow.box_at(t_new);
    double worst = 0.0;
    int worst_i = -1;
    for (int i = 0; i < n; ++i) {
        if (!std::isfinite(s_new[i].x()) || !std::isfinite(s_new[i].y()) || !std::isfinite(th_new[i])) {
            std::ostringstream msg;
            msg << "non-finite position or angle of staple " << i << " in the step from t = " << t;
            throw SimulationError(msg.str());
        }
        // The affine background flow is exact; only the motion relative to it is bounded.
        Eigen::Vector2d affine = s0_[i];
        affine.x() += h * flow.shear_rate * s0_[i].y();
        const double moved = box.L * (s_new[i] - affine).norm() +
                             2.0 * std::abs(std::sin(0.5 * (th_new[i] - th0[i]))) * state.shape.reach;
        if (moved > worst) { worst = moved; worst_i = i; }
    }
    if (worst > guard_.max_displacement) {
        std::ostringstream msg;
        msg << "unstable step: a rod end of staple " << worst_i << " moved " << worst
            << " D in one step from t = " << t << " (limit " << guard_.max_displacement
            << "; reduce dt)";
        throw SimulationError(msg.str());
    }
    for (int i = 0; i < n; ++i) {
        state.position[i] = box.wrap(box.L * s_new[i]);
        state.theta[i] = th_new[i];
    }
    state.L = box.L;
    state.strain = box.strain;
    state.time = t_new;
}

}  // namespace staples
