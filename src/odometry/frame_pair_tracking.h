#pragma once
// One frame tracked against a keyframe outside the odometry, as the odometry
// tracks it: both bodies estimated at the middle of the cameras' capture
// times (docs/design.md, "Estimation time"), the keyframe's scan deskewed to
// that time and projected into each camera at its capture time, the
// keyframe's points selected from it; the result is brought back to the
// frames' own times. For the tools that track single pairs (pdlvo_track) or
// one pair under many rigs (pdlvo_time_offsets).
#include <Eigen/Geometry>

#include <vector>

#include "camera/rig.h"
#include "image/image_pyramid.h"
#include "io/frame.h"
#include "odometry/odometry.h"
#include "problems/tracking_problem.h"

namespace pdlvo {

// The bodies' motion around each frame ([v; w] per second in the body
// frame), which places every camera at its capture time and deskews the scan.
// With capture_times false every camera is taken at its frame's time and the
// scan as given (the twists are not used).
struct FramePairMotion {
  Vector6d twist_keyframe = Vector6d::Zero();
  Vector6d twist_frame = Vector6d::Zero();
  bool capture_times = true;
};

// Tracks `frame` against `keyframe` from `init` (T_cur_kf between the frames'
// own times) with the tracking, selection, projection and pyramid options of
// `options`; with `guesses`, the odometry's guesses around init
// (TrackingGuesses, taking the keyframe as the previous frame) with
// options.good_rmse. The result's T_cur_kf is between the frames' own times.
TrackingResult TrackFramePair(const Rig& rig, const Frame& keyframe, const Frame& frame,
                              const FramePairMotion& motion, const Eigen::Isometry3d& init,
                              const OdometryOptions& options, bool guesses = false);

// The same with the frames' pyramids (BuildPyramids with options.pyramid)
// given: they do not depend on the rig, so one pair tracked under many rigs
// builds them once.
TrackingResult TrackFramePair(const Rig& rig, const Frame& keyframe, const std::vector<ImagePyramid>& keyframe_pyramids,
                              const std::vector<ImagePyramid>& frame_pyramids, const FramePairMotion& motion,
                              const Eigen::Isometry3d& init, const OdometryOptions& options, bool guesses = false);

}  // namespace pdlvo
