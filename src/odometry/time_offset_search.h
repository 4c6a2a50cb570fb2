#pragma once
// Each camera's capture-time offset (RigCamera::time_offset_s) checked against
// its images. A camera whose offset is wrong by dt is placed, in every frame,
// where the rig was dt earlier or later: its LiDAR depths land beside the
// edges they belong to, and its motion between two frames is off by dt x the
// change of velocity, so its own residuals grow however well the rest of the
// rig tracks. For each camera and each shift of its offset, frame pairs are
// tracked with the whole rig from a reference motion (the ground truth, or
// the odometry's own trajectory), and the RMSE of the camera's same-camera
// blocks is pooled over the pairs; a parabola through the lowest shift and its
// two neighbours gives the estimate. Same-camera blocks only: the cross-view
// blocks of a real rig mislead (docs/measurements.md, "Capture-time offsets
// from the images").
#include <Eigen/Geometry>

#include <functional>
#include <optional>
#include <vector>

#include "camera/rig.h"
#include "geometry/trajectory.h"
#include "io/dataset.h"
#include "odometry/frame_pair_tracking.h"
#include "odometry/odometry.h"

namespace pdlvo {

// Frame `frame` tracked against `keyframe` (positions in the dataset) from
// the reference's T_cur_kf, its cameras placed along the reference's motion.
struct ReferencePair {
  int keyframe = 0;
  int frame = 0;
  Eigen::Isometry3d T_cur_kf = Eigen::Isometry3d::Identity();
  FramePairMotion motion;
};

// The pairs (k, k + gap), k = first, first + step, ... <= last, from
// `reference` (a pose per frame position, nullopt where it has none); each
// frame's twist over the step before it (after it for position 0). Pairs
// that need a missing pose are left out.
std::vector<ReferencePair> ReferencePairs(const std::vector<std::optional<StampedPose>>& reference, int first,
                                          int last, int step, int gap);

// The poses of `trajectory` at the frames' timestamps: the nearest within
// max_diff_s, else nullopt.
std::vector<std::optional<StampedPose>> PosesAtFrames(const Trajectory& trajectory,
                                                      const std::vector<FrameStamp>& stamps, double max_diff_s);

struct TimeOffsetSearchOptions {
  std::vector<double> shifts_s = {-0.04, -0.03, -0.02, -0.01, 0.0, 0.01, 0.02, 0.03, 0.04};  // added to each offset
  std::vector<int> cameras;  // the cameras searched, one at a time; empty = all
  OdometryOptions odometry;  // its tracking, selection, projection and pyramid
};

struct OffsetCurve {
  int camera = 0;
  std::vector<double> shifts_s;
  // Per shift: the camera's same-camera RMSE pooled over the pairs that
  // tracked at every shift (NaN if none did).
  std::vector<double> rmse;
  // [shift][pair]: the camera's same-camera RMSE and blocks in each pair
  // (NaN and 0 where that pair did not track or the camera had no block).
  std::vector<std::vector<double>> pair_rmse;
  std::vector<std::vector<int>> pair_blocks;
  // The shift that fits the images best (ParabolaMinimum of rmse); none
  // when the lowest RMSE is at an end of the shifts or beside a shift
  // without one.
  std::optional<double> best_shift_s;
  // The same from the first and from the second half of the pairs (in
  // their order: two stretches of the recording), which tells how well the
  // estimate holds along it.
  std::optional<double> first_half_shift_s;
  std::optional<double> second_half_shift_s;
  std::vector<double> first_half_rmse;  // per shift, pooled over each half
  std::vector<double> second_half_rmse;
};

// One curve per searched camera, in the order of options.cameras, with the
// shifts applied to `rig` (the dataset's frames, any rig of its cameras).
// `progress(done, total)` after each pair, if given.
std::vector<OffsetCurve> SearchTimeOffsets(const Dataset& dataset, const Rig& rig,
                                           const std::vector<ReferencePair>& pairs,
                                           const TimeOffsetSearchOptions& options,
                                           const std::function<void(int, int)>& progress = {});

// The vertex of the parabola through the lowest finite y (the first on
// ties; not at either end) and its two neighbours, x increasing; nullopt if
// the lowest is at an end or a neighbour is not finite.
std::optional<double> ParabolaMinimum(const std::vector<double>& x, const std::vector<double>& y);

// The curve whose RMSE falls most from shift 0 to its lowest shift,
// relative to its RMSE at shift 0, and that lowest shift (its estimate, or
// the end of the shifts where the lowest lies there): the camera to mend
// first. A camera timed far off pulls the whole rig's track and with it the
// other cameras' curves, so only the clearest error is taken before the next
// search. Only curves whose two halves of the pairs also have their lowest
// on the same side of shift 0 count: a fall that one stretch of the
// recording does not show is noise. nullopt when no curve counts or shift 0
// was not tried.
struct CameraToMend {
  std::size_t curve = 0;
  double shift_s = 0.0;
  double fall = 0.0;  // (rmse at 0 - lowest) / rmse at 0
};
std::optional<CameraToMend> MostImproved(const std::vector<OffsetCurve>& curves);

// The rig with camera `camera`'s time_offset_s moved by shift_s.
Rig WithTimeOffsetShifted(const Rig& rig, int camera, double shift_s);

}  // namespace pdlvo
