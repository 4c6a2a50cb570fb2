#pragma once
// A point of a keyframe with LiDAR depth, ready to become photometric factors.
#include <Eigen/Core>

namespace pdlvo {

enum class DepthSource : unsigned char {
  kLidarPoint,  // the pixel is the sub-pixel projection of one LiDAR return; depth is its z
};

struct DepthPoint {
  int camera = 0;                                    // rig index of the host camera
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();   // level 0, sub-pixel
  double depth = 0.0;                                // z in the host camera, metres
  double gradient = 0.0;                             // image gradient magnitude at the pixel (level 0)
  DepthSource source = DepthSource::kLidarPoint;
};

}  // namespace pdlvo
