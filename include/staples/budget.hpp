#pragma once
/// \file budget.hpp
/// Bounded work for every request (issue 25): before a run starts, what it will take in
/// memory and what its outputs will take on disk, against what the machine has. A run
/// that cannot fit is refused (InputError, one line with the estimate) unless forced
/// (`staples run --force`). The constants and the rules are in docs/outputs.md,
/// "Resource estimate".

#include "frame_sink.hpp"
#include "scene.hpp"
#include "stepper.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace staples {

/// Frames a sink (the renderer's PNGs or video) takes: one every `interval` of `clock`,
/// each about `bytes_per_frame` on disk.
struct FrameBudget {
    std::string what;              ///< "PNG frames", "video"
    std::string key;               ///< the scene key that sets its cadence, for messages ("render.every")
    Clock clock = Clock::time;     ///< clock of the cadence
    double interval = 0.0;         ///< one frame per this much of `clock`
    double bytes_per_frame = 0.0;  ///< bytes each frame takes on disk
};

/// One item of an estimate.
struct BudgetItem {
    std::string what;    ///< "trajectory.xyz (1001 frames)"
    std::string key;     ///< the scene key that decides its size ("output.trajectory_every")
    double bytes = 0.0;  ///< its size in bytes
};

/// What a run will take.
struct RunEstimate {
    std::vector<BudgetItem> memory;   ///< staples, rods, neighbour list, observables, output buffers
    std::vector<BudgetItem> outputs;  ///< every file the run writes
    /// Sum of the memory items, in bytes.
    double memory_bytes() const;
    /// Sum of the output items, in bytes.
    double output_bytes() const;
};

/// Estimates the run of `scene` over `legs` from N particles of `shape` in a box of
/// side L (the stages' lengths; frames counted from them). `frames`: the sinks'.
RunEstimate estimate_run(const Scene& scene, const StapleShape& shape, int N, double L, const std::vector<Leg>& legs,
                         const std::vector<FrameBudget>& frames = {});

/// What the machine offers the run.
struct Resources {
    double memory = 0.0;        ///< bytes of memory available
    std::string memory_source;  ///< "MemAvailable", "cgroup memory.max", "STAPLES_MEMORY_AVAILABLE"
    double disk = 0.0;          ///< bytes free on the output directory's file system
    std::string disk_source;    ///< the directory statvfs was asked about, or the variable
};

/// MemAvailable of /proc/meminfo, lowered to the cgroup's limit (memory.max less
/// memory.current) when there is one; the free space (statvfs f_bavail) of the file
/// system `out_dir` will be on (its nearest existing ancestor). The environment
/// variables STAPLES_MEMORY_AVAILABLE and STAPLES_DISK_AVAILABLE (bytes) replace them
/// (tests; a machine whose limits staples cannot see).
Resources available_resources(const std::filesystem::path& out_dir);

/// The most a run may write without --force, whatever the free space: 100 GiB.
inline constexpr double output_cap_bytes = 100.0 * 1024 * 1024 * 1024;

/// Throws InputError ("file:line: key: the run needs about ... ; --force runs it
/// anyway") when the estimate's memory exceeds the memory available, or its outputs the
/// free space or output_cap_bytes. The key is the largest item's, located in the scene
/// (or "--set" when it was given there).
void check_budget(const Scene& scene, const RunEstimate& estimate, const Resources& resources);

/// "1.5 GB", "312 MB", "12 kB" (powers of 1000).
std::string human_bytes(double bytes);

}  // namespace staples
