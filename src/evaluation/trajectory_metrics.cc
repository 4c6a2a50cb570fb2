#include "evaluation/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/errors.h"

namespace pdlvo {
namespace {

void CheckPaired(const Trajectory& ref, const Trajectory& est) {
  if (ref.size() != est.size()) {
    throw std::invalid_argument("trajectories must have the same number of poses (" +
                                std::to_string(ref.size()) + " vs " +
                                std::to_string(est.size()) + ")");
  }
  if (ref.empty()) throw std::invalid_argument("trajectories have no poses");
}

}  // namespace

ErrorStatistics ComputeStatistics(const std::vector<double>& errors) {
  if (errors.empty()) throw std::invalid_argument("ComputeStatistics: no errors");
  ErrorStatistics stats;
  const double n = static_cast<double>(errors.size());
  stats.count = errors.size();
  double sum = 0.0;
  for (double e : errors) {
    sum += e;
    stats.sse += e * e;
  }
  stats.mean = sum / n;
  stats.rmse = std::sqrt(stats.sse / n);
  double squared_deviations = 0.0;  // two passes, as numpy's std
  for (double e : errors) squared_deviations += (e - stats.mean) * (e - stats.mean);
  stats.std = std::sqrt(squared_deviations / n);

  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const size_t half = sorted.size() / 2;
  stats.median = sorted.size() % 2 == 1 ? sorted[half]
                                        : 0.5 * (sorted[half - 1] + sorted[half]);
  stats.min = sorted.front();
  stats.max = sorted.back();
  return stats;
}

ApeResult ComputeApe(const Trajectory& ref, const Trajectory& est, Alignment alignment) {
  CheckPaired(ref, est);
  ApeResult result;
  result.alignment = AlignPositions(ref, est, alignment);
  const Trajectory aligned = TransformTrajectory(est, result.alignment);
  result.errors.reserve(ref.size());
  for (size_t i = 0; i < ref.size(); ++i) {
    result.errors.push_back(
        (aligned[i].T_w_b.translation() - ref[i].T_w_b.translation()).norm());
  }
  result.stats = ComputeStatistics(result.errors);
  result.path_length_m = PathLength(ref);
  result.rmse_percent = result.path_length_m > 0.0
                            ? 100.0 * result.stats.rmse / result.path_length_m
                            : std::numeric_limits<double>::quiet_NaN();
  return result;
}

std::vector<PosePair> PairsByFrames(size_t num_poses, size_t delta) {
  if (delta == 0) throw std::invalid_argument("PairsByFrames: delta must be >= 1");
  std::vector<PosePair> pairs;
  for (size_t j = delta; j < num_poses; j += delta) pairs.push_back({j - delta, j});
  return pairs;
}

std::vector<PosePair> PairsByPath(const Trajectory& trajectory, double delta_m) {
  if (!(delta_m > 0.0)) throw std::invalid_argument("PairsByPath: delta must be > 0");
  std::vector<size_t> ids;
  double path = 0.0;
  for (size_t i = 1; i < trajectory.size(); ++i) {
    path += (trajectory[i].T_w_b.translation() -
             trajectory[i - 1].T_w_b.translation()).norm();
    if (path >= delta_m) {
      ids.push_back(i);
      path = 0.0;
    }
  }
  std::vector<PosePair> pairs;
  for (size_t k = 1; k < ids.size(); ++k) pairs.push_back({ids[k - 1], ids[k]});
  return pairs;
}

RpeResult ComputeRpe(const Trajectory& ref, const Trajectory& est, const RpeOptions& options) {
  CheckPaired(ref, est);
  RpeResult result;
  result.alignment = AlignPositions(ref, est, options.alignment);
  const Trajectory aligned = TransformTrajectory(est, result.alignment);

  if (options.delta_unit == DeltaUnit::kFrames) {
    if (!(options.delta >= 1.0) || options.delta != std::floor(options.delta)) {
      throw std::invalid_argument("RPE: a delta in frames must be an integer >= 1");
    }
    result.pairs = PairsByFrames(aligned.size(), static_cast<size_t>(options.delta));
  } else {
    result.pairs = PairsByPath(aligned, options.delta);
  }
  if (result.pairs.empty()) {
    throw InputError("RPE: delta = " + std::to_string(options.delta) +
                     (options.delta_unit == DeltaUnit::kFrames ? " frames" : " m") +
                     " gives no pose pair among " + std::to_string(aligned.size()) +
                     " poses; use a smaller delta");
  }

  result.errors.reserve(result.pairs.size());
  for (const PosePair& pair : result.pairs) {
    const Eigen::Isometry3d Q_rel = ref[pair.i].T_w_b.inverse() * ref[pair.j].T_w_b;
    const Eigen::Isometry3d P_rel = aligned[pair.i].T_w_b.inverse() * aligned[pair.j].T_w_b;
    result.errors.push_back((Q_rel.inverse() * P_rel).translation().norm());
  }
  result.stats = ComputeStatistics(result.errors);
  return result;
}

}  // namespace pdlvo
