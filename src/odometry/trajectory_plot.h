#pragma once
// trajectory.png: a top view of an odometry run.
#include <opencv2/core.hpp>

#include <string>

#include "geometry/trajectory.h"
#include "odometry/trajectory_evaluation.h"

namespace pdlvo {

struct TrajectoryPlotOptions {
  int width = 1200;   // pixels, at least 400
  int height = 900;   // pixels, at least 300
};

// The horizontal plane of the world frame seen from above: the world is the
// first body frame, front-right-down, so x points up the image, y to the right
// and z into it; metres on both axes, one scale for both. Without `ate` (null)
// the estimate is drawn in one colour. With it, the ground truth of the paired
// poses is drawn in the estimate's frame (the ATE alignment undone) under the
// estimate, which is coloured by its ATE error (grey where a pose has no
// ground truth) with a colour bar, and the legend gives the ATE.
cv::Mat3b DrawTrajectoryTopView(const Trajectory& estimate, const AteEvaluation* ate,
                                const TrajectoryPlotOptions& options = TrajectoryPlotOptions());

// Draws it and writes a PNG; raises InputError if the file cannot be written.
void WriteTrajectoryPlot(const Trajectory& estimate, const AteEvaluation* ate, const std::string& path,
                         const TrajectoryPlotOptions& options = TrajectoryPlotOptions());

}  // namespace pdlvo
