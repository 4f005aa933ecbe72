#include "quasistatic.hpp"

#include <cmath>
#include <sstream>

namespace staples {

void scale_to_packing_fraction(State& state, double phi) {
    const double L = state.shape.box_side(state.size(), phi);
    const double s = L / state.L;
    for (auto& r : state.position) r *= s;
    state.L = L;
}

QuasistaticTrial measure_state(const State& state, const ContactReport& rep, double energy_tolerance, int dof) {
    QuasistaticTrial t;
    const int n = state.size();
    t.phi = state.packing_fraction();
    t.energy = n > 0 ? rep.energy / n : 0.0;
    t.jammed = t.energy >= energy_tolerance;
    t.pressure = rep.pressure();
    t.stress = rep.stress;
    t.z = rep.mean_contact_number();
    t.rattlers = remove_rattlers(rep, dof);
    t.contacts = static_cast<long>(rep.contacts.size());
    t.crossings = rep.crossings;
    t.max_overlap = rep.max_overlap;
    return t;
}

QuasistaticTrial minimise_and_measure(State& state, ForceField& forces, const FireSettings& fire, int dof,
                                      const std::atomic<bool>* stop) {
    ContactReport rep;
    const FireResult result = fire_minimize(state, forces, fire, stop, &rep);
    QuasistaticTrial t = measure_state(state, rep, fire.energy_tolerance, dof);
    t.fire = result;
    return t;
}

QuasistaticResult quasistatic_jamming(const State& start, ForceField& forces, const FireSettings& fire,
                                      const QuasistaticSettings& qs,
                                      const std::function<void(const QuasistaticTrial&, const State&)>& on_trial,
                                      const std::atomic<bool>* stop) {
    QuasistaticResult res;
    std::optional<State> lo, hi;
    std::optional<QuasistaticTrial> lo_trial, hi_trial;
    // The densest packing fraction a trial may reach: phi_max, or the box's smallest side.
    const int n = start.size();
    const double phi_cap = std::min(qs.phi_max, start.shape.packing_fraction(n, start.shape.min_box));

    auto run_trial = [&](State s, int from) -> bool {
        QuasistaticTrial t = minimise_and_measure(s, forces, fire, qs.dof, stop);
        t.index = static_cast<int>(res.trials.size());
        t.from = from;
        res.iterations += t.fire.iterations;
        if (t.fire.stop == FireStop::interrupted) {
            res.interrupted = true;
            res.message = "interrupted";
            return false;
        }
        // An unjammed state at or above the jammed end voids it (the re-test below).
        if (!t.jammed && hi_trial && t.phi >= hi_trial->phi) {
            hi.reset();
            hi_trial.reset();
        }
        t.phi_lo = t.jammed ? (lo_trial ? lo_trial->phi : NAN) : t.phi;
        t.phi_hi = t.jammed ? t.phi : (hi_trial ? hi_trial->phi : NAN);
        if (t.jammed) {
            hi = s;
            hi_trial = t;
        } else {
            lo = s;
            lo_trial = t;
        }
        res.trials.push_back(t);
        if (on_trial) on_trial(t, s);
        return true;
    };
    // A trial scaled from the densest unjammed state (or, above jamming, the least dense
    // jammed one) to `phi`.
    auto trial_from = [&](const std::optional<State>& base, const std::optional<QuasistaticTrial>& base_trial,
                          double phi) -> bool {
        State s = *base;
        scale_to_packing_fraction(s, phi);
        return run_trial(std::move(s), base_trial->index);
    };

    if (!run_trial(start, -1)) return res;
    // Below: compress the densest unjammed state by phi_step until a state jams. Above
    // (a jammed start): decompress the least dense jammed state until one does not.
    while (!lo) {
        const double target = hi_trial->phi - qs.phi_step;
        if (!(target > 0)) {
            res.message = "no unjammed state found on decompressing to phi > 0";
            return res;
        }
        if (!trial_from(hi, hi_trial, target)) return res;
    }
    double step = qs.phi_step;
    bool growing = false;  // after a failed re-test: steps from 2 phi_tolerance, doubling
    for (;;) {
        while (!hi) {
            if (lo_trial->phi >= phi_cap) {
                std::ostringstream msg;
                msg << "no jammed state up to phi = " << phi_cap
                    << (phi_cap < qs.phi_max ? " (the smallest box side)" : " (until_phi)");
                res.message = msg.str();
                return res;
            }
            if (!trial_from(lo, lo_trial, std::min(lo_trial->phi + step, phi_cap))) return res;
            if (growing) step *= 2;
        }
        // Bisection: each trial from the densest unjammed state, at the bracket's midpoint.
        while (hi_trial->phi - lo_trial->phi > qs.phi_tolerance) {
            if (!trial_from(lo, lo_trial, 0.5 * (lo_trial->phi + hi_trial->phi))) return res;
        }
        if (hi_trial->from == lo_trial->index) break;
        // The jammed end was compressed from an earlier, less dense unjammed state, and
        // every trial from the later ones stayed unjammed: try its phi from the latest.
        // Jammed: the bracket holds. Unjammed: that state is the new lower end, and the
        // search goes upwards from it in steps growing from twice the tolerance.
        if (!trial_from(lo, lo_trial, hi_trial->phi)) return res;
        if (hi) break;
        step = 2 * qs.phi_tolerance;
        growing = true;
    }
    res.found = true;
    res.jammed = hi;
    res.unjammed = lo;
    res.at_jamming = hi_trial;
    res.below_jamming = lo_trial;
    return res;
}

}  // namespace staples
