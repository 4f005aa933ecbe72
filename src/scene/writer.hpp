#pragma once
/// \file writer.hpp
/// The one interface of everything a run writes (as HOOMD's writers): measurement rows,
/// trajectory frames, rendered frames, the observables, checkpoints and the summary.
///
/// A writer owns a Trigger (trigger.hpp) that says when it writes, and says what it
/// needs at such an instant (`needs`). The run loop asks every writer's trigger once per
/// instant, computes the union of what the due writers need once (the contact pass, with
/// forces, torques, stress and contacts; a render snapshot), and hands it to each of
/// them in turn (`write`). `save`/`load` carry a writer's state through a checkpoint
/// (its trigger's grid included); `finish` is called once at the end of a run, also a
/// failed or interrupted one.

#include "forces.hpp"
#include "snapshot.hpp"
#include "state.hpp"
#include "trigger.hpp"

#include <filesystem>
#include <istream>
#include <ostream>
#include <string>

namespace staples {

/// What a writer needs computed at an instant.
struct Needs {
    bool contacts = false;  ///< the contact pass: forces, torques, stress, contacts
    bool snapshot = false;  ///< a render snapshot (with contacts when `contacts`)
    bool step = false;      ///< the angles before the step that reached the instant
    Needs& operator|=(const Needs& o) {
        contacts = contacts || o.contacts;
        snapshot = snapshot || o.snapshot;
        step = step || o.step;
        return *this;
    }
};

/// The counters of a run at an instant.
struct RunCounters {
    long steps = 0;
    long rebuilds = 0;
    long evaluations = 0;
    long reports = 0;
    double dt = 0.0;  ///< the step the integrator takes now (heun_adaptive: its controller's)
};

/// Where a run is in its protocol at an instant (for checkpoints): `step` steps of leg
/// `leg` done, the leg anchored at (t0, L0, strain0).
struct ProtocolPosition {
    std::size_t leg = 0;
    long long step = 0;
    double t0 = 0.0, L0 = 0.0, strain0 = 0.0;
};

struct QuasistaticTrial;

/// Everything a writer may read at an instant. `report` and `snapshot` are set when
/// some due writer needs them (and null otherwise).
struct Instant {
    const State& state;
    Moment moment;
    double shear_rate = 0.0;
    double compression_rate = 0.0;
    RunCounters counters{};
    ProtocolPosition position{};
    double done = 0.0;  ///< fraction of the protocol's total time done (the progress line)
    const ContactReport* report = nullptr;
    const Snapshot* snapshot = nullptr;                ///< without contacts
    const Snapshot* snapshot_with_contacts = nullptr;  ///< with contacts, z_i and energies
    const QuasistaticTrial* trial = nullptr;           ///< an energy run's minimised state (energy_run.hpp)
    /// The angles before the integrator's step that reached `state`, and its length h (a
    /// writer that needs them, after a step of this run): theta-dot_i of the step is
    /// (theta_i - theta_before_i) / h, the rate the integrator moved it at.
    const std::vector<double>* theta_before = nullptr;
    double step_h = 0.0;
};

class Writer {
public:
    explicit Writer(Trigger trigger = Trigger::never()) : trigger_(std::move(trigger)) {}
    virtual ~Writer() = default;
    Writer(const Writer&) = delete;
    Writer& operator=(const Writer&) = delete;

    /// A short name without whitespace, written into checkpoints beside its state.
    virtual std::string name() const = 0;
    /// What `write` needs.
    virtual Needs needs() const { return {}; }
    /// Called once before the first instant, when the output directory is ready:
    /// `resumed` says the run continues from a checkpoint (load() comes next).
    virtual void begin(bool resumed) { (void)resumed; }
    /// Writes at a due instant.
    virtual void write(const Instant& instant) = 0;
    /// The writer's state (files' lengths, accumulators, the trigger's grid) as
    /// whitespace-separated tokens (checkpoint.hpp's ckpt::put), and back.
    virtual void save(std::ostream& out) const { trigger_.save(out); }
    virtual void load(std::istream& in) { trigger_.load(in); }
    /// Called once at the end of the run with its last instant.
    virtual void finish(const Instant& last) { (void)last; }
    /// Whether an adaptive stepper should land exactly on this writer's time grid.
    virtual bool lands() const { return false; }
    /// How many times it has written (the observables' samples, for summary.json).
    virtual long written() const { return 0; }

    /// The trigger (a writer that wraps another object may hand out that one's).
    virtual Trigger& trigger() { return trigger_; }
    virtual const Trigger& trigger() const { return trigger_; }

private:
    Trigger trigger_;
};

}  // namespace staples
