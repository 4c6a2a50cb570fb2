#pragma once
// Accuracy of point depths against ground-truth depth images (synthetic
// sequences written with --write_depth).
#include <opencv2/core.hpp>

#include <vector>

#include "camera/depth_point.h"

namespace pdlvo {

struct DepthErrorStats {
  int points = 0;               // points with a ground-truth depth
  double median_rel_err = 0.0;  // median |d - d_gt| / d_gt
  double outlier_frac = 0.0;    // fraction with relative error above 5%
  // mean (d - d_gt) / d_gt over the points within 5%: a bias of the depths
  // (negative: too near), which motion estimated from them inherits as a scale.
  double mean_signed_rel_err = 0.0;
};

// The ground-truth depth (metres) at a sub-pixel position of a 16-bit
// millimetre depth image: inverse depth interpolated bilinearly when the four
// neighbours lie on one surface (exact on planes), the nearest pixel's depth
// otherwise; 0 if there is none (sky or outside).
double GroundTruthDepthAt(const cv::Mat& depth_mm, const Eigen::Vector2d& pixel);

// Statistics over `points` of one camera (those with points[i].camera == camera).
DepthErrorStats EvaluateDepth(const std::vector<DepthPoint>& points, int camera, const cv::Mat& depth_mm);

}  // namespace pdlvo
