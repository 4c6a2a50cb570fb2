#include "odometry/keyframe_decision.h"

#include <algorithm>
#include <cmath>

namespace pdlvo {
namespace {

bool InView(const PinholeCamera& camera, const Eigen::Vector3d& p_c, Eigen::Vector2d* uv) {
  if (p_c.z() <= 1e-6) return false;
  *uv = camera.Project(p_c);
  return camera.IsInside(*uv);
}

}  // namespace

KeyframeCues MeasureKeyframeCues(const Rig& rig, const std::vector<DepthPoint>& points,
                                 const Eigen::Isometry3d& T_cur_kf, bool cross_view, const std::vector<int>& cameras,
                                 const std::vector<std::vector<Brightness>>& brightness,
                                 const Eigen::MatrixXi& pair_residuals) {
  std::vector<int> used = cameras;
  if (used.empty()) {
    for (int c = 0; c < rig.num_cameras(); ++c) used.push_back(c);
  }
  KeyframeCues cues;
  double sum_t = 0.0, sum_rt = 0.0;
  int count_t = 0, count_rt = 0, visible = 0;
  for (const DepthPoint& point : points) {
    const RigCamera& host = rig.cameras[point.camera];
    const double size = host.intrinsics.width + host.intrinsics.height;
    const Eigen::Vector3d p_c = host.intrinsics.Unproject(point.pixel, point.depth);
    const Eigen::Vector3d p_b = host.T_cam_body.inverse() * p_c;
    Eigen::Vector2d uv;
    // Translation alone, seen from the host camera: p_c + R_cam_body t. The
    // body's translation: what a rotation moves the off-centre cameras (a few
    // centimetres on a Ladybug) is left to flow_rt.
    if (InView(host.intrinsics, p_c + host.T_cam_body.linear() * T_cur_kf.translation(), &uv)) {
      sum_t += ((uv - point.pixel) / size).squaredNorm();
      ++count_t;
    }
    const Eigen::Vector3d p_cur = T_cur_kf * p_b;
    if (InView(host.intrinsics, host.T_cam_body * p_cur, &uv)) {
      sum_rt += ((uv - point.pixel) / size).squaredNorm();
      ++count_rt;
    }
    const bool seen = std::any_of(used.begin(), used.end(), [&](int c) {
      if (!cross_view && c != point.camera) return false;
      const RigCamera& target = rig.cameras[c];
      return InView(target.intrinsics, target.T_cam_body * p_cur, &uv);
    });
    visible += seen ? 1 : 0;
  }
  if (count_t > 0) cues.flow_t = std::sqrt(sum_t / count_t);
  if (count_rt > 0) cues.flow_rt = std::sqrt(sum_rt / count_rt);
  if (!points.empty()) cues.visible_fraction = static_cast<double>(visible) / static_cast<double>(points.size());
  double weighted = 0.0;
  long long weights = 0;
  const int pairs = std::min<int>(static_cast<int>(brightness.size()), static_cast<int>(pair_residuals.rows()));
  for (int c = 0; c < pairs; ++c) {
    if (c >= static_cast<int>(brightness[c].size()) || c >= pair_residuals.cols()) continue;
    const int n = pair_residuals(c, c);
    if (n <= 0 || !(brightness[c][c].a > 0.0)) continue;
    weighted += n * std::abs(std::log(brightness[c][c].a));
    weights += n;
  }
  if (weights > 0) cues.log_brightness = weighted / static_cast<double>(weights);
  return cues;
}

double KeyframeScore(const KeyframeCues& cues, const KeyframeCriteria& criteria) {
  return criteria.flow_t_weight * cues.flow_t + criteria.flow_rt_weight * cues.flow_rt +
         criteria.brightness_weight * cues.log_brightness;
}

bool NeedsKeyframe(const KeyframeCues& cues, double inlier_fraction, int frames_since_keyframe,
                   const KeyframeCriteria& criteria) {
  return KeyframeScore(cues, criteria) > 1.0 || cues.visible_fraction < criteria.min_visible_fraction ||
         inlier_fraction < criteria.min_inlier_fraction || frames_since_keyframe >= criteria.max_gap;
}

}  // namespace pdlvo
