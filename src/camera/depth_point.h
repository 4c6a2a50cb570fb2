#pragma once
// A point of a keyframe with LiDAR depth, ready to become photometric factors.
#include <Eigen/Core>
#include <array>

namespace pdlvo {

enum class DepthSource : unsigned char {
  kLidarPoint,  // the pixel is the sub-pixel projection of one LiDAR return; depth is its z
};

// Coarse pyramid levels (1 .. this) a point can carry a depth of its own for.
constexpr int kMaxCoarseDepthLevels = 7;

struct DepthPoint {
  int camera = 0;                                    // rig index of the host camera
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();   // level 0, sub-pixel
  double depth = 0.0;                                // z in the host camera, metres
  double gradient = 0.0;                             // image gradient magnitude at the pixel (level 0)
  DepthSource source = DepthSource::kLidarPoint;
  // coarse_depths[k - 1]: the depth its residual pattern moves with at
  // pyramid level k (SetFootprintDepths); 0: `depth` (so at every level
  // when none is set).
  std::array<double, kMaxCoarseDepthLevels> coarse_depths{};
};

// The depth of `p` at pyramid `level`.
inline double DepthAtLevel(const DepthPoint& p, int level) {
  if (level < 1 || level > kMaxCoarseDepthLevels || !(p.coarse_depths[level - 1] > 0.0)) return p.depth;
  return p.coarse_depths[level - 1];
}

}  // namespace pdlvo
