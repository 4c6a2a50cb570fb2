#include "odometry/time_offset_search.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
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

// The RMSE per shift pooled over those of the pairs `chosen` (indices) that
// tracked at every shift, so that each shift is judged on the same pairs:
// sqrt(sum rmse^2 x blocks / sum blocks), NaN without such a pair.
std::vector<double> PooledRmse(const OffsetCurve& curve, const std::vector<int>& chosen) {
  const std::size_t shifts = curve.shifts_s.size();
  std::vector<double> squares(shifts, 0.0), blocks(shifts, 0.0);
  for (int p : chosen) {
    bool everywhere = true;
    for (std::size_t s = 0; s < shifts; ++s) everywhere = everywhere && curve.pair_blocks[s][p] > 0;
    if (!everywhere) continue;
    for (std::size_t s = 0; s < shifts; ++s) {
      squares[s] += curve.pair_rmse[s][p] * curve.pair_rmse[s][p] * curve.pair_blocks[s][p];
      blocks[s] += curve.pair_blocks[s][p];
    }
  }
  std::vector<double> rmse(shifts, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t s = 0; s < shifts; ++s)
    if (blocks[s] > 0) rmse[s] = std::sqrt(squares[s] / blocks[s]);
  return rmse;
}

// The index of the lowest finite value, the first on ties; -1 if none.
int LowestIndex(const std::vector<double>& values) {
  int lowest = -1;
  for (int i = 0; i < static_cast<int>(values.size()); ++i)
    if (std::isfinite(values[i]) && (lowest < 0 || values[i] < values[lowest])) lowest = i;
  return lowest;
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
  const int lowest = LowestIndex(y);
  if (lowest <= 0 || lowest + 1 >= static_cast<int>(y.size())) return std::nullopt;
  const double x0 = x[lowest - 1], x1 = x[lowest], x2 = x[lowest + 1];
  const double y0 = y[lowest - 1], y1 = y[lowest], y2 = y[lowest + 1];
  if (!std::isfinite(y0) || !std::isfinite(y2)) return std::nullopt;
  // Vertex of the interpolating parabola. y1 is the first of the lowest, so
  // y0 > y1 <= y2: a <= 0 < b, the denominator is negative and the vertex
  // lies in [x0, x2].
  const double a = (x1 - x0) * (y1 - y2), b = (x1 - x2) * (y1 - y0);
  return x1 - 0.5 * ((x1 - x0) * a - (x1 - x2) * b) / (a - b);
}

std::optional<CameraToMend> MostImproved(const std::vector<OffsetCurve>& curves) {
  std::optional<CameraToMend> best;
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const OffsetCurve& curve = curves[c];
    const auto zero = std::find(curve.shifts_s.begin(), curve.shifts_s.end(), 0.0);
    const int lowest = LowestIndex(curve.rmse);
    if (zero == curve.shifts_s.end() || lowest < 0) continue;
    const double at_zero = curve.rmse[zero - curve.shifts_s.begin()];
    if (!std::isfinite(at_zero) || !(curve.rmse[lowest] < at_zero)) continue;
    // The side of shift 0 where a curve's lowest lies: -1, 0 (at 0 or none), +1.
    const auto side = [&curve](const std::vector<double>& rmse) {
      const int i = LowestIndex(rmse);
      return i < 0 ? 0 : (curve.shifts_s[i] > 0.0) - (curve.shifts_s[i] < 0.0);
    };
    const int whole = side(curve.rmse);
    if (side(curve.first_half_rmse) != whole || side(curve.second_half_rmse) != whole) continue;
    const double fall = (at_zero - curve.rmse[lowest]) / at_zero;
    if (!best || fall > best->fall)
      best = CameraToMend{c, curve.best_shift_s ? *curve.best_shift_s : curve.shifts_s[lowest], fall};
  }
  return best;
}

Rig WithTimeOffsetShifted(const Rig& rig, int camera, double shift_s) {
  if (camera < 0 || camera >= rig.num_cameras())
    throw InputError("no camera " + std::to_string(camera) + " in the rig");
  Rig shifted = rig;
  shifted.cameras[camera].time_offset_s += shift_s;
  return shifted;
}

std::vector<OffsetCurve> SearchTimeOffsets(const Dataset& dataset, const Rig& rig,
                                           const std::vector<ReferencePair>& pairs,
                                           const TimeOffsetSearchOptions& options,
                                           const std::function<void(int, int)>& progress) {
  if (rig.num_cameras() != dataset.rig().num_cameras())
    throw InputError("the rig has " + std::to_string(rig.num_cameras()) + " cameras, the dataset " +
                     std::to_string(dataset.rig().num_cameras()));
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
    curves[c].pair_rmse.assign(shifts, std::vector<double>(pairs.size(), std::numeric_limits<double>::quiet_NaN()));
    curves[c].pair_blocks.assign(shifts, std::vector<int>(pairs.size(), 0));
  }
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const Frame keyframe = dataset.ReadFrame(pairs[p].keyframe);
    const std::vector<ImagePyramid> keyframe_pyramids = BuildPyramids(keyframe.images, options.odometry.pyramid);
    const std::vector<ImagePyramid> frame_pyramids =
        BuildPyramids(dataset.ReadFrame(pairs[p].frame).images, options.odometry.pyramid);
    const auto track = [&](const Rig& r) {
      return TrackFramePair(r, keyframe, keyframe_pyramids, frame_pyramids, pairs[p].motion, pairs[p].T_cur_kf,
                            options.odometry);
    };
    std::optional<TrackingResult> unshifted;  // the same for every camera
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      const int camera = cameras[c];
      for (int s = 0; s < shifts; ++s) {
        const double shift = options.shifts_s[s];
        if (shift == 0.0 && !unshifted) unshifted = track(rig);
        const TrackingResult result = shift == 0.0 ? *unshifted : track(WithTimeOffsetShifted(rig, camera, shift));
        if (!result.success) continue;
        const int blocks = result.pair_residuals(camera, camera);
        if (blocks == 0) continue;
        curves[c].pair_rmse[s][p] = result.pair_rmse(camera, camera);
        curves[c].pair_blocks[s][p] = blocks;
      }
    }
    if (progress) progress(static_cast<int>(p) + 1, static_cast<int>(pairs.size()));
  }
  std::vector<int> every_pair, first_half, second_half;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    every_pair.push_back(static_cast<int>(p));
    (2 * p < pairs.size() ? first_half : second_half).push_back(static_cast<int>(p));
  }
  for (OffsetCurve& curve : curves) {
    curve.rmse = PooledRmse(curve, every_pair);
    curve.best_shift_s = ParabolaMinimum(curve.shifts_s, curve.rmse);
    curve.first_half_rmse = PooledRmse(curve, first_half);
    curve.second_half_rmse = PooledRmse(curve, second_half);
    curve.first_half_shift_s = ParabolaMinimum(curve.shifts_s, curve.first_half_rmse);
    curve.second_half_shift_s = ParabolaMinimum(curve.shifts_s, curve.second_half_rmse);
  }
  return curves;
}

}  // namespace pdlvo
