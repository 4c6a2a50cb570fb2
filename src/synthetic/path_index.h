#pragma once
// Where a ground point lies relative to the vehicle path: distance along the
// path and signed lateral offset (left positive), for laying out roads,
// markings and objects. A grid of nearest path samples makes queries O(1).
#include <Eigen/Core>

#include <vector>

#include "synthetic/motion.h"

namespace pdlvo::synthetic {

class PathIndex {
 public:
  // `path` densely sampled (spacing well below `radius_m`); queries farther
  // than radius_m from it return false.
  PathIndex(std::vector<PathSample> path, double radius_m);

  bool Locate(const Eigen::Vector2d& xy, double* along, double* lateral) const;
  // Distance to the polyline (a large number beyond the radius).
  double Distance(const Eigen::Vector2d& xy) const;

  const std::vector<PathSample>& path() const { return path_; }

 private:
  int NearestSample(const Eigen::Vector2d& xy) const;

  std::vector<PathSample> path_;
  double radius_;
  double cell_ = 1.0;
  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<int> nearest_;  // per cell, -1 = beyond the radius
};

}  // namespace pdlvo::synthetic
