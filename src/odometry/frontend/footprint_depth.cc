#include "odometry/frontend/footprint_depth.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>

namespace pdlvo {
namespace {

// Summed-area tables of the inverse depths and the counts of one camera's
// projections, binned at their level-0 pixels: (h + 1) x (w + 1), entry (y, x)
// the sums over the pixels above and left of (y, x).
struct ProjectionSums {
  ProjectionSums(const std::vector<LidarProjection>& projections, const cv::Size& size)
      : inverse_depth(size.height + 1, size.width + 1, 0.0), count(size.height + 1, size.width + 1, 0.0) {
    for (const LidarProjection& p : projections) {
      // Pixel centres are at whole coordinates.
      const int x = std::clamp(static_cast<int>(std::floor(p.pixel.x() + 0.5)), 0, size.width - 1);
      const int y = std::clamp(static_cast<int>(std::floor(p.pixel.y() + 0.5)), 0, size.height - 1);
      inverse_depth(y + 1, x + 1) += 1.0 / p.depth;
      count(y + 1, x + 1) += 1.0;
    }
    for (int y = 1; y <= size.height; ++y) {
      for (int x = 1; x <= size.width; ++x) {
        inverse_depth(y, x) += inverse_depth(y - 1, x) + inverse_depth(y, x - 1) - inverse_depth(y - 1, x - 1);
        count(y, x) += count(y - 1, x) + count(y, x - 1) - count(y - 1, x - 1);
      }
    }
  }

  // The sums over the pixels x0 <= x < x1, y0 <= y < y1.
  static double Box(const cv::Mat1d& table, int x0, int y0, int x1, int y1) {
    if (x1 <= x0 || y1 <= y0) return 0.0;
    return table(y1, x1) - table(y0, x1) - table(y1, x0) + table(y0, x0);
  }

  cv::Mat1d inverse_depth, count;
};

}  // namespace

void SetFootprintDepths(const std::vector<std::vector<LidarProjection>>& projections,
                        const std::vector<cv::Size>& sizes, int from_level, double radius,
                        std::vector<DepthPoint>* points) {
  CHECK_EQ(projections.size(), sizes.size());
  CHECK_GT(radius, 0.0);
  if (from_level <= 0 || from_level > kMaxCoarseDepthLevels || points->empty()) return;
  for (std::size_t c = 0; c < projections.size(); ++c) {
    bool any = false;
    for (const DepthPoint& p : *points) any = any || p.camera == static_cast<int>(c);
    if (!any) continue;
    const cv::Size& size = sizes[c];
    const ProjectionSums sums(projections[c], size);
    for (DepthPoint& p : *points) {
      if (p.camera != static_cast<int>(c)) continue;
      for (int k = from_level; k <= kMaxCoarseDepthLevels; ++k) {
        const double r = radius * (1 << k);
        // The pixels whose centres lie within r of the point, clamped to the image.
        const int x0 = std::clamp(static_cast<int>(std::ceil(p.pixel.x() - r)), 0, size.width);
        const int x1 = std::clamp(static_cast<int>(std::floor(p.pixel.x() + r)) + 1, 0, size.width);
        const int y0 = std::clamp(static_cast<int>(std::ceil(p.pixel.y() - r)), 0, size.height);
        const int y1 = std::clamp(static_cast<int>(std::floor(p.pixel.y() + r)) + 1, 0, size.height);
        const double n = ProjectionSums::Box(sums.count, x0, y0, x1, y1);
        const double inverse = n > 0.0 ? ProjectionSums::Box(sums.inverse_depth, x0, y0, x1, y1) / n : 0.0;
        p.coarse_depths[k - 1] = inverse > 0.0 ? 1.0 / inverse : 0.0;
      }
    }
  }
}

}  // namespace pdlvo
