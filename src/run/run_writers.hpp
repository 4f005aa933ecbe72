#pragma once
/// \file run_writers.hpp
/// The writers (writer.hpp) of a run's own files: measurements.csv, trajectory.xyz (and
/// its converted copies), and the frame sinks (renderers) wrapped as writers.
/// Checkpoints and summary.json are written by writers in run.cpp, which read the run's
/// own state. Each notes the files it writes in the run's `outputs` (output_dir.hpp).

#include "appended_files.hpp"
#include "frame_sink.hpp"
#include "output_dir.hpp"
#include "run.hpp"
#include "scene.hpp"
#include "writer.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

namespace staples {

/// Rows of measurements.csv: at the run's start, every [output] `every` of time counted
/// from `t0` (landed on exactly by heun_adaptive) and at the end of every stage.
std::unique_ptr<Writer> make_measurement_writer(const Scene& scene, double t0, OutputSet& outputs);
/// Frames of trajectory.xyz: at the start and every [output] trajectory_every from `t0`
/// (landed on exactly); at the end, the copies in the scene's trajectory_formats.
/// Without trajectory_every, never.
std::unique_ptr<Writer> make_trajectory_writer(const Scene& scene, double t0, OutputSet& outputs);
/// A frame sink as a writer: its own trigger, a snapshot with contacts when it needs them.
std::unique_ptr<Writer> make_sink_writer(FrameSink& sink);

/// What the progress line shows and when (RunOptions' progress settings).
struct ProgressSettings {
    ProgressMode mode = ProgressMode::none;
    double every = 30.0;      ///< wall seconds between lines (ProgressMode::lines)
    std::string description;  ///< "scene.toml -> out: 64 staples, ...", for the first line
    long first_steps = 0;     ///< steps done before this run began (a resumed run)
};
/// The progress line on `out` (stderr) as a writer on a wall-clock trigger: terminal, a
/// line redrawn in place every 0.5 s and ended at the run's end; lines, a plain line when
/// the run begins ("staples: started ...") and one every `every` seconds; none, never.
/// Each shows the fraction done (Instant::done), the ETA, t, the strain (shear) or phi,
/// and the steps per wall second since this run began.
std::unique_ptr<Writer> make_progress_writer(const ProgressSettings& settings, std::FILE* out = stderr);

}  // namespace staples
