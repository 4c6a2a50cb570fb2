#include "odometry/frontend/depth_evaluation.h"

#include <algorithm>
#include <cmath>

namespace pdlvo {

double GroundTruthDepthAt(const cv::Mat& depth_mm, const Eigen::Vector2d& pixel) {
  if (depth_mm.empty() || pixel.x() < 0 || pixel.y() < 0 || pixel.x() > depth_mm.cols - 1 ||
      pixel.y() > depth_mm.rows - 1)
    return 0.0;
  const int x0 = std::min(static_cast<int>(pixel.x()), depth_mm.cols - 2);
  const int y0 = std::min(static_cast<int>(pixel.y()), depth_mm.rows - 2);
  double d[4];
  for (int k = 0; k < 4; ++k) d[k] = depth_mm.at<uint16_t>(y0 + k / 2, x0 + k % 2) / 1000.0;
  const double lo = *std::min_element(d, d + 4), hi = *std::max_element(d, d + 4);
  const double fx = pixel.x() - x0, fy = pixel.y() - y0;
  if (lo > 0.0 && hi <= 1.05 * lo) {
    const double inv = (1 - fy) * ((1 - fx) / d[0] + fx / d[1]) + fy * ((1 - fx) / d[2] + fx / d[3]);
    return 1.0 / inv;
  }
  return d[(fy >= 0.5 ? 2 : 0) + (fx >= 0.5 ? 1 : 0)];
}

DepthErrorStats EvaluateDepth(const std::vector<DepthPoint>& points, int camera, const cv::Mat& depth_mm) {
  std::vector<double> errors;
  double signed_sum = 0.0;
  int within = 0;
  for (const DepthPoint& p : points) {
    if (p.camera != camera) continue;
    const double gt = GroundTruthDepthAt(depth_mm, p.pixel);
    if (gt <= 0.0) continue;
    const double relative = (p.depth - gt) / gt;
    errors.push_back(std::abs(relative));
    if (std::abs(relative) <= 0.05) {
      signed_sum += relative;
      ++within;
    }
  }
  DepthErrorStats stats;
  stats.points = static_cast<int>(errors.size());
  if (errors.empty()) return stats;
  stats.mean_signed_rel_err = within > 0 ? signed_sum / within : 0.0;
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  stats.median_rel_err = errors[errors.size() / 2];
  stats.outlier_frac =
      static_cast<double>(std::count_if(errors.begin(), errors.end(), [](double e) { return e > 0.05; })) /
      errors.size();
  return stats;
}

}  // namespace pdlvo
