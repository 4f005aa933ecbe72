#include "minimize.hpp"

#include "forces.hpp"

#include <algorithm>
#include <cmath>

namespace staples {

std::string to_string(FireStop stop) {
    switch (stop) {
        case FireStop::force: return "force";
        case FireStop::zero_energy: return "zero_energy";
        case FireStop::energy_change: return "energy_change";
        case FireStop::max_iterations: return "max_iterations";
        case FireStop::interrupted: return "interrupted";
    }
    return "unknown";
}

double rotation_length(const StapleShape& shape) { return shape.moment > 0 ? std::sqrt(shape.moment) : 0.0; }

double force_residual(const std::vector<Eigen::Vector2d>& force, const std::vector<double>& torque, double l) {
    double most = 0.0;
    const double inv_l = l > 0 ? 1.0 / l : 0.0;
    for (std::size_t i = 0; i < force.size(); ++i) {
        const double t = torque[i] * inv_l;
        most = std::max(most, force[i].squaredNorm() + t * t);
    }
    return std::sqrt(most);
}

namespace {

// FIRE's velocities of the generalised coordinates (x, y, l theta), its step and mixing.
struct FireMotion {
    std::vector<double> vx, vy, vw;
    double dt = 0.0, alpha = 0.0;
    long downhill = 0;
    double last_energy = NAN;
};

// The stopping rules, on the configuration reached after `it` steps: true when one holds
// (res.stop says which). Sets res.residual and res.iterations.
bool fire_stops(long it, const Forces& f, double inv_l, const State& state, ForceField& forces, const Box& box,
                const FireSettings& fs, const std::atomic<bool>* stop, FireMotion& m, FireResult& res) {
    const int n = state.size();
    double most = 0.0;
    for (int i = 0; i < n; ++i) {
        const double t = f.torque[i] * inv_l;
        most = std::max(most, f.force[i].squaredNorm() + t * t);
    }
    res.residual = std::sqrt(most);
    res.iterations = it;
    bool stopped = false;
    if (res.residual < fs.force_tolerance) {
        res.stop = FireStop::force;
        stopped = true;
    } else if (it > 0 && it % fs.check_every == 0) {
        const double E = forces.report(state.position, state.theta, box).energy;
        ++res.energy_checks;
        if (E / n < fs.energy_tolerance) {
            res.stop = FireStop::zero_energy;
            stopped = true;
        } else if (std::abs(E - m.last_energy) / n < fs.energy_change_tolerance) {
            res.stop = FireStop::energy_change;
            stopped = true;
        }
        m.last_energy = E;
    }
    if (!stopped && it >= fs.max_iterations) {
        res.stop = FireStop::max_iterations;
        stopped = true;
    }
    if (!stopped && stop && stop->load()) {
        res.stop = FireStop::interrupted;
        stopped = true;
    }
    return stopped;
}

// FIRE: the power P = F . v of the translations decides between speeding up and a
// restart. A rotation whose torque opposes it is stopped on its own: the energy has a
// kink in the angle where two overlapping rods are parallel, the torque flips sign
// across it, and a global restart at every flip would stall the whole system
// (docs/physics.md, "Energy minimisation").
void fire_adapt(long it, const Forces& f, double inv_l, State& state, const FireSettings& fs, FireMotion& m,
                FireResult& res) {
    const int n = state.size();
    double P = 0.0;
    for (int i = 0; i < n; ++i) P += f.force[i].x() * m.vx[i] + f.force[i].y() * m.vy[i];
    for (int i = 0; i < n; ++i)
        if (f.torque[i] * m.vw[i] < 0) m.vw[i] = 0.0;
    if (P > 0) {
        ++m.downhill;
        if (m.downhill > fs.n_min) {
            m.dt = std::min(m.dt * fs.f_inc, fs.dt_max);
            m.alpha *= fs.f_alpha;
        }
        return;
    }
    m.downhill = 0;
    // No step cut in the first n_min steps, where P = 0 only because v = 0.
    if (it >= fs.n_min) {
        m.dt = std::max(m.dt * fs.f_dec, fs.dt_min);
        ++res.restarts;
        // Half a step back along the velocity that went uphill (FIRE 2.0).
        for (int i = 0; i < n; ++i) {
            state.position[i].x() -= 0.5 * m.dt * m.vx[i];
            state.position[i].y() -= 0.5 * m.dt * m.vy[i];
            state.theta[i] -= 0.5 * m.dt * m.vw[i] * inv_l;
        }
    }
    m.alpha = fs.alpha_start;
    std::fill(m.vx.begin(), m.vx.end(), 0.0);
    std::fill(m.vy.begin(), m.vy.end(), 0.0);
    std::fill(m.vw.begin(), m.vw.end(), 0.0);
}

// Semi-implicit Euler: kick, mix the velocity towards the force, drift (the largest
// rod-end move of the step, |dr| + |dtheta| reach, at most max_move).
void fire_move(const Forces& f, double inv_l, State& state, const FireSettings& fs, FireMotion& m) {
    const int n = state.size();
    const double dt = m.dt, alpha = m.alpha, reach = state.shape.reach;
    std::vector<double>&vx = m.vx, &vy = m.vy, &vw = m.vw;
    double vv = 0.0, ff = 0.0;
    for (int i = 0; i < n; ++i) {
        vx[i] += dt * f.force[i].x();
        vy[i] += dt * f.force[i].y();
        vw[i] += dt * f.torque[i] * inv_l;
        const double t = f.torque[i] * inv_l;
        vv += vx[i] * vx[i] + vy[i] * vy[i] + vw[i] * vw[i];
        ff += f.force[i].squaredNorm() + t * t;
    }
    if (ff > 0) {
        const double mix = alpha * std::sqrt(vv / ff);
        for (int i = 0; i < n; ++i) {
            vx[i] = (1 - alpha) * vx[i] + mix * f.force[i].x();
            vy[i] = (1 - alpha) * vy[i] + mix * f.force[i].y();
            vw[i] = (1 - alpha) * vw[i] + mix * f.torque[i] * inv_l;
        }
    }
    double move = 0.0;
    for (int i = 0; i < n; ++i)
        move = std::max(move, dt * (std::hypot(vx[i], vy[i]) + std::abs(vw[i]) * inv_l * reach));
    const double h = move > fs.max_move ? dt * fs.max_move / move : dt;
    for (int i = 0; i < n; ++i) {
        state.position[i].x() += h * vx[i];
        state.position[i].y() += h * vy[i];
        state.theta[i] += h * vw[i] * inv_l;
    }
}

}  // namespace

FireResult fire_minimize(State& state, ForceField& forces, const FireSettings& fs, const std::atomic<bool>* stop,
                         ContactReport* final_report) {
    const int n = state.size();
    const double l = rotation_length(state.shape);
    const double inv_l = l > 0 ? 1.0 / l : 0.0;
    const Box box = state.box();
    FireResult res;
    if (n == 0) return res;

    FireMotion m;
    m.vx.assign(n, 0.0);
    m.vy.assign(n, 0.0);
    m.vw.assign(n, 0.0);
    m.dt = fs.dt;
    m.alpha = fs.alpha_start;
    Forces f;
    forces.evaluate(state.position, state.theta, box, f);
    ++res.evaluations;
    for (long it = 0; !fire_stops(it, f, inv_l, state, forces, box, fs, stop, m, res); ++it) {
        fire_adapt(it, f, inv_l, state, fs, m, res);
        fire_move(f, inv_l, state, fs, m);
        forces.evaluate(state.position, state.theta, box, f);
        ++res.evaluations;
    }
    res.dt = m.dt;
    state.wrap_positions();  // the force field takes wrapped and unwrapped positions alike
    ContactReport rep = forces.report(state.position, state.theta, box);
    res.energy = rep.energy;
    if (final_report) *final_report = std::move(rep);
    return res;
}

}  // namespace staples
