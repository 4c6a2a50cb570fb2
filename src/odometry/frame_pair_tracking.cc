#include "odometry/frame_pair_tracking.h"

#include "image/image_pyramid.h"
#include "lidar/lidar_deskew.h"
#include "odometry/frontend/lidar_projection.h"
#include "odometry/frontend/point_selector.h"

namespace pdlvo {

TrackingResult TrackFramePair(const Rig& rig, const Frame& keyframe, const Frame& frame,
                              const FramePairMotion& motion, const Eigen::Isometry3d& init,
                              const OdometryOptions& options, bool guesses) {
  return TrackFramePair(rig, keyframe, BuildPyramids(keyframe.images, options.pyramid),
                        BuildPyramids(frame.images, options.pyramid), motion, init, options, guesses);
}

TrackingResult TrackFramePair(const Rig& rig, const Frame& keyframe, const std::vector<ImagePyramid>& keyframe_pyramids,
                              const std::vector<ImagePyramid>& frame_pyramids, const FramePairMotion& motion,
                              const Eigen::Isometry3d& init, const OdometryOptions& options, bool guesses) {
  const Vector6d twist_keyframe = motion.capture_times ? motion.twist_keyframe : Vector6d::Zero();
  const Vector6d twist_frame = motion.capture_times ? motion.twist_frame : Vector6d::Zero();
  const double estimation_time = motion.capture_times ? CaptureMidpoint(rig) : 0.0;
  const Rig rig_estimated = WithTimeOffsetsFrom(rig, estimation_time);
  const Eigen::Isometry3d T_estimated_frame_keyframe = EstimatedToFrameTime(estimation_time, twist_keyframe);
  const Eigen::Isometry3d T_estimated_frame_current = EstimatedToFrameTime(estimation_time, twist_frame);
  const LidarScan scan = DeskewScan(keyframe.scan, LidarTwist(rig, twist_keyframe), estimation_time);
  const std::vector<DepthPoint> points = SelectPoints(
      keyframe.images, rig_estimated,
      ProjectScan(scan, rig_estimated, CaptureExtrinsics(rig_estimated, twist_keyframe), options.projection),
      options.selection);
  Tracker tracker(rig_estimated, options.tracking);
  tracker.SetKeyframe(keyframe_pyramids, points, twist_keyframe);
  const Eigen::Isometry3d init_estimated = T_estimated_frame_current * init * T_estimated_frame_keyframe.inverse();
  TrackingResult result =
      guesses ? tracker.TrackWithGuesses(frame_pyramids, TrackingGuesses(Eigen::Isometry3d::Identity(), init_estimated),
                                         options.good_rmse, twist_frame)
              : tracker.Track(frame_pyramids, init_estimated, twist_frame);
  result.T_cur_kf = T_estimated_frame_current.inverse() * result.T_cur_kf * T_estimated_frame_keyframe;
  return result;
}

}  // namespace pdlvo
