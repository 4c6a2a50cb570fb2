#pragma once
// Trajectory error metrics with evo's conventions (evo/core/metrics.py).
//
// APE (translation part): |p_est,i - p_ref,i| after aligning the estimate to
// the reference (Umeyama on positions; SE(3), Sim(3) or none).
// RPE (translation part): for each index pair (i, j), the translation norm of
//   E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j),  Q = reference, P = (aligned) estimate,
// with the pairs chosen on the estimate as evo does by default (consecutive
// pairs, not all pairs):
//   frames: ids 0, delta, 2 delta, ... and the pairs between consecutive ids;
//   metres: walking along the estimate from pose 0, an id is emitted whenever
//     the path accumulated since the last id (or since pose 0) reaches delta,
//     and the pairs are again between consecutive ids (so pose 0 itself is
//     not an id, as in evo's filter_pairs_by_path).
// Inverses are rigid, [R^T, -R^T t], as evo's lie.se3_inverse (this matters
// for KITTI files, whose rotations are kept as written, see trajectory_io.h).
// Both inputs are paired by index (associate first with AssociateByTime).
#include <cstddef>
#include <vector>

#include "evaluation/umeyama.h"
#include "geometry/trajectory.h"

namespace pdlvo {

// evo's statistics: std is the population std (numpy's default ddof = 0), the
// median of an even count is the mean of the two middle values.
struct ErrorStatistics {
  size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double std = 0.0;
  double min = 0.0;
  double max = 0.0;
  double sse = 0.0;  // sum of squared errors
};

// Throws std::invalid_argument on an empty list.
ErrorStatistics ComputeStatistics(const std::vector<double>& errors);

struct ApeResult {
  std::vector<double> errors;  // one per pose pair, in metres
  ErrorStatistics stats;
  UmeyamaResult alignment;     // applied to the estimate
  double path_length_m = 0.0;  // of the reference positions
  double rmse_percent = 0.0;   // 100 * rmse / path_length_m (NaN if no path)
};

// Throws InputError when the alignment is impossible (see umeyama.h) and
// std::invalid_argument when the lengths differ or are zero.
ApeResult ComputeApe(const Trajectory& ref, const Trajectory& est, Alignment alignment);

enum class DeltaUnit { kFrames, kMeters };

struct RpeOptions {
  double delta = 1.0;  // an integer >= 1 for frames, > 0 for metres
  DeltaUnit delta_unit = DeltaUnit::kFrames;
  Alignment alignment = Alignment::kNone;  // evo_rpe's default
};

// Pose index pairs of evo's consecutive-pairs mode (see above).
struct PosePair {
  size_t i = 0;
  size_t j = 0;
};
std::vector<PosePair> PairsByFrames(size_t num_poses, size_t delta);
std::vector<PosePair> PairsByPath(const Trajectory& trajectory, double delta_m);

struct RpeResult {
  std::vector<PosePair> pairs;  // indices into both trajectories
  std::vector<double> errors;   // one per pair, in metres
  ErrorStatistics stats;
  UmeyamaResult alignment;      // applied to the estimate before the pairs
};

// Throws InputError when no pair fits the delta (as evo), or when the
// alignment is impossible; std::invalid_argument on bad options or lengths.
RpeResult ComputeRpe(const Trajectory& ref, const Trajectory& est, const RpeOptions& options);

}  // namespace pdlvo
