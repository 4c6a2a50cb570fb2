#pragma once
// The accuracy of an odometry run against ground truth, as pdlvo_eval (and
// evo) compute it: poses associated by nearest timestamp within 0.01 s, the
// estimate aligned onto the ground truth by SE(3) Umeyama (docs/design.md 4.6).
#include <optional>
#include <vector>

#include "evaluation/trajectory_association.h"
#include "evaluation/trajectory_metrics.h"
#include "geometry/trajectory.h"

namespace pdlvo {

struct AteEvaluation {
  std::vector<IndexPair> pairs;  // (ground truth, estimate) indices, in time order
  TrajectoryPair poses;          // the paired poses, pair k at index k
  ApeResult ape;                 // errors[k] belongs to pairs[k]
};

// Empty while the ATE is not defined: fewer than 3 pairs, or paired positions
// that do not span a plane (e.g. the first frames of a straight drive).
std::optional<AteEvaluation> EvaluateAte(const Trajectory& ground_truth, const Trajectory& estimate);

struct RpeOverTime {
  double delta_s = 0.0;  // the requested time between the poses of a pair
  int delta_frames = 0;  // what it became: delta_s / the median frame interval, rounded
  RpeResult rpe;
};

// The RPE (translation, no alignment, evo's consecutive pairs) between paired
// poses about `delta_s` apart. Empty when the poses span less than that.
std::optional<RpeOverTime> EvaluateRpeOverTime(const TrajectoryPair& poses, double delta_s);

}  // namespace pdlvo
