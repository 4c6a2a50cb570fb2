#include "lidar/lidar_deskew.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdlvo {

LidarScan DeskewScan(const LidarScan& scan, const Vector6d& twist_lidar, double to_time) {
  if (!scan.has_time() && to_time == 0.0) return scan;
  LidarScan out = scan;
  // Points come in firing order: the motion of a time step of 20 us (0.2 mm
  // at 10 m/s) is shared by the points of that step.
  constexpr double kStep = 2e-5;
  long cached_step = std::numeric_limits<long>::min();
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double time = scan.has_time() ? static_cast<double>(scan.time[i]) : 0.0;
    const long step = std::lround(time / kStep);
    if (step != cached_step) {
      motion = SE3Exp((static_cast<double>(step) * kStep - to_time) * twist_lidar);
      cached_step = step;
    }
    const auto& p = scan.points[i];
    const Eigen::Vector3d q = motion * Eigen::Vector3d(p.x, p.y, p.z);
    out.points[i].x = static_cast<float>(q.x());
    out.points[i].y = static_cast<float>(q.y());
    out.points[i].z = static_cast<float>(q.z());
  }
  std::fill(out.time.begin(), out.time.end(), 0.0f);
  return out;
}

Vector6d LidarTwist(const Rig& rig, const Vector6d& twist_body) {
  return SE3Adjoint(rig.T_body_lidar.inverse()) * twist_body;
}

}  // namespace pdlvo
