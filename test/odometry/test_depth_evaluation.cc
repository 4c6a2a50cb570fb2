#include "odometry/frontend/depth_evaluation.h"

#include <gtest/gtest.h>

#include <vector>

namespace pdlvo {
namespace {

DepthPoint PointAt(int camera, double u, double v, double depth) {
  DepthPoint p;
  p.camera = camera;
  p.pixel = Eigen::Vector2d(u, v);
  p.depth = depth;
  return p;
}

// A wall 10 m away (16-bit millimetres) with a patch of sky (0) in one corner.
cv::Mat Wall() {
  cv::Mat depth(20, 30, CV_16UC1, cv::Scalar(10000));
  depth(cv::Rect(0, 0, 5, 5)).setTo(0);
  return depth;
}

TEST(DepthEvaluation, ErrorsRelativeToTheRenderedDepth) {
  const std::vector<DepthPoint> points = {
      PointAt(0, 10.2, 10.7, 10.1),  // +1%
      PointAt(0, 20.0, 15.0, 9.9),   // -1%
      PointAt(0, 12.5, 8.0, 10.03),  // +0.3%
      PointAt(0, 25.0, 12.0, 13.0),  // +30%: an outlier
      PointAt(0, 2.0, 2.0, 4.0),     // on the sky: no ground truth
      PointAt(1, 10.0, 10.0, 20.0),  // another camera
  };
  const DepthErrorStats stats = EvaluateDepth(points, 0, Wall());
  EXPECT_EQ(stats.points, 4);
  EXPECT_DOUBLE_EQ(stats.outlier_frac, 0.25);
  EXPECT_NEAR(stats.median_rel_err, 0.01, 1e-9);  // of 0.003, 0.01, 0.01, 0.3 the upper middle
  // The bias of the points within 5%, outliers left out: (0.01 - 0.01 + 0.003) / 3.
  EXPECT_NEAR(stats.mean_signed_rel_err, 0.001, 1e-9);
}

TEST(DepthEvaluation, TooNearIsNegative) {
  const std::vector<DepthPoint> points = {PointAt(0, 10.0, 10.0, 9.8), PointAt(0, 15.0, 12.0, 9.9)};
  EXPECT_NEAR(EvaluateDepth(points, 0, Wall()).mean_signed_rel_err, -0.015, 1e-9);
}

}  // namespace
}  // namespace pdlvo
