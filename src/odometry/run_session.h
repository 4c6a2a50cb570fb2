#pragma once
// A whole odometry run over a dataset's frames, with its outputs in one
// folder: trajectory.tum (flushed frame by frame), timing.csv (a line per
// frame), map.pcd and keyframes.tum (keyframes as their poses become final),
// trajectory.png and metrics.json (at the end). Reading runs ahead on a
// thread of its own and the window BA on another (OdometryOptions::
// mapping_thread), or everything in one thread, in one order.
#include <functional>
#include <optional>
#include <string>

#include "io/dataset.h"
#include "odometry/odometry.h"
#include "odometry/trajectory_evaluation.h"

namespace pdlvo {

// Where a run stands, after a frame.
struct RunProgress {
  int done = 0, total = 0, tracked = 0;
  // The ATE of the frames so far, where ground truth defines one (computed
  // when called: a pass over the trajectory).
  std::function<std::optional<double>()> ate_m;
};

struct RunOptions {
  std::string out_dir = "pdlvo_out";
  int start_frame = 0;
  int end_frame = -1;  // exclusive; -1: the dataset's last frame
  // Frames decoded ahead on a reader thread (FrameReadAhead); 0: each frame
  // is read in turn.
  int read_ahead = 2;
  // Asked after every frame: true ends the run there, outputs written.
  std::function<bool()> stop_requested;
  // Told of every per-frame fault ("frame 3: <file>: <problem>; going on
  // without it"); by default printed on stderr.
  std::function<void(const std::string&)> report_fault;
  // Called after every frame (e.g. for a progress line).
  std::function<void(const RunProgress&)> progress;
};

struct RunSummary {
  int frames = 0, tracked = 0, keyframes = 0, frames_with_faults = 0;
  std::size_t map_points = 0;
  bool stopped = false;  // by stop_requested, before the last frame
  double path_length_m = 0.0;
  double frame_ms_mean = 0.0;   // Odometry::Process per frame
  double read_ms_mean = 0.0;    // reading a frame (on the reader thread when reading ahead)
  double wall_ms_per_frame = 0.0;  // the whole loop's wall time per frame, reading and writing included
  double tracking_ms_median = 0.0, ba_ms_median = 0.0;
  double realtime_factor = 0.0;       // mean frame interval / frame_ms_mean
  double wall_realtime_factor = 0.0;  // mean frame interval / wall_ms_per_frame
  bool has_ground_truth = false;
  std::optional<AteEvaluation> ate;  // none without ground truth, or where it does not define one
  std::optional<RpeOverTime> rpe;
};

// Runs the odometry on frames [start_frame, end_frame) and writes the
// outputs into out_dir (which must exist). Per-frame faults (a missing or
// corrupt file) are reported on stderr and cost only their frame.
RunSummary RunOdometry(const Dataset& dataset, const OdometryOptions& odometry_options, const RunOptions& options);

// The summary as pdlvo_run prints it (a few lines).
std::string SummaryText(const RunSummary& summary);

}  // namespace pdlvo
