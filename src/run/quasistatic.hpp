#pragma once
/// \file quasistatic.hpp
/// Quasistatic jamming (docs/physics.md, "Quasistatic jamming"): affine compression by
/// steps of φ, each followed by a FIRE minimisation, and a bisection on φ for the point
/// where a minimised state first keeps a finite energy (O'Hern, Silbert, Liu & Nagel,
/// PRE 68, 011306, 2003). Every trial starts from the densest unjammed state found so
/// far, so the history of the final state is one of compression only, and the jammed
/// end of the final bracket is always a compression of its unjammed end: where the
/// jammed end came from an earlier unjammed state, its φ is tried again from the latest
/// one, and the search goes on upwards if that trial stays unjammed.

#include "forces.hpp"
#include "minimize.hpp"
#include "rattlers.hpp"
#include "state.hpp"

#include <atomic>
#include <functional>
#include <optional>
#include <vector>

namespace staples {

/// The protocol's parameters (a quasistatic [[stage]]).
struct QuasistaticSettings {
    double phi_step = 1e-2;       ///< Δφ of the compression steps before the first jammed state
    double phi_tolerance = 1e-5;  ///< the bisection stops when φ_hi − φ_lo is at most this
    double phi_max = 0.95;        ///< no jammed state up to here: the search stops (not found)
    int dof = 3;                  ///< degrees of freedom per particle, for rattlers
};

/// One minimised state and what it shows.
struct QuasistaticTrial {
    int index = 0;  ///< 0: the starting state, minimised
    int from = -1;  ///< the trial whose minimised state this one was scaled from (-1: the start)
    double phi = 0.0;
    bool jammed = false;  ///< E/N >= the minimiser's energy_tolerance after minimising
    FireResult fire;
    double energy = 0.0;    ///< E/N
    double pressure = 0.0;  ///< p
    Eigen::Matrix2d stress = Eigen::Matrix2d::Zero();
    double z = 0.0;            ///< <z> of all particles
    RattlerAnalysis rattlers;  ///< and without rattlers
    long contacts = 0;
    long crossings = 0;
    double max_overlap = 0.0;
    double phi_lo = 0.0;  ///< the bracket after this trial (phi_hi: NaN until a jammed state is found;
    double phi_hi = 0.0;  ///< phi_lo: NaN while no unjammed state is known)
};

/// The measurements of a state from its contact report (no minimisation): phi, E/N,
/// jammed (E/N >= energy_tolerance), p, stress, <z>, rattlers (dof), contacts.
QuasistaticTrial measure_state(const State& state, const ContactReport& rep, double energy_tolerance, int dof);

/// Minimises `state` and describes it (`index` and φ bracket left to the caller).
QuasistaticTrial minimise_and_measure(State& state, ForceField& forces, const FireSettings& fire, int dof,
                                      const std::atomic<bool>* stop = nullptr);

/// Moves every position affinely so that the box reaches packing fraction `phi` (the
/// angles, strain and time stay).
void scale_to_packing_fraction(State& state, double phi);

/// What the search found.
struct QuasistaticResult {
    bool found = false;  ///< a jammed and an unjammed state within phi_tolerance
    bool interrupted = false;
    std::string message;                    ///< why nothing was found
    std::optional<State> jammed, unjammed;  ///< the bracket's states: φ_hi (= φ_J) and φ_lo
    std::optional<QuasistaticTrial> at_jamming, below_jamming;
    std::vector<QuasistaticTrial> trials;
    long iterations = 0;  ///< FIRE steps of all trials
    /// φ_J: the least φ at which a minimised state was found jammed.
    double phi_jamming() const { return at_jamming ? at_jamming->phi : NAN; }
};

/// Runs the search from `start` (minimised first; a start that is jammed is decompressed
/// by phi_step until it is not). `on_trial` sees each minimised state as it comes.
QuasistaticResult quasistatic_jamming(const State& start, ForceField& forces, const FireSettings& fire,
                                      const QuasistaticSettings& settings,
                                      const std::function<void(const QuasistaticTrial&, const State&)>& on_trial = {},
                                      const std::atomic<bool>* stop = nullptr);

}  // namespace staples
