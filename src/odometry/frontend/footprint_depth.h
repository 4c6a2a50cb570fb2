#pragma once
// The depth a point's residual pattern moves with at the coarse pyramid
// levels.
//
// At level k a pattern pixel is a 2^k x 2^k average of the level-0 image, and
// the 8-pixel pattern with its interpolation reads the level-0 image within
// about (2 + 1 + 0.5) x 2^k pixels of the point: 2 pixels of the level for the
// pattern, 1 for the bilinear taps, half of the level's own average. What it
// sees there moves with the depths there, not with the one LiDAR return at its
// centre: tracked from the ground truth at level 4 alone, the points nearer
// than 6 m came out 18% short and those beyond 25 m 31% long
// (docs/measurements.md). A point therefore takes, at level k, 1 / the mean
// inverse depth of its camera's LiDAR projections within that square, each
// return counted once. That mends the coarse levels' length but not always
// their basin (car_speed), so the selection leaves it off by default.
#include <opencv2/core.hpp>
#include <vector>

#include "camera/depth_point.h"
#include "odometry/frontend/lidar_projection.h"

namespace pdlvo {

// Sets points[i].coarse_depths for the levels from_level .. kMaxCoarseDepthLevels
// from the projections of the point's camera within radius x 2^k pixels (a
// square of the level-0 pixels whose centres lie that close) at level k;
// `sizes` are the cameras' level-0 image sizes. A point's own projection is
// among them, so every point gets a depth. from_level 0 sets nothing.
void SetFootprintDepths(const std::vector<std::vector<LidarProjection>>& projections,
                        const std::vector<cv::Size>& sizes, int from_level, double radius,
                        std::vector<DepthPoint>* points);

}  // namespace pdlvo
