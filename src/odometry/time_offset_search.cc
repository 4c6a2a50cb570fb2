#include "odometry/time_offset_search.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "common/errors.h"

namespace pdlvo {
namespace {

// The reference's twist of frame position i: over the step before it, or
// after it for the first; nullopt without the poses.
std::optional<Vector6d> TwistAt(const std::vector<std::optional<StampedPose>>& reference, int i) {
  const int before = i > 0 ? i - 1 : i, after = i > 0 ? i : i + 1;
  if (after >= static_cast<int>(reference.size()) || !reference[before] || !reference[after]) return std::nullopt;
  return TwistBetween(*reference[before], *reference[after]);
}

// The RMSE per shift pooled over the pairs `chosen` (indices, repeats
// allowed): sqrt(sum rmse^2 x blocks / sum blocks), NaN without blocks.
std::vector<double> PooledRmse(const OffsetCurve& curve, const std::vector<int>& chosen) {
  std::vector<double> rmse(curve.shifts_s.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t s = 0; s < rmse.size(); ++s) {
    double squares = 0.0;
    long blocks = 0;
    for (int p : chosen) {
      if (curve.pair_blocks[s][p] == 0) continue;
      squares += curve.pair_rmse[s][p] * curve.pair_rmse[s][p] * curve.pair_blocks[s][p];
      blocks += curve.pair_blocks[s][p];
    }
    if (blocks > 0) rmse[s] = std::sqrt(squares / blocks);
  }
  return rmse;
}

std::optional<double> BootstrapStddev(const OffsetCurve& curve) {
  const int pairs = static_cast<int>(curve.pair_rmse.empty() ? 0 : curve.pair_rmse[0].size());
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> pick(0, pairs - 1);
  double sum = 0.0, sum_sq = 0.0;
  int found = 0;
  std::vector<int> chosen(pairs);
  for (int r = 0; r < kBootstrapResamples; ++r) {
    for (int& p : chosen) p = pick(rng);
    const std::optional<double> shift = ParabolaMinimum(curve.shifts_s, PooledRmse(curve, chosen));
    if (!shift) continue;
    sum += *shift;
    sum_sq += *shift * *shift;
    ++found;
  }
  if (found < 2) return std::nullopt;
  const double mean = sum / found;
  return std::sqrt(std::max(0.0, (sum_sq - found * mean * mean) / (found - 1)));
}

}  // namespace

std::vector<ReferencePair> ReferencePairs(const std::vector<std::optional<StampedPose>>& reference, int first,
                                          int last, int step, int gap) {
  if (step < 1 || gap < 1) throw InputError("the step and the gap must be at least 1");
  std::vector<ReferencePair> pairs;
  const int n = static_cast<int>(reference.size());
  for (int k = std::max(first, 0); k <= last && k + gap < n; k += step) {
    const std::optional<Vector6d> twist_keyframe = TwistAt(reference, k), twist_frame = TwistAt(reference, k + gap);
    if (!reference[k] || !reference[k + gap] || !twist_keyframe || !twist_frame) continue;
    ReferencePair pair;
    pair.keyframe = k;
    pair.frame = k + gap;
    pair.T_cur_kf = reference[k + gap]->T_w_b.inverse() * reference[k]->T_w_b;
    pair.motion.twist_keyframe = *twist_keyframe;
    pair.motion.twist_frame = *twist_frame;
    pairs.push_back(pair);
  }
  return pairs;
}

std::vector<std::optional<StampedPose>> PosesAtFrames(const Trajectory& trajectory,
                                                      const std::vector<FrameStamp>& stamps, double max_diff_s) {
  std::vector<std::optional<StampedPose>> poses(stamps.size());
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    const double t = stamps[i].timestamp;
    const auto later = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                                        [](const StampedPose& p, double time) { return p.t < time; });
    const StampedPose* best = nullptr;
    if (later != trajectory.end()) best = &*later;
    if (later != trajectory.begin() && (best == nullptr || t - std::prev(later)->t < best->t - t))
      best = &*std::prev(later);
    if (best != nullptr && std::abs(best->t - t) <= max_diff_s) poses[i] = *best;
  }
  return poses;
}

