#pragma once
// A trajectory: body poses in the world with their timestamps (seconds).
#include <vector>

#include <Eigen/Geometry>

#include "geometry/se3.h"

namespace pdlvo {

struct StampedPose {
  double t = 0.0;
  Eigen::Isometry3d T_w_b = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<StampedPose>;

// Sum of the distances between consecutive positions, in metres.
inline double PathLength(const Trajectory& trajectory) {
  double length = 0.0;
  for (size_t i = 1; i < trajectory.size(); ++i) {
    length += (trajectory[i].T_w_b.translation() -
               trajectory[i - 1].T_w_b.translation()).norm();
  }
  return length;
}

// The body's twist ([v; w] per second, body frame) that takes it from `from`
// to `to`: T_w_b(to) = T_w_b(from) Exp(dt twist). Zero unless time increases.
inline Vector6d TwistBetween(const StampedPose& from, const StampedPose& to) {
  const double dt = to.t - from.t;
  if (!(dt > 0.0)) return Vector6d::Zero();
  return SE3Log(from.T_w_b.inverse() * to.T_w_b) / dt;
}

}  // namespace pdlvo
