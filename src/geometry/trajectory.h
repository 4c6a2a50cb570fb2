#pragma once
// A trajectory: body poses in the world with their timestamps (seconds).
#include <vector>

#include <Eigen/Geometry>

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

}  // namespace pdlvo
