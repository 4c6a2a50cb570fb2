#pragma once
// When a tracked frame becomes a keyframe: DSO's criteria for a rig of
// cameras. The cues say how far the current view has moved from the newest
// keyframe's, measured on the keyframe's points.
#include <Eigen/Geometry>
#include <vector>

#include "camera/depth_point.h"
#include "camera/rig.h"
#include "problems/brightness.h"

namespace pdlvo {

struct KeyframeCues {
  // RMS shift of the points in their host camera's image (each point in its
  // own camera, one RMS over all), as a fraction of the image's width +
  // height (as DSO): under the body's translation of T_cur_kf alone (the parallax that changes how the points look), and under the
  // whole motion, over the points that stay inside their host image.
  double flow_t = 0.0;
  double flow_rt = 0.0;
  // Fraction of the points in front of and inside the image of a camera that
  // tracking pairs with their host: any camera in use with cross-view pairs,
  // the host alone without.
  double visible_fraction = 1.0;
  // |log a| of the same-camera pairs' brightness gains, weighted by the pairs'
  // residuals (one gain for the frame, as in DSO).
  double log_brightness = 0.0;
};

// `cameras`: the cameras the current frame can use (empty: all). `brightness` and
// `pair_residuals` as TrackingResult gives them ([keyframe camera][current
// camera]); either may be empty.
KeyframeCues MeasureKeyframeCues(const Rig& rig, const std::vector<DepthPoint>& points,
                                 const Eigen::Isometry3d& T_cur_kf, bool cross_view, const std::vector<int>& cameras,
                                 const std::vector<std::vector<Brightness>>& brightness,
                                 const Eigen::MatrixXi& pair_residuals);

// DSO's rule: a keyframe when
//   flow_t_weight flow_t + flow_rt_weight flow_rt + brightness_weight |log a| > 1,
// when fewer points than min_visible_fraction stay visible, when tracking's
// inlier fraction drops below min_inlier_fraction, or after max_gap frames.
struct KeyframeCriteria {
  double flow_t_weight = 25.0;
  double flow_rt_weight = 5.0;
  double brightness_weight = 2.0;
  double min_visible_fraction = 0.7;
  double min_inlier_fraction = 0.8;
  int max_gap = 8;
};

// The weighted sum of the cues that DSO compares with 1.
double KeyframeScore(const KeyframeCues& cues, const KeyframeCriteria& criteria);

// `inlier_fraction`: tracking's; `frames_since_keyframe`: counting this frame.
bool NeedsKeyframe(const KeyframeCues& cues, double inlier_fraction, int frames_since_keyframe,
                   const KeyframeCriteria& criteria);

}  // namespace pdlvo
