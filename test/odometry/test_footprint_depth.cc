// SetFootprintDepths, on hand-placed projections. The sums are summed-area
// tables, so the figures agree to rounding.
#include "odometry/frontend/footprint_depth.h"

#include <gtest/gtest.h>

#include <vector>

namespace pdlvo {
namespace {

LidarProjection At(double u, double v, double depth) { return {Eigen::Vector2d(u, v), depth, 0}; }

// One camera, the point at (50, 40) at 4 m; a projection at 8 m 6 px away
// (inside level 1's square of 3.5 x 2 = 7 px), one at 16 m 12 px away (inside
// level 2's 14 px) and one at 2 m 25 px away (inside level 3's 28 px).
TEST(FootprintDepth, EachLevelAveragesTheInverseDepthsUnderItsSquare) {
  const std::vector<std::vector<LidarProjection>> projections = {
      {At(50, 40, 4.0), At(56, 40, 8.0), At(50, 28, 16.0), At(75, 40, 2.0)}};
  std::vector<DepthPoint> points = {DepthPoint{0, Eigen::Vector2d(50, 40), 4.0}};
  SetFootprintDepths(projections, {cv::Size(200, 100)}, 1, 3.5, &points);
  const DepthPoint& p = points[0];
  EXPECT_NEAR(DepthAtLevel(p, 0), 4.0, 1e-12);
  EXPECT_NEAR(DepthAtLevel(p, 1), 2.0 / (1 / 4.0 + 1 / 8.0), 1e-12);
  EXPECT_NEAR(DepthAtLevel(p, 2), 3.0 / (1 / 4.0 + 1 / 8.0 + 1 / 16.0), 1e-12);
  const double all = 4.0 / (1 / 4.0 + 1 / 8.0 + 1 / 16.0 + 1 / 2.0);
  for (int level = 3; level <= kMaxCoarseDepthLevels; ++level) EXPECT_NEAR(DepthAtLevel(p, level), all, 1e-12);
  EXPECT_NEAR(DepthAtLevel(p, kMaxCoarseDepthLevels + 1), 4.0, 1e-12);  // beyond the levels a point holds

  // From level 3: the finer levels keep the point's own depth.
  std::vector<DepthPoint> from3 = {DepthPoint{0, Eigen::Vector2d(50, 40), 4.0}};
  SetFootprintDepths(projections, {cv::Size(200, 100)}, 3, 3.5, &from3);
  EXPECT_EQ(DepthAtLevel(from3[0], 1), 4.0);
  EXPECT_EQ(DepthAtLevel(from3[0], 2), 4.0);
  EXPECT_NEAR(DepthAtLevel(from3[0], 3), all, 1e-12);
}

// The square is of the pixels whose centres lie within the radius: a
// projection binned to the pixel 7 to the right counts at level 1, one binned
// to the pixel 8 to the left or below does not.
TEST(FootprintDepth, SquaresHoldThePixelsWhoseCentresLieWithinTheRadius) {
  const std::vector<std::vector<LidarProjection>> projections = {
      {At(50, 40, 4.0), At(57.4, 40, 8.0), At(42.4, 40.2, 8.0), At(50, 47.6, 16.0)}};
  std::vector<DepthPoint> points = {DepthPoint{0, Eigen::Vector2d(50, 40), 4.0}};
  SetFootprintDepths(projections, {cv::Size(200, 100)}, 1, 3.5, &points);
  // 57.4 -> pixel 57 (7 px, in), 42.4 -> pixel 42 (8 px, out), 47.6 -> pixel 48 (8 px, out).
  EXPECT_NEAR(DepthAtLevel(points[0], 1), 2.0 / (1 / 4.0 + 1 / 8.0), 1e-12);
}

// Points take their own camera's projections only, a square at the image
// edge is clipped, and level 0 (off) sets nothing.
TEST(FootprintDepth, CamerasStayApartEdgesClipAndOffSetsNothing) {
  const std::vector<std::vector<LidarProjection>> projections = {{At(1, 1, 3.0), At(4, 2, 6.0)},
                                                                 {At(2, 2, 30.0), At(1, 1, 10.0)}};
  std::vector<DepthPoint> points = {DepthPoint{0, Eigen::Vector2d(1, 1), 3.0},
                                    DepthPoint{1, Eigen::Vector2d(1, 1), 10.0}};
  std::vector<DepthPoint> untouched = points;
  SetFootprintDepths(projections, {cv::Size(20, 10), cv::Size(20, 10)}, 0, 3.5, &untouched);
  for (int k = 0; k < kMaxCoarseDepthLevels; ++k) EXPECT_EQ(untouched[0].coarse_depths[k], 0.0);
  SetFootprintDepths(projections, {cv::Size(20, 10), cv::Size(20, 10)}, 1, 3.5, &points);
  EXPECT_NEAR(DepthAtLevel(points[0], 1), 2.0 / (1 / 3.0 + 1 / 6.0), 1e-12);
  EXPECT_NEAR(DepthAtLevel(points[1], 1), 2.0 / (1 / 30.0 + 1 / 10.0), 1e-12);
  EXPECT_NEAR(DepthAtLevel(points[1], 2), DepthAtLevel(points[1], 1), 1e-12);
}

}  // namespace
}  // namespace pdlvo
