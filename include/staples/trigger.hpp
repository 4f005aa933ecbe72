#pragma once
/// \file trigger.hpp
/// When a writer writes (as HOOMD's Trigger): one type for every cadence of a run.
///
/// A trigger is asked once per instant of the run (the run's start, then after every
/// step) with the instant's clocks. Its forms:
///   - every(clock, period): fires when the clock has moved another period along a grid
///     counted from its origin. Without an origin the first instant the trigger is asked
///     about is the origin and fires; with one (`every(clock, period, origin)`) the first
///     fire is one period after it. A step that jumps several periods fires once and the
///     grid stays (it does not restart from the late instant). The grid absorbs the
///     rounding of the clock with a slack of 1e-6 of min(period, the clock's last move).
///     Clocks: time, strain (signed, the grid counts |strain - origin|), |strain|, phi,
///     and wall: wall-clock seconds since this trigger last fired.
///   - at_start (the run's first instant), at_leg_end (an instant that ends a leg of the
///     protocol), at_stop (the instant a signal stops the run), always, never;
///   - window(clock, lo, hi): true while lo <= clock <= hi;
///   - any_of (fires when one of its parts does; every part is asked, so that each keeps
///     its grid) and all_of (fires when all do; asked in order, and stops at the first
///     that says no, so a grid behind a window counts only inside the window), and
///     none_of(event) (for example "not at the run's start").
/// Triggers with a time grid name the next time they fire (`next_time`), so that an
/// adaptive stepper lands on it exactly. save/load carry the grids through checkpoints.

#include <istream>
#include <memory>
#include <ostream>
#include <vector>

namespace staples {

/// What a trigger may count in.
enum class Clock {
    time,        ///< simulation time
    strain,      ///< Lees-Edwards strain
    abs_strain,  ///< its magnitude
    phi,         ///< packing fraction
    wall,        ///< wall-clock seconds since the run (or its resumption) began
};

/// The clocks of one instant of a run.
struct Moment {
    double time = 0.0;     ///< simulation time
    double strain = 0.0;   ///< Lees-Edwards strain
    double phi = 0.0;      ///< packing fraction
    double wall = 0.0;     ///< wall-clock seconds since the run (or its resumption) began
    bool start = false;    ///< the run's first instant
    bool leg_end = false;  ///< the instant lands on the end of a protocol leg
    bool stop = false;     ///< the run stops here (a signal asked it to)
};

/// When something happens in a run: a tree of events and grids of clocks, asked once per instant.
class Trigger {
public:
    /// A trigger that never fires.
    Trigger();
    /// A copy with its own grids' state.
    Trigger(const Trigger& other);
    /// Copies other's tree and grids' state.
    Trigger& operator=(const Trigger& other);
    /// Takes other's tree.
    Trigger(Trigger&&) noexcept;
    /// Takes other's tree.
    Trigger& operator=(Trigger&&) noexcept;
    /// Frees the tree.
    ~Trigger();

    /// Never fires.
    static Trigger never();
    /// Fires at every instant asked.
    static Trigger always();
    /// The run's first instant.
    static Trigger at_start();
    /// The instants that end a protocol leg.
    static Trigger at_leg_end();
    /// The instant a run stops early (a signal).
    static Trigger at_stop();
    /// Every `period` of `clock` (period <= 0: never; except the clock `wall`, where a
    /// period <= 0 also never fires), the origin at the first instant asked.
    static Trigger every(Clock clock, double period);
    /// The same with a fixed origin: first fire at origin + period.
    static Trigger every(Clock clock, double period, double origin);
    /// Every step (true at each instant asked).
    static Trigger every_step() { return always(); }
    /// While `clock` lies in [lo, hi].
    static Trigger window(Clock clock, double lo, double hi);
    /// Where any part fires (every part asked, so each advances its grid).
    static Trigger any_of(std::vector<Trigger> parts);
    /// Where every part fires (never for none).
    static Trigger all_of(std::vector<Trigger> parts);
    /// True where `event` is false; for the events (at_start, at_leg_end, window) only,
    /// as a grid asked through it would still advance.
    static Trigger none_of(Trigger event);

    /// Asks the trigger about an instant (advances its grids; fires at most once).
    bool operator()(const Moment& m);
    /// The next time a time grid of this trigger fires (infinite when none).
    double next_time() const;
    /// Whether asking would ever fire (never() and an empty any_of do not).
    bool can_fire() const;
    /// For every(): the points of its grid that the last ask passed over without a fire
    /// of their own (the clock moved more than one period between two asks; a late step
    /// fires once and keeps the grid); 0 for the other kinds.
    long long skipped() const;

    /// The grids' state as whitespace-separated tokens (checkpoint.hpp), and back; the
    /// structure is rebuilt from the scene, only its counters travel.
    void save(std::ostream& out) const;
    /// Restores what save wrote.
    void load(std::istream& in);

    /// A node of the tree (trigger.cpp).
    struct Node;

private:
    /// A trigger of this tree.
    explicit Trigger(std::unique_ptr<Node> node);
    std::unique_ptr<Node> node_;  ///< the tree's root
};

}  // namespace staples
