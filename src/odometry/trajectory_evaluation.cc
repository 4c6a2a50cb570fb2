#include "odometry/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace pdlvo {

std::optional<AteEvaluation> EvaluateAte(const Trajectory& ground_truth, const Trajectory& estimate) {
  AteEvaluation result;
  result.pairs = AssociateByTime(ground_truth, estimate);
  if (result.pairs.size() < 3) return std::nullopt;
  result.poses = SelectPairs(ground_truth, estimate, result.pairs);
  try {
    result.ape = ComputeApe(result.poses.ref, result.poses.est, Alignment::kSE3);
  } catch (const InputError&) {
    return std::nullopt;  // degenerate alignment (umeyama.h)
  }
  return result;
}

std::optional<RpeOverTime> EvaluateRpeOverTime(const TrajectoryPair& poses, double delta_s) {
  const Trajectory& est = poses.est;
  if (est.size() < 2) return std::nullopt;
  std::vector<double> intervals;
  for (std::size_t i = 1; i < est.size(); ++i) intervals.push_back(est[i].t - est[i - 1].t);
  std::nth_element(intervals.begin(), intervals.begin() + intervals.size() / 2, intervals.end());
  const double median_interval = intervals[intervals.size() / 2];
  if (!(median_interval > 0.0)) return std::nullopt;
  RpeOverTime result;
  result.delta_s = delta_s;
  result.delta_frames = std::max(1, static_cast<int>(std::lround(delta_s / median_interval)));
  if (static_cast<std::size_t>(result.delta_frames) >= est.size()) return std::nullopt;
  RpeOptions options;
  options.delta = result.delta_frames;
  options.delta_unit = DeltaUnit::kFrames;
  result.rpe = ComputeRpe(poses.ref, poses.est, options);
  return result;
}

}  // namespace pdlvo