std::optional<double> ParabolaMinimum(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw InputError("ParabolaMinimum: x and y differ in length");
  int lowest = -1;
  for (int i = 0; i < static_cast<int>(y.size()); ++i)
    if (std::isfinite(y[i]) && (lowest < 0 || y[i] < y[lowest])) lowest = i;
  if (lowest <= 0 || lowest + 1 >= static_cast<int>(y.size())) return std::nullopt;
  const double x0 = x[lowest - 1], x1 = x[lowest], x2 = x[lowest + 1];
  const double y0 = y[lowest - 1], y1 = y[lowest], y2 = y[lowest + 1];
  if (!std::isfinite(y0) || !std::isfinite(y2)) return std::nullopt;
  // Vertex of the interpolating parabola; y1 is lowest, so it lies in [x0, x2]
  // (the denominator is zero only for three equal values: the middle then).
  const double a = (x1 - x0) * (y1 - y2), b = (x1 - x2) * (y1 - y0);
  const double denominator = a - b;
  if (denominator == 0.0) return x1;
  return x1 - 0.5 * ((x1 - x0) * a - (x1 - x2) * b) / denominator;
}

Rig WithTimeOffsetShifted(const Rig& rig, int camera, double shift_s) {
  if (camera < 0 || camera >= rig.num_cameras())
    throw InputError("no camera " + std::to_string(camera) + " in the rig");
  Rig shifted = rig;
  shifted.cameras[camera].time_offset_s += shift_s;
  return shifted;
}

std::vector<OffsetCurve> SearchTimeOffsets(const Dataset& dataset, const std::vector<ReferencePair>& pairs,
                                           const TimeOffsetSearchOptions& options,
                                           const std::function<void(int, int)>& progress) {
  const Rig& rig = dataset.rig();
  std::vector<int> cameras = options.cameras;
  if (cameras.empty())
    for (int c = 0; c < rig.num_cameras(); ++c) cameras.push_back(c);
  for (int camera : cameras)
    if (camera < 0 || camera >= rig.num_cameras())
      throw InputError("no camera " + std::to_string(camera) + " in the rig");
  const int shifts = static_cast<int>(options.shifts_s.size());
  if (shifts < 3) throw InputError("the search needs at least three shifts");
  for (int s = 1; s < shifts; ++s)
    if (!(options.shifts_s[s] > options.shifts_s[s - 1]))
      throw InputError("the shifts must increase");
  std::vector<OffsetCurve> curves(cameras.size());
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    curves[c].camera = cameras[c];
    curves[c].shifts_s = options.shifts_s;
    curves[c].blocks.assign(shifts, 0);
    curves[c].pairs_tracked.assign(shifts, 0);
    curves[c].pair_rmse.assign(shifts, std::vector<double>(pairs.size(), std::numeric_limits<double>::quiet_NaN()));
    curves[c].pair_blocks.assign(shifts, std::vector<int>(pairs.size(), 0));
  }
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Frame keyframe = dataset.ReadFrame(pairs[p].keyframe);
    const Frame frame = dataset.ReadFrame(pairs[p].frame);
    const auto track = [&](const Rig& r) {
      return TrackFramePair(r, keyframe, frame, pairs[p].motion, pairs[p].T_cur_kf, options.odometry);
    };
    std::optional<TrackingResult> unshifted;  // the same for every camera
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      const int camera = cameras[c];
      for (int s = 0; s < shifts; ++s) {
        const double shift = options.shifts_s[s];
        if (shift == 0.0 && !unshifted) unshifted = track(rig);
        const TrackingResult result = shift == 0.0 ? *unshifted : track(WithTimeOffsetShifted(rig, camera, shift));
        const int blocks = result.pair_residuals(camera, camera);
        if (!result.success || blocks == 0) continue;
        curves[c].pair_rmse[s][p] = result.pair_rmse(camera, camera);
        curves[c].pair_blocks[s][p] = blocks;
        curves[c].blocks[s] += blocks;
        ++curves[c].pairs_tracked[s];
      }
    }
    if (progress) progress(static_cast<int>(p) + 1, static_cast<int>(pairs.size()));
  }
  std::vector<int> every_pair(pairs.size());
  for (std::size_t p = 0; p < pairs.size(); ++p) every_pair[p] = static_cast<int>(p);
  for (OffsetCurve& curve : curves) {
    curve.rmse = PooledRmse(curve, every_pair);
    curve.best_shift_s = ParabolaMinimum(curve.shifts_s, curve.rmse);
    if (curve.best_shift_s) curve.best_shift_stddev_s = BootstrapStddev(curve);
  }
  return curves;
}

}  // namespace pdlvo
