#pragma once
// One LiDAR sweep in the LiDAR frame, as a PCL cloud, with optional per-point
// time (seconds relative to the frame timestamp).
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

namespace pdlvo {

struct LidarScan {
  pcl::PointCloud<pcl::PointXYZI> points;
  // Empty, or one time per point.
  std::vector<float> time;

  bool has_time() const { return !time.empty(); }
  std::size_t size() const { return points.size(); }
};

}  // namespace pdlvo
