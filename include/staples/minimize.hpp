#pragma once
/// \file minimize.hpp
/// FIRE energy minimisation (Bitzek, Koskinen, Gähler, Moseler & Gumbsch, PRL 97,
/// 170201, 2006, with the semi-implicit Euler step and the half-step correction of
/// Guénolé et al., Comput. Mater. Sci. 175, 109584, 2020) of the elastic contact energy
/// over every particle's position and angle, at a fixed box (docs/physics.md, "Energy
/// minimisation").
///
/// The generalised coordinates of particle i are (x_i, y_i, ℓ θ_i) with ℓ = √I, I the
/// shape's moment constant (a length squared), so that all three carry a length and
/// their generalised forces (F_x, F_y, τ/ℓ) a force. FIRE's fictitious dynamics then
/// has unit mass and moment of inertia I, the same ratio of rotational to translational
/// mobility as the overdamped equations of motion (θ̇ = τ/I, ṙ = F).
///
/// It is written against the force field's interface alone (forces and torques from
/// ForceField::evaluate, the energy from ForceField::report), so it works for any shape
/// the force field handles.

#include "state.hpp"

#include <atomic>
#include <string>

namespace staples {

class ForceField;      ///< forces.hpp
struct ContactReport;  ///< forces.hpp

/// FIRE's parameters and stopping rules (the [minimizer] table of a scene).
struct FireSettings {
    double dt = 0.02;          ///< first step (time units of the fictitious dynamics)
    double dt_max = 0.2;       ///< largest step
    double dt_min = 2e-3;      ///< the step is never cut below this (see docs/physics.md: kinks)
    double alpha_start = 0.1;  ///< FIRE's mixing parameter after a restart
    double f_alpha = 0.99;     ///< alpha shrinks by this after each downhill step past n_min
    double f_inc = 1.1;        ///< dt grows by this after each downhill step past n_min
    double f_dec = 0.5;        ///< dt shrinks by this at an uphill step (P <= 0)
    int n_min = 5;             ///< downhill steps before dt may grow (and before dt may shrink at the start)
    double max_move = 0.1;     ///< D: largest move of any rod end in one step (the step is scaled down)
    /// Stop when max_i sqrt(|F_i|^2 + (tau_i/l)^2) is below this (force units, per particle).
    double force_tolerance = 1e-12;
    /// Stop when E/N is below this: the energy counts as zero (the state is unjammed).
    double energy_tolerance = 1e-16;
    /// Stop when |E(n) - E(n - check_every)| / N is below this (energy per particle).
    double energy_change_tolerance = 1e-24;
    int check_every = 50;           ///< iterations between energy evaluations
    long max_iterations = 1000000;  ///< stop after this many iterations (reported as such)
};

/// Why a minimisation stopped.
enum class FireStop {
    force,           ///< the largest generalised force fell below force_tolerance
    zero_energy,     ///< E/N fell below energy_tolerance (unjammed)
    energy_change,   ///< the energy per particle stopped changing (energy_change_tolerance)
    max_iterations,  ///< max_iterations reached
    interrupted,     ///< the stop flag was set
};
/// "force", "zero_energy", "energy_change", "max_iterations" or "interrupted".
std::string to_string(FireStop stop);

/// What a minimisation did.
struct FireResult {
    FireStop stop = FireStop::force;  ///< why it stopped
    long iterations = 0;              ///< FIRE steps taken
    long evaluations = 0;             ///< force evaluations (one per step, and the first)
    long energy_checks = 0;           ///< contact passes for the energy
    long restarts = 0;                ///< uphill steps (P <= 0) after which the velocities were zeroed
    double energy = 0.0;              ///< total elastic energy at the end
    double residual = 0.0;            ///< max_i sqrt(|F_i|^2 + (tau_i/l)^2) at the end
    double dt = 0.0;                  ///< the step FIRE had reached
    /// E/N at the end.
    double energy_per_particle(int N) const { return N > 0 ? energy / N : 0.0; }
};

/// The length ℓ = √I that turns an angle into a generalised coordinate (0: the shape's
/// rotations carry no moment and are not minimised over).
double rotation_length(const StapleShape& shape);

/// Per-particle residual max_i sqrt(|F_i|^2 + (tau_i/l)^2) of forces and torques.
double force_residual(const std::vector<Eigen::Vector2d>& force, const std::vector<double>& torque, double l);

/// Minimises the elastic energy of `state` at its box and strain, moving positions and
/// angles (time unchanged; positions wrapped on return). `stop` (a signal flag) ends it
/// early with FireStop::interrupted. The contact report of the final state goes to
/// `final_report` when given.
FireResult fire_minimize(State& state, ForceField& forces, const FireSettings& settings,
                         const std::atomic<bool>* stop = nullptr, ContactReport* final_report = nullptr);

}  // namespace staples
