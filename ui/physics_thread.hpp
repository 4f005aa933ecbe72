#pragma once
/// \file physics_thread.hpp
/// The simulation of the viewer in a thread of its own (MuJoCo simulate's pattern):
/// edits are queued and applied between steps; after steps it publishes a ViewFrame,
/// which the UI thread copies under a short lock and draws without holding it.

#include "controls.hpp"
#include "staples/snapshot.hpp"
#include "staples/staple.hpp"

#include <Eigen/Core>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace staples::ui {

/// Observables at one instant, for the live plots.
struct Sample {
    double time = 0.0;
    double strain = 0.0;
    double packing_fraction = 0.0;
    double pressure = 0.0;
    double mean_contact_number = 0.0;
    double nematic_order = 0.0;   ///< S_2 = |<exp(2 i theta)>|
    double rotation_ratio = 0.0;  ///< omega-bar / gamma-dot = |<theta-dot_i>| / |gamma-dot| (0 without shear)
};

/// Number of bins of the accumulated P(theta) over [0, 2 pi).
inline constexpr int orientation_bins = 48;

/// What the physics thread publishes after a batch of steps.
struct ViewFrame {
    long serial = 0;                     ///< increases with every publication
    Snapshot snapshot;                   ///< with contacts and theta-dot_i
    std::vector<Eigen::Vector2d> force;  ///< F_i
    std::vector<double> torque;          ///< tau_i
    StapleShape shape;
    Controls controls;                       ///< as applied
    long programme_id = 0;                   ///< the last RunProgramme's id (0: none)
    std::size_t programme_stage = 0;         ///< its stage running now
    bool programme_done = false;             ///< it ran out, or an edit by hand stopped it
    bool holding = false;                    ///< at the target phi, relaxing
    long steps = 0;                          ///< since the thread started
    long neighbour_rebuilds = 0;             ///< of the current force field
    double dt = 0.0;                         ///< the step the integrator takes now (heun_adaptive: its controller's)
    double steps_per_second = 0.0;           ///< over the last second of wall time
    std::string error;                       ///< last failure (the state is the last good one)
    std::vector<double> orientation_counts;  ///< P(theta) histogram, time-averaged over steps
    double mean_abs_rotation_rate = 0.0;     ///< <|theta-dot|> over staples and steps
    long statistics_steps = 0;
    std::string statistics_note;  ///< why and when the statistics last restarted
};

/// Runs the simulation of one viewer.
class PhysicsThread {
public:
    /// Starts the thread with the given drive and system (random sequential addition).
    PhysicsThread(const Controls& controls, const SystemSpec& system);
    /// Stops and joins the thread.
    ~PhysicsThread();
    PhysicsThread(const PhysicsThread&) = delete;
    PhysicsThread& operator=(const PhysicsThread&) = delete;

    /// Queues an edit for the physics thread.
    void push(Edit edit);
    /// Copies the latest frame into `out` when it is newer than `out.serial`; true if so.
    bool latest(ViewFrame& out);
    /// Moves the samples published since the last call to the end of `out`.
    void drain_samples(std::vector<Sample>& out);

private:
    struct Simulation;
    void run();
    // The queued edits, applied between two steps; StepOnce adds to `step_requests`.
    void apply_edits(Simulation& sim, std::deque<Edit>& edits, long& step_requests);
    // Steps for one publish interval (or the requested single steps while paused) within
    // the time budget of the speed; true when it stepped.
    bool advance(Simulation& sim, long& step_requests, double& time_budget,
                 std::chrono::steady_clock::time_point& last_wall);

    std::mutex edit_mutex_;
    std::condition_variable edit_signal_;
    std::deque<Edit> edits_;
    bool stopping_ = false;

    std::mutex frame_mutex_;
    std::condition_variable taken_signal_;  // the UI took the latest frame
    long taken_serial_ = 0;
    ViewFrame frame_;
    std::vector<Sample> samples_;

    Controls initial_controls_;
    SystemSpec initial_system_;
    std::thread thread_;
};

}  // namespace staples::ui
